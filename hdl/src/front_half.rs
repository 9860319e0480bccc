//! The front half of the chip: pixels in, K Hough banks voted at one pixel per
//! clock, then, between frames, addition and suppression with the maximum
//! search, and the clearing of the banks for the next frame.
//!
//! Phases after the frame's last pixel (cycles at the default configuration):
//!   drain    K/2 + 4          the last pixel's votes leave the pipeline   (105)
//!   scan     K/2·(2·bins + 2) addition and suppression, one slice (its two
//!                             banks) at a time through two shared lanes (51,712)
//!   reduce   1                the larger of the two lanes' maxima
//!   hold     —                `frame_done`; the extraction reads the combined
//!                             space through the `ext_*` port until `release_banks`
//!   clear    bins             the combined cells are zeroed, every bank at once (255)
//! A pixel arriving outside the vote phase is not counted and sets `overrun`.
//! `abort` ends a broken frame early: the same phases run (so the banks are
//! clean for the next frame) and `frame_error` marks the result void.

use crate::add_suppress::AddSuppressLane;
use crate::binarize::Binarizer;
use crate::params::{Params, BANK_ADDR_BITS, COUNT_BITS};
use crate::pipeline_slice::PipelineSlice;
use rust_hdl::prelude::*;

#[derive(Copy, Clone, Debug, PartialEq, LogicState)]
pub enum Phase {
    Vote,
    Drain,
    Scan,
    Reduce,
    Hold,
    Clear,
}

/// Post-frame cycle counts of one configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PhaseLengths {
    pub drain: u64,
    pub scan: u64,
    pub reduce: u64,
    pub clear: u64,
}

impl PhaseLengths {
    pub fn new(p: &Params) -> PhaseLengths {
        let bins = p.rho_bins() as u64;
        PhaseLengths {
            drain: p.half_angles() as u64 + 4,
            scan: p.half_angles() as u64 * (2 * bins + 2),
            reduce: 1,
            clear: bins,
        }
    }
    /// From the last pixel to `frame_done` (the Hough result ready).
    pub fn to_result(&self) -> u64 {
        self.drain + self.scan + self.reduce
    }
}

#[derive(LogicBlock)]
pub struct FrontHalf {
    pub clock: Signal<In, Clock>,
    /// Synchronous reset: back to the vote phase.
    pub reset: Signal<In, Bit>,
    pub pix_valid: Signal<In, Bit>,
    pub pix_sof: Signal<In, Bit>,
    pub pix_sol: Signal<In, Bit>,
    /// The pixel is the last of its frame.
    pub pix_eof: Signal<In, Bit>,
    pub pix_y: Signal<In, Bits<10>>,
    /// The frame in progress is broken (capture saw a bad line): end it now,
    /// clear the banks, and report `frame_error` with `frame_done`.
    pub abort: Signal<In, Bit>,
    /// Hold phase: read the combined cell `ext_addr` of bank (`ext_slice`,
    /// `ext_upper`: angle ext_slice + K/2·ext_upper); `ext_data` shows it from the next clock.
    pub ext_addr: Signal<In, Bits<BANK_ADDR_BITS>>,
    pub ext_slice: Signal<In, Bits<10>>,
    pub ext_upper: Signal<In, Bit>,
    pub ext_data: Signal<Out, Bits<COUNT_BITS>>,
    /// Hold phase: the extraction is done; clear the banks and take the next frame.
    pub release_banks: Signal<In, Bit>,

    /// Not in the vote phase.
    pub busy: Signal<Out, Bit>,
    /// One clock when the Hough result is ready (hold phase begins); `max_vote` is then valid.
    pub frame_done: Signal<Out, Bit>,
    /// The maximum combined vote within |ρ| ≤ R_v (valid from `frame_done` to the next scan).
    pub max_vote: Signal<Out, Bits<COUNT_BITS>>,
    /// With `frame_done`: the frame was aborted, its Hough result is void.
    pub frame_error: Signal<Out, Bit>,
    pub overrun: Signal<Out, Bit>,
    /// The scan's data this clock is the outer cell of bin `scan_bin` (observation).
    pub scan_outer_now: Signal<Out, Bit>,
    pub scan_bin: Signal<Out, Bits<BANK_ADDR_BITS>>,
    /// The slice being scanned (observation).
    pub scan_slice: Signal<Out, Bits<10>>,

