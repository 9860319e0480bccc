//! Addition and suppression between frames (§3.3): two lanes in step, the
//! lower serving the first half of the slices and the upper the rest, the
//! scan's read delayed to the banks' data; their write-backs, or the clear
//! pass's zeros; and the larger of their maxima.

use crate::add_suppress::AddSuppressLane;
use crate::layout::{BANK_ADDR_BITS, COUNT_BITS, SLICE_ADDR_BITS, UPPER_BASE};
use crate::params::Params;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct ScanLanes {
    pub clock: Signal<In, Clock>,
    /// The scan's read this clock (the sequencer's): a cell, its area, angle and bin.
    pub read_valid: Signal<In, Bit>,
    pub read_outer: Signal<In, Bit>,
    pub read_upper: Signal<In, Bit>,
    pub read_bin: Signal<In, Bits<BANK_ADDR_BITS>>,
    /// The read multiplexers' data, registered: `READ_LATENCY` +
    /// `MUX_LATENCY` clocks after the sequencer names the read (registers in
    /// the parent, where the multiplexers are: rust-hdl sees a loop through a
    /// child block's inputs and outputs).
    pub data_lo: Signal<In, Bits<COUNT_BITS>>,
    pub data_hi: Signal<In, Bits<COUNT_BITS>>,
    /// Both maxima start from zero (the scan begins).
    pub start_maxima: Signal<In, Bit>,
    /// The Reduce phase: keep the larger maximum.
    pub reduce: Signal<In, Bit>,
    /// The clear pass: both lanes' buses write 0 to `clear_address`.
    pub clearing: Signal<In, Bit>,
    pub clear_address: Signal<In, Bits<SLICE_ADDR_BITS>>,
    /// Each lane's write bus to its banks.
    pub w_lo_en: Signal<Out, Bit>,
    pub w_lo_addr: Signal<Out, Bits<SLICE_ADDR_BITS>>,
    pub w_lo_data: Signal<Out, Bits<COUNT_BITS>>,
    pub w_hi_en: Signal<Out, Bit>,
    pub w_hi_addr: Signal<Out, Bits<SLICE_ADDR_BITS>>,
    pub w_hi_data: Signal<Out, Bits<COUNT_BITS>>,
    /// The maximum combined vote within |ρ| ≤ R_v, from Reduce on.
    pub max_vote: Signal<Out, Bits<COUNT_BITS>>,
    /// The lanes' data this clock (observation): outer cell, bin, angle half.
    pub scan_outer_now: Signal<Out, Bit>,
    pub scan_bin: Signal<Out, Bits<BANK_ADDR_BITS>>,
    pub scan_upper: Signal<Out, Bit>,

    pub lane_lo: AddSuppressLane,
    pub lane_hi: AddSuppressLane,
    // The read, a clock later: with the slices' read register.
    data2_valid: DFF<Bit>,
    data2_outer: DFF<Bit>,
    data2_upper: DFF<Bit>,
    data2_bin: DFF<Bits<BANK_ADDR_BITS>>,
    /// A clock later: with the multiplexers' group registers.
    data3_valid: DFF<Bit>,
    data3_outer: DFF<Bit>,
    data3_upper: DFF<Bit>,
    data3_bin: DFF<Bits<BANK_ADDR_BITS>>,
    /// The same a clock later, with the banks' data registered after the read
    /// multiplexer (`data_lo`, `data_hi`): what the lanes work on.
    lane_in_valid: DFF<Bit>,
    lane_in_outer: DFF<Bit>,
    lane_in_upper: DFF<Bit>,
    lane_in_bin: DFF<Bits<BANK_ADDR_BITS>>,
    global_max: DFF<Bits<COUNT_BITS>>,
    /// The lanes' writes, registered: each fans out to its half of the
    /// slices across the die (the placed chip's longest path ran from the
    /// lane's sum to a bank's write port). A clock later they land with the
    /// maximum's stage (`MAX_LATENCY`), inside the scan period.
    w_lo_en_r: DFF<Bit>,
    w_lo_addr_r: DFF<Bits<SLICE_ADDR_BITS>>,
    w_lo_data_r: DFF<Bits<COUNT_BITS>>,
    w_hi_en_r: DFF<Bit>,
    w_hi_addr_r: DFF<Bits<SLICE_ADDR_BITS>>,
    w_hi_data_r: DFF<Bits<COUNT_BITS>>,
    lane_cell: Signal<Local, Bits<SLICE_ADDR_BITS>>,
    in_range: Signal<Local, Bit>,
    valid_lo: Constant<Bits<BANK_ADDR_BITS>>,
    valid_hi: Constant<Bits<BANK_ADDR_BITS>>,
    upper_base: Constant<Bits<SLICE_ADDR_BITS>>,
}

