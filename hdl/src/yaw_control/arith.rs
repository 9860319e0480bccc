//! The yaw control's arithmetic, one pipeline of registers per step of
//! the model (`perch_sim::model::{pwm, filter}`), each register computed
//! every clock from registers: the angle of an index, the low-pass
//! filter's relative angles and means, the controller's operands, and eq.
//! (2)'s sum and pulse. The sequencer in `mod.rs` waits `SETTLE` clocks
//! for a result after changing an operand.

use crate::layout::DEG_FRAC;
use crate::params::{Controller, Params};
use rust_hdl::prelude::*;

const HALF_TURN: u64 = 180 << DEG_FRAC;

/// A value on the 180° circle brought into [0°, 180°): x + 180° when
/// negative, x − 180° from 180° on (x in (−180°, 360°), two's complement
/// Q8 degrees), registered.
#[derive(LogicBlock)]
pub struct CircleWrap {
    pub clock: Signal<In, Clock>,
    pub x: Signal<In, Bits<32>>,
    pub wrapped: Signal<Out, Bits<32>>,
    r: DFF<Bits<32>>,
    half_turn: Constant<Bits<32>>,
    sign32: Constant<Bits<32>>,
}

impl Default for CircleWrap {
    fn default() -> CircleWrap {
        CircleWrap {
            clock: Default::default(),
            x: Default::default(),
            wrapped: Default::default(),
            r: Default::default(),
            half_turn: Constant::new(HALF_TURN.to_bits()),
            sign32: Constant::new((1u64 << 31).to_bits()),
        }
    }
}

impl Logic for CircleWrap {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, r);
        self.r.d.next = self.x.val();
        if (self.x.val() & self.sign32.val()).any() {
            self.r.d.next = self.x.val() + self.half_turn.val();
        } else if self.x.val() >= self.half_turn.val() {
            self.r.d.next = self.x.val() - self.half_turn.val();
        }
        self.wrapped.next = self.r.q.val();
    }
}

/// θ from the multiplier's product u·δ (Q16 of Q8 degrees, u the index
/// within its half): rounded, + 90° in the upper half, brought below 180°
/// (`index_to_theta_q`).
#[derive(LogicBlock)]
pub struct AngleOfIndex {
    pub clock: Signal<In, Clock>,
    pub product: Signal<In, Bits<64>>,
    pub upper: Signal<In, Bit>,
    pub theta: Signal<Out, Bits<16>>,
    rounded_r: DFF<Bits<16>>,
    theta_raw_r: DFF<Bits<16>>,
    theta_red_r: DFF<Bits<16>>,
    round16: Constant<Bits<64>>,
    sixteen: Constant<Bits<6>>,
    ninety: Constant<Bits<16>>,
    half_turn16: Constant<Bits<16>>,
}

impl Default for AngleOfIndex {
    fn default() -> AngleOfIndex {
        AngleOfIndex {
            clock: Default::default(),
            product: Default::default(),
            upper: Default::default(),
            theta: Default::default(),
            rounded_r: Default::default(),
            theta_raw_r: Default::default(),
            theta_red_r: Default::default(),
            round16: Constant::new((1u64 << 15).to_bits()),
            sixteen: Constant::new(16u64.to_bits()),
            ninety: Constant::new((90u64 << DEG_FRAC).to_bits()),
            half_turn16: Constant::new(HALF_TURN.to_bits()),
        }
    }
}

impl Logic for AngleOfIndex {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, rounded_r, theta_raw_r, theta_red_r);
        self.rounded_r.d.next =
            bit_cast::<16, 64>((self.product.val() + self.round16.val()) >> self.sixteen.val());
        self.theta_raw_r.d.next = self.rounded_r.q.val();
        if self.upper.val() {
            self.theta_raw_r.d.next = self.rounded_r.q.val() + self.ninety.val();
        }
        self.theta_red_r.d.next = self.theta_raw_r.q.val();
        if self.theta_raw_r.q.val() >= self.half_turn16.val() {
            self.theta_red_r.d.next = self.theta_raw_r.q.val() - self.half_turn16.val();
        }
        self.theta.next = self.theta_red_r.q.val();
    }
}

