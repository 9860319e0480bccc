//! The controller's memory between frames: e of the last commanding frame,
//! whether there is one, and Σe (PID only). The model's `pwm::YawLaw`
//! holds the same registers.

use crate::params::{Controller, Params};
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct ControllerHistory {
    pub clock: Signal<In, Clock>,
    /// Forget everything (reset, and every frame that commands no rotation).
    pub forget: Signal<In, Bit>,
    /// Keep `integral_next` as Σe (PID only; Σe stays 0 otherwise).
    pub integrate: Signal<In, Bit>,
    pub integral_next: Signal<In, Bits<32>>,
    /// Keep `error` as the last commanding frame's e.
    pub remember: Signal<In, Bit>,
    pub error: Signal<In, Bits<32>>,
    /// The registers below, as outputs.
    pub last_error: Signal<Out, Bits<32>>,
    pub has_last: Signal<Out, Bit>,
    pub error_sum: Signal<Out, Bits<32>>,

    /// Two's complement Q8 (public for the simulations to compare).
    pub prev_error: DFF<Bits<32>>,
    pub prev_valid: DFF<Bit>,
    pub integral: DFF<Bits<32>>,
    has_i: Constant<Bit>,
}

impl ControllerHistory {
    pub fn new(p: &Params) -> ControllerHistory {
        ControllerHistory {
            clock: Default::default(),
            forget: Default::default(),
            integrate: Default::default(),
            integral_next: Default::default(),
            remember: Default::default(),
            error: Default::default(),
            last_error: Default::default(),
            has_last: Default::default(),
            error_sum: Default::default(),
            prev_error: Default::default(),
            prev_valid: Default::default(),
            integral: Default::default(),
            has_i: Constant::new(p.yaw.controller == Controller::Pid),
        }
    }
}

impl Logic for ControllerHistory {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, prev_error, prev_valid, integral);
        if self.integrate.val() & self.has_i.val() {
            self.integral.d.next = self.integral_next.val();
        }
        if self.remember.val() {
            self.prev_error.d.next = self.error.val();
            self.prev_valid.d.next = true;
        }
        if self.forget.val() {
            self.prev_error.d.next = 0.into();
            self.prev_valid.d.next = false;
            self.integral.d.next = 0.into();
        }
        self.last_error.next = self.prev_error.q.val();
        self.has_last.next = self.prev_valid.q.val();
        self.error_sum.next = self.integral.q.val();
    }
}