impl ScanLanes {
    pub fn new(p: &Params) -> ScanLanes {
        let rho_max = p.rho_max() as u64;
        let r_v = p.region.valid_radius as u64;
        ScanLanes {
            clock: Default::default(),
            read_valid: Default::default(),
            read_outer: Default::default(),
            read_upper: Default::default(),
            read_bin: Default::default(),
            data_lo: Default::default(),
            data_hi: Default::default(),
            start_maxima: Default::default(),
            reduce: Default::default(),
            clearing: Default::default(),
            clear_address: Default::default(),
            w_lo_en: Default::default(),
            w_lo_addr: Default::default(),
            w_lo_data: Default::default(),
            w_hi_en: Default::default(),
            w_hi_addr: Default::default(),
            w_hi_data: Default::default(),
            max_vote: Default::default(),
            scan_outer_now: Default::default(),
            scan_bin: Default::default(),
            scan_upper: Default::default(),
            lane_lo: AddSuppressLane::new(p),
            lane_hi: AddSuppressLane::new(p),
            data2_valid: Default::default(),
            data2_outer: Default::default(),
            data2_upper: Default::default(),
            data2_bin: Default::default(),
            data3_valid: Default::default(),
            data3_outer: Default::default(),
            data3_upper: Default::default(),
            data3_bin: Default::default(),
            lane_in_valid: Default::default(),
            lane_in_outer: Default::default(),
            lane_in_upper: Default::default(),
            lane_in_bin: Default::default(),
            global_max: Default::default(),
            w_lo_en_r: Default::default(),
            w_lo_addr_r: Default::default(),
            w_lo_data_r: Default::default(),
            w_hi_en_r: Default::default(),
            w_hi_addr_r: Default::default(),
            w_hi_data_r: Default::default(),
            lane_cell: Default::default(),
            in_range: Default::default(),
            valid_lo: Constant::new((rho_max.saturating_sub(r_v)).to_bits()),
            valid_hi: Constant::new((rho_max + r_v).min(2 * rho_max).to_bits()),
            upper_base: Constant::new(UPPER_BASE.to_bits()),
        }
    }
}

