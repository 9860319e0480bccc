//! Eq. (2)'s sum, one multiplier pass per term: P first, then D (PD, PID),
//! then I (PID), each |operand|·gain with its sign into the sum, and the
//! pulse from the sum (the model's `pwm::YawLaw::step`).

use super::arith::{Eq2Output, NextTerm};
use crate::params::Params;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct TermSum {
    pub clock: Signal<In, Clock>,
    /// Begin the sum: 0, and the P term into the multiplier.
    pub first: Signal<In, Bit>,
    /// The multiplier's product is the term's: into the sum, and the next
    /// term (if `more`) into the multiplier.
    pub add: Signal<In, Bit>,
    /// The operands e, Δe and Σe (two's complement Q8).
    pub error: Signal<In, Bits<32>>,
    pub delta: Signal<In, Bits<32>>,
    pub integral: Signal<In, Bits<32>>,
    pub product: Signal<In, Bits<64>>,
    /// Start the multiplier on `mul_a`·`mul_b` this clock.
    pub start: Signal<Out, Bit>,
    pub mul_a: Signal<Out, Bits<32>>,
    pub mul_b: Signal<Out, Bits<32>>,
    /// Another term follows the one just multiplied.
    pub more: Signal<Out, Bit>,
    /// T_stable ± the sum, clamped (µs), once the sum has settled.
    pub pulse: Signal<Out, Bits<32>>,

    next_term: NextTerm,
    eq2: Eq2Output,
    /// The term being multiplied (0 P, 1 D, 2 I), its sign, the running sum.
    term: DFF<Bits<2>>,
    negative: DFF<Bit>,
    acc: DFF<Bits<64>>,
}

impl TermSum {
    pub fn new(p: &Params) -> TermSum {
        TermSum {
            clock: Default::default(),
            first: Default::default(),
            add: Default::default(),
            error: Default::default(),
            delta: Default::default(),
            integral: Default::default(),
            product: Default::default(),
            start: Default::default(),
            mul_a: Default::default(),
            mul_b: Default::default(),
            more: Default::default(),
            pulse: Default::default(),
            next_term: NextTerm::new(p),
            eq2: Eq2Output::new(p),
            term: Default::default(),
            negative: Default::default(),
            acc: Default::default(),
        }
    }
}

impl Logic for TermSum {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, term, negative, acc);
        self.next_term.clock.next = self.clock.val();
        self.next_term.beginning.next = self.first.val();
        self.next_term.term.next = self.term.q.val();
        self.next_term.error.next = self.error.val();
        self.next_term.delta.next = self.delta.val();
        self.next_term.integral.next = self.integral.val();
        self.eq2.clock.next = self.clock.val();
        self.eq2.product.next = self.product.val();
        self.eq2.integral_term.next = self.term.q.val() == 2;
        self.eq2.negative.next = self.negative.q.val();
        self.eq2.acc.next = self.acc.q.val();
        self.start.next = self.first.val() | (self.add.val() & self.next_term.more.val());
        if self.first.val() {
            self.acc.d.next = 0.into();
        }
        if self.add.val() {
            self.acc.d.next = self.eq2.acc_next.val();
        }
        if self.start.val() {
            self.term.d.next = self.next_term.which.val();
            self.negative.d.next = self.next_term.negative.val();
        }
        self.mul_a.next = self.next_term.magnitude.val();
        self.mul_b.next = self.next_term.gain.val();
        self.more.next = self.next_term.more.val();
        self.pulse.next = self.eq2.pulse.val();
    }
}