/// The low-pass filter's arithmetic (`filter::LowPass`): a window slot's
/// angle relative to θ (`wrap_diff(slot, θ)`), |mean| of the window's
/// relative angles (the jump test), and the command: the mean of the new
/// window (the replaced slot's relative angle taken out) + θ, on the circle.
#[derive(LogicBlock)]
pub struct LowPassArith {
    pub clock: Signal<In, Clock>,
    /// The window slot to compare with θ (Q8 degrees).
    pub slot: Signal<In, Bits<16>>,
    pub theta: Signal<In, Bits<16>>,
    /// Σ of the window's relative angles, and the one θ replaces.
    pub sum: Signal<In, Bits<32>>,
    pub replaced_rel: Signal<In, Bits<32>>,
    pub rel: Signal<Out, Bits<32>>,
    pub mean_abs: Signal<Out, Bits<32>>,
    pub command: Signal<Out, Bits<32>>,
    wrap: CircleWrap,
    command_wrap: CircleWrap,
    slot_r: DFF<Bits<16>>,
    quarter_minus_theta_r: DFF<Bits<32>>,
    diff_r: DFF<Bits<32>>,
    rel_r: DFF<Bits<32>>,
    mean_abs_r: DFF<Bits<32>>,
    cmd_sum_r: DFF<Bits<32>>,
    cmd_raw_r: DFF<Bits<32>>,
    mean: Signal<Local, Bits<32>>,
    new_mean: Signal<Local, Bits<32>>,
    quarter_turn: Constant<Bits<32>>,
    window_shift: Constant<Bits<5>>,
    /// The sign bits an arithmetic shift by `window_shift` brings in.
    mean_fill: Constant<Bits<32>>,
    sign32: Constant<Bits<32>>,
    zero32: Constant<Bits<32>>,
}

impl LowPassArith {
    pub fn new(p: &Params) -> LowPassArith {
        let shift = (p.filter.window as u64).trailing_zeros() as u64;
        LowPassArith {
            clock: Default::default(),
            slot: Default::default(),
            theta: Default::default(),
            sum: Default::default(),
            replaced_rel: Default::default(),
            rel: Default::default(),
            mean_abs: Default::default(),
            command: Default::default(),
            wrap: Default::default(),
            command_wrap: Default::default(),
            slot_r: Default::default(),
            quarter_minus_theta_r: Default::default(),
            diff_r: Default::default(),
            rel_r: Default::default(),
            mean_abs_r: Default::default(),
            cmd_sum_r: Default::default(),
            cmd_raw_r: Default::default(),
            mean: Default::default(),
            new_mean: Default::default(),
            quarter_turn: Constant::new((HALF_TURN / 2).to_bits()),
            window_shift: Constant::new(shift.to_bits()),
            mean_fill: Constant::new(
                if shift == 0 {
                    0
                } else {
                    ((1u64 << shift) - 1) << (32 - shift)
                }
                .to_bits(),
            ),
            sign32: Constant::new((1u64 << 31).to_bits()),
            zero32: Constant::new(0u64.to_bits()),
        }
    }
}

impl Logic for LowPassArith {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            slot_r,
            quarter_minus_theta_r,
            diff_r,
            rel_r,
            mean_abs_r,
            cmd_sum_r,
            cmd_raw_r
        );
        self.wrap.clock.next = self.clock.val();
        self.command_wrap.clock.next = self.clock.val();
        // wrap_diff(slot, θ) in [−90°, 90°): slot − θ + 90°, wrapped into
        // [0°, 180°), − 90°.
        self.slot_r.d.next = self.slot.val();
        self.quarter_minus_theta_r.d.next =
            self.quarter_turn.val() - bit_cast::<32, 16>(self.theta.val());
        self.diff_r.d.next =
            bit_cast::<32, 16>(self.slot_r.q.val()) + self.quarter_minus_theta_r.q.val();
        self.wrap.x.next = self.diff_r.q.val();
        self.rel_r.d.next = self.wrap.wrapped.val() - self.quarter_turn.val();
        // The old window's mean (an arithmetic shift) and its magnitude.
        self.mean.next = self.sum.val() >> self.window_shift.val();
        if (self.sum.val() & self.sign32.val()).any() {
            self.mean.next = (self.sum.val() >> self.window_shift.val()) | self.mean_fill.val();
        }
        self.mean_abs_r.d.next = self.mean.val();
        if (self.mean.val() & self.sign32.val()).any() {
            self.mean_abs_r.d.next = self.zero32.val() - self.mean.val();
        }
        // The new window's mean + θ, on the circle.
        self.cmd_sum_r.d.next = self.sum.val() - self.replaced_rel.val();
        self.new_mean.next = self.cmd_sum_r.q.val() >> self.window_shift.val();
        if (self.cmd_sum_r.q.val() & self.sign32.val()).any() {
            self.new_mean.next =
                (self.cmd_sum_r.q.val() >> self.window_shift.val()) | self.mean_fill.val();
        }
        self.cmd_raw_r.d.next = self.new_mean.val() + bit_cast::<32, 16>(self.theta.val());
        self.command_wrap.x.next = self.cmd_raw_r.q.val();
        self.rel.next = self.rel_r.q.val();
        self.mean_abs.next = self.mean_abs_r.q.val();
        self.command.next = self.command_wrap.wrapped.val();
    }
}

