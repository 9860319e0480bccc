//! Small sequential arithmetic for the once-a-frame work: a shift-and-add
//! multiplier and a restoring divider, a bit per clock. Between frames there
//! are thousands of idle clocks, so the chip needs no DSP and no wide
//! combinational multiplier for them.

use rust_hdl::prelude::*;

/// Unsigned 32 x 32 → 64-bit a × b (the extractor's and the yaw control's):
/// `WideMultiplier` behind a register for its inputs, so the logic that
/// chooses the operands ends at a register instead of running on into the
/// 64-bit load (the path that set the yaw control's clock). `start`, `a` and
/// `b` are taken a clock later; `busy` is high from the clock after `start`
/// until `product` is valid, one clock longer than the bare multiplier's.
#[derive(LogicBlock, Default)]
pub struct SeqMultiplier {
    pub clock: Signal<In, Clock>,
    pub start: Signal<In, Bit>,
    pub a: Signal<In, Bits<32>>,
    pub b: Signal<In, Bits<32>>,
    pub busy: Signal<Out, Bit>,
    pub product: Signal<Out, Bits<64>>,
    start_r: DFF<Bit>,
    a_r: DFF<Bits<32>>,
    b_r: DFF<Bits<32>>,
    mul: WideMultiplier<32, 32, 64>,
}

impl Logic for SeqMultiplier {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, start_r, a_r, b_r);
        self.mul.clock.next = self.clock.val();
        self.start_r.d.next = self.start.val();
        self.a_r.d.next = self.a.val();
        self.b_r.d.next = self.b.val();
        self.mul.start.next = self.start_r.q.val();
        self.mul.a.next = self.a_r.q.val();
        self.mul.b.next = self.b_r.q.val();
        self.busy.next = self.start_r.q.val() | self.mul.busy.val();
        self.product.next = self.mul.product.val();
    }
}

/// Unsigned floor(num / den), den > 0; `start` loads, `busy` until `quotient` is valid.
#[derive(LogicBlock, Default)]
pub struct SeqDivider {
    pub clock: Signal<In, Clock>,
    pub start: Signal<In, Bit>,
    pub num: Signal<In, Bits<32>>,
    pub den: Signal<In, Bits<32>>,
    pub busy: Signal<Out, Bit>,
    pub quotient: Signal<Out, Bits<32>>,
    rem: DFF<Bits<33>>,
    rest: DFF<Bits<32>>,
    q: DFF<Bits<32>>,
    divisor: DFF<Bits<33>>,
    steps: DFF<Bits<6>>,
    trial: Signal<Local, Bits<33>>,
}

impl Logic for SeqDivider {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, rem, rest, q, divisor, steps);
        // One restoring step: bring down the next numerator bit, subtract if it fits.
        self.trial.next = self.rem.q.val() << 1;
        if self.rest.q.val().get_bit(31) {
            self.trial.next = (self.rem.q.val() << 1) | 1;
        }
        if self.start.val() {
            self.rem.d.next = 0.into();
            self.rest.d.next = self.num.val();
            self.q.d.next = 0.into();
            self.divisor.d.next = bit_cast::<33, 32>(self.den.val());
            self.steps.d.next = 32.into();
        } else if self.steps.q.val().any() {
            self.rest.d.next = self.rest.q.val() << 1;
            self.steps.d.next = self.steps.q.val() - 1;
            if self.trial.val() >= self.divisor.q.val() {
                self.rem.d.next = self.trial.val() - self.divisor.q.val();
                self.q.d.next = (self.q.q.val() << 1) | 1;
            } else {
                self.rem.d.next = self.trial.val();
                self.q.d.next = self.q.q.val() << 1;
            }
        }
        self.busy.next = self.steps.q.val().any();
        self.quotient.next = self.q.q.val();
    }
}

/// Unsigned a × b of any widths (A-bit a, B-bit b, P-bit product, P ≥ A + B
/// or the product known to fit): `start` loads, `busy` is high until
/// `product` is valid, at most B clocks (one per bit of b, stopping when the
/// rest of b is zero; one clock when b is zero).
#[derive(LogicBlock, Default)]
pub struct WideMultiplier<const A: usize, const B: usize, const P: usize> {
    pub clock: Signal<In, Clock>,
    pub start: Signal<In, Bit>,
    pub a: Signal<In, Bits<A>>,
    pub b: Signal<In, Bits<B>>,
    pub busy: Signal<Out, Bit>,
    /// `busy` on the next clock (for a parent that registers a test of it).
    pub busy_next: Signal<Out, Bit>,
    pub product: Signal<Out, Bits<P>>,
    acc: DFF<Bits<P>>,
    shifted: DFF<Bits<P>>,
    rest: DFF<Bits<B>>,
    /// Busy: from `start` (for a clock even when b is zero) while `rest`
    /// has bits left, registered, so that `busy` leaves a register and not
    /// a B-input OR behind the operand's own logic.
    busy_r: DFF<Bit>,
    /// `rest` is not zero (or `start` was just taken): the test made a
    /// clock ahead, so that the step's enable (of `acc`, `shifted` and
    /// `rest`: a few hundred flip-flops across the die) leaves a register,
    /// not a B-input OR.
    nonzero: DFF<Bit>,
    busy_n: Signal<Local, Bit>,
}

