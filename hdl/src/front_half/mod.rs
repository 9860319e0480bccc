//! The front half of the chip: pixels in (at most one every other clock), K
//! Hough angles voted in K/2 banks, then, between frames, addition and
//! suppression with the maximum search, and the clearing of the banks for the
//! next frame.
//!
//! Phases after the frame's last pixel (cycles at the default configuration):
//!   drain    K/2 + 7                the last pixel's votes leave the pipeline (108)
//!   scan     ceil(K/4)·2·(2·bins+6) addition and suppression: two lanes, each
//!                                   serving half of the slices, one slice at a
//!                                   time, angle n then K/2 + n (52,632)
//!   reduce   1                      the larger of the two lanes' maxima
//!   hold     —                      `frame_done`; the extraction reads the combined
//!                                   space (the outer cells) and the shape check the
//!                                   inner votes through the `ext_*` port until
//!                                   `release_banks`
//!   clear    4·bins                 every cell is zeroed, every bank at once (1,020)
//! Beside them Otsu's unit searches the frame's histogram (`otsu`, at most
//! `otsu::pass_clocks`, 20,469 at the default) for the next frame's threshold.
//! `ready` says a pixel may come this clock (vote phase, Otsu's pass done,
//! none the clock before); a pixel at any other time is not counted and sets
//! `overrun`.
//! The object pixels inside the inner circle are counted while streaming;
//! with `frame_done` comes `refusal`: bit 0 the frame was binarized with an
//! untrusted threshold (Otsu's fallback), bit 1 its count exceeds
//! `Params::bar_cover_limit`. Either way the frame gives no bar.
//! `abort` ends a broken frame early: the same phases run (so the banks are
//! clean for the next frame) and `frame_error` marks the result void.
//!
//! Here: the pixels, the banks' addresses and data paths, the lanes; in
//! `sequencer`, the phases and the inner-circle count.

pub mod sequencer;

use crate::add_suppress::{AddSuppressLane, LANE_LATENCY};
use crate::binarize::Binarizer;
use crate::layout::{BANK_ADDR_BITS, COUNT_BITS, INNER_COUNT_BITS};
use crate::layout::{SLICE_ADDR_BITS, UPPER_BASE};
use crate::otsu::Otsu;
use crate::params::Params;
use crate::pipeline_slice::{PipelineSlice, READ_LATENCY};
use rust_hdl::prelude::*;
use sequencer::{InnerCover, PhaseSequencer};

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
            drain: p.half_angles() as u64 + 7,
            scan: lower_slices(p) as u64 * 2 * scan_period(p),
            reduce: 1,
            clear: 4 * bins,
        }
    }
    /// From the last pixel to `frame_done` (the Hough result ready).
    pub fn to_result(&self) -> u64 {
        self.drain + self.scan + self.reduce
    }
}

/// Clocks one lane spends on one angle of a slice: 2·bins reads (inner and
/// outer cell of each bin), the slice's read latency, and the lane's
/// pipeline to its last write-back.
pub fn scan_period(p: &Params) -> u64 {
    2 * p.rho_bins() as u64 + READ_LATENCY + 2 + LANE_LATENCY
}

/// Clocks from the extraction port's address to its `ext_data`: the
/// address register (it fans out to every bank), the slices' read and the
/// port's output register.
pub const EXT_LATENCY: u64 = READ_LATENCY + 2;

/// Clocks per pixel the front half needs: a bank votes its two angles on two clocks.
pub const CLOCKS_PER_PIXEL: u64 = 2;

/// The slices the lower lane serves (0 .. this); the upper lane serves the rest.
pub fn lower_slices(p: &Params) -> usize {
    p.half_angles().div_ceil(2)
}

#[derive(LogicBlock)]
pub struct FrontHalf {
    pub clock: Signal<In, Clock>,
    /// Synchronous reset: a frame in progress or the post-frame work is
    /// aborted (drained and cleared); then the vote phase.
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
    /// Hold phase: read cell `ext_addr` of angle ext_slice + K/2·ext_upper
    /// (its area bit set: the combined value; clear: the inner vote);
    /// `ext_data` shows it `EXT_LATENCY` clocks later.
    pub ext_addr: Signal<In, Bits<BANK_ADDR_BITS>>,
    pub ext_slice: Signal<In, Bits<10>>,
    pub ext_upper: Signal<In, Bit>,
    pub ext_data: Signal<Out, Bits<COUNT_BITS>>,
    /// Hold phase: the extraction is done; clear the banks and take the next frame.
    pub release_banks: Signal<In, Bit>,