    pub binarizer: Binarizer,
    pub slices: Vec<PipelineSlice>,
    /// Addition and suppression of the scanned slice's two banks.
    pub lane_p: AddSuppressLane,
    pub lane_q: AddSuppressLane,

    phase: DFF<Phase>,
    counter: DFF<Bits<16>>,
    slice: DFF<Bits<10>>,
    data_valid: DFF<Bit>,
    data_outer: DFF<Bit>,
    data_bin: DFF<Bits<BANK_ADDR_BITS>>,
    global_max: DFF<Bits<COUNT_BITS>>,
    done: DFF<Bit>,
    overrun_flag: DFF<Bit>,
    frame_open: DFF<Bit>,
    aborted: DFF<Bit>,
    mux_slice: Signal<Local, Bits<10>>,
    mux_data_p: Signal<Local, Bits<COUNT_BITS>>,
    mux_data_q: Signal<Local, Bits<COUNT_BITS>>,
    half_counter: Signal<Local, Bits<16>>,

    drain_last: Constant<Bits<16>>,
    scan_reads: Constant<Bits<16>>,
    scan_last: Constant<Bits<16>>,
    last_slice: Constant<Bits<10>>,
    clear_last: Constant<Bits<16>>,
    valid_lo: Constant<Bits<BANK_ADDR_BITS>>,
    valid_hi: Constant<Bits<BANK_ADDR_BITS>>,
    outer_base: Constant<Bits<BANK_ADDR_BITS>>,
}

impl FrontHalf {
    pub fn new(p: &Params) -> FrontHalf {
        let len = PhaseLengths::new(p);
        let c16 = |v: u64| Constant::new(v.to_bits::<16>());
        let rho_max = p.rho_max() as u64;
        let r_v = p.region.valid_radius as u64;
        FrontHalf {
            clock: Default::default(),
            reset: Default::default(),
            pix_valid: Default::default(),
            pix_sof: Default::default(),
            pix_sol: Default::default(),
            pix_eof: Default::default(),
            pix_y: Default::default(),
            abort: Default::default(),
            ext_addr: Default::default(),
            ext_slice: Default::default(),
            ext_upper: Default::default(),
            ext_data: Default::default(),
            release_banks: Default::default(),
            busy: Default::default(),
            frame_done: Default::default(),
            max_vote: Default::default(),
            frame_error: Default::default(),
            overrun: Default::default(),
            scan_outer_now: Default::default(),
            scan_bin: Default::default(),
            scan_slice: Default::default(),
            binarizer: Binarizer::new(p),
            slices: (0..p.half_angles())
                .map(|_| PipelineSlice::new(p))
                .collect(),
            lane_p: AddSuppressLane::new(p),
            lane_q: AddSuppressLane::new(p),
            phase: Default::default(),
            counter: Default::default(),
            slice: Default::default(),
            data_valid: Default::default(),
            data_outer: Default::default(),
            data_bin: Default::default(),
            global_max: Default::default(),
            done: Default::default(),
            overrun_flag: Default::default(),
            frame_open: Default::default(),
            aborted: Default::default(),
            mux_slice: Default::default(),
            mux_data_p: Default::default(),
            mux_data_q: Default::default(),
            half_counter: Default::default(),
            drain_last: c16(len.drain - 1),
            scan_reads: c16(2 * p.rho_bins() as u64),
            scan_last: c16(2 * p.rho_bins() as u64 + 1),
            last_slice: Constant::new((p.half_angles() as u64 - 1).to_bits()),
            clear_last: c16(len.clear - 1),
            valid_lo: Constant::new((rho_max.saturating_sub(r_v)).to_bits()),
            valid_hi: Constant::new((rho_max + r_v).min(2 * rho_max).to_bits()),
            outer_base: Constant::new(crate::hough_bank::OUTER_BASE.to_bits()),
        }
    }
}

