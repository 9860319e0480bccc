//! From the extraction result to the yaw pulse width: the angle in Q8
//! degrees, the low-pass filter (§3.5) and eq. (2), in the model's integer
//! arithmetic (see the model's `filter` and `pwm` modules for the readings).
//!
//! Once per frame, sequentially:
//!   θ      = n·δ or 90° + (n − K/2)·δ from the Q4 index (one multiply)
//!   filter = window of the last W angles; a jump beyond max_jump → no rotation
//!   D      = T_stable ± (sum + 2^15) >> 16, clamped to C−..C+, where the
//!            Q16 sum is e·G (eq. 2), + Δe·GD (PD, PID), + Σe·GI >> 8 (PID):
//!            one multiply per term, each an unsigned magnitude and a sign
//!
//! Timing: every arithmetic step is a register of its own (the child
//! blocks in `arith`, each register computed every clock from registers),
//! so no path holds more than one carry chain and a multiplexer. A state
//! acts only once its operands have run through that pipeline: `settle`
//! counts `SETTLE` clocks after each action (and after the multiplier
//! finishes), at a few hundred clocks per frame. This block is the
//! sequencer: the states, the window, the controller's registers and the
//! one multiplier the angle and the terms share.

pub mod arith;

use crate::arith::SeqMultiplier;
use crate::layout::IDX_FRAC;
use crate::params::{Controller, Params};
use arith::{AngleOfIndex, ControllerOperands, Eq2Output, LowPassArith, NextTerm};
use rust_hdl::prelude::*;

/// Largest filter window (a power of two up to 16, validated in `Params`).
pub const MAX_WINDOW: usize = 16;

#[derive(Copy, Clone, Debug, PartialEq, LogicState)]
pub enum YawState {
    Idle,
    Angle,
    Filter,
    /// The relative angle of the slot θ replaces, registered (it ends a long
    /// path that would otherwise run on into the new mean).
    Replace,
    Mean,
    Pulse,
    /// One multiply per controller term, summed into `acc`.
    Terms,
    Clamp,
}

#[derive(LogicBlock)]
pub struct YawControl {
    pub clock: Signal<In, Clock>,
    /// Synchronous reset: the power-up state (filter empty, no controller
    /// history, the pulse T_stable).
    pub reset: Signal<In, Bit>,
    /// One clock with a new extraction result.
    pub update: Signal<In, Bit>,
    pub found: Signal<In, Bit>,
    pub index_q: Signal<In, Bits<16>>,
    /// The yaw pulse width in µs, and its outcome (0 no bar, 1 jump, 2 command).
    pub pulse_us: Signal<Out, Bits<16>>,
    pub outcome: Signal<Out, Bits<2>>,
    /// The commanded (filtered) angle, Q8 degrees, valid with outcome 2.
    pub command: Signal<Out, Bits<16>>,
    /// One clock when `pulse_us` has been updated.
    pub done: Signal<Out, Bit>,

    mul: SeqMultiplier,
    /// The low-pass filter's registers (public for the simulations to compare).
    pub window: Vec<DFF<Bits<16>>>,
    state: DFF<YawState>,
    pub filled: DFF<Bit>,
    pub next_slot: DFF<Bits<5>>,
    step: DFF<Bits<5>>,
    started: DFF<Bit>,
    theta: DFF<Bits<16>>,
    sum: DFF<Bits<32>>,
    replaced_rel: DFF<Bits<32>>,
    jump: DFF<Bit>,
    cmd: DFF<Bits<16>>,
    /// The controller's registers: e of the last commanding frame (two's
    /// complement Q8), whether there is one, and Σe (public for the simulations).
    pub prev_error: DFF<Bits<32>>,
    pub prev_valid: DFF<Bit>,
    pub integral: DFF<Bits<32>>,
    error: DFF<Bits<32>>,
    delta: DFF<Bits<32>>,
    /// The term being multiplied (0 P, 1 D, 2 I), its sign, the running sum.
    term: DFF<Bits<2>>,
    negative: DFF<Bit>,
    acc: DFF<Bits<64>>,
    /// Starts at T_stable: no rotation before the first frame.
    r_pulse: DFFWithInit<Bits<16>>,
    r_outcome: DFF<Bits<2>>,
    r_done: DFF<Bit>,

