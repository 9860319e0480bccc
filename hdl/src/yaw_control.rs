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
//! Timing: every arithmetic step is a register of its own (`*_r`, computed
//! every clock from registers), so no path holds more than one carry chain
//! and a multiplexer. A state acts only once its operands have run through
//! that pipeline: `settle` counts `SETTLE` clocks after each action (and
//! after the multiplier finishes), at a few hundred clocks per frame.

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

    /// Clocks left before the pipeline registers hold the current state's values.
    settle: DFF<Bits<3>>,
    upper_r: DFF<Bit>,
    rounded_r: DFF<Bits<16>>,
    theta_raw_r: DFF<Bits<16>>,
    theta_red_r: DFF<Bits<16>>,
    slot_r: DFF<Bits<16>>,
    quarter_minus_theta_r: DFF<Bits<32>>,
    diff_r: DFF<Bits<32>>,
    wrapped_r: DFF<Bits<32>>,
    rel_r: DFF<Bits<32>>,
    mean_abs_r: DFF<Bits<32>>,
    cmd_sum_r: DFF<Bits<32>>,
    cmd_raw_r: DFF<Bits<32>>,
    cmd_wrapped_r: DFF<Bits<32>>,
    error_now_r: DFF<Bits<32>>,
    quarter_minus_prev_r: DFF<Bits<32>>,
    delta_raw_r: DFF<Bits<32>>,
    delta_wrapped_r: DFF<Bits<32>>,
    delta_rel_r: DFF<Bits<32>>,
    integral_sum_r: DFF<Bits<32>>,
    integral_next_r: DFF<Bits<32>>,
    magnitude_r: DFF<Bits<64>>,
    signed_term_r: DFF<Bits<64>>,
    acc_next_r: DFF<Bits<64>>,
    shifted_r: DFF<Bits<64>>,
    pulse_r: DFF<Bits<32>>,
    clamped_r: DFF<Bits<32>>,

    ready: Signal<Local, Bit>,
    upper_half: Signal<Local, Bit>,
    u_rel: Signal<Local, Bits<16>>,
    slot_select: Signal<Local, Bits<5>>,
    mean: Signal<Local, Bits<32>>,
    new_mean: Signal<Local, Bits<32>>,
    next_term: Signal<Local, Bits<2>>,
    more_terms: Signal<Local, Bit>,
    /// Start the multiplier on the next term this clock.
    start_term: Signal<Local, Bit>,
    operand: Signal<Local, Bits<32>>,
    operand_abs: Signal<Local, Bits<32>>,
    term_gain: Signal<Local, Bits<32>>,
    shifted: Signal<Local, Bits<64>>,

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
    /// −limit in two's complement: a negative Σe below it is clamped to it.
    i_neg_limit: Constant<Bits<32>>,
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
    settle_clocks: Constant<Bits<3>>,
}

