//! The low-pass filter (§3.5, the model's `filter::LowPass`) for a found
//! angle θ: the first fills the window; each later one is compared with
//! every slot (the sum of relative angles), the jump test is the old
//! window's mean, and the command the new window's mean, as θ replaces the
//! oldest slot. One step per `ready` while the parent's pass runs.

use super::arith::LowPassArith;
use super::window::FilterWindow;
use crate::params::Params;
use rust_hdl::prelude::*;

#[derive(Copy, Clone, Debug, PartialEq, LogicState)]
pub enum FilterPhase {
    /// Slot `step` relative to θ into the sum.
    Sum,
    /// The relative angle of the slot θ replaces, registered (it ends a long
    /// path that would otherwise run on into the new mean).
    Replace,
    /// The jump test and the command; θ joins the window.
    Mean,
}

#[derive(LogicBlock)]
pub struct LowPassFilter {
    pub clock: Signal<In, Clock>,
    /// Synchronous reset: the window empty, the command 0.
    pub reset: Signal<In, Bit>,
    /// The arithmetic's registers hold the current step's values.
    pub ready: Signal<In, Bit>,
    /// The parent's filter pass: take a step on each `ready`.
    pub run: Signal<In, Bit>,
    /// The first angle: fill the window with θ, command θ.
    pub fill: Signal<In, Bit>,
    pub theta: Signal<In, Bits<16>>,
    /// The pass ends this clock (`jump` and `command` from the next).
    pub done: Signal<Out, Bit>,
    pub filled: Signal<Out, Bit>,
    pub jump: Signal<Out, Bit>,
    /// The commanded (filtered) angle, Q8 degrees.
    pub command: Signal<Out, Bits<16>>,

    /// The window's registers (public for the simulations to compare).
    pub window: FilterWindow,
    arith: LowPassArith,
    phase: DFF<FilterPhase>,
    /// `phase` is `Mean`, in a register of its own: `done` is computed
    /// from it beside the yaw control's state, not in the LUT of the
    /// window's write (`phase == Mean`), which the placer puts beside the
    /// slots across the die.
    at_mean: DFF<Bit>,
    phase_next: Signal<Local, FilterPhase>,
    step: DFF<Bits<5>>,
    sum: DFF<Bits<32>>,
    replaced_rel: DFF<Bits<32>>,
    jump_r: DFF<Bit>,
    cmd: DFF<Bits<16>>,
    acting: Signal<Local, Bit>,
    window_last: Constant<Bits<5>>,
    max_jump: Constant<Bits<32>>,
}

impl LowPassFilter {
    pub fn new(p: &Params) -> LowPassFilter {
        LowPassFilter {
            clock: Default::default(),
            reset: Default::default(),
            ready: Default::default(),
            run: Default::default(),
            fill: Default::default(),
            theta: Default::default(),
            done: Default::default(),
            filled: Default::default(),
            jump: Default::default(),
            command: Default::default(),
            at_mean: Default::default(),
            phase_next: Default::default(),
            window: FilterWindow::new(p),
            arith: LowPassArith::new(p),
            phase: Default::default(),
            step: Default::default(),
            sum: Default::default(),
            replaced_rel: Default::default(),
            jump_r: Default::default(),
            cmd: Default::default(),
            acting: Default::default(),
            window_last: Constant::new((p.filter.window as u64 - 1).to_bits()),
            max_jump: Constant::new((p.max_jump_q8() as u64).to_bits()),
        }
    }
}

impl Logic for LowPassFilter {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            phase,
            at_mean,
            step,
            sum,
            replaced_rel,
            jump_r,
            cmd
        );
        self.phase_next.next = self.phase.q.val();
        self.acting.next = self.run.val() & self.ready.val();
        self.window.clock.next = self.clock.val();
        self.window.reset.next = self.reset.val();
        self.window.theta.next = self.theta.val();
        self.window.fill.next = self.fill.val();
        self.window.push.next = self.acting.val() & (self.phase.q.val() == FilterPhase::Mean);
        self.window.read_index.next = self.step.q.val();
        self.window.read_oldest.next = self.phase.q.val() == FilterPhase::Replace;
        self.arith.clock.next = self.clock.val();
        self.arith.slot.next = self.window.slot.val();
        self.arith.theta.next = self.theta.val();
        self.arith.sum.next = self.sum.q.val();
        self.arith.replaced_rel.next = self.replaced_rel.q.val();
        self.done.next = self.acting.val() & self.at_mean.q.val();
        if self.acting.val() {
            match self.phase.q.val() {
                FilterPhase::Sum => {
                    self.sum.d.next = self.sum.q.val() + self.arith.rel.val();
                    self.step.d.next = self.step.q.val() + 1;
                    if self.step.q.val() == self.window_last.val() {
                        self.phase_next.next = FilterPhase::Replace;
                    }
                }
                FilterPhase::Replace => {
                    self.replaced_rel.d.next = self.arith.rel.val();
                    self.phase_next.next = FilterPhase::Mean;
                }
                FilterPhase::Mean => {
                    self.jump_r.d.next = self.arith.mean_abs.val() > self.max_jump.val();
                    self.cmd.d.next = bit_cast::<16, 32>(self.arith.command.val());
                    self.step.d.next = 0.into();
                    self.sum.d.next = 0.into();
                    self.phase_next.next = FilterPhase::Sum;
                }
                _ => {
                    self.phase_next.next = FilterPhase::Sum;
                }
            }
        }
        if self.fill.val() {
            self.cmd.d.next = self.theta.val();
            self.jump_r.d.next = false;
        }
        if self.reset.val() {
            self.phase_next.next = FilterPhase::Sum;
            self.step.d.next = 0.into();
            self.sum.d.next = 0.into();
            self.cmd.d.next = 0.into();
        }
        // Through a local: a DFF's input read back here is a delta late
        // in rust-hdl's simulation.
        self.phase.d.next = self.phase_next.val();
        self.at_mean.d.next = self.phase_next.val() == FilterPhase::Mean;
        self.filled.next = self.window.filled.val();
        self.jump.next = self.jump_r.q.val();
        self.command.next = self.cmd.q.val();
    }
}
