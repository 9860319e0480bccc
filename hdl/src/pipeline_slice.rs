//! One slice of the parallel Hough transform (Fig. 5): a FIHT2 unit with the
//! two Hough RAM banks it feeds (angles n and K/2 + n) and their addition and
//! suppression lanes.

use crate::add_suppress::AddSuppressLane;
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

    // The post-frame sequencer's signals, shared by every slice.
    pub scan: Signal<In, Bit>,
    pub scan_addr: Signal<In, Bits<BANK_ADDR_BITS>>,
    pub inner_now: Signal<In, Bit>,
    pub outer_now: Signal<In, Bit>,
    pub bin: Signal<In, Bits<BANK_ADDR_BITS>>,
    pub in_valid_range: Signal<In, Bit>,
    pub clear: Signal<In, Bit>,
    pub clear_addr: Signal<In, Bits<BANK_ADDR_BITS>>,
    pub shift_en: Signal<In, Bit>,
    /// The maximum chain: this slice passes `chain_in` on and shows its head.
    pub chain_in: Signal<In, Bits<COUNT_BITS>>,
    pub chain_out: Signal<Out, Bits<COUNT_BITS>>,
    /// The two banks' read data (the extraction port reads them through these).
    pub read_data_p: Signal<Out, Bits<COUNT_BITS>>,
    pub read_data_q: Signal<Out, Bits<COUNT_BITS>>,

    pub unit: Fiht2Unit,
    /// Bank and lane of angle n (fed by p) and of angle K/2 + n (fed by q).
    pub bank_p: HoughBank,
    pub bank_q: HoughBank,
    pub lane_p: AddSuppressLane,
    pub lane_q: AddSuppressLane,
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
            inner_now: Default::default(),
            outer_now: Default::default(),
            bin: Default::default(),
            in_valid_range: Default::default(),
            clear: Default::default(),
            clear_addr: Default::default(),
            shift_en: Default::default(),
            chain_in: Default::default(),
            chain_out: Default::default(),
            read_data_p: Default::default(),
            read_data_q: Default::default(),
            unit: Fiht2Unit::new(p),
            bank_p: HoughBank::new(p),
            bank_q: HoughBank::new(p),
            lane_p: AddSuppressLane::new(p),
            lane_q: AddSuppressLane::new(p),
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
        self.bank_p.write_en.next = self.lane_p.write_en.val();
        self.bank_p.write_addr.next = self.lane_p.write_addr.val();
        self.bank_p.write_data.next = self.lane_p.write_data.val();

        self.bank_q.clock.next = self.clock.val();
        self.bank_q.vote_valid.next = self.unit.valid.val();
        self.bank_q.vote_inner.next = self.unit.inner.val();
        self.bank_q.vote_rho.next = self.unit.q.val();
        self.bank_q.scan.next = self.scan.val();
        self.bank_q.scan_addr.next = self.scan_addr.val();
        self.bank_q.write_en.next = self.lane_q.write_en.val();
        self.bank_q.write_addr.next = self.lane_q.write_addr.val();
        self.bank_q.write_data.next = self.lane_q.write_data.val();

        self.lane_p.clock.next = self.clock.val();
        self.lane_p.inner_now.next = self.inner_now.val();
        self.lane_p.outer_now.next = self.outer_now.val();
        self.lane_p.bin.next = self.bin.val();
        self.lane_p.in_valid_range.next = self.in_valid_range.val();
        self.lane_p.read_data.next = self.bank_p.read_data.val();
        self.lane_p.clear.next = self.clear.val();
        self.lane_p.clear_addr.next = self.clear_addr.val();
        self.lane_p.shift_en.next = self.shift_en.val();
        self.lane_p.shift_in.next = self.lane_q.max_vote.val();

        self.lane_q.clock.next = self.clock.val();
        self.lane_q.inner_now.next = self.inner_now.val();
        self.lane_q.outer_now.next = self.outer_now.val();
        self.lane_q.bin.next = self.bin.val();
        self.lane_q.in_valid_range.next = self.in_valid_range.val();
        self.lane_q.read_data.next = self.bank_q.read_data.val();
        self.lane_q.clear.next = self.clear.val();
        self.lane_q.clear_addr.next = self.clear_addr.val();
        self.lane_q.shift_en.next = self.shift_en.val();
        self.lane_q.shift_in.next = self.chain_in.val();

        self.chain_out.next = self.lane_p.max_vote.val();
        self.read_data_p.next = self.bank_p.read_data.val();
        self.read_data_q.next = self.bank_q.read_data.val();
    }
}