    /// A pixel may come this clock.
    pub ready: Signal<Out, Bit>,
    /// Not in the vote phase.
    pub busy: Signal<Out, Bit>,
    /// The binarizer's threshold (for the overlay).
    pub threshold: Signal<Out, Bits<10>>,
    /// One clock when the Hough result is ready (hold phase begins); `max_vote` is then valid.
    pub frame_done: Signal<Out, Bit>,
    /// The maximum combined vote within |ρ| ≤ R_v (valid from `frame_done` to the next scan).
    pub max_vote: Signal<Out, Bits<COUNT_BITS>>,
    /// With `frame_done`: the frame was aborted, its Hough result is void.
    pub frame_error: Signal<Out, Bit>,
    /// From `frame_done` to the next: the frame's object pixels inside the
    /// inner circle, and why it gives no bar (bit 0 untrusted threshold,
    /// bit 1 crowded; zero when it may).
    pub inner_objects: Signal<Out, Bits<INNER_COUNT_BITS>>,
    pub refusal: Signal<Out, Bits<2>>,
    pub overrun: Signal<Out, Bit>,
    /// The lanes' data this clock is the outer cell of bin `scan_bin` of angle
    /// slot + K/2·scan_upper (lower lane) and slot + lower_slices + K/2·scan_upper
    /// (upper lane) (observation).
    pub scan_outer_now: Signal<Out, Bit>,
    pub scan_bin: Signal<Out, Bits<BANK_ADDR_BITS>>,
    pub scan_upper: Signal<Out, Bit>,
    pub scan_slot: Signal<Out, Bits<10>>,

    pub binarizer: Binarizer,
    /// The frame's histogram and Otsu's threshold for the next (in Otsu mode).
    pub otsu: Otsu,
    pub slices: Vec<PipelineSlice>,
    /// Addition and suppression of the lower and the upper half of the slices.
    pub lane_lo: AddSuppressLane,
    pub lane_hi: AddSuppressLane,

    sequencer: PhaseSequencer,
    inner_cover: InnerCover,
    took: DFF<Bit>,
    /// `can_take`, registered: computed from the next clock's phase, pixel
    /// and Otsu state, so that the capture FIFO's read starts at a register.
    can_take_r: DFF<Bit>,
    // The same, a clock later: with the slices' read register.
    data2_valid: DFF<Bit>,
    data2_outer: DFF<Bit>,
    data2_upper: DFF<Bit>,
    data2_bin: DFF<Bits<BANK_ADDR_BITS>>,
    /// The same a clock later, with the banks' data registered after the read
    /// multiplexer: what the lanes work on (a pipeline stage between the
    /// block RAMs' outputs and the lanes' write-back).
    lane_in_valid: DFF<Bit>,
    lane_in_outer: DFF<Bit>,
    lane_in_upper: DFF<Bit>,
    lane_in_bin: DFF<Bits<BANK_ADDR_BITS>>,
    lane_in_lo: DFF<Bits<COUNT_BITS>>,
    lane_in_hi: DFF<Bits<COUNT_BITS>>,
    global_max: DFF<Bits<COUNT_BITS>>,
    /// A pixel of an open frame is in the binarizer's register.
    counting: DFF<Bit>,
    overrun_flag: DFF<Bit>,
    can_take: Signal<Local, Bit>,
    accept: Signal<Local, Bit>,
    /// The vote phase ends this clock: a whole frame, an abort, a reset.
    frame_ends: Signal<Local, Bit>,
    clearing: Signal<Local, Bit>,
    // The read multiplexers' selects and the extraction port's output,
    // registered (they change only between passes, before their data).
    mux_lo: DFF<Bits<10>>,
    mux_hi: DFF<Bits<10>>,
    ext_hi: DFF<Bit>,
    ext_reg: DFF<Bits<COUNT_BITS>>,
    mux_data_lo: Signal<Local, Bits<COUNT_BITS>>,
    mux_data_hi: Signal<Local, Bits<COUNT_BITS>>,
    half_counter: Signal<Local, Bits<16>>,
    scan_address: Signal<Local, Bits<SLICE_ADDR_BITS>>,
    scan_area: Signal<Local, Bits<SLICE_ADDR_BITS>>,
    scan_angle: Signal<Local, Bits<SLICE_ADDR_BITS>>,
    clear_angle: Signal<Local, Bits<SLICE_ADDR_BITS>>,
    clear_area: Signal<Local, Bits<SLICE_ADDR_BITS>>,
    /// The extraction port's bank address, registered: it fans out to every bank.
    ext_address: DFF<Bits<SLICE_ADDR_BITS>>,
    clear_address: Signal<Local, Bits<SLICE_ADDR_BITS>>,
    lane_cell: Signal<Local, Bits<SLICE_ADDR_BITS>>,
    w_lo_en: Signal<Local, Bit>,
    w_lo_addr: Signal<Local, Bits<SLICE_ADDR_BITS>>,
    w_lo_data: Signal<Local, Bits<COUNT_BITS>>,
    w_hi_en: Signal<Local, Bit>,
    w_hi_addr: Signal<Local, Bits<SLICE_ADDR_BITS>>,
    w_hi_data: Signal<Local, Bits<COUNT_BITS>>,

