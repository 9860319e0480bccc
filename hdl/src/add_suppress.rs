//! Addition and suppression (§3.3). The front half has two lanes, each serving
//! half of the slices and scanning one of them at a time, angle n and then
//! angle K/2 + n. For each ρ bin the sequencer reads the inner cell and
//! then the outer cell; the lane keeps the inner vote, and when the outer vote
//! arrives forms combined = inner + outer (inner > T_in) or 0, weighted by
//! the bin's chord weight (`Params::chord_weight`: 1 unless
//! `extract.chord_normalize`) and held at the word's top value, and writes it
//! into the outer cell two clocks later (the sum and the weight, then the
//! product: one carry chain and a table, or one multiplier, a stage). The
//! inner cell keeps its vote for the whole-shape check. The lane keeps the
//! maximum combined vote of the bins inside |ρ| ≤ R_v over all the slices
//! it scans.
//!
//! `shift_en` loads `shift_in` into the maximum (the front half loads 0 at the
//! start of a scan). Clearing is not the lanes' job: the front half clears
//! every bank at once.

use crate::layout::{BIN_BITS, CHORD_WEIGHT_FRAC, COUNT_BITS};
use crate::layout::{OUTER_BASE, SLICE_ADDR_BITS};
use crate::params::Params;
use rust_hdl::prelude::*;

/// Clocks from a bin's outer vote to the lane's write of its combined value.
pub const LANE_LATENCY: u64 = 2;

/// Clocks from a bin's outer vote to the lane's maximum holding it: the
/// comparison with the maximum takes a stage of its own after the write's
/// (the product's held value into the comparison was the lanes' longest path).
pub const MAX_LATENCY: u64 = LANE_LATENCY + 1;

/// Address bits of the chord-weight table (|ρ| in bins, below 2^7 = 128).
const WEIGHT_ADDR_BITS: usize = BIN_BITS - 1;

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
    /// Observation: the inner vote (valid with `outer_now`).
    pub inner_vote: Signal<Out, Bits<COUNT_BITS>>,

    inner_latch: DFF<Bits<COUNT_BITS>>,
    lane_max: DFF<Bits<COUNT_BITS>>,
    // Stage 1: the sum and the bin's |ρ|; stage 2: the weighted sum.
    s1_valid: DFF<Bit>,
    s1_in_range: DFF<Bit>,
    s1_cell: DFF<Bits<SLICE_ADDR_BITS>>,
    s1_sum: DFF<Bits<16>>,
    /// The bin's chord weight, looked up in stage 1 so that stage 2's
    /// multiplier starts at a register (the table into the multiplier was
    /// the lanes' longest path).
    s1_weight: DFF<Bits<16>>,
    s2_valid: DFF<Bit>,
    s2_in_range: DFF<Bit>,
    s2_cell: DFF<Bits<SLICE_ADDR_BITS>>,
    s2_product: DFF<Bits<32>>,
    /// The written value and whether it counts for the maximum, a clock later.
    s3_counts: DFF<Bit>,
    s3_combined: DFF<Bits<COUNT_BITS>>,
    sum: Signal<Local, Bits<16>>,
    bin_rho: Signal<Local, Bits<BIN_BITS>>,
    abs_rho: Signal<Local, Bits<WEIGHT_ADDR_BITS>>,
    weighted: Signal<Local, Bits<32>>,
    combined: Signal<Local, Bits<COUNT_BITS>>,
    weights: ROM<Bits<16>, WEIGHT_ADDR_BITS>,
    t_in: Constant<Bits<COUNT_BITS>>,
    rho_max: Constant<Bits<BIN_BITS>>,
    top: Constant<Bits<32>>,
    weight_frac: Constant<Bits<6>>,
    outer_base: Constant<Bits<SLICE_ADDR_BITS>>,
}