    /// Clocks left before the pipeline registers hold the current state's values.
    settle: DFF<Bits<3>>,
    upper_r: DFF<Bit>,
    angle: AngleOfIndex,
    low_pass: LowPassArith,
    operands: ControllerOperands,
    eq2: Eq2Output,
    next_term: NextTerm,

    ready: Signal<Local, Bit>,
    upper_half: Signal<Local, Bit>,
    u_rel: Signal<Local, Bits<16>>,
    slot_select: Signal<Local, Bits<5>>,
    /// Start the multiplier on the next term this clock.
    start_term: Signal<Local, Bit>,

    half_q: Constant<Bits<16>>,
    deg_per_index: Constant<Bits<32>>,
    window_last: Constant<Bits<5>>,
    max_jump: Constant<Bits<32>>,
    has_i: Constant<Bit>,
    stable: Constant<Bits<32>>,
    settle_clocks: Constant<Bits<3>>,
}

/// Clocks a state waits after an action before it acts again: the depth
/// of the pipeline registers (four stages at most, from a window slot to
/// its relative angle) with one to spare.
pub const SETTLE: u64 = 5;

impl YawControl {
    pub fn new(p: &Params) -> YawControl {
        let w = p.filter.window as u64;
        YawControl {
            clock: Default::default(),
            reset: Default::default(),
            update: Default::default(),
            found: Default::default(),
            index_q: Default::default(),
            pulse_us: Default::default(),
            outcome: Default::default(),
            command: Default::default(),
            done: Default::default(),
            mul: Default::default(),
            window: (0..MAX_WINDOW).map(|_| Default::default()).collect(),
            state: Default::default(),
            filled: Default::default(),
            next_slot: Default::default(),
            step: Default::default(),
            started: Default::default(),
            theta: Default::default(),
            sum: Default::default(),
            replaced_rel: Default::default(),
            jump: Default::default(),
            cmd: Default::default(),
            prev_error: Default::default(),
            prev_valid: Default::default(),
            integral: Default::default(),
            error: Default::default(),
            delta: Default::default(),
            term: Default::default(),
            negative: Default::default(),
            acc: Default::default(),
            r_pulse: DFFWithInit::new((p.pwm.stable_us as u64).to_bits()),
            r_outcome: Default::default(),
            r_done: Default::default(),
            settle: Default::default(),
            upper_r: Default::default(),
            angle: Default::default(),
            low_pass: LowPassArith::new(p),
            operands: ControllerOperands::new(p),
            eq2: Eq2Output::new(p),
            next_term: NextTerm::new(p),
            ready: Default::default(),
            upper_half: Default::default(),
            u_rel: Default::default(),
            slot_select: Default::default(),
            start_term: Default::default(),
            half_q: Constant::new(((p.half_angles() as u64) << IDX_FRAC).to_bits()),
            deg_per_index: Constant::new((p.deg_per_index_q() as u64).to_bits()),
            window_last: Constant::new((w - 1).to_bits()),
            max_jump: Constant::new((p.max_jump_q8() as u64).to_bits()),
            has_i: Constant::new(p.yaw.controller == Controller::Pid),
            stable: Constant::new((p.pwm.stable_us as u64).to_bits()),
            settle_clocks: Constant::new(SETTLE.to_bits()),
        }
    }
}