    lower_count: Constant<Bits<10>>,
    valid_lo: Constant<Bits<BANK_ADDR_BITS>>,
    valid_hi: Constant<Bits<BANK_ADDR_BITS>>,
    outer_base: Constant<Bits<SLICE_ADDR_BITS>>,
    upper_base: Constant<Bits<SLICE_ADDR_BITS>>,
}

impl FrontHalf {
    pub fn new(p: &Params) -> FrontHalf {
        let rho_max = p.rho_max() as u64;
        let r_v = p.region.valid_radius as u64;
        let lower = lower_slices(p) as u64;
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
            ready: Default::default(),
            busy: Default::default(),
            threshold: Default::default(),
            frame_done: Default::default(),
            max_vote: Default::default(),
            frame_error: Default::default(),
            inner_objects: Default::default(),
            refusal: Default::default(),
            overrun: Default::default(),
            scan_outer_now: Default::default(),
            scan_bin: Default::default(),
            scan_upper: Default::default(),
            scan_slot: Default::default(),
            binarizer: Binarizer::new(p),
            otsu: Otsu::new(p),
            slices: (0..p.half_angles())
                .map(|_| PipelineSlice::new(p))
                .collect(),
            lane_lo: AddSuppressLane::new(p),
            lane_hi: AddSuppressLane::new(p),
            sequencer: PhaseSequencer::new(p),
            inner_cover: InnerCover::new(p),
            took: Default::default(),
            can_take_r: Default::default(),
            data2_valid: Default::default(),
            data2_outer: Default::default(),
            data2_upper: Default::default(),
            data2_bin: Default::default(),
            lane_in_valid: Default::default(),
            lane_in_outer: Default::default(),
            lane_in_upper: Default::default(),
            lane_in_bin: Default::default(),
            lane_in_lo: Default::default(),
            lane_in_hi: Default::default(),
            global_max: Default::default(),
            counting: Default::default(),
            overrun_flag: Default::default(),
            can_take: Default::default(),
            accept: Default::default(),
            frame_ends: Default::default(),
            clearing: Default::default(),
            mux_lo: Default::default(),
            mux_hi: Default::default(),
            ext_hi: Default::default(),
            ext_reg: Default::default(),
            mux_data_lo: Default::default(),
            mux_data_hi: Default::default(),
            half_counter: Default::default(),
            scan_address: Default::default(),
            scan_area: Default::default(),
            scan_angle: Default::default(),
            clear_angle: Default::default(),
            clear_area: Default::default(),
            ext_address: Default::default(),
            clear_address: Default::default(),
            lane_cell: Default::default(),
            w_lo_en: Default::default(),
            w_lo_addr: Default::default(),
            w_lo_data: Default::default(),
            w_hi_en: Default::default(),
            w_hi_addr: Default::default(),
            w_hi_data: Default::default(),
            lower_count: Constant::new(lower.to_bits()),
            valid_lo: Constant::new((rho_max.saturating_sub(r_v)).to_bits()),
            valid_hi: Constant::new((rho_max + r_v).min(2 * rho_max).to_bits()),
            outer_base: Constant::new(crate::layout::OUTER_BASE.to_bits()),
            upper_base: Constant::new(UPPER_BASE.to_bits()),
        }
    }

    /// The slices the lower lane serves (0 .. this).
    pub fn lower_slices(&self) -> usize {
        self.slices.len().div_ceil(2)
    }
}

