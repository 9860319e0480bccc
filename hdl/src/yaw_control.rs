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

use crate::arith::SeqMultiplier;
use crate::layout::{DEG_FRAC, IDX_FRAC};
use crate::params::{Controller, Params};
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

    upper_half: Signal<Local, Bit>,
    u_rel: Signal<Local, Bits<16>>,
    rounded: Signal<Local, Bits<64>>,
    theta_raw: Signal<Local, Bits<16>>,
    slot_value: Signal<Local, Bits<16>>,
    diff: Signal<Local, Bits<32>>,
    wrapped: Signal<Local, Bits<32>>,
    rel: Signal<Local, Bits<32>>,
    mean: Signal<Local, Bits<32>>,
    mean_abs: Signal<Local, Bits<32>>,
    cmd_sum: Signal<Local, Bits<32>>,
    new_mean: Signal<Local, Bits<32>>,
    cmd_raw: Signal<Local, Bits<32>>,
    cmd_wrapped: Signal<Local, Bits<32>>,
    clamped: Signal<Local, Bits<32>>,
    error_now: Signal<Local, Bits<32>>,
    delta_raw: Signal<Local, Bits<32>>,
    delta_wrapped: Signal<Local, Bits<32>>,
    integral_sum: Signal<Local, Bits<32>>,
    integral_next: Signal<Local, Bits<32>>,
    next_term: Signal<Local, Bits<2>>,
    more_terms: Signal<Local, Bit>,
    /// Start the multiplier on the next term this clock.
    start_term: Signal<Local, Bit>,
    operand: Signal<Local, Bits<32>>,
    operand_abs: Signal<Local, Bits<32>>,
    term_gain: Signal<Local, Bits<32>>,
    magnitude: Signal<Local, Bits<64>>,
    signed_term: Signal<Local, Bits<64>>,
    acc_next: Signal<Local, Bits<64>>,
    shifted: Signal<Local, Bits<64>>,
    pulse: Signal<Local, Bits<32>>,

    half_q: Constant<Bits<16>>,
    deg_per_index: Constant<Bits<32>>,
    ninety: Constant<Bits<16>>,
    half_turn: Constant<Bits<32>>,
    quarter_turn: Constant<Bits<32>>,
    half_turn16: Constant<Bits<16>>,
    round16: Constant<Bits<64>>,
    window_last: Constant<Bits<5>>,
    window_shift: Constant<Bits<5>>,
    mean_fill: Constant<Bits<32>>,
    max_jump: Constant<Bits<32>>,
    gain: Constant<Bits<32>>,
    d_gain: Constant<Bits<32>>,
    i_gain: Constant<Bits<32>>,
    has_d: Constant<Bit>,
    has_i: Constant<Bit>,
    i_limit: Constant<Bits<32>>,
    i_round: Constant<Bits<64>>,
    i_shift: Constant<Bits<6>>,
    stable: Constant<Bits<32>>,
    c_plus: Constant<Bits<32>>,
    c_minus: Constant<Bits<32>>,
    reverse: Constant<Bit>,
    sign32: Constant<Bits<32>>,
    sign64: Constant<Bits<64>>,
    fill16_64: Constant<Bits<64>>,
    zero32: Constant<Bits<32>>,
    zero64: Constant<Bits<64>>,
    sixteen: Constant<Bits<6>>,
}

