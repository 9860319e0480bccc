//! Addition and suppression (§3.3). The front half has two lanes, each serving
//! half of the slices and scanning one of them at a time, angle n and then
//! angle K/2 + n. For each ρ bin the sequencer reads the inner cell and
//! then the outer cell; the lane keeps the inner vote, and when the outer vote
//! arrives writes combined = inner + outer (inner > T_in) or 0 into the inner
//! cell, then zeroes the outer cell on the next clock. It keeps the maximum
//! combined vote of the bins inside |ρ| ≤ R_v over all the slices it scans.
//!
//! `shift_en` loads `shift_in` into the maximum (the front half loads 0 at the
//! start of a scan). Clearing is not the lanes' job: the front half clears
//! every bank at once.

use crate::layout::COUNT_BITS;
use crate::layout::{OUTER_BASE, SLICE_ADDR_BITS};
use crate::params::Params;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct AddSuppressLane {
    pub clock: Signal<In, Clock>,
    /// The bank's read data is the inner (resp. outer) vote of bin `bin`.
    pub inner_now: Signal<In, Bit>,
    pub outer_now: Signal<In, Bit>,
    /// The inner cell's bank address (angle bit and ρ bin).
    pub bin: Signal<In, Bits<SLICE_ADDR_BITS>>,
    /// `bin` lies within |ρ| ≤ R_v.
    pub in_valid_range: Signal<In, Bit>,
    pub read_data: Signal<In, Bits<COUNT_BITS>>,
    pub shift_en: Signal<In, Bit>,
    pub shift_in: Signal<In, Bits<COUNT_BITS>>,

    pub write_en: Signal<Out, Bit>,
    pub write_addr: Signal<Out, Bits<SLICE_ADDR_BITS>>,
    pub write_data: Signal<Out, Bits<COUNT_BITS>>,
    pub max_vote: Signal<Out, Bits<COUNT_BITS>>,
    /// Observation: the inner vote, and the combined value (valid with `outer_now`).
    pub inner_vote: Signal<Out, Bits<COUNT_BITS>>,
    pub combined: Signal<Out, Bits<COUNT_BITS>>,

    inner_latch: DFF<Bits<COUNT_BITS>>,
    lane_max: DFF<Bits<COUNT_BITS>>,
    zero_pending: DFF<Bit>,
    zero_bin: DFF<Bits<SLICE_ADDR_BITS>>,
    t_in: Constant<Bits<COUNT_BITS>>,
    outer_base: Constant<Bits<SLICE_ADDR_BITS>>,
}

impl AddSuppressLane {
    pub fn new(p: &Params) -> AddSuppressLane {
        AddSuppressLane {
            clock: Default::default(),
            inner_now: Default::default(),
            outer_now: Default::default(),
            bin: Default::default(),
            in_valid_range: Default::default(),
            read_data: Default::default(),
            shift_en: Default::default(),
            shift_in: Default::default(),
            write_en: Default::default(),
            write_addr: Default::default(),
            write_data: Default::default(),
            max_vote: Default::default(),
            inner_vote: Default::default(),
            combined: Default::default(),
            inner_latch: Default::default(),
            lane_max: Default::default(),
            zero_pending: Default::default(),
            zero_bin: Default::default(),
            t_in: Constant::new((p.t_in() as u64).to_bits()),
            outer_base: Constant::new(OUTER_BASE.to_bits()),
        }
    }
}

impl Logic for AddSuppressLane {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, inner_latch, lane_max, zero_pending, zero_bin);
        if self.inner_now.val() {
            self.inner_latch.d.next = self.read_data.val();
        }
        self.combined.next = 0.into();
        if self.inner_latch.q.val() > self.t_in.val() {
            self.combined.next = self.inner_latch.q.val() + self.read_data.val();
        }
        self.inner_vote.next = self.inner_latch.q.val();

        self.write_en.next = false;
        self.write_addr.next = self.bin.val();
        self.write_data.next = 0.into();
        self.zero_pending.d.next = false;
        if self.outer_now.val() {
            self.write_en.next = true;
            self.write_data.next = self.combined.val();
            self.zero_pending.d.next = true;
            self.zero_bin.d.next = self.bin.val();
        } else if self.zero_pending.q.val() {
            self.write_en.next = true;
            self.write_addr.next = self.zero_bin.q.val() | self.outer_base.val();
        }

        if self.shift_en.val() {
            self.lane_max.d.next = self.shift_in.val();
        } else if self.outer_now.val()
            & self.in_valid_range.val()
            & (self.combined.val() > self.lane_max.q.val())
        {
            self.lane_max.d.next = self.combined.val();
        }
        self.max_vote.next = self.lane_max.q.val();
    }
}