impl Logic for FrontHalf {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            took,
            can_take_r,
            data2_valid,
            data2_outer,
            data2_upper,
            data2_bin,
            mux_lo,
            mux_hi,
            ext_hi,
            ext_reg,
            ext_address,
            lane_in_valid,
            lane_in_outer,
            lane_in_upper,
            lane_in_bin,
            lane_in_lo,
            lane_in_hi,
            global_max,
            counting,
            overrun_flag
        );
        // Pixels: at most one every other clock, only while voting and not
        // while Otsu's pass runs.
        self.can_take.next = self.can_take_r.q.val();
        self.accept.next = self.pix_valid.val() & self.can_take.val();
        self.took.d.next = self.accept.val();
        self.binarizer.clock.next = self.clock.val();
        self.binarizer.valid.next = self.accept.val();
        self.binarizer.sof.next = self.pix_sof.val();
        self.binarizer.sol.next = self.pix_sol.val();
        self.binarizer.y10.next = self.pix_y.val();
        self.binarizer.threshold.next = self.otsu.threshold.val();

        // The phases.
        self.sequencer.clock.next = self.clock.val();
        self.sequencer.reset.next = self.reset.val();
        self.sequencer.abort.next = self.abort.val();
        self.sequencer.accept.next = self.accept.val();
        self.sequencer.pix_sof.next = self.pix_sof.val();
        self.sequencer.pix_eof.next = self.pix_eof.val();
        self.sequencer.release_banks.next = self.release_banks.val();
        self.clearing.next = self.sequencer.phase.val() == Phase::Clear;

        // The histogram counts the frame's pixels; its pass starts as the
        // vote phase ends and is taken only for a whole frame.
        self.frame_ends.next = (self.sequencer.phase.val() == Phase::Vote)
            & ((self.accept.val() & self.pix_eof.val())
                | ((self.abort.val() | self.reset.val()) & self.sequencer.frame_open.val()));
        self.otsu.clock.next = self.clock.val();
        self.otsu.reset.next = self.reset.val();
        self.otsu.pix_valid.next =
            self.accept.val() & (self.sequencer.frame_open.val() | self.pix_sof.val());
        self.otsu.y10.next = self.pix_y.val();
        self.otsu.start.next = self.frame_ends.val();
        self.otsu.commit.next = self.accept.val() & self.pix_eof.val() & !self.reset.val();
        // The frame's object pixels inside the inner circle, a clock behind
        // the pixels (the binarizer's register), and the refusal at Reduce.
        self.counting.d.next =
            self.accept.val() & (self.sequencer.frame_open.val() | self.pix_sof.val());
        self.inner_cover.clock.next = self.clock.val();
        self.inner_cover.counting.next = self.counting.q.val();
        self.inner_cover.object.next = self.binarizer.object.val();
        self.inner_cover.inner.next = self.binarizer.inner.val();
        self.inner_cover.latch.next = self.sequencer.phase.val() == Phase::Reduce;
        self.inner_cover.trusted.next = self.otsu.used_trusted.val();

        // Bank addresses of the scan, the extraction port and the clear pass.
        self.half_counter.next = self.sequencer.counter.val() >> 1;
        self.scan_area.next = 0.into();
        if self.sequencer.counter.val().get_bit(0) {
            self.scan_area.next = self.outer_base.val();
        }
        self.scan_angle.next = 0.into();
        if self.sequencer.upper.val() {
            self.scan_angle.next = self.upper_base.val();
        }
        self.scan_address.next = bit_cast::<SLICE_ADDR_BITS, 16>(self.half_counter.val())
            | self.scan_area.val()
            | self.scan_angle.val();
        self.ext_address.d.next = bit_cast::<SLICE_ADDR_BITS, BANK_ADDR_BITS>(self.ext_addr.val());
        if self.ext_upper.val() {
            self.ext_address.d.next =
                bit_cast::<SLICE_ADDR_BITS, BANK_ADDR_BITS>(self.ext_addr.val())
                    | self.upper_base.val();
        }
        // Clear: counter 4b + 2a + u zeroes area a's cell of bin b, angle u.
        self.clear_angle.next = 0.into();
        if self.sequencer.counter.val().get_bit(0) {
            self.clear_angle.next = self.upper_base.val();
        }
        self.clear_area.next = 0.into();
        if self.sequencer.counter.val().get_bit(1) {
            self.clear_area.next = self.outer_base.val();
        }
        self.clear_address.next =
            bit_cast::<SLICE_ADDR_BITS, 16>(self.sequencer.counter.val() >> 2)
                | self.clear_angle.val()
                | self.clear_area.val();

        // The lanes' writes, or the clear pass's zeros.
        self.w_lo_en.next = self.lane_lo.write_en.val();
        self.w_lo_addr.next = self.lane_lo.write_addr.val();
        self.w_lo_data.next = self.lane_lo.write_data.val();
        self.w_hi_en.next = self.lane_hi.write_en.val();
        self.w_hi_addr.next = self.lane_hi.write_addr.val();
        self.w_hi_data.next = self.lane_hi.write_data.val();
        if self.clearing.val() {
            self.w_lo_en.next = true;
            self.w_lo_addr.next = self.clear_address.val();
            self.w_lo_data.next = 0.into();
            self.w_hi_en.next = true;
            self.w_hi_addr.next = self.clear_address.val();
            self.w_hi_data.next = 0.into();
        }
        // The banks: read by the scan (Scan) or the extraction port (Hold).
        for i in 0..self.slices.len() {
            self.slices[i].clock.next = self.clock.val();
            self.slices[i].scan.next = (self.sequencer.phase.val() == Phase::Scan)
                | (self.sequencer.phase.val() == Phase::Hold);
            self.slices[i].scan_addr.next = self.scan_address.val();
            if self.sequencer.phase.val() == Phase::Hold {
                self.slices[i].scan_addr.next = self.ext_address.q.val();
            }
        }
        for i in 0..self.lower_slices() {
            self.slices[i].selected.next =
                (self.sequencer.slot.val().index() == i) | self.clearing.val();
            self.slices[i].lane_write.next = self.w_lo_en.val();
            self.slices[i].lane_addr.next = self.w_lo_addr.val();
            self.slices[i].lane_data.next = self.w_lo_data.val();
        }
        for i in self.lower_slices()..self.slices.len() {
            self.slices[i].selected.next =
                (self.sequencer.slot_hi.val().index() == i) | self.clearing.val();
            self.slices[i].lane_write.next = self.w_hi_en.val();
            self.slices[i].lane_addr.next = self.w_hi_addr.val();
            self.slices[i].lane_data.next = self.w_hi_data.val();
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

        // One read port per lane out of its banks: the scanned slice's, or the extraction's.
        self.mux_lo.d.next = self.ext_slice.val();
        self.mux_hi.d.next = self.ext_slice.val();
        if self.sequencer.phase.val() == Phase::Scan {
            self.mux_lo.d.next = self.sequencer.slot.val();
            self.mux_hi.d.next = self.sequencer.slot_hi.val();
        }
        // Selected into locals first: a lane input set to 0 and then to the
        // bank's data in one pass would glitch, and the lane's outputs feed
        // back into this block, which an event simulator runs forever.
        self.mux_data_lo.next = 0.into();
        self.mux_data_hi.next = 0.into();
        for i in 0..self.lower_slices() {
            if self.mux_lo.q.val().index() == i {
                self.mux_data_lo.next = self.slices[i].read_data.val();
            }
        }
        for i in self.lower_slices()..self.slices.len() {
            if self.mux_hi.q.val().index() == i {
                self.mux_data_hi.next = self.slices[i].read_data.val();
            }
        }
        self.lane_in_lo.d.next = self.mux_data_lo.val();
        self.lane_in_hi.d.next = self.mux_data_hi.val();
        self.data2_valid.d.next = self.sequencer.read_valid.val();
        self.data2_outer.d.next = self.sequencer.read_outer.val();
        self.data2_upper.d.next = self.sequencer.read_upper.val();
        self.data2_bin.d.next = self.sequencer.read_bin.val();
        self.lane_in_valid.d.next = self.data2_valid.q.val();
        self.lane_in_outer.d.next = self.data2_outer.q.val();
        self.lane_in_upper.d.next = self.data2_upper.q.val();
        self.lane_in_bin.d.next = self.data2_bin.q.val();
        self.lane_lo.read_data.next = self.lane_in_lo.q.val();
        self.lane_hi.read_data.next = self.lane_in_hi.q.val();
        self.ext_hi.d.next = self.ext_slice.val() >= self.lower_count.val();
        self.ext_reg.d.next = self.mux_data_lo.val();
        if self.ext_hi.q.val() {
            self.ext_reg.d.next = self.mux_data_hi.val();
        }
        self.ext_data.next = self.ext_reg.q.val();

        // The two lanes, in step.
        self.lane_cell.next = bit_cast::<SLICE_ADDR_BITS, BANK_ADDR_BITS>(self.lane_in_bin.q.val());
        if self.lane_in_upper.q.val() {
            self.lane_cell.next =
                bit_cast::<SLICE_ADDR_BITS, BANK_ADDR_BITS>(self.lane_in_bin.q.val())
                    | self.upper_base.val();
        }
        self.lane_lo.clock.next = self.clock.val();
        self.lane_hi.clock.next = self.clock.val();
        self.lane_lo.inner_now.next = self.lane_in_valid.q.val() & !self.lane_in_outer.q.val();
        self.lane_hi.inner_now.next = self.lane_in_valid.q.val() & !self.lane_in_outer.q.val();
        self.lane_lo.outer_now.next = self.lane_in_valid.q.val() & self.lane_in_outer.q.val();
        self.lane_hi.outer_now.next = self.lane_in_valid.q.val() & self.lane_in_outer.q.val();
        self.lane_lo.bin.next = self.lane_cell.val();
        self.lane_hi.bin.next = self.lane_cell.val();
        self.lane_lo.in_valid_range.next = (self.lane_in_bin.q.val() >= self.valid_lo.val())
            & (self.lane_in_bin.q.val() <= self.valid_hi.val());
        self.lane_hi.in_valid_range.next = (self.lane_in_bin.q.val() >= self.valid_lo.val())
            & (self.lane_in_bin.q.val() <= self.valid_hi.val());
        self.lane_lo.shift_in.next = 0.into();
        self.lane_hi.shift_in.next = 0.into();
        // Both lanes' maxima start from zero as the scan begins.
        self.lane_lo.shift_en.next = self.sequencer.start_maxima.val();
        self.lane_hi.shift_en.next = self.sequencer.start_maxima.val();
        // Reduce: the larger of the two lanes' maxima.
        if self.sequencer.phase.val() == Phase::Reduce {
            self.global_max.d.next = self.lane_lo.max_vote.val();
            if self.lane_hi.max_vote.val() > self.lane_lo.max_vote.val() {
                self.global_max.d.next = self.lane_hi.max_vote.val();
            }
        }

        if self.pix_valid.val() & !self.can_take.val() {
            self.overrun_flag.d.next = true;
        }
        if self.reset.val() {
            self.overrun_flag.d.next = false;
        }
        // Next clock: voting, no pixel this clock, Otsu's pass not running.
        self.can_take_r.d.next = (self.sequencer.phase_next.val() == Phase::Vote)
            & !self.accept.val()
            & !self.otsu.busy_next.val();
        self.frame_error.next = self.sequencer.aborted.val();
        self.inner_objects.next = self.inner_cover.inner_objects.val();
        self.refusal.next = self.inner_cover.refusal.val();
        self.ready.next = self.can_take.val();
        self.busy.next = self.sequencer.phase.val() != Phase::Vote;
        self.threshold.next = self.otsu.threshold.val();
        self.frame_done.next = self.sequencer.frame_done.val();
        self.max_vote.next = self.global_max.q.val();
        self.overrun.next = self.overrun_flag.q.val();
        self.scan_outer_now.next = self.lane_in_valid.q.val() & self.lane_in_outer.q.val();
        self.scan_bin.next = self.lane_in_bin.q.val();
        self.scan_upper.next = self.lane_in_upper.q.val();
        self.scan_slot.next = self.sequencer.slot.val();
    }
}