impl Logic for FrontHalf {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            phase,
            counter,
            slice,
            data_valid,
            data_outer,
            data_bin,
            global_max,
            done,
            overrun_flag,
            frame_open,
            aborted
        );
        self.binarizer.clock.next = self.clock.val();
        self.binarizer.valid.next = self.pix_valid.val() & (self.phase.q.val() == Phase::Vote);
        self.binarizer.sof.next = self.pix_sof.val();
        self.binarizer.sol.next = self.pix_sol.val();
        self.binarizer.y10.next = self.pix_y.val();

        // Sequencer outputs, overridden per phase below.
        self.half_counter.next = self.counter.q.val() >> 1;
        self.done.d.next = false;
        self.data_valid.d.next = false;
        self.data_outer.d.next = self.counter.q.val().get_bit(0);
        self.data_bin.d.next = bit_cast::<BANK_ADDR_BITS, 16>(self.half_counter.val());
        for i in 0..self.slices.len() {
            self.slices[i].clock.next = self.clock.val();
            self.slices[i].scan.next = false;
            self.slices[i].scan_addr.next = bit_cast::<BANK_ADDR_BITS, 16>(self.half_counter.val());
            if self.counter.q.val().get_bit(0) {
                self.slices[i].scan_addr.next =
                    bit_cast::<BANK_ADDR_BITS, 16>(self.half_counter.val()) | self.outer_base.val();
            }
            self.slices[i].selected.next = self.slice.q.val().index() == i;
            self.slices[i].lane_write.next = self.lane_p.write_en.val();
            self.slices[i].lane_addr.next = self.lane_p.write_addr.val();
            self.slices[i].lane_data_p.next = self.lane_p.write_data.val();
            self.slices[i].lane_data_q.next = self.lane_q.write_data.val();
            self.slices[i].clear.next = false;
            self.slices[i].clear_addr.next = bit_cast::<BANK_ADDR_BITS, 16>(self.counter.q.val());
        }
        // The FIHT2 chain: the binarizer feeds unit 0, unit n feeds unit n+1.
        self.slices[0].p_in.next = self.binarizer.p0.val();
        self.slices[0].q_in.next = self.binarizer.q0.val();
        self.slices[0].valid_in.next = self.binarizer.object.val();
        self.slices[0].inner_in.next = self.binarizer.inner.val();
        for i in 1..self.slices.len() {
            self.slices[i].p_in.next = self.slices[i - 1].p_next.val();
            self.slices[i].q_in.next = self.slices[i - 1].q_next.val();
            self.slices[i].valid_in.next = self.slices[i - 1].valid_out.val();
            self.slices[i].inner_in.next = self.slices[i - 1].inner_out.val();
        }

        // One read port out of the banks: the scanned slice's, or the extraction's.
        self.mux_slice.next = self.ext_slice.val();
        if self.phase.q.val() == Phase::Scan {
            self.mux_slice.next = self.slice.q.val();
        }
        // Selected into locals first: a lane input set to 0 and then to the
        // bank's data in one pass would glitch, and the lane's outputs feed
        // back into this block, which an event simulator runs forever.
        self.mux_data_p.next = 0.into();
        self.mux_data_q.next = 0.into();
        for i in 0..self.slices.len() {
            if self.mux_slice.val().index() == i {
                self.mux_data_p.next = self.slices[i].read_data_p.val();
                self.mux_data_q.next = self.slices[i].read_data_q.val();
            }
        }
        self.lane_p.read_data.next = self.mux_data_p.val();
        self.lane_q.read_data.next = self.mux_data_q.val();
        self.ext_data.next = self.mux_data_p.val();
        if self.ext_upper.val() {
            self.ext_data.next = self.mux_data_q.val();
        }

        // The two lanes, in step.
        self.lane_p.clock.next = self.clock.val();
        self.lane_q.clock.next = self.clock.val();
        self.lane_p.inner_now.next = self.data_valid.q.val() & !self.data_outer.q.val();
        self.lane_q.inner_now.next = self.data_valid.q.val() & !self.data_outer.q.val();
        self.lane_p.outer_now.next = self.data_valid.q.val() & self.data_outer.q.val();
        self.lane_q.outer_now.next = self.data_valid.q.val() & self.data_outer.q.val();
        self.lane_p.bin.next = self.data_bin.q.val();
        self.lane_q.bin.next = self.data_bin.q.val();
        self.lane_p.in_valid_range.next = (self.data_bin.q.val() >= self.valid_lo.val())
            & (self.data_bin.q.val() <= self.valid_hi.val());
        self.lane_q.in_valid_range.next = (self.data_bin.q.val() >= self.valid_lo.val())
            & (self.data_bin.q.val() <= self.valid_hi.val());
        self.lane_p.shift_in.next = 0.into();
        self.lane_q.shift_in.next = 0.into();
        self.lane_p.shift_en.next = false;
        self.lane_q.shift_en.next = false;

        match self.phase.q.val() {
            Phase::Vote => {
                if self.pix_valid.val() & self.pix_sof.val() {
                    self.frame_open.d.next = true;
                    self.aborted.d.next = false;
                }
                if self.pix_valid.val() & self.pix_eof.val() {
                    self.phase.d.next = Phase::Drain;
                    self.counter.d.next = 0.into();
                    self.frame_open.d.next = false;
                } else if self.abort.val() & self.frame_open.q.val() {
                    self.phase.d.next = Phase::Drain;
                    self.counter.d.next = 0.into();
                    self.frame_open.d.next = false;
                    self.aborted.d.next = true;
                }
            }
            Phase::Drain => {
                self.counter.d.next = self.counter.q.val() + 1;
                if self.counter.q.val() == self.drain_last.val() {
                    self.phase.d.next = Phase::Scan;
                    self.counter.d.next = 0.into();
                    self.slice.d.next = 0.into();
                    // Start both lanes' maxima from zero.
                    self.lane_p.shift_en.next = true;
                    self.lane_q.shift_en.next = true;
                }
            }
            Phase::Scan => {
                for i in 0..self.slices.len() {
                    self.slices[i].scan.next = true;
                }
                self.data_valid.d.next = self.counter.q.val() < self.scan_reads.val();
                self.counter.d.next = self.counter.q.val() + 1;
                if self.counter.q.val() == self.scan_last.val() {
                    self.counter.d.next = 0.into();
                    self.slice.d.next = self.slice.q.val() + 1;
                    if self.slice.q.val() == self.last_slice.val() {
                        self.phase.d.next = Phase::Reduce;
                    }
                }
            }
            Phase::Reduce => {
                self.global_max.d.next = self.lane_p.max_vote.val();
                if self.lane_q.max_vote.val() > self.lane_p.max_vote.val() {
                    self.global_max.d.next = self.lane_q.max_vote.val();
                }
                self.phase.d.next = Phase::Hold;
                self.done.d.next = true;
            }
            Phase::Hold => {
                for i in 0..self.slices.len() {
                    self.slices[i].scan.next = true;
                    self.slices[i].scan_addr.next = self.ext_addr.val();
                }
                if self.release_banks.val() {
                    self.phase.d.next = Phase::Clear;
                    self.counter.d.next = 0.into();
                }
            }
            Phase::Clear => {
                for i in 0..self.slices.len() {
                    self.slices[i].clear.next = true;
                }
                self.counter.d.next = self.counter.q.val() + 1;
                if self.counter.q.val() == self.clear_last.val() {
                    self.phase.d.next = Phase::Vote;
                    self.counter.d.next = 0.into();
                }
            }
            _ => {
                self.phase.d.next = Phase::Vote;
            }
        }
        if self.pix_valid.val() & (self.phase.q.val() != Phase::Vote) {
            self.overrun_flag.d.next = true;
        }
        if self.reset.val() {
            self.phase.d.next = Phase::Vote;
            self.counter.d.next = 0.into();
            self.overrun_flag.d.next = false;
            self.frame_open.d.next = false;
        }
        self.frame_error.next = self.aborted.q.val();
        self.busy.next = self.phase.q.val() != Phase::Vote;
        self.frame_done.next = self.done.q.val();
        self.max_vote.next = self.global_max.q.val();
        self.overrun.next = self.overrun_flag.q.val();
        self.scan_outer_now.next = self.data_valid.q.val() & self.data_outer.q.val();
        self.scan_bin.next = self.data_bin.q.val();
        self.scan_slice.next = self.slice.q.val();
    }
}