/// The controller's operands (`pwm::YawLaw`): e = 90° − command, Δe = e −
/// e_prev on the 180° circle, and Σe + e clamped to ±limit (two's
/// complement Q8 degrees).
#[derive(LogicBlock)]
pub struct ControllerOperands {
    pub clock: Signal<In, Clock>,
    pub command: Signal<In, Bits<16>>,
    pub prev_error: Signal<In, Bits<32>>,
    pub integral: Signal<In, Bits<32>>,
    pub error: Signal<Out, Bits<32>>,
    pub delta: Signal<Out, Bits<32>>,
    pub integral_next: Signal<Out, Bits<32>>,
    delta_wrap: CircleWrap,
    error_now_r: DFF<Bits<32>>,
    quarter_minus_prev_r: DFF<Bits<32>>,
    delta_raw_r: DFF<Bits<32>>,
    delta_rel_r: DFF<Bits<32>>,
    integral_sum_r: DFF<Bits<32>>,
    integral_next_r: DFF<Bits<32>>,
    ninety: Constant<Bits<16>>,
    quarter_turn: Constant<Bits<32>>,
    i_limit: Constant<Bits<32>>,
    /// −limit in two's complement: a negative Σe below it is clamped to it.
    i_neg_limit: Constant<Bits<32>>,
    sign32: Constant<Bits<32>>,
}

impl ControllerOperands {
    pub fn new(p: &Params) -> ControllerOperands {
        let limit = p.yaw_integral_limit_q() as u64;
        ControllerOperands {
            clock: Default::default(),
            command: Default::default(),
            prev_error: Default::default(),
            integral: Default::default(),
            error: Default::default(),
            delta: Default::default(),
            integral_next: Default::default(),
            delta_wrap: Default::default(),
            error_now_r: Default::default(),
            quarter_minus_prev_r: Default::default(),
            delta_raw_r: Default::default(),
            delta_rel_r: Default::default(),
            integral_sum_r: Default::default(),
            integral_next_r: Default::default(),
            ninety: Constant::new((90u64 << DEG_FRAC).to_bits()),
            quarter_turn: Constant::new((HALF_TURN / 2).to_bits()),
            i_limit: Constant::new(limit.to_bits()),
            i_neg_limit: Constant::new(((1u64 << 32) - limit).to_bits()),
            sign32: Constant::new((1u64 << 31).to_bits()),
        }
    }
}

impl Logic for ControllerOperands {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            error_now_r,
            quarter_minus_prev_r,
            delta_raw_r,
            delta_rel_r,
            integral_sum_r,
            integral_next_r
        );
        self.delta_wrap.clock.next = self.clock.val();
        self.error_now_r.d.next =
            bit_cast::<32, 16>(self.ninety.val()) - bit_cast::<32, 16>(self.command.val());
        self.quarter_minus_prev_r.d.next = self.quarter_turn.val() - self.prev_error.val();
        self.delta_raw_r.d.next = self.error_now_r.q.val() + self.quarter_minus_prev_r.q.val();
        self.delta_wrap.x.next = self.delta_raw_r.q.val();
        self.delta_rel_r.d.next = self.delta_wrap.wrapped.val() - self.quarter_turn.val();
        self.integral_sum_r.d.next = self.integral.val() + self.error_now_r.q.val();
        // A negative sum below −limit (as an unsigned word: below 2^32 − limit).
        self.integral_next_r.d.next = self.integral_sum_r.q.val();
        if (self.integral_sum_r.q.val() & self.sign32.val()).any() {
            if self.integral_sum_r.q.val() < self.i_neg_limit.val() {
                self.integral_next_r.d.next = self.i_neg_limit.val();
            }
        } else if self.integral_sum_r.q.val() > self.i_limit.val() {
            self.integral_next_r.d.next = self.i_limit.val();
        }
        self.error.next = self.error_now_r.q.val();
        self.delta.next = self.delta_rel_r.q.val();
        self.integral_next.next = self.integral_next_r.q.val();
    }
}

