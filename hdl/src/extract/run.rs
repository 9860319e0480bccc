//! One angle row's runs (`perch_sim::model::extract::{row_runs, row_winner}`):
//! the tip templates and the tail search over the row's cells as they come
//! out of the line buffer, and the row's winner among the runs they close.

use crate::arith::{sign_bit, zero};
use crate::layout::BANK_ADDR_BITS;
use crate::params::Params;
use rust_hdl::prelude::*;

/// Tip matching and tail search. Each clock with `shift` one cell arrives,
/// from the highest bin down, with its neighbours at rows n−1 (`above`) and
/// n+1 (`below`); with `step` it is also searched. A run begins at a set cell
/// with no set cell before it (bin b+1) in rows n−1, n, n+1 (the four tip
/// templates, the one before being the last cell shifted in), and closes at
/// its `max_gap_bins` + 1-th blank cell in a row, or on `close` (the row's
/// end): then `cand` is high for a clock with its tip and tail (its last set
/// cell). `clear` forgets the cells before and any open run (a new row).
#[derive(LogicBlock)]
pub struct RunDetector {
    pub clock: Signal<In, Clock>,
    pub shift: Signal<In, Bit>,
    pub step: Signal<In, Bit>,
    pub close: Signal<In, Bit>,
    pub clear: Signal<In, Bit>,
    pub bin: Signal<In, Bits<BANK_ADDR_BITS>>,
    pub above: Signal<In, Bit>,
    pub here: Signal<In, Bit>,
    pub below: Signal<In, Bit>,
    pub cand: Signal<Out, Bit>,
    pub cand_tip: Signal<Out, Bits<BANK_ADDR_BITS>>,
    pub cand_tail: Signal<Out, Bits<BANK_ADDR_BITS>>,
    above_before: DFF<Bit>,
    here_before: DFF<Bit>,
    below_before: DFF<Bit>,
    in_run: DFF<Bit>,
    run_tip: DFF<Bits<BANK_ADDR_BITS>>,
    /// The run's lowest set bin so far, and the blank bins since.
    run_tail: DFF<Bits<BANK_ADDR_BITS>>,
    gap: DFF<Bits<4>>,
    /// `cand` as it is decided (the output is assigned once).
    closing: Signal<Local, Bit>,
    max_gap: Constant<Bits<4>>,
}

impl RunDetector {
    pub fn new(p: &Params) -> RunDetector {
        RunDetector {
            clock: Default::default(),
            shift: Default::default(),
            step: Default::default(),
            close: Default::default(),
            clear: Default::default(),
            bin: Default::default(),
            above: Default::default(),
            here: Default::default(),
            below: Default::default(),
            cand: Default::default(),
            cand_tip: Default::default(),
            cand_tail: Default::default(),
            above_before: Default::default(),
            here_before: Default::default(),
            below_before: Default::default(),
            in_run: Default::default(),
            run_tip: Default::default(),
            run_tail: Default::default(),
            gap: Default::default(),
            closing: Default::default(),
            max_gap: Constant::new((p.extract.max_gap_bins as u64).to_bits()),
        }
    }
}

impl Logic for RunDetector {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            above_before,
            here_before,
            below_before,
            in_run,
            run_tip,
            run_tail,
            gap
        );
        self.closing.next = false;
        self.cand_tip.next = self.run_tip.q.val();
        self.cand_tail.next = self.run_tail.q.val();
        if self.close.val() {
            self.closing.next = self.in_run.q.val();
            self.in_run.d.next = false;
        }
        if self.step.val() {
            if self.in_run.q.val() {
                if self.here.val() {
                    self.run_tail.d.next = self.bin.val();
                    self.gap.d.next = 0.into();
                } else if self.gap.q.val() >= self.max_gap.val() {
                    self.closing.next = true;
                    self.in_run.d.next = false;
                } else {
                    self.gap.d.next = self.gap.q.val() + 1;
                }
            } else if self.here.val()
                & !self.here_before.q.val()
                & !self.above_before.q.val()
                & !self.below_before.q.val()
            {
                self.in_run.d.next = true;
                self.run_tip.d.next = self.bin.val();
                self.run_tail.d.next = self.bin.val();
                self.gap.d.next = 0.into();
            }
        }
        if self.shift.val() {
            self.above_before.d.next = self.above.val();
            self.here_before.d.next = self.here.val();
            self.below_before.d.next = self.below.val();
        }
        if self.clear.val() {
            self.above_before.d.next = false;
            self.here_before.d.next = false;
            self.below_before.d.next = false;
            self.in_run.d.next = false;
        }
        self.cand.next = self.closing.val();
    }
}

