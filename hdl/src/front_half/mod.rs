//! The front half of the chip: pixels in (at most one every other clock), K
//! Hough angles voted in K/2 banks, then, between frames, addition and
//! suppression with the maximum search, and the clearing of the banks for the
//! next frame.
//!
//! Phases after the frame's last pixel (cycles at the default configuration):
//!   drain    K/2 + 7                the last pixel's votes leave the pipeline (108)
//!   scan     ceil(K/4)·2·(2·bins+7) addition and suppression: two lanes, each
//!                                   serving half of the slices, one slice at a
//!                                   time, angle n then K/2 + n (52,836)
//!   reduce   1                      the larger of the two lanes' maxima
//!   hold     —                      `frame_done`; the extraction reads the combined
//!                                   space (the outer cells) and the shape check the
//!                                   inner votes through the `ext_*` port until
//!                                   `release_banks`
//!   clear    4·bins                 every cell is zeroed, every bank at once (1,020)
//! Beside them Otsu's unit searches the frame's histogram (`otsu`, at most
//! `otsu::pass_clocks`, 20,647 at the default) for the next frame's threshold.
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
//! Here: the pixels, the banks and their read multiplexers; in `sequencer`,
//! the phases and the inner-circle count; in `addresses`, the banks'
//! addresses; in `lanes`, addition and suppression's two lanes.

pub mod addresses;
pub mod lanes;
pub mod sequencer;

use crate::add_suppress::MAX_LATENCY;
use crate::binarize::Binarizer;
use crate::layout::{BANK_ADDR_BITS, COUNT_BITS, INNER_COUNT_BITS};
use crate::otsu::Otsu;
use crate::params::Params;
use crate::pipeline_slice::{PipelineSlice, READ_LATENCY};
use addresses::BankAddresses;
use lanes::ScanLanes;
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

/// Clocks from a slice's `read_data` to its lane's or the extraction
/// port's register: the read multiplexer is two-level, a register for each
/// group of `READ_GROUP` slices (placed near their block RAMs) and then the
/// OR of the groups across the chip, each a clock.
pub const MUX_LATENCY: u64 = 2;

/// Slices per first-level group of the read multiplexers. The index
/// `i / 8` in `FrontHalf::update` spells it out (rust-hdl evaluates an index
/// from loop variables and literals only); a compile-time check keeps the two
/// in step.
pub const READ_GROUP: usize = 8;
const _: () = assert!(READ_GROUP == 8, "FrontHalf::update's index i / 8");

/// Clocks one lane spends on one angle of a slice: 2·bins reads (inner and
/// outer cell of each bin), the slice's read latency, the read multiplexer,
/// and the lane's pipeline to its last write-back and its maximum.
pub fn scan_period(p: &Params) -> u64 {
    2 * p.rho_bins() as u64 + READ_LATENCY + MUX_LATENCY + 1 + MAX_LATENCY
}

/// Clocks from the extraction port's address to its `ext_data`: the
/// address register (it fans out to every bank), the slices' read and the
/// read multiplexer's two levels (the second is the port's register).
pub const EXT_LATENCY: u64 = READ_LATENCY + 1 + MUX_LATENCY;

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
    pub lanes: ScanLanes,
    addresses: BankAddresses,

    sequencer: PhaseSequencer,
    inner_cover: InnerCover,
    took: DFF<Bit>,
    /// `can_take`, registered: computed from the next clock's phase, pixel
    /// and Otsu state, so that the capture FIFO's read starts at a register.
    can_take_r: DFF<Bit>,
    /// The banks' data registered after the read multiplexers: what the lanes
    /// work on (a pipeline stage between the block RAMs' outputs and the
    /// lanes' write-back).
    lane_in_lo: DFF<Bits<COUNT_BITS>>,
    lane_in_hi: DFF<Bits<COUNT_BITS>>,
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
    ext_hi2: DFF<Bit>,
    scan_r: DFF<Bit>,
    ext_reg: DFF<Bits<COUNT_BITS>>,
    /// The first level: each group of `READ_GROUP` slices' selected read
    /// for each lane (zero when the lane's slice is elsewhere).
    group_lo: Vec<DFF<Bits<COUNT_BITS>>>,
    group_hi: Vec<DFF<Bits<COUNT_BITS>>>,
    mux_data_lo: Signal<Local, Bits<COUNT_BITS>>,
    mux_data_hi: Signal<Local, Bits<COUNT_BITS>>,
    group_data_lo: Vec<Signal<Local, Bits<COUNT_BITS>>>,
    group_data_hi: Vec<Signal<Local, Bits<COUNT_BITS>>>,
    lower_count: Constant<Bits<10>>,
}