/// Eq. (2)'s sum and pulse: a finished term (|operand|·gain, the I term
/// rounded and shifted by its extra fraction bits) with its sign into the
/// sum; the pulse T_stable ± (sum + 2^15) >> 16 (arithmetic), clamped to
/// C−..C+. The validated ranges keep |sum >> 16| far below 2^31.
#[derive(LogicBlock)]
pub struct Eq2Output {
    pub clock: Signal<In, Clock>,
    pub product: Signal<In, Bits<64>>,
    /// The product is the I term's.
    pub integral_term: Signal<In, Bit>,
    pub negative: Signal<In, Bit>,
    pub acc: Signal<In, Bits<64>>,
    pub acc_next: Signal<Out, Bits<64>>,
    pub pulse: Signal<Out, Bits<32>>,
    magnitude_r: DFF<Bits<64>>,
    signed_term_r: DFF<Bits<64>>,
    acc_next_r: DFF<Bits<64>>,
    shifted_r: DFF<Bits<64>>,
    pulse_r: DFF<Bits<32>>,
    clamped_r: DFF<Bits<32>>,
    shifted: Signal<Local, Bits<64>>,
    i_round: Constant<Bits<64>>,
    i_shift: Constant<Bits<6>>,
    round16: Constant<Bits<64>>,
    sixteen: Constant<Bits<6>>,
    sign32: Constant<Bits<32>>,
    sign64: Constant<Bits<64>>,
    fill16_64: Constant<Bits<64>>,
    zero64: Constant<Bits<64>>,
    stable: Constant<Bits<32>>,
    c_plus: Constant<Bits<32>>,
    c_minus: Constant<Bits<32>>,
    reverse: Constant<Bit>,
}

impl Eq2Output {
    pub fn new(p: &Params) -> Eq2Output {
        Eq2Output {
            clock: Default::default(),
            product: Default::default(),
            integral_term: Default::default(),
            negative: Default::default(),
            acc: Default::default(),
            acc_next: Default::default(),
            pulse: Default::default(),
            magnitude_r: Default::default(),
            signed_term_r: Default::default(),
            acc_next_r: Default::default(),
            shifted_r: Default::default(),
            pulse_r: Default::default(),
            clamped_r: Default::default(),
            shifted: Default::default(),
            i_round: Constant::new((1u64 << (Params::YAW_I_EXTRA_FRAC - 1)).to_bits()),
            i_shift: Constant::new((Params::YAW_I_EXTRA_FRAC as u64).to_bits()),
            round16: Constant::new((1u64 << 15).to_bits()),
            sixteen: Constant::new(16u64.to_bits()),
            sign32: Constant::new((1u64 << 31).to_bits()),
            sign64: Constant::new((1u64 << 63).to_bits()),
            fill16_64: Constant::new((0xFFFFu64 << 48).to_bits()),
            zero64: Constant::new(0u64.to_bits()),
            stable: Constant::new((p.pwm.stable_us as u64).to_bits()),
            c_plus: Constant::new((p.c_plus_us() as u64).to_bits()),
            c_minus: Constant::new((p.c_minus_us() as u64).to_bits()),
            reverse: Constant::new(p.pwm.reverse),
        }
    }
}

impl Logic for Eq2Output {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            magnitude_r,
            signed_term_r,
            acc_next_r,
            shifted_r,
            pulse_r,
            clamped_r
        );
        self.magnitude_r.d.next = self.product.val();
        if self.integral_term.val() {
            self.magnitude_r.d.next =
                (self.product.val() + self.i_round.val()) >> self.i_shift.val();
        }
        self.signed_term_r.d.next = self.magnitude_r.q.val();
        if self.negative.val() {
            self.signed_term_r.d.next = self.zero64.val() - self.magnitude_r.q.val();
        }
        self.acc_next_r.d.next = self.acc.val() + self.signed_term_r.q.val();
        self.shifted.next = (self.acc.val() + self.round16.val()) >> self.sixteen.val();
        if ((self.acc.val() + self.round16.val()) & self.sign64.val()).any() {
            self.shifted.next = ((self.acc.val() + self.round16.val()) >> self.sixteen.val())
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
        self.acc_next.next = self.acc_next_r.q.val();
        self.pulse.next = self.clamped_r.q.val();
    }
}

