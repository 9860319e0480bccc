//! The object's averages (the model's `extract::averaged`): the angle
//! index Σn/count and the centre distance Σ(2·centre)/(2·count), each with
//! IDX_FRAC fraction bits and rounded by the divider; an index below 0 is
//! the same line at index + K with ρ negated.

use crate::arith::{sign_bit, zero, SignedDivider};
use crate::layout::{BANK_ADDR_BITS, IDX_FRAC};
use crate::params::Params;
use rust_hdl::prelude::*;

#[derive(Copy, Clone, Debug, PartialEq, LogicState)]
pub enum AveragePhase {
    Idle,
    Index,
    Rho,
}

#[derive(LogicBlock)]
pub struct Averages {
    pub clock: Signal<In, Clock>,
    /// Synchronous reset: abandon a division.
    pub reset: Signal<In, Bit>,
    /// The scan has ended: divide (`count`, `sum_n`, `sum_c2` held).
    pub start: Signal<In, Bit>,
    /// The object's rows, Σ of their angles n and of their 2·centres.
    pub count: Signal<In, Bits<BANK_ADDR_BITS>>,
    pub sum_n: Signal<In, Bits<32>>,
    pub sum_c2: Signal<In, Bits<32>>,
    /// One clock as the results are written (valid from the next).
    pub done: Signal<Out, Bit>,
    pub found: Signal<Out, Bit>,
    pub index_q: Signal<Out, Bits<16>>,
    pub rho_q: Signal<Out, Bits<16>>,

    div: SignedDivider,
    phase: DFF<AveragePhase>,
    div_started: DFF<Bit>,
    r_found: DFF<Bit>,
    r_index: DFF<Bits<32>>,
    r_rho: DFF<Bits<32>>,
    /// The average's numerator (index or ρ), assigned to the divider once.
    num: Signal<Local, Bits<32>>,
    wrap_q: Constant<Bits<32>>,
    frac_shift: Constant<Bits<6>>,
    frac_shift_plus1: Constant<Bits<6>>,
    sign32: Constant<Bits<32>>,
    zero32: Constant<Bits<32>>,
}

impl Averages {
    pub fn new(p: &Params) -> Averages {
        Averages {
            clock: Default::default(),
            reset: Default::default(),
            start: Default::default(),
            count: Default::default(),
            sum_n: Default::default(),
            sum_c2: Default::default(),
            done: Default::default(),
            found: Default::default(),
            index_q: Default::default(),
            rho_q: Default::default(),
            div: Default::default(),
            phase: Default::default(),
            div_started: Default::default(),
            r_found: Default::default(),
            r_index: Default::default(),
            r_rho: Default::default(),
            num: Default::default(),
            wrap_q: Constant::new(((p.angles() as u64) << IDX_FRAC).to_bits()),
            frac_shift: Constant::new((IDX_FRAC as u64).to_bits()),
            frac_shift_plus1: Constant::new((IDX_FRAC as u64 + 1).to_bits()),
            sign32: sign_bit(),
            zero32: zero(),
        }
    }
}

impl Logic for Averages {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, phase, div_started, r_found, r_index, r_rho);
        // Rounded division: floor((2·num + den) / (2·den)).
        self.div.clock.next = self.clock.val();
        self.div.start.next = false;
        self.div.den.next = bit_cast::<32, BANK_ADDR_BITS>(self.count.val()) << 1;
        self.num.next = (self.sum_n.val() << self.frac_shift_plus1.val())
            + bit_cast::<32, BANK_ADDR_BITS>(self.count.val());
        if self.phase.q.val() == AveragePhase::Rho {
            self.num.next = (self.sum_c2.val() << self.frac_shift.val())
                + bit_cast::<32, BANK_ADDR_BITS>(self.count.val());
        }
        self.div.num.next = self.num.val();
        self.done.next = false;
        match self.phase.q.val() {
            AveragePhase::Idle => {
                if self.start.val() {
                    self.div_started.d.next = false;
                    self.phase.d.next = AveragePhase::Index;
                }
            }
            AveragePhase::Index => {
                if !self.count.val().any() {
                    self.r_found.d.next = false;
                    self.done.next = true;
                    self.phase.d.next = AveragePhase::Idle;
                } else if !self.div_started.q.val() {
                    self.div.start.next = true;
                    self.div_started.d.next = true;
                } else if !self.div.busy.val() {
                    self.r_index.d.next = self.div.quotient.val();
                    self.div_started.d.next = false;
                    self.phase.d.next = AveragePhase::Rho;
                }
            }
            AveragePhase::Rho => {
                if !self.div_started.q.val() {
                    self.div.start.next = true;
                    self.div_started.d.next = true;
                } else if !self.div.busy.val() {
                    self.r_rho.d.next = self.div.quotient.val();
                    self.r_found.d.next = true;
                    if (self.r_index.q.val() & self.sign32.val()).any() {
                        self.r_index.d.next = self.r_index.q.val() + self.wrap_q.val();
                        self.r_rho.d.next = self.zero32.val() - self.div.quotient.val();
                    }
                    self.done.next = true;
                    self.phase.d.next = AveragePhase::Idle;
                }
            }
            _ => {
                self.phase.d.next = AveragePhase::Idle;
            }
        }
        if self.reset.val() {
            self.phase.d.next = AveragePhase::Idle;
        }
        self.found.next = self.r_found.q.val();
        self.index_q.next = bit_cast::<16, 32>(self.r_index.q.val());
        self.rho_q.next = bit_cast::<16, 32>(self.r_rho.q.val());
    }
}
