//! One slice of the parallel Hough transform (Fig. 5): a FIHT2 unit with the
//! two Hough RAM banks it feeds (angles n and K/2 + n). Between frames the
//! front half's addition-and-suppression lanes write the slice it selects,
//! and the clear pass zeroes every slice at once.

use crate::fiht2_unit::Fiht2Unit;
use crate::hough_bank::HoughBank;
use crate::params::{Params, BANK_ADDR_BITS, COUNT_BITS, FIHT2_BITS};
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct PipelineSlice {
    pub clock: Signal<In, Clock>,
    pub p_in: Signal<In, Bits<FIHT2_BITS>>,
    pub q_in: Signal<In, Bits<FIHT2_BITS>>,
    pub valid_in: Signal<In, Bit>,
    pub inner_in: Signal<In, Bit>,
    pub p_next: Signal<Out, Bits<FIHT2_BITS>>,
    pub q_next: Signal<Out, Bits<FIHT2_BITS>>,
    pub valid_out: Signal<Out, Bit>,
    pub inner_out: Signal<Out, Bit>,

    // The post-frame sequencer's signals.
    pub scan: Signal<In, Bit>,
    pub scan_addr: Signal<In, Bits<BANK_ADDR_BITS>>,
    /// This slice is the one being scanned: the lanes' writes are for it.
    pub selected: Signal<In, Bit>,
    pub lane_write: Signal<In, Bit>,
    pub lane_addr: Signal<In, Bits<BANK_ADDR_BITS>>,
    pub lane_data_p: Signal<In, Bits<COUNT_BITS>>,
    pub lane_data_q: Signal<In, Bits<COUNT_BITS>>,
    /// Clear pass: zero cell `clear_addr` of both banks (every slice at once).
    pub clear: Signal<In, Bit>,
    pub clear_addr: Signal<In, Bits<BANK_ADDR_BITS>>,
    /// The two banks' read data.
    pub read_data_p: Signal<Out, Bits<COUNT_BITS>>,
    pub read_data_q: Signal<Out, Bits<COUNT_BITS>>,

    pub unit: Fiht2Unit,
    /// The banks of angle n (fed by p) and of angle K/2 + n (fed by q).
    pub bank_p: HoughBank,
    pub bank_q: HoughBank,
}

impl PipelineSlice {
    pub fn new(p: &Params) -> PipelineSlice {
        PipelineSlice {
            clock: Default::default(),
            p_in: Default::default(),
            q_in: Default::default(),
            valid_in: Default::default(),
            inner_in: Default::default(),
            p_next: Default::default(),
            q_next: Default::default(),
            valid_out: Default::default(),
            inner_out: Default::default(),
            scan: Default::default(),
            scan_addr: Default::default(),
            selected: Default::default(),
            lane_write: Default::default(),
            lane_addr: Default::default(),
            lane_data_p: Default::default(),
            lane_data_q: Default::default(),
            clear: Default::default(),
            clear_addr: Default::default(),
            read_data_p: Default::default(),
            read_data_q: Default::default(),
            unit: Fiht2Unit::new(p),
            bank_p: HoughBank::new(p),
            bank_q: HoughBank::new(p),
        }
    }
}

impl Logic for PipelineSlice {
    #[hdl_gen]
    fn update(&mut self) {
        self.unit.clock.next = self.clock.val();
        self.unit.p_in.next = self.p_in.val();
        self.unit.q_in.next = self.q_in.val();
        self.unit.valid_in.next = self.valid_in.val();
        self.unit.inner_in.next = self.inner_in.val();
        self.p_next.next = self.unit.p_next.val();
        self.q_next.next = self.unit.q_next.val();
        self.valid_out.next = self.unit.valid.val();
        self.inner_out.next = self.unit.inner.val();

        self.bank_p.clock.next = self.clock.val();
        self.bank_p.vote_valid.next = self.unit.valid.val();
        self.bank_p.vote_inner.next = self.unit.inner.val();
        self.bank_p.vote_rho.next = self.unit.p.val();
        self.bank_p.scan.next = self.scan.val();
        self.bank_p.scan_addr.next = self.scan_addr.val();
        self.bank_p.write_en.next =
            self.clear.val() | (self.selected.val() & self.lane_write.val());
        self.bank_p.write_addr.next = self.lane_addr.val();
        self.bank_p.write_data.next = self.lane_data_p.val();
        if self.clear.val() {
            self.bank_p.write_addr.next = self.clear_addr.val();
            self.bank_p.write_data.next = 0.into();
        }

        self.bank_q.clock.next = self.clock.val();
        self.bank_q.vote_valid.next = self.unit.valid.val();
        self.bank_q.vote_inner.next = self.unit.inner.val();
        self.bank_q.vote_rho.next = self.unit.q.val();
        self.bank_q.scan.next = self.scan.val();
        self.bank_q.scan_addr.next = self.scan_addr.val();
        self.bank_q.write_en.next =
            self.clear.val() | (self.selected.val() & self.lane_write.val());
        self.bank_q.write_addr.next = self.lane_addr.val();
        self.bank_q.write_data.next = self.lane_data_q.val();
        if self.clear.val() {
            self.bank_q.write_addr.next = self.clear_addr.val();
            self.bank_q.write_data.next = 0.into();
        }

        self.read_data_p.next = self.bank_p.read_data.val();
        self.read_data_q.next = self.bank_q.read_data.val();
    }
}
