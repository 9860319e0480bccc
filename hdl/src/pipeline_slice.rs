//! One slice of the parallel Hough transform (Fig. 5): a FIHT2 unit with the
//! Hough RAM bank it feeds (angles n and K/2 + n). Between frames the front
//! half's addition-and-suppression lane writes the slice when it is selected;
//! in the clear pass every slice is selected at once.

use crate::fiht2::Fiht2Unit;
use crate::hough_bank::HoughBank;
use crate::layout::SLICE_ADDR_BITS;
use crate::layout::{COUNT_BITS, FIHT2_BITS};
use crate::params::Params;
use rust_hdl::prelude::*;

/// Clocks from a scan or extraction address to the slice's `read_data`:
/// the block RAM's one and the bank's output register's.
pub const READ_LATENCY: u64 = 2;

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
    pub scan_addr: Signal<In, Bits<SLICE_ADDR_BITS>>,
    /// The lane's write is for this slice.
    pub selected: Signal<In, Bit>,
    pub lane_write: Signal<In, Bit>,
    pub lane_addr: Signal<In, Bits<SLICE_ADDR_BITS>>,
    pub lane_data: Signal<In, Bits<COUNT_BITS>>,
    /// The bank's read data, registered (`READ_LATENCY` clocks after the
    /// address): the block RAM's output leaves no time for the read
    /// multiplexer over the slices behind it.
    pub read_data: Signal<Out, Bits<COUNT_BITS>>,

    pub unit: Fiht2Unit,
    pub bank: HoughBank,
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
            lane_data: Default::default(),
            read_data: Default::default(),
            unit: Fiht2Unit::new(p),
            bank: HoughBank::new(p),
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

        self.bank.clock.next = self.clock.val();
        self.bank.vote_valid.next = self.unit.valid.val();
        self.bank.vote_inner.next = self.unit.inner.val();
        self.bank.vote_p.next = self.unit.p.val();
        self.bank.vote_q.next = self.unit.q.val();
        self.bank.scan.next = self.scan.val();
        self.bank.scan_addr.next = self.scan_addr.val();
        self.bank.write_en.next = self.selected.val() & self.lane_write.val();
        self.bank.write_addr.next = self.lane_addr.val();
        self.bank.write_data.next = self.lane_data.val();
        self.read_data.next = self.bank.read_data.val();
    }
}