impl<const A: usize, const B: usize, const P: usize> Logic for WideMultiplier<A, B, P> {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, acc, shifted, rest, busy_r, nonzero);
        self.busy_n.next = false;
        self.nonzero.d.next = false;
        if self.start.val() {
            self.acc.d.next = 0.into();
            self.shifted.d.next = bit_cast::<P, A>(self.a.val());
            self.rest.d.next = self.b.val();
            self.busy_n.next = true;
            // Set whatever b is: with b zero, one step of a zero `rest`
            // adds nothing and leaves the product 0 (no OR of b behind
            // its operand's logic).
            self.nonzero.d.next = true;
        } else if self.nonzero.q.val() {
            if self.rest.q.val().get_bit(0) {
                self.acc.d.next = self.acc.q.val() + self.shifted.q.val();
            }
            self.shifted.d.next = self.shifted.q.val() << 1;
            self.rest.d.next = self.rest.q.val() >> 1;
            self.busy_n.next = (self.rest.q.val() >> 1).any();
            self.nonzero.d.next = (self.rest.q.val() >> 1).any();
        }
        self.busy_r.d.next = self.busy_n.val();
        self.busy.next = self.busy_r.q.val();
        self.busy_next.next = self.busy_n.val();
        self.product.next = self.acc.q.val();
    }
}

/// The sign bit of an N-bit two's complement word, as a constant.
pub fn sign_bit<const N: usize>() -> Constant<Bits<N>> {
    Constant::new((1u64 << (N - 1)).to_bits())
}

/// An N-bit zero, for negating (0 − x) a word of N bits.
pub fn zero<const N: usize>() -> Constant<Bits<N>> {
    Constant::new(0u64.to_bits())
}

/// Signed floor(num / den) for a two's complement num and den > 0, on the
/// unsigned `SeqDivider`: a negative num is divided as −ceil(|num| / den) =
/// −floor((|num| + den − 1) / den). `start` loads (and latches the sign),
/// `busy` until `quotient` (two's complement) is valid.
#[derive(LogicBlock)]
pub struct SignedDivider {
    pub clock: Signal<In, Clock>,
    pub start: Signal<In, Bit>,
    pub num: Signal<In, Bits<32>>,
    pub den: Signal<In, Bits<32>>,
    pub busy: Signal<Out, Bit>,
    pub quotient: Signal<Out, Bits<32>>,
    div: SeqDivider,
    negative: DFF<Bit>,
    /// The quotient, signed: outputs are assigned once (a glitch on an
    /// output that feeds its own inputs back runs an event simulator forever).
    signed_q: Signal<Local, Bits<32>>,
    sign32: Constant<Bits<32>>,
    zero32: Constant<Bits<32>>,
}

impl Default for SignedDivider {
    fn default() -> SignedDivider {
        SignedDivider {
            clock: Default::default(),
            start: Default::default(),
            num: Default::default(),
            den: Default::default(),
            busy: Default::default(),
            quotient: Default::default(),
            div: Default::default(),
            negative: Default::default(),
            signed_q: Default::default(),
            sign32: sign_bit(),
            zero32: zero(),
        }
    }
}

impl Logic for SignedDivider {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, negative);
        self.div.clock.next = self.clock.val();
        self.div.start.next = self.start.val();
        self.div.den.next = self.den.val();
        self.div.num.next = self.num.val();
        if (self.num.val() & self.sign32.val()).any() {
            // floor(−a / d) = −ceil(a / d) = −floor((a + d − 1) / d)
            self.div.num.next = self.den.val() - self.num.val() - 1;
        }
        if self.start.val() {
            self.negative.d.next = (self.num.val() & self.sign32.val()).any();
        }
        self.signed_q.next = self.div.quotient.val();
        if self.negative.q.val() {
            self.signed_q.next = self.zero32.val() - self.div.quotient.val();
        }
        self.quotient.next = self.signed_q.val();
        self.busy.next = self.div.busy.val();
    }
}
