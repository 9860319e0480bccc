//! The yaw control (angle, low-pass filter, eq. 2) in rust-hdl simulation.

use super::tick;
use perch_hdl::yaw_control::YawControl;
use perch_hdl::Params;
use rust_hdl::prelude::*;

/// The hardware's answer to one frame's extraction result.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct YawStep {
    /// 0 no bar, 1 jump, 2 command.
    pub outcome: u8,
    /// The filtered angle (Q8 degrees), meaningful with a command.
    pub command: u32,
    pub pulse_us: u32,
    /// The controller's registers after the frame (two's complement).
    pub prev_error: u32,
    pub prev_valid: bool,
    pub integral: u32,
    pub cycles: u64,
}

pub struct YawSim {
    pub uut: YawControl,
}

impl YawSim {
    pub fn new(params: &Params) -> YawSim {
        let mut uut = YawControl::new(params);
        uut.connect_all();
        assert!(simulate(&mut uut, 1000), "logic did not settle");
        YawSim { uut }
    }

    /// Before any frame the pulse is T_stable.
    pub fn pulse_us(&self) -> u32 {
        self.uut.pulse_us.val().index() as u32
    }

    pub fn step(&mut self, found: bool, index_q: u32) -> YawStep {
        self.uut.update.next = true;
        self.uut.found.next = found;
        self.uut.index_q.next = (index_q as u64).to_bits();
        tick(&mut self.uut, |u| &mut u.clock);
        self.uut.update.next = false;
        let mut cycles = 1;
        while !self.uut.done.val() {
            assert!(cycles < 10_000, "yaw control never finished");
            tick(&mut self.uut, |u| &mut u.clock);
            cycles += 1;
        }
        YawStep {
            outcome: self.uut.outcome.val().index() as u8,
            command: self.uut.command.val().index() as u32,
            pulse_us: self.pulse_us(),
            prev_error: self.uut.history.prev_error.q.val().index() as u32,
            prev_valid: self.uut.history.prev_valid.q.val(),
            integral: self.uut.history.integral.q.val().index() as u32,
            cycles,
        }
    }
}