impl YawControl {
    pub fn new(p: &Params) -> YawControl {
        let w = p.filter.window as u64;
        let shift = w.trailing_zeros() as u64;
        let half_turn = 180u64 << DEG_FRAC;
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
            upper_half: Default::default(),
            u_rel: Default::default(),
            rounded: Default::default(),
            theta_raw: Default::default(),
            slot_value: Default::default(),
            diff: Default::default(),
            wrapped: Default::default(),
            rel: Default::default(),
            mean: Default::default(),
            mean_abs: Default::default(),
            cmd_sum: Default::default(),
            new_mean: Default::default(),
            cmd_raw: Default::default(),
            cmd_wrapped: Default::default(),
            clamped: Default::default(),
            error_now: Default::default(),
            delta_raw: Default::default(),
            delta_wrapped: Default::default(),
            integral_sum: Default::default(),
            integral_next: Default::default(),
            next_term: Default::default(),
            more_terms: Default::default(),
            start_term: Default::default(),
            operand: Default::default(),
            operand_abs: Default::default(),
            term_gain: Default::default(),
            magnitude: Default::default(),
            signed_term: Default::default(),
            acc_next: Default::default(),
            shifted: Default::default(),
            pulse: Default::default(),
            half_q: Constant::new(((p.half_angles() as u64) << IDX_FRAC).to_bits()),
            deg_per_index: Constant::new((p.deg_per_index_q() as u64).to_bits()),
            ninety: Constant::new((90u64 << DEG_FRAC).to_bits()),
            half_turn: Constant::new(half_turn.to_bits()),
            quarter_turn: Constant::new((half_turn / 2).to_bits()),
            half_turn16: Constant::new(half_turn.to_bits()),
            round16: Constant::new((1u64 << 15).to_bits()),
            window_last: Constant::new((w - 1).to_bits()),
            window_shift: Constant::new(shift.to_bits()),
            mean_fill: Constant::new(
                if shift == 0 {
                    0
                } else {
                    ((1u64 << shift) - 1) << (32 - shift)
                }
                .to_bits(),
            ),
            max_jump: Constant::new((p.max_jump_q8() as u64).to_bits()),
            gain: Constant::new((p.pwm_gain_q() as u64).to_bits()),
            d_gain: Constant::new((p.yaw_d_gain_q() as u64).to_bits()),
            i_gain: Constant::new((p.yaw_i_gain_q() as u64).to_bits()),
            has_d: Constant::new(p.yaw.controller != Controller::P),
            has_i: Constant::new(p.yaw.controller == Controller::Pid),
            i_limit: Constant::new((p.yaw_integral_limit_q() as u64).to_bits()),
            i_round: Constant::new((1u64 << (Params::YAW_I_EXTRA_FRAC - 1)).to_bits()),
            i_shift: Constant::new((Params::YAW_I_EXTRA_FRAC as u64).to_bits()),
            stable: Constant::new((p.pwm.stable_us as u64).to_bits()),
            c_plus: Constant::new((p.c_plus_us() as u64).to_bits()),
            c_minus: Constant::new((p.c_minus_us() as u64).to_bits()),
            reverse: Constant::new(p.pwm.reverse),
            sign32: Constant::new((1u64 << 31).to_bits()),
            sign64: Constant::new((1u64 << 63).to_bits()),
            fill16_64: Constant::new((0xFFFFu64 << 48).to_bits()),
            zero32: Constant::new(0u64.to_bits()),
            zero64: Constant::new(0u64.to_bits()),
            sixteen: Constant::new(16u64.to_bits()),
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
            r_done
        );
        for i in 0..self.window.len() {
            self.window[i].clock.next = self.clock.val();
            self.window[i].d.next = self.window[i].q.val();
        }
        self.mul.clock.next = self.clock.val();
        self.mul.start.next = false;
        self.start_term.next = false;
        self.r_done.d.next = false;

        // The angle: which half of the index range, and the index within it.
        self.upper_half.next = self.index_q.val() >= self.half_q.val();
        self.u_rel.next = self.index_q.val();
        if self.upper_half.val() {
            self.u_rel.next = self.index_q.val() - self.half_q.val();
        }
        self.mul.a.next = bit_cast::<32, 16>(self.u_rel.val());
        self.mul.b.next = self.deg_per_index.val();
        self.rounded.next = (self.mul.product.val() + self.round16.val()) >> self.sixteen.val();
        self.theta_raw.next = bit_cast::<16, 64>(self.rounded.val());
        if self.upper_half.val() {
            self.theta_raw.next = bit_cast::<16, 64>(self.rounded.val()) + self.ninety.val();
        }

        // wrap_diff(window slot, θ) on the 180° circle, in [−90°, 90°).
        self.slot_value.next = 0.into();
        for i in 0..self.window.len() {
            if (self.state.q.val() == YawState::Filter) & (self.step.q.val().index() == i) {
                self.slot_value.next = self.window[i].q.val();
            }
            if (self.state.q.val() == YawState::Replace) & (self.next_slot.q.val().index() == i) {
                self.slot_value.next = self.window[i].q.val();
            }
        }
        self.diff.next = bit_cast::<32, 16>(self.slot_value.val())
            - bit_cast::<32, 16>(self.theta.q.val())
            + self.quarter_turn.val();
        self.wrapped.next = self.diff.val();
        if (self.diff.val() & self.sign32.val()).any() {
            self.wrapped.next = self.diff.val() + self.half_turn.val();
        } else if self.diff.val() >= self.half_turn.val() {
            self.wrapped.next = self.diff.val() - self.half_turn.val();
        }
        self.rel.next = self.wrapped.val() - self.quarter_turn.val();