impl Logic for YawControl {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            state,
            filled,
            next_slot,
            step,
            started,
            theta,
            sum,
            replaced_rel,
            jump,
            cmd,
            prev_error,
            prev_valid,
            integral,
            error,
            delta,
            term,
            negative,
            acc,
            r_pulse,
            r_outcome,
            r_done,
            settle,
            upper_r
        );
        for i in 0..self.window.len() {
            self.window[i].clock.next = self.clock.val();
            self.window[i].d.next = self.window[i].q.val();
        }
        self.mul.clock.next = self.clock.val();
        self.mul.start.next = false;
        self.start_term.next = false;
        self.r_done.d.next = false;

        // A state acts once the pipeline holds its operands: `settle`
        // clocks after the last action, and never while multiplying.
        self.ready.next = (!self.settle.q.val().any()) & !self.mul.busy.val();
        if self.settle.q.val().any() {
            self.settle.d.next = self.settle.q.val() - 1;
        }
        if self.mul.busy.val() {
            self.settle.d.next = self.settle_clocks.val();
        }

        // The angle: which half of the index range, and the index within it
        // (into the multiplier as the frame's result arrives).
        self.upper_half.next = self.index_q.val() >= self.half_q.val();
        self.u_rel.next = self.index_q.val();
        if self.upper_half.val() {
            self.u_rel.next = self.index_q.val() - self.half_q.val();
        }
        self.mul.a.next = bit_cast::<32, 16>(self.u_rel.val());
        self.mul.b.next = self.deg_per_index.val();
        self.angle.clock.next = self.clock.val();
        self.angle.product.next = self.mul.product.val();
        self.angle.upper.next = self.upper_r.q.val();

        // The filter: the window slot to compare with θ (the filter's
        // step, or the one θ replaces), the sums, the command.
        self.slot_select.next = self.step.q.val();
        if self.state.q.val() == YawState::Replace {
            self.slot_select.next = self.next_slot.q.val();
        }
        self.low_pass.clock.next = self.clock.val();
        self.low_pass.slot.next = 0.into();
        for i in 0..self.window.len() {
            if self.slot_select.val().index() == i {
                self.low_pass.slot.next = self.window[i].q.val();
            }
        }
        self.low_pass.theta.next = self.theta.q.val();
        self.low_pass.sum.next = self.sum.q.val();
        self.low_pass.replaced_rel.next = self.replaced_rel.q.val();

        // The controller's operands from the command and its registers.
        self.operands.clock.next = self.clock.val();
        self.operands.command.next = self.cmd.q.val();
        self.operands.prev_error.next = self.prev_error.q.val();
        self.operands.integral.next = self.integral.q.val();

        // The next term and its operand.
        self.next_term.beginning.next = self.state.q.val() == YawState::Pulse;
        self.next_term.term.next = self.term.q.val();
        self.next_term.error.next = self.operands.error.val();
        self.next_term.delta.next = self.delta.q.val();
        self.next_term.integral.next = self.integral.q.val();

        // A finished term into the sum, and the pulse from the sum.
        self.eq2.clock.next = self.clock.val();
        self.eq2.product.next = self.mul.product.val();
        self.eq2.integral_term.next = self.term.q.val() == 2;
        self.eq2.negative.next = self.negative.q.val();
        self.eq2.acc.next = self.acc.q.val();

        match self.state.q.val() {
            YawState::Idle => {
                if self.update.val() {
                    if self.found.val() {
                        self.mul.start.next = true;
                        self.upper_r.d.next = self.upper_half.val();
                        self.settle.d.next = self.settle_clocks.val();
                        self.state.d.next = YawState::Angle;
                    } else {
                        self.r_outcome.d.next = 0.into();
                        self.r_pulse.d.next = bit_cast::<16, 32>(self.stable.val());
                        self.r_done.d.next = true;
                        self.prev_valid.d.next = false;
                        self.prev_error.d.next = 0.into();
                        self.integral.d.next = 0.into();
                    }
                }
            }
            YawState::Angle => {
                if self.ready.val() {
                    self.theta.d.next = self.angle.theta.val();
                    self.step.d.next = 0.into();
                    self.sum.d.next = 0.into();
                    self.started.d.next = false;
                    self.settle.d.next = self.settle_clocks.val();
                    self.state.d.next = YawState::Filter;
                    if !self.filled.q.val() {
                        self.state.d.next = YawState::Pulse;
                    }
                }
            }
            YawState::Filter => {
                if self.ready.val() {
                    self.sum.d.next = self.sum.q.val() + self.low_pass.rel.val();
                    self.step.d.next = self.step.q.val() + 1;
                    self.settle.d.next = self.settle_clocks.val();
                    if self.step.q.val() == self.window_last.val() {
                        self.state.d.next = YawState::Replace;
                    }
                }
            }
            YawState::Replace => {
                if self.ready.val() {
                    self.replaced_rel.d.next = self.low_pass.rel.val();
                    self.settle.d.next = self.settle_clocks.val();
                    self.state.d.next = YawState::Mean;
                }
            }
            YawState::Mean => {
                if self.ready.val() {
                    self.jump.d.next = self.low_pass.mean_abs.val() > self.max_jump.val();
                    self.cmd.d.next = bit_cast::<16, 32>(self.low_pass.command.val());
                    for i in 0..self.window.len() {
                        if self.next_slot.q.val().index() == i {
                            self.window[i].d.next = self.theta.q.val();
                        }
                    }
                    self.next_slot.d.next = self.next_slot.q.val() + 1;
                    if self.next_slot.q.val() == self.window_last.val() {
                        self.next_slot.d.next = 0.into();
                    }
                    self.settle.d.next = self.settle_clocks.val();
                    self.state.d.next = YawState::Pulse;
                    self.started.d.next = false;
                }
            }
            YawState::Pulse => {
                if self.ready.val() {
                    if !self.filled.q.val() {
                        // The first angle fills the window and is the command.
                        for i in 0..self.window.len() {
                            self.window[i].d.next = self.theta.q.val();
                        }
                        self.filled.d.next = true;
                        self.cmd.d.next = self.theta.q.val();
                        self.jump.d.next = false;
                        self.settle.d.next = self.settle_clocks.val();
                    } else if self.jump.q.val() {
                        self.r_outcome.d.next = 1.into();
                        self.r_pulse.d.next = bit_cast::<16, 32>(self.stable.val());
                        self.r_done.d.next = true;
                        self.prev_valid.d.next = false;
                        self.prev_error.d.next = 0.into();
                        self.integral.d.next = 0.into();
                        self.state.d.next = YawState::Idle;
                    } else if !self.started.q.val() {
                        // The P term first (`next_term` is 0 in this state).
                        self.started.d.next = true;
                        self.error.d.next = self.operands.error.val();
                        self.delta.d.next = 0.into();
                        if self.prev_valid.q.val() {
                            self.delta.d.next = self.operands.delta.val();
                        }
                        if self.has_i.val() {
                            self.integral.d.next = self.operands.integral_next.val();
                        }
                        self.acc.d.next = 0.into();
                        self.start_term.next = true;
                        self.settle.d.next = self.settle_clocks.val();
                        self.state.d.next = YawState::Terms;
                    }
                }
            }
            YawState::Terms => {
                if self.ready.val() {
                    self.acc.d.next = self.eq2.acc_next.val();
                    self.settle.d.next = self.settle_clocks.val();
                    self.state.d.next = YawState::Clamp;
                    if self.next_term.more.val() {
                        self.start_term.next = true;
                        self.state.d.next = YawState::Terms;
                    }
                }
            }
            YawState::Clamp => {
                if self.ready.val() {
                    self.r_outcome.d.next = 2.into();
                    self.r_pulse.d.next = bit_cast::<16, 32>(self.eq2.pulse.val());
                    self.r_done.d.next = true;
                    self.prev_error.d.next = self.error.q.val();
                    self.prev_valid.d.next = true;
                    self.state.d.next = YawState::Idle;
                }
            }
            _ => {
                self.state.d.next = YawState::Idle;
            }
        }
        // One pass of the multiplier for the next term: |operand| · gain.
        if self.start_term.val() {
            self.term.d.next = self.next_term.which.val();
            self.negative.d.next = self.next_term.negative.val();
            self.mul.a.next = self.next_term.magnitude.val();
            self.mul.b.next = self.next_term.gain.val();
            self.mul.start.next = true;
        }
        if self.reset.val() {
            self.state.d.next = YawState::Idle;
            self.filled.d.next = false;
            self.next_slot.d.next = 0.into();
            for i in 0..self.window.len() {
                self.window[i].d.next = 0.into();
            }
            self.cmd.d.next = 0.into();
            self.prev_error.d.next = 0.into();
            self.prev_valid.d.next = false;
            self.integral.d.next = 0.into();
            self.r_pulse.d.next = bit_cast::<16, 32>(self.stable.val());
            self.r_outcome.d.next = 0.into();
            self.r_done.d.next = false;
        }
        self.pulse_us.next = self.r_pulse.q.val();
        self.outcome.next = self.r_outcome.q.val();
        self.command.next = self.cmd.q.val();
        self.done.next = self.r_done.q.val();
    }
}