/// Clocks a state waits after an action before it acts again: the depth
/// of the pipeline registers (four stages at most, from a window slot to
/// its relative angle) with one to spare.
pub const SETTLE: u64 = 5;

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
            settle: Default::default(),
            upper_r: Default::default(),
            rounded_r: Default::default(),
            theta_raw_r: Default::default(),
            theta_red_r: Default::default(),
            slot_r: Default::default(),
            quarter_minus_theta_r: Default::default(),
            diff_r: Default::default(),
            wrapped_r: Default::default(),
            rel_r: Default::default(),
            mean_abs_r: Default::default(),
            cmd_sum_r: Default::default(),
            cmd_raw_r: Default::default(),
            cmd_wrapped_r: Default::default(),
            error_now_r: Default::default(),
            quarter_minus_prev_r: Default::default(),
            delta_raw_r: Default::default(),
            delta_wrapped_r: Default::default(),
            delta_rel_r: Default::default(),
            integral_sum_r: Default::default(),
            integral_next_r: Default::default(),
            magnitude_r: Default::default(),
            signed_term_r: Default::default(),
            acc_next_r: Default::default(),
            shifted_r: Default::default(),
            pulse_r: Default::default(),
            clamped_r: Default::default(),
            ready: Default::default(),
            upper_half: Default::default(),
            u_rel: Default::default(),
            slot_select: Default::default(),
            mean: Default::default(),
            new_mean: Default::default(),
            next_term: Default::default(),
            more_terms: Default::default(),
            start_term: Default::default(),
            operand: Default::default(),
            operand_abs: Default::default(),
            term_gain: Default::default(),
            shifted: Default::default(),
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
            i_neg_limit: Constant::new(((1u64 << 32) - p.yaw_integral_limit_q() as u64).to_bits()),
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
            upper_r,
            rounded_r,
            theta_raw_r,
            theta_red_r,
            slot_r,
            quarter_minus_theta_r,
            diff_r,
            wrapped_r,
            rel_r,
            mean_abs_r,
            cmd_sum_r,
            cmd_raw_r,
            cmd_wrapped_r,
            error_now_r,
            quarter_minus_prev_r,
            delta_raw_r,
            delta_wrapped_r,
            delta_rel_r,
            integral_sum_r,
            integral_next_r,
            magnitude_r,
            signed_term_r,
            acc_next_r,
            shifted_r,
            pulse_r,
            clamped_r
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
        self.rounded_r.d.next =
            bit_cast::<16, 64>((self.mul.product.val() + self.round16.val()) >> self.sixteen.val());
        self.theta_raw_r.d.next = self.rounded_r.q.val();
        if self.upper_r.q.val() {
            self.theta_raw_r.d.next = self.rounded_r.q.val() + self.ninety.val();
        }
        self.theta_red_r.d.next = self.theta_raw_r.q.val();
        if self.theta_raw_r.q.val() >= self.half_turn16.val() {
            self.theta_red_r.d.next = self.theta_raw_r.q.val() - self.half_turn16.val();
        }

        // wrap_diff(window slot, θ) on the 180° circle, in [−90°, 90°): the
        // slot (the filter's step, or the one θ replaces), slot − θ + 90°,
        // wrapped into [0°, 180°), − 90°.
        self.slot_select.next = self.step.q.val();
        if self.state.q.val() == YawState::Replace {
            self.slot_select.next = self.next_slot.q.val();
        }
        self.slot_r.d.next = 0.into();
        for i in 0..self.window.len() {
            if self.slot_select.val().index() == i {
                self.slot_r.d.next = self.window[i].q.val();
            }
        }
        self.quarter_minus_theta_r.d.next =
            self.quarter_turn.val() - bit_cast::<32, 16>(self.theta.q.val());
        self.diff_r.d.next =
            bit_cast::<32, 16>(self.slot_r.q.val()) + self.quarter_minus_theta_r.q.val();
        self.wrapped_r.d.next = self.diff_r.q.val();
        if (self.diff_r.q.val() & self.sign32.val()).any() {
            self.wrapped_r.d.next = self.diff_r.q.val() + self.half_turn.val();
        } else if self.diff_r.q.val() >= self.half_turn.val() {
            self.wrapped_r.d.next = self.diff_r.q.val() - self.half_turn.val();
        }
        self.rel_r.d.next = self.wrapped_r.q.val() - self.quarter_turn.val();

        // Means of the old window (jump test) and of the new one (command).
        self.mean.next = self.sum.q.val() >> self.window_shift.val();
        if (self.sum.q.val() & self.sign32.val()).any() {
            self.mean.next = (self.sum.q.val() >> self.window_shift.val()) | self.mean_fill.val();
        }
        self.mean_abs_r.d.next = self.mean.val();
        if (self.mean.val() & self.sign32.val()).any() {
            self.mean_abs_r.d.next = self.zero32.val() - self.mean.val();
        }
        self.cmd_sum_r.d.next = self.sum.q.val() - self.replaced_rel.q.val();
        self.new_mean.next = self.cmd_sum_r.q.val() >> self.window_shift.val();
        if (self.cmd_sum_r.q.val() & self.sign32.val()).any() {
            self.new_mean.next =
                (self.cmd_sum_r.q.val() >> self.window_shift.val()) | self.mean_fill.val();
        }
        self.cmd_raw_r.d.next = self.new_mean.val() + bit_cast::<32, 16>(self.theta.q.val());
        self.cmd_wrapped_r.d.next = self.cmd_raw_r.q.val();
        if (self.cmd_raw_r.q.val() & self.sign32.val()).any() {
            self.cmd_wrapped_r.d.next = self.cmd_raw_r.q.val() + self.half_turn.val();
        } else if self.cmd_raw_r.q.val() >= self.half_turn.val() {
            self.cmd_wrapped_r.d.next = self.cmd_raw_r.q.val() - self.half_turn.val();
        }

        // The controller's operands: e = 90° − command, Δe on the 180° circle
        // (0 without a previous error), Σe + e clamped to ±limit.
        self.error_now_r.d.next =
            bit_cast::<32, 16>(self.ninety.val()) - bit_cast::<32, 16>(self.cmd.q.val());
        self.quarter_minus_prev_r.d.next = self.quarter_turn.val() - self.prev_error.q.val();
        self.delta_raw_r.d.next = self.error_now_r.q.val() + self.quarter_minus_prev_r.q.val();
        self.delta_wrapped_r.d.next = self.delta_raw_r.q.val();
        if (self.delta_raw_r.q.val() & self.sign32.val()).any() {
            self.delta_wrapped_r.d.next = self.delta_raw_r.q.val() + self.half_turn.val();
        } else if self.delta_raw_r.q.val() >= self.half_turn.val() {
            self.delta_wrapped_r.d.next = self.delta_raw_r.q.val() - self.half_turn.val();
        }
        self.delta_rel_r.d.next = self.delta_wrapped_r.q.val() - self.quarter_turn.val();
        self.integral_sum_r.d.next = self.integral.q.val() + self.error_now_r.q.val();
        // A negative sum below −limit (as an unsigned word: below 2^32 − limit).
        self.integral_next_r.d.next = self.integral_sum_r.q.val();
        if (self.integral_sum_r.q.val() & self.sign32.val()).any() {
            if self.integral_sum_r.q.val() < self.i_neg_limit.val() {
                self.integral_next_r.d.next = self.i_neg_limit.val();
            }
        } else if self.integral_sum_r.q.val() > self.i_limit.val() {
            self.integral_next_r.d.next = self.i_limit.val();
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
            self.operand.next = self.error_now_r.q.val();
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
        self.magnitude_r.d.next = self.mul.product.val();
        if self.term.q.val() == 2 {
            self.magnitude_r.d.next =
                (self.mul.product.val() + self.i_round.val()) >> self.i_shift.val();
        }
        self.signed_term_r.d.next = self.magnitude_r.q.val();
        if self.negative.q.val() {
            self.signed_term_r.d.next = self.zero64.val() - self.magnitude_r.q.val();
        }
        self.acc_next_r.d.next = self.acc.q.val() + self.signed_term_r.q.val();

        // The pulse: T_stable ± (sum + 2^15) >> 16 (arithmetic), clamped. The
        // validated ranges keep |sum >> 16| far below 2^31.
        self.shifted.next = (self.acc.q.val() + self.round16.val()) >> self.sixteen.val();
        if ((self.acc.q.val() + self.round16.val()) & self.sign64.val()).any() {
            self.shifted.next = ((self.acc.q.val() + self.round16.val()) >> self.sixteen.val())
                | self.fill16_64.val();
        }
        self.shifted_r.d.next = self.shifted.val();
        self.pulse_r.d.next = self.stable.val() + bit_cast::<32, 64>(self.shifted_r.q.val());
        if self.reverse.val() {
            self.pulse_r.d.next = self.stable.val() - bit_cast::<32, 64>(self.shifted_r.q.val());
        }
        self.clamped_r.d.next = self.pulse_r.q.val();
        if (self.pulse_r.q.val() & self.sign32.val()).any()
            | (self.pulse_r.q.val() < self.c_minus.val())
        {
            self.clamped_r.d.next = self.c_minus.val();
        } else if self.pulse_r.q.val() > self.c_plus.val() {
            self.clamped_r.d.next = self.c_plus.val();
        }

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
                    self.theta.d.next = self.theta_red_r.q.val();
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
                    self.sum.d.next = self.sum.q.val() + self.rel_r.q.val();
                    self.step.d.next = self.step.q.val() + 1;
                    self.settle.d.next = self.settle_clocks.val();
                    if self.step.q.val() == self.window_last.val() {
                        self.state.d.next = YawState::Replace;
                    }
                }
            }
            YawState::Replace => {
                if self.ready.val() {
                    self.replaced_rel.d.next = self.rel_r.q.val();
                    self.settle.d.next = self.settle_clocks.val();
                    self.state.d.next = YawState::Mean;
                }
            }
            YawState::Mean => {
                if self.ready.val() {
                    self.jump.d.next = self.mean_abs_r.q.val() > self.max_jump.val();
                    self.cmd.d.next = bit_cast::<16, 32>(self.cmd_wrapped_r.q.val());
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
                        self.error.d.next = self.error_now_r.q.val();
                        self.delta.d.next = 0.into();
                        if self.prev_valid.q.val() {
                            self.delta.d.next = self.delta_rel_r.q.val();
                        }
                        if self.has_i.val() {
                            self.integral.d.next = self.integral_next_r.q.val();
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
                    self.acc.d.next = self.acc_next_r.q.val();
                    self.settle.d.next = self.settle_clocks.val();
                    self.state.d.next = YawState::Clamp;
                    if self.more_terms.val() {
                        self.start_term.next = true;
                        self.state.d.next = YawState::Terms;
                    }
                }
            }
            YawState::Clamp => {
                if self.ready.val() {
                    self.r_outcome.d.next = 2.into();
                    self.r_pulse.d.next = bit_cast::<16, 32>(self.clamped_r.q.val());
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