/// Which of eq. (2)'s terms the multiplier takes next: P when the pulse
/// begins, then D (PD, PID), then I (PID); its operand (e, Δe or Σe) as a
/// magnitude and a sign, and its gain. Each operand's magnitude and sign
/// are registered (a clock behind the operands, which the yaw control's
/// `SETTLE` covers), so the choice of term is a multiplexer, not a negation.
#[derive(LogicBlock)]
pub struct NextTerm {
    pub clock: Signal<In, Clock>,
    /// The pulse begins: the first term (P) is next.
    pub beginning: Signal<In, Bit>,
    /// The term just multiplied (0 P, 1 D, 2 I).
    pub term: Signal<In, Bits<2>>,
    pub error: Signal<In, Bits<32>>,
    pub delta: Signal<In, Bits<32>>,
    pub integral: Signal<In, Bits<32>>,
    /// The term next (0 P, 1 D, 2 I).
    pub which: Signal<Out, Bits<2>>,
    /// Another term follows the one just multiplied.
    pub more: Signal<Out, Bit>,
    pub magnitude: Signal<Out, Bits<32>>,
    pub negative: Signal<Out, Bit>,
    pub gain: Signal<Out, Bits<32>>,
    /// |e|, |Δe|, |Σe| and their signs, registered.
    error_abs: DFF<Bits<32>>,
    delta_abs: DFF<Bits<32>>,
    integral_abs: DFF<Bits<32>>,
    error_neg: DFF<Bit>,
    delta_neg: DFF<Bit>,
    integral_neg: DFF<Bit>,
    p_gain: Constant<Bits<32>>,
    d_gain: Constant<Bits<32>>,
    i_gain: Constant<Bits<32>>,
    has_d: Constant<Bit>,
    has_i: Constant<Bit>,
    sign32: Constant<Bits<32>>,
    zero32: Constant<Bits<32>>,
}

impl NextTerm {
    pub fn new(p: &Params) -> NextTerm {
        NextTerm {
            clock: Default::default(),
            beginning: Default::default(),
            term: Default::default(),
            error: Default::default(),
            delta: Default::default(),
            integral: Default::default(),
            which: Default::default(),
            more: Default::default(),
            magnitude: Default::default(),
            negative: Default::default(),
            gain: Default::default(),
            error_abs: Default::default(),
            delta_abs: Default::default(),
            integral_abs: Default::default(),
            error_neg: Default::default(),
            delta_neg: Default::default(),
            integral_neg: Default::default(),
            p_gain: Constant::new((p.pwm_gain_q() as u64).to_bits()),
            d_gain: Constant::new((p.yaw_d_gain_q() as u64).to_bits()),
            i_gain: Constant::new((p.yaw_i_gain_q() as u64).to_bits()),
            has_d: Constant::new(p.yaw.controller != Controller::P),
            has_i: Constant::new(p.yaw.controller == Controller::Pid),
            sign32: Constant::new((1u64 << 31).to_bits()),
            zero32: Constant::new(0u64.to_bits()),
        }
    }
}

impl Logic for NextTerm {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            error_abs,
            delta_abs,
            integral_abs,
            error_neg,
            delta_neg,
            integral_neg
        );
        self.which.next = 2.into();
        self.more.next = (self.term.val() != 2) & self.has_i.val();
        if self.beginning.val() {
            self.which.next = 0.into();
            self.more.next = true;
        } else if (self.term.val() == 0) & self.has_d.val() {
            self.which.next = 1.into();
            self.more.next = true;
        }
        self.magnitude.next = self.integral_abs.q.val();
        self.negative.next = self.integral_neg.q.val();
        self.gain.next = self.i_gain.val();
        if self.which.val() == 0 {
            self.magnitude.next = self.error_abs.q.val();
            self.negative.next = self.error_neg.q.val();
            self.gain.next = self.p_gain.val();
        } else if self.which.val() == 1 {
            self.magnitude.next = self.delta_abs.q.val();
            self.negative.next = self.delta_neg.q.val();
            self.gain.next = self.d_gain.val();
        }

        // The operands' magnitudes and signs, a clock behind them.
        self.error_neg.d.next = (self.error.val() & self.sign32.val()).any();
        self.error_abs.d.next = self.error.val();
        if (self.error.val() & self.sign32.val()).any() {
            self.error_abs.d.next = self.zero32.val() - self.error.val();
        }
        self.delta_neg.d.next = (self.delta.val() & self.sign32.val()).any();
        self.delta_abs.d.next = self.delta.val();
        if (self.delta.val() & self.sign32.val()).any() {
            self.delta_abs.d.next = self.zero32.val() - self.delta.val();
        }
        self.integral_neg.d.next = (self.integral.val() & self.sign32.val()).any();
        self.integral_abs.d.next = self.integral.val();
        if (self.integral.val() & self.sign32.val()).any() {
            self.integral_abs.d.next = self.zero32.val() - self.integral.val();
        }
    }
}