        // Means of the old window (jump test) and of the new one (command).
        self.mean.next = self.sum.q.val() >> self.window_shift.val();
        if (self.sum.q.val() & self.sign32.val()).any() {
            self.mean.next = (self.sum.q.val() >> self.window_shift.val()) | self.mean_fill.val();
        }
        self.mean_abs.next = self.mean.val();
        if (self.mean.val() & self.sign32.val()).any() {
            self.mean_abs.next = self.zero32.val() - self.mean.val();
        }
        self.cmd_sum.next = self.sum.q.val() - self.replaced_rel.q.val();
        self.new_mean.next = self.cmd_sum.val() >> self.window_shift.val();
        if (self.cmd_sum.val() & self.sign32.val()).any() {
            self.new_mean.next =
                (self.cmd_sum.val() >> self.window_shift.val()) | self.mean_fill.val();
        }
        self.cmd_raw.next = self.new_mean.val() + bit_cast::<32, 16>(self.theta.q.val());
        self.cmd_wrapped.next = self.cmd_raw.val();
        if (self.cmd_raw.val() & self.sign32.val()).any() {
            self.cmd_wrapped.next = self.cmd_raw.val() + self.half_turn.val();
        } else if self.cmd_raw.val() >= self.half_turn.val() {
            self.cmd_wrapped.next = self.cmd_raw.val() - self.half_turn.val();
        }

        // The controller's operands: e = 90° − command, Δe on the 180° circle
        // (0 without a previous error), Σe + e clamped to ±limit.
        self.error_now.next =
            bit_cast::<32, 16>(self.ninety.val()) - bit_cast::<32, 16>(self.cmd.q.val());
        self.delta_raw.next =
            self.error_now.val() - self.prev_error.q.val() + self.quarter_turn.val();
        self.delta_wrapped.next = self.delta_raw.val();
        if (self.delta_raw.val() & self.sign32.val()).any() {
            self.delta_wrapped.next = self.delta_raw.val() + self.half_turn.val();
        } else if self.delta_raw.val() >= self.half_turn.val() {
            self.delta_wrapped.next = self.delta_raw.val() - self.half_turn.val();
        }
        self.integral_sum.next = self.integral.q.val() + self.error_now.val();
        self.integral_next.next = self.integral_sum.val();
        if (self.integral_sum.val() & self.sign32.val()).any() {
            if (self.zero32.val() - self.integral_sum.val()) > self.i_limit.val() {
                self.integral_next.next = self.zero32.val() - self.i_limit.val();
            }
        } else if self.integral_sum.val() > self.i_limit.val() {
            self.integral_next.next = self.i_limit.val();
        }

        // The next term: P when the pulse begins, then D (PD, PID), then I
        // (PID); its operand (e, Δe or Σe) as magnitude and sign, its gain.
        self.next_term.next = 2.into();
        self.more_terms.next = (self.term.q.val() != 2) & self.has_i.val();
        if self.state.q.val() == YawState::Pulse {
            self.next_term.next = 0.into();
            self.more_terms.next = true;
        } else if (self.term.q.val() == 0) & self.has_d.val() {
            self.next_term.next = 1.into();
            self.more_terms.next = true;
        }
        self.operand.next = self.integral.q.val();
        self.term_gain.next = self.i_gain.val();
        if self.next_term.val() == 0 {
            self.operand.next = self.error_now.val();
            self.term_gain.next = self.gain.val();
        } else if self.next_term.val() == 1 {
            self.operand.next = self.delta.q.val();
            self.term_gain.next = self.d_gain.val();
        }
        self.operand_abs.next = self.operand.val();
        if (self.operand.val() & self.sign32.val()).any() {
            self.operand_abs.next = self.zero32.val() - self.operand.val();
        }

        // A finished term into the sum: its magnitude (the I term rounded and
        // shifted by its extra fraction bits), with its sign.
        self.magnitude.next = self.mul.product.val();
        if self.term.q.val() == 2 {
            self.magnitude.next =
                (self.mul.product.val() + self.i_round.val()) >> self.i_shift.val();
        }
        self.signed_term.next = self.magnitude.val();
        if self.negative.q.val() {
            self.signed_term.next = self.zero64.val() - self.magnitude.val();
        }
        self.acc_next.next = self.acc.q.val() + self.signed_term.val();