impl Logic for ScanLanes {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            data2_valid,
            data2_outer,
            data2_upper,
            data2_bin,
            data3_valid,
            data3_outer,
            data3_upper,
            data3_bin,
            lane_in_valid,
            lane_in_outer,
            lane_in_upper,
            lane_in_bin,
            global_max,
            w_lo_en_r,
            w_lo_addr_r,
            w_lo_data_r,
            w_hi_en_r,
            w_hi_addr_r,
            w_hi_data_r
        );
        self.data2_valid.d.next = self.read_valid.val();
        self.data2_outer.d.next = self.read_outer.val();
        self.data2_upper.d.next = self.read_upper.val();
        self.data2_bin.d.next = self.read_bin.val();
        self.data3_valid.d.next = self.data2_valid.q.val();
        self.data3_outer.d.next = self.data2_outer.q.val();
        self.data3_upper.d.next = self.data2_upper.q.val();
        self.data3_bin.d.next = self.data2_bin.q.val();
        self.lane_in_valid.d.next = self.data3_valid.q.val();
        self.lane_in_outer.d.next = self.data3_outer.q.val();
        self.lane_in_upper.d.next = self.data3_upper.q.val();
        self.lane_in_bin.d.next = self.data3_bin.q.val();

        // The two lanes, in step: the same cell of their own slices.
        self.lane_cell.next = bit_cast::<SLICE_ADDR_BITS, BANK_ADDR_BITS>(self.lane_in_bin.q.val());
        if self.lane_in_upper.q.val() {
            self.lane_cell.next =
                bit_cast::<SLICE_ADDR_BITS, BANK_ADDR_BITS>(self.lane_in_bin.q.val())
                    | self.upper_base.val();
        }
        self.in_range.next = (self.lane_in_bin.q.val() >= self.valid_lo.val())
            & (self.lane_in_bin.q.val() <= self.valid_hi.val());
        self.lane_lo.clock.next = self.clock.val();
        self.lane_hi.clock.next = self.clock.val();
        self.lane_lo.inner_now.next = self.lane_in_valid.q.val() & !self.lane_in_outer.q.val();
        self.lane_hi.inner_now.next = self.lane_in_valid.q.val() & !self.lane_in_outer.q.val();
        self.lane_lo.outer_now.next = self.lane_in_valid.q.val() & self.lane_in_outer.q.val();
        self.lane_hi.outer_now.next = self.lane_in_valid.q.val() & self.lane_in_outer.q.val();
        self.lane_lo.bin.next = self.lane_cell.val();
        self.lane_hi.bin.next = self.lane_cell.val();
        self.lane_lo.in_valid_range.next = self.in_range.val();
        self.lane_hi.in_valid_range.next = self.in_range.val();
        self.lane_lo.read_data.next = self.data_lo.val();
        self.lane_hi.read_data.next = self.data_hi.val();
        self.lane_lo.shift_in.next = 0.into();
        self.lane_hi.shift_in.next = 0.into();
        self.lane_lo.shift_en.next = self.start_maxima.val();
        self.lane_hi.shift_en.next = self.start_maxima.val();

        // The lanes' writes, or the clear pass's zeros.
        self.w_lo_en_r.d.next = self.lane_lo.write_en.val();
        self.w_lo_addr_r.d.next = self.lane_lo.write_addr.val();
        self.w_lo_data_r.d.next = self.lane_lo.write_data.val();
        self.w_hi_en_r.d.next = self.lane_hi.write_en.val();
        self.w_hi_addr_r.d.next = self.lane_hi.write_addr.val();
        self.w_hi_data_r.d.next = self.lane_hi.write_data.val();
        self.w_lo_en.next = self.w_lo_en_r.q.val();
        self.w_lo_addr.next = self.w_lo_addr_r.q.val();
        self.w_lo_data.next = self.w_lo_data_r.q.val();
        self.w_hi_en.next = self.w_hi_en_r.q.val();
        self.w_hi_addr.next = self.w_hi_addr_r.q.val();
        self.w_hi_data.next = self.w_hi_data_r.q.val();
        if self.clearing.val() {
            self.w_lo_en.next = true;
            self.w_lo_addr.next = self.clear_address.val();
            self.w_lo_data.next = 0.into();
            self.w_hi_en.next = true;
            self.w_hi_addr.next = self.clear_address.val();
            self.w_hi_data.next = 0.into();
        }
        if self.reduce.val() {
            self.global_max.d.next = self.lane_lo.max_vote.val();
            if self.lane_hi.max_vote.val() > self.lane_lo.max_vote.val() {
                self.global_max.d.next = self.lane_hi.max_vote.val();
            }
        }
        self.max_vote.next = self.global_max.q.val();
        self.scan_outer_now.next = self.lane_in_valid.q.val() & self.lane_in_outer.q.val();
        self.scan_bin.next = self.lane_in_bin.q.val();
        self.scan_upper.next = self.lane_in_upper.q.val();
    }
}