impl AddSuppressLane {
    pub fn new(p: &Params) -> AddSuppressLane {
        // |ρ| ≤ rho_max; the entries beyond are never read.
        let weight = |r: u32| {
            if r as i32 <= p.rho_max() {
                p.chord_weight(r)
            } else {
                0
            }
        };
        let weights = (0..1u32 << WEIGHT_ADDR_BITS).map(|r| (weight(r) as u64).to_bits());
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
            inner_latch: Default::default(),
            lane_max: Default::default(),
            s1_valid: Default::default(),
            s1_in_range: Default::default(),
            s1_cell: Default::default(),
            s1_sum: Default::default(),
            s1_weight: Default::default(),
            s2_valid: Default::default(),
            s2_in_range: Default::default(),
            s2_cell: Default::default(),
            s2_product: Default::default(),
            s3_counts: Default::default(),
            s3_combined: Default::default(),
            sum: Default::default(),
            bin_rho: Default::default(),
            abs_rho: Default::default(),
            weighted: Default::default(),
            combined: Default::default(),
            weights: ROM::<Bits<16>, WEIGHT_ADDR_BITS>::from(weights),
            t_in: Constant::new((p.t_in() as u64).to_bits()),
            rho_max: Constant::new((p.rho_max() as u64).to_bits()),
            top: Constant::new(((1u64 << COUNT_BITS) - 1).to_bits()),
            weight_frac: Constant::new((CHORD_WEIGHT_FRAC as u64).to_bits()),
            outer_base: Constant::new(OUTER_BASE.to_bits()),
        }
    }
}

impl Logic for AddSuppressLane {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            inner_latch,
            lane_max,
            s1_valid,
            s1_in_range,
            s1_cell,
            s1_sum,
            s1_weight,
            s2_valid,
            s2_in_range,
            s2_cell,
            s2_product,
            s3_counts,
            s3_combined
        );
        if self.inner_now.val() {
            self.inner_latch.d.next = self.read_data.val();
        }
        self.inner_vote.next = self.inner_latch.q.val();

        // Stage 1: inner + outer where the inner vote passes T_in; the
        // weight of the bin's |ρ|.
        self.sum.next = 0.into();
        if self.inner_latch.q.val() > self.t_in.val() {
            self.sum.next = bit_cast::<16, COUNT_BITS>(self.inner_latch.q.val())
                + bit_cast::<16, COUNT_BITS>(self.read_data.val());
        }
        self.bin_rho.next = bit_cast::<BIN_BITS, SLICE_ADDR_BITS>(self.bin.val());
        self.abs_rho.next =
            bit_cast::<WEIGHT_ADDR_BITS, BIN_BITS>(self.bin_rho.val() - self.rho_max.val());
        if self.bin_rho.val() < self.rho_max.val() {
            self.abs_rho.next =
                bit_cast::<WEIGHT_ADDR_BITS, BIN_BITS>(self.rho_max.val() - self.bin_rho.val());
        }
        self.weights.address.next = self.abs_rho.val();
        self.s1_weight.d.next = self.weights.data.val();
        self.s1_valid.d.next = self.outer_now.val();
        self.s1_in_range.d.next = self.in_valid_range.val();
        self.s1_cell.d.next = self.bin.val() | self.outer_base.val();
        self.s1_sum.d.next = self.sum.val();

        // Stage 2: the weighted sum.
        self.s2_product.d.next = self.s1_sum.q.val() * self.s1_weight.q.val();
        self.s2_valid.d.next = self.s1_valid.q.val();
        self.s2_in_range.d.next = self.s1_in_range.q.val();
        self.s2_cell.d.next = self.s1_cell.q.val();

        // Write-back: the weight's fraction dropped, held at the top value.
        self.weighted.next = self.s2_product.q.val() >> self.weight_frac.val();
        self.combined.next = bit_cast::<COUNT_BITS, 32>(self.weighted.val());
        if self.weighted.val() > self.top.val() {
            self.combined.next = bit_cast::<COUNT_BITS, 32>(self.top.val());
        }
        self.write_en.next = self.s2_valid.q.val();
        self.write_addr.next = self.s2_cell.q.val();
        self.write_data.next = self.combined.val();

        // Stage 3: the maximum of the values written within |ρ| ≤ R_v.
        self.s3_counts.d.next = self.s2_valid.q.val() & self.s2_in_range.q.val();
        self.s3_combined.d.next = self.combined.val();
        if self.shift_en.val() {
            self.lane_max.d.next = self.shift_in.val();
        } else if self.s3_counts.q.val() & (self.s3_combined.q.val() > self.lane_max.q.val()) {
            self.lane_max.d.next = self.s3_combined.q.val();
        }
        self.max_vote.next = self.lane_max.q.val();
    }
}