/// The row's winner: each closed run on its way through three stages (its
/// length and twice its centre, |centre|, the comparison; one carry chain
/// each) to the longest run in the diameter range with its centre within
/// R_v, ties to the one nearer the centre. `clear` starts a row (no winner:
/// `length` 0). A run reaches the winner three clocks after its `cand`.
#[derive(LogicBlock)]
pub struct RowWinner {
    pub clock: Signal<In, Clock>,
    pub clear: Signal<In, Bit>,
    pub cand: Signal<In, Bit>,
    pub cand_tip: Signal<In, Bits<BANK_ADDR_BITS>>,
    pub cand_tail: Signal<In, Bits<BANK_ADDR_BITS>>,
    pub length: Signal<Out, Bits<BANK_ADDR_BITS>>,
    pub tip: Signal<Out, Bits<BANK_ADDR_BITS>>,
    /// tip + tail − 2·rho_max, two's complement, and its magnitude.
    pub centre2: Signal<Out, Bits<16>>,
    pub centre2_abs: Signal<Out, Bits<16>>,
    ca_valid: DFF<Bit>,
    ca_tip: DFF<Bits<BANK_ADDR_BITS>>,
    ca_tail: DFF<Bits<BANK_ADDR_BITS>>,
    cb_valid: DFF<Bit>,
    cb_tip: DFF<Bits<BANK_ADDR_BITS>>,
    cb_len: DFF<Bits<BANK_ADDR_BITS>>,
    cb_c2: DFF<Bits<16>>,
    cc_valid: DFF<Bit>,
    cc_tip: DFF<Bits<BANK_ADDR_BITS>>,
    cc_len: DFF<Bits<BANK_ADDR_BITS>>,
    cc_c2: DFF<Bits<16>>,
    cc_abs: DFF<Bits<16>>,
    loc_len: DFF<Bits<BANK_ADDR_BITS>>,
    loc_tip: DFF<Bits<BANK_ADDR_BITS>>,
    loc_c2: DFF<Bits<16>>,
    loc_abs: DFF<Bits<16>>,
    two_rho_max: Constant<Bits<16>>,
    d_min: Constant<Bits<BANK_ADDR_BITS>>,
    d_max: Constant<Bits<BANK_ADDR_BITS>>,
    two_r_v: Constant<Bits<16>>,
    sign16: Constant<Bits<16>>,
    zero16: Constant<Bits<16>>,
}

impl RowWinner {
    pub fn new(p: &Params) -> RowWinner {
        RowWinner {
            clock: Default::default(),
            clear: Default::default(),
            cand: Default::default(),
            cand_tip: Default::default(),
            cand_tail: Default::default(),
            length: Default::default(),
            tip: Default::default(),
            centre2: Default::default(),
            centre2_abs: Default::default(),
            ca_valid: Default::default(),
            ca_tip: Default::default(),
            ca_tail: Default::default(),
            cb_valid: Default::default(),
            cb_tip: Default::default(),
            cb_len: Default::default(),
            cb_c2: Default::default(),
            cc_valid: Default::default(),
            cc_tip: Default::default(),
            cc_len: Default::default(),
            cc_c2: Default::default(),
            cc_abs: Default::default(),
            loc_len: Default::default(),
            loc_tip: Default::default(),
            loc_c2: Default::default(),
            loc_abs: Default::default(),
            two_rho_max: Constant::new((2 * p.rho_max() as u64).to_bits()),
            d_min: Constant::new((p.region.bar_diameter_min as u64).to_bits()),
            d_max: Constant::new((p.region.bar_diameter_max as u64).to_bits()),
            two_r_v: Constant::new((2 * p.region.valid_radius as u64).to_bits()),
            sign16: sign_bit(),
            zero16: zero(),
        }
    }
}

impl Logic for RowWinner {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self, clock, ca_valid, ca_tip, ca_tail, cb_valid, cb_tip, cb_len, cb_c2, cc_valid,
            cc_tip, cc_len, cc_c2, cc_abs, loc_len, loc_tip, loc_c2, loc_abs
        );
        self.ca_valid.d.next = self.cand.val();
        self.ca_tip.d.next = self.cand_tip.val();
        self.ca_tail.d.next = self.cand_tail.val();
        self.cb_valid.d.next = self.ca_valid.q.val();
        self.cb_tip.d.next = self.ca_tip.q.val();
        self.cb_len.d.next = self.ca_tip.q.val() - self.ca_tail.q.val() + 1;
        self.cb_c2.d.next = bit_cast::<16, BANK_ADDR_BITS>(self.ca_tip.q.val())
            + bit_cast::<16, BANK_ADDR_BITS>(self.ca_tail.q.val())
            - self.two_rho_max.val();
        self.cc_valid.d.next = self.cb_valid.q.val();
        self.cc_tip.d.next = self.cb_tip.q.val();
        self.cc_len.d.next = self.cb_len.q.val();
        self.cc_c2.d.next = self.cb_c2.q.val();
        self.cc_abs.d.next = self.cb_c2.q.val();
        if (self.cb_c2.q.val() & self.sign16.val()).any() {
            self.cc_abs.d.next = self.zero16.val() - self.cb_c2.q.val();
        }
        if self.cc_valid.q.val()
            & (self.cc_len.q.val() >= self.d_min.val())
            & (self.cc_len.q.val() <= self.d_max.val())
            & (self.cc_abs.q.val() <= self.two_r_v.val())
            & ((self.loc_len.q.val() == 0)
                | (self.cc_len.q.val() > self.loc_len.q.val())
                | ((self.cc_len.q.val() == self.loc_len.q.val())
                    & (self.cc_abs.q.val() < self.loc_abs.q.val())))
        {
            self.loc_len.d.next = self.cc_len.q.val();
            self.loc_tip.d.next = self.cc_tip.q.val();
            self.loc_c2.d.next = self.cc_c2.q.val();
            self.loc_abs.d.next = self.cc_abs.q.val();
        }
        if self.clear.val() {
            self.loc_len.d.next = 0.into();
        }
        self.length.next = self.loc_len.q.val();
        self.tip.next = self.loc_tip.q.val();
        self.centre2.next = self.loc_c2.q.val();
        self.centre2_abs.next = self.loc_abs.q.val();
    }
}