        // The pulse: T_stable ± (sum + 2^15) >> 16 (arithmetic), clamped. The
        // validated ranges keep |sum >> 16| far below 2^31.
        self.shifted.next = (self.acc.q.val() + self.round16.val()) >> self.sixteen.val();
        if ((self.acc.q.val() + self.round16.val()) & self.sign64.val()).any() {
            self.shifted.next = ((self.acc.q.val() + self.round16.val()) >> self.sixteen.val())
                | self.fill16_64.val();
        }
        self.pulse.next = self.stable.val() + bit_cast::<32, 64>(self.shifted.val());
        if self.reverse.val() {
            self.pulse.next = self.stable.val() - bit_cast::<32, 64>(self.shifted.val());
        }
        self.clamped.next = self.pulse.val();
        if (self.pulse.val() & self.sign32.val()).any() | (self.pulse.val() < self.c_minus.val()) {
            self.clamped.next = self.c_minus.val();
        } else if self.pulse.val() > self.c_plus.val() {
            self.clamped.next = self.c_plus.val();
        }

        match self.state.q.val() {
            YawState::Idle => {
                if self.update.val() {
                    if self.found.val() {
                        self.mul.start.next = true;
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
                if !self.mul.busy.val() {
                    self.theta.d.next = self.theta_raw.val();
                    if self.theta_raw.val() >= self.half_turn16.val() {
                        self.theta.d.next = self.theta_raw.val() - self.half_turn16.val();
                    }
                    self.step.d.next = 0.into();
                    self.sum.d.next = 0.into();
                    self.started.d.next = false;
                    self.state.d.next = YawState::Filter;
                    if !self.filled.q.val() {
                        self.state.d.next = YawState::Pulse;
                    }
                }
            }
            YawState::Filter => {
                self.sum.d.next = self.sum.q.val() + self.rel.val();
                self.step.d.next = self.step.q.val() + 1;
                if self.step.q.val() == self.window_last.val() {
                    self.state.d.next = YawState::Replace;
                }
            }
            YawState::Replace => {
                self.replaced_rel.d.next = self.rel.val();
                self.state.d.next = YawState::Mean;
            }
            YawState::Mean => {
                self.jump.d.next = self.mean_abs.val() > self.max_jump.val();
                self.cmd.d.next = bit_cast::<16, 32>(self.cmd_wrapped.val());
                for i in 0..self.window.len() {
                    if self.next_slot.q.val().index() == i {
                        self.window[i].d.next = self.theta.q.val();
                    }
                }
                self.next_slot.d.next = self.next_slot.q.val() + 1;
                if self.next_slot.q.val() == self.window_last.val() {
                    self.next_slot.d.next = 0.into();
                }
                self.state.d.next = YawState::Pulse;
                self.started.d.next = false;
            }
            YawState::Pulse => {
                if !self.filled.q.val() {
                    // The first angle fills the window and is the command.
                    for i in 0..self.window.len() {
                        self.window[i].d.next = self.theta.q.val();
                    }
                    self.filled.d.next = true;
                    self.cmd.d.next = self.theta.q.val();
                    self.jump.d.next = false;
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
                    self.error.d.next = self.error_now.val();
                    self.delta.d.next = 0.into();
                    if self.prev_valid.q.val() {
                        self.delta.d.next = self.delta_wrapped.val() - self.quarter_turn.val();
                    }
                    if self.has_i.val() {
                        self.integral.d.next = self.integral_next.val();
                    }
                    self.acc.d.next = 0.into();
                    self.start_term.next = true;
                    self.state.d.next = YawState::Terms;
                }
            }
            YawState::Terms => {
                if !self.mul.busy.val() {
                    self.acc.d.next = self.acc_next.val();
                    self.state.d.next = YawState::Clamp;
                    if self.more_terms.val() {
                        self.start_term.next = true;
                        self.state.d.next = YawState::Terms;
                    }
                }
            }
            YawState::Clamp => {
                self.r_outcome.d.next = 2.into();
                self.r_pulse.d.next = bit_cast::<16, 32>(self.clamped.val());
                self.r_done.d.next = true;
                self.prev_error.d.next = self.error.q.val();
                self.prev_valid.d.next = true;
                self.state.d.next = YawState::Idle;
            }
            _ => {
                self.state.d.next = YawState::Idle;
            }
        }
        // One pass of the multiplier for the next term: |operand| · gain.
        if self.start_term.val() {
            self.term.d.next = self.next_term.val();
            self.negative.d.next = (self.operand.val() & self.sign32.val()).any();
            self.mul.a.next = self.operand_abs.val();
            self.mul.b.next = self.term_gain.val();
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