impl FrontHalf {
    pub fn new(p: &Params) -> FrontHalf {
        let lower = lower_slices(p) as u64;
        let groups = p.half_angles().div_ceil(READ_GROUP);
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
            lanes: ScanLanes::new(p),
            addresses: Default::default(),
            sequencer: PhaseSequencer::new(p),
            inner_cover: InnerCover::new(p),
            took: Default::default(),
            can_take_r: Default::default(),
            lane_in_lo: Default::default(),
            lane_in_hi: Default::default(),
            counting: Default::default(),
            overrun_flag: Default::default(),
            can_take: Default::default(),
            accept: Default::default(),
            frame_ends: Default::default(),
            clearing: Default::default(),
            mux_lo: Default::default(),
            mux_hi: Default::default(),
            ext_hi: Default::default(),
            ext_hi2: Default::default(),
            scan_r: Default::default(),
            ext_reg: Default::default(),
            group_lo: (0..groups).map(|_| Default::default()).collect(),
            group_hi: (0..groups).map(|_| Default::default()).collect(),
            mux_data_lo: Default::default(),
            mux_data_hi: Default::default(),
            group_data_lo: (0..groups).map(|_| Default::default()).collect(),
            group_data_hi: (0..groups).map(|_| Default::default()).collect(),
            lower_count: Constant::new(lower.to_bits()),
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
            mux_lo,
            mux_hi,
            ext_hi,
            ext_hi2,
            scan_r,
            ext_reg,
            lane_in_lo,
            lane_in_hi,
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

        // The banks' addresses, and addition and suppression's two lanes.
        self.addresses.clock.next = self.clock.val();
        self.addresses.counter.next = self.sequencer.counter.val();
        self.addresses.counter_next.next = self.sequencer.counter_next.val();
        self.addresses.upper_next.next = self.sequencer.upper_next.val();
        // (The frame's last pixel never leads to Hold, Scan or a vote.)
        self.addresses.hold_next.next = self.sequencer.phase_next_no_eof.val() == Phase::Hold;
        self.addresses.ext_addr.next = self.ext_addr.val();
        self.addresses.ext_upper.next = self.ext_upper.val();
        self.lanes.clock.next = self.clock.val();
        self.lanes.read_valid.next = self.sequencer.read_valid.val();
        self.lanes.read_outer.next = self.sequencer.read_outer.val();
        self.lanes.read_upper.next = self.sequencer.read_upper.val();
        self.lanes.read_bin.next = self.sequencer.read_bin.val();
        self.lanes.data_lo.next = self.lane_in_lo.q.val();
        self.lanes.data_hi.next = self.lane_in_hi.q.val();
        self.lanes.start_maxima.next = self.sequencer.start_maxima.val();
        self.lanes.reduce.next = self.sequencer.phase.val() == Phase::Reduce;
        self.lanes.clearing.next = self.clearing.val();
        self.lanes.clear_address.next = self.addresses.clear_address.val();
        // The banks: read by the scan (Scan) or the extraction port (Hold).
        // The banks' scan mode (Scan or Hold), registered from the next
        // phase: the same value, leaving a register for every bank on the die.
        self.scan_r.d.next = (self.sequencer.phase_next_no_eof.val() == Phase::Scan)
            | (self.sequencer.phase_next_no_eof.val() == Phase::Hold);
        for i in 0..self.slices.len() {
            self.slices[i].clock.next = self.clock.val();
            self.slices[i].scan.next = self.scan_r.q.val();
            self.slices[i].scan_addr.next = self.addresses.read_address.val();
        }
        for i in 0..self.lower_slices() {
            self.slices[i].selected.next =
                (self.sequencer.slot.val().index() == i) | self.clearing.val();
            self.slices[i].lane_write.next = self.lanes.w_lo_en.val();
            self.slices[i].lane_addr.next = self.lanes.w_lo_addr.val();
            self.slices[i].lane_data.next = self.lanes.w_lo_data.val();
        }
        for i in self.lower_slices()..self.slices.len() {
            self.slices[i].selected.next =
                (self.sequencer.slot_hi.val().index() == i) | self.clearing.val();
            self.slices[i].lane_write.next = self.lanes.w_hi_en.val();
            self.slices[i].lane_addr.next = self.lanes.w_hi_addr.val();
            self.slices[i].lane_data.next = self.lanes.w_hi_data.val();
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
        // First level: within each group of eight slices, registered.
        for g in 0..self.group_lo.len() {
            self.group_lo[g].clock.next = self.clock.val();
            self.group_hi[g].clock.next = self.clock.val();
            self.group_data_lo[g].next = 0.into();
            self.group_data_hi[g].next = 0.into();
        }
        for i in 0..self.lower_slices() {
            if self.mux_lo.q.val().index() == i {
                self.group_data_lo[i / 8].next = self.slices[i].read_data.val();
            }
        }
        for i in self.lower_slices()..self.slices.len() {
            if self.mux_hi.q.val().index() == i {
                self.group_data_hi[i / 8].next = self.slices[i].read_data.val();
            }
        }
        // Second level: the groups' OR (only the selected one is not zero).
        self.mux_data_lo.next = 0.into();
        self.mux_data_hi.next = 0.into();
        for g in 0..self.group_lo.len() {
            self.group_lo[g].d.next = self.group_data_lo[g].val();
            self.group_hi[g].d.next = self.group_data_hi[g].val();
            self.mux_data_lo.next = self.mux_data_lo.val() | self.group_lo[g].q.val();
            self.mux_data_hi.next = self.mux_data_hi.val() | self.group_hi[g].q.val();
        }
        self.lane_in_lo.d.next = self.mux_data_lo.val();
        self.lane_in_hi.d.next = self.mux_data_hi.val();
        self.ext_hi.d.next = self.ext_slice.val() >= self.lower_count.val();
        self.ext_hi2.d.next = self.ext_hi.q.val();
        self.ext_reg.d.next = self.mux_data_lo.val();
        if self.ext_hi2.q.val() {
            self.ext_reg.d.next = self.mux_data_hi.val();
        }
        self.ext_data.next = self.ext_reg.q.val();

        if self.pix_valid.val() & !self.can_take.val() {
            self.overrun_flag.d.next = true;
        }
        if self.reset.val() {
            self.overrun_flag.d.next = false;
        }
        // Next clock: voting, no pixel this clock, Otsu's pass not running
        // (a pass starting this clock ends the vote or comes with a pixel).
        self.can_take_r.d.next = (self.sequencer.phase_next_no_eof.val() == Phase::Vote)
            & !self.accept.val()
            & !self.otsu.still_busy_next.val();
        self.frame_error.next = self.sequencer.aborted.val();
        self.inner_objects.next = self.inner_cover.inner_objects.val();
        self.refusal.next = self.inner_cover.refusal.val();
        self.ready.next = self.can_take.val();
        self.busy.next = self.sequencer.phase.val() != Phase::Vote;
        self.threshold.next = self.otsu.threshold.val();
        self.frame_done.next = self.sequencer.frame_done.val();
        self.max_vote.next = self.lanes.max_vote.val();
        self.overrun.next = self.overrun_flag.q.val();
        self.scan_outer_now.next = self.lanes.scan_outer_now.val();
        self.scan_bin.next = self.lanes.scan_bin.val();
        self.scan_upper.next = self.lanes.scan_upper.val();
        self.scan_slot.next = self.sequencer.slot.val();
    }
}
