//! Otsu's threshold (§5's proposal) in the chip: the frame's Y histogram in a
//! block RAM (256 bins of Y10 >> 2), searched after the frame while the front
//! half does its post-frame work, the result the binarizer's threshold for
//! the next frame. The arithmetic is the model's (`perch_sim::model::otsu`),
//! exact, one multiplier bit per clock:
//!   A(t) = N·t − S (A(0) = −S, then + N per bin), d(t) = d(t−1) + h(t)·A(t)
//!   (= N·s0 − S·w0), den(t) = w0·(N − w0); t beats the best when
//!   den > 0 and d²·den_best > d_best²·den; a tie right after the best (an
//!   empty bin) extends its plateau, whose middle is the split; at the end
//!   the best is used when 4·|d_best| ≥ otsu_min_contrast·den_best.
//! When it is not, the next frame gets the fallback, 4·m − otsu_min_contrast
//! within the Otsu bounds, m the first bin with A(m) ≥ 0 (the mean rounded
//! up), and is marked untrusted (`trusted` low): the frame gives no bar.
//! Two best splits are kept (`BestSplit` twice, their cross products made
//! side by side): the plain one over every candidate bin, and the limited
//! one over the bins whose w0 is within `Params::otsu_object_limit`; the
//! plain one is taken when its object class is within
//! `Params::otsu_plain_limit`, else the limited one (`choice`).
//! Every bin is read once and zeroed behind the read, so the histogram is
//! empty for the next frame. Pixels wait while the pass runs (`busy`): the
//! pass is shorter than the front half's own post-frame work at the default.
//!
//! A pass follows every frame, whole or aborted (to clear the histogram);
//! only a whole frame's result is taken (`commit`). Reset returns the
//! threshold to the static one and voids a running pass's result.
//!
//! Here: the pass's sequence; in `histogram`, the histogram; in `sums`,
//! the pass's sums bin by bin; in `choice`, the best split and the
//! threshold chosen from it.

pub mod choice;
pub mod histogram;
pub mod sums;

use crate::layout::{OTSU_BINS, OTSU_BIN_BITS, OTSU_BIN_SHIFT, OTSU_COUNT_BITS};
use crate::params::{Params, ThresholdMode};
use choice::{BestSplit, ThresholdChoice};
use histogram::Histogram;
use rust_hdl::prelude::*;
use sums::PassSums;

/// Widths of the pass: |A| < 2^27, |d| < 2^46, den < 2^36, d²·den < 2^128.
pub const A_BITS: usize = 28;
pub const D_BITS: usize = 47;
pub const D2_BITS: usize = 92;
pub const DEN_BITS: usize = 36;
pub const CROSS_BITS: usize = 128;

#[derive(Copy, Clone, Debug, PartialEq, LogicState)]
pub enum OtsuState {
    Idle,
    Latch,
    Read,
    /// h(t) registered out of the block RAM; its bin zeroed behind the read.
    Data,
    /// w0 += h(t).
    Sum,
    /// The h·A and w0·(N − w0) products begin.
    Products,
    Accumulate,
    /// |d| into the squaring multiplier.
    StartSquare,
    Square,
    /// The cross products' comparison, registered, is read a clock after they end.
    Cross,
    Next,
    Guard,
    GuardWait,
}

/// The most clocks a pass takes (from `start` to `done`): per bin below the
/// search range a read, the sum and the h·A and w0·(N − w0) products, per
/// candidate bin also d² and the two cross products (compared in two
/// registered steps), per bin above it a
/// read, the sum and a clear; then the contrast guards' products (ten bits
/// of the contrast) and a clock for their verdicts to be registered.
pub fn pass_clocks(p: &Params) -> u64 {
    let lo = (p.binarize.otsu_min >> OTSU_BIN_SHIFT) as u64 - 1;
    let hi = (p.binarize.otsu_max >> OTSU_BIN_SHIFT) as u64 - 1;
    let accumulate = 4 + (OTSU_COUNT_BITS as u64 + 1) + 1;
    let candidate = accumulate + 1 + (D_BITS as u64 + 1) + (DEN_BITS as u64 + 1) + 2;
    let above = OTSU_BINS as u64 - 1 - hi;
    1 + lo * accumulate + (hi - lo + 1) * candidate + above * 4 + 1 + 12 + 1
}

#[derive(LogicBlock)]
pub struct Otsu {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    /// A pixel of the frame (counted into the histogram).
    pub pix_valid: Signal<In, Bit>,
    pub y10: Signal<In, Bits<10>>,
    /// The frame has ended (or was aborted): search and clear the histogram ...
    pub start: Signal<In, Bit>,
    /// ... and, with `start`, take the result (the frame was whole).
    pub commit: Signal<In, Bit>,
    /// The pass is running: no pixels may come.
    pub busy: Signal<Out, Bit>,
    /// `busy` as it will be on the next clock, for a pass already running
    /// (for a registered `ready`). A pass that `start` begins this clock is
    /// left out: `start` comes with the frame's last pixel or as the vote
    /// ends, and either stops the pixels by itself; so `start`'s logic stays
    /// off the path to `ready` (placement, issue 39).
    pub still_busy_next: Signal<Out, Bit>,
    /// One clock at the end of a pass.
    pub done: Signal<Out, Bit>,
    /// The binarizer's threshold (Y10: object when below).
    pub threshold: Signal<Out, Bits<10>>,
    /// The threshold the last frame to end was binarized with (observation).
    pub used: Signal<Out, Bits<10>>,
    /// `threshold` may be trusted (Otsu's split passed, or the configured one).
    pub trusted: Signal<Out, Bit>,
    /// `used` could be trusted.
    pub used_trusted: Signal<Out, Bit>,

    histogram: Histogram,
    sums: PassSums,
    best: BestSplit,
    plain: BestSplit,
    choice: ThresholdChoice,
    state: DFF<OtsuState>,
    state_next: Signal<Local, OtsuState>,
    /// The square is kept this clock (Square, its multiplier done): the
    /// same test made a clock ahead from the next state, so that the cross
    /// multipliers' `start`, which loads a few hundred flip-flops across
    /// the die, leaves a register.
    keep_r: DFF<Bit>,
    t: DFF<Bits<OTSU_BIN_BITS>>,
    commit_flag: DFF<Bit>,
    done_reg: DFF<Bit>,
    /// The bin's w0 is within the object limit (a limited candidate).
    within_limit: DFF<Bit>,

    enabled: Constant<Bit>,
    t_lo: Constant<Bits<OTSU_BIN_BITS>>,
    t_hi: Constant<Bits<OTSU_BIN_BITS>>,
    last_bin: Constant<Bits<OTSU_BIN_BITS>>,
    object_limit: Constant<Bits<OTSU_COUNT_BITS>>,
}

impl Otsu {
    pub fn new(p: &Params) -> Otsu {
        let b = &p.binarize;
        let bin = |v: u32| ((v >> OTSU_BIN_SHIFT) as u64 - 1).to_bits();
        Otsu {
            clock: Default::default(),
            reset: Default::default(),
            pix_valid: Default::default(),
            y10: Default::default(),
            start: Default::default(),
            commit: Default::default(),
            busy: Default::default(),
            still_busy_next: Default::default(),
            done: Default::default(),
            threshold: Default::default(),
            used: Default::default(),
            trusted: Default::default(),
            used_trusted: Default::default(),
            histogram: Histogram::new(p),
            sums: Default::default(),
            best: Default::default(),
            plain: Default::default(),
            choice: ThresholdChoice::new(p),
            state: Default::default(),
            state_next: Default::default(),
            keep_r: Default::default(),
            t: Default::default(),
            commit_flag: Default::default(),
            done_reg: Default::default(),
            within_limit: Default::default(),
            enabled: Constant::new(b.mode == ThresholdMode::Otsu),
            t_lo: Constant::new(bin(b.otsu_min)),
            t_hi: Constant::new(bin(b.otsu_max)),
            last_bin: Constant::new(((OTSU_BINS - 1) as u64).to_bits()),
            object_limit: Constant::new((p.otsu_object_limit() as u64).to_bits()),
        }
    }
}

impl Logic for Otsu {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            state,
            keep_r,
            t,
            commit_flag,
            done_reg,
            within_limit
        );
        self.histogram.clock.next = self.clock.val();
        self.sums.clock.next = self.clock.val();
        self.best.clock.next = self.clock.val();
        self.plain.clock.next = self.clock.val();
        self.choice.clock.next = self.clock.val();

        // The histogram: pixels between passes; in a pass, bin t read and taken.
        // Each child input is assigned once: a glitch into a child whose
        // outputs come back here would run an event simulator forever.
        self.histogram.count_pixel.next =
            (self.state.q.val() == OtsuState::Idle) & self.pix_valid.val();
        self.histogram.y10.next = self.y10.val();
        self.histogram.restart.next = self.state.q.val() == OtsuState::Latch;
        self.histogram.read.next = self.state.q.val() == OtsuState::Read;
        self.histogram.take.next = self.state.q.val() == OtsuState::Data;
        self.histogram.t.next = self.t.q.val();

        // The sums, bin by bin.
        self.sums.start_pass.next = self.state.q.val() == OtsuState::Latch;
        self.sums.count.next = self.histogram.count.val();
        self.sums.total.next = self.histogram.total.val();
        self.sums.h.next = self.histogram.h.val();
        self.sums.t.next = self.t.q.val();
        self.sums.add_bin.next = self.state.q.val() == OtsuState::Sum;
        self.sums.products.next = self.state.q.val() == OtsuState::Products;
        self.sums.accumulate.next =
            (self.state.q.val() == OtsuState::Accumulate) & !self.sums.products_busy.val();
        self.sums.square.next = self.state.q.val() == OtsuState::StartSquare;
        self.sums.keep_square.next = self.keep_r.q.val();
        self.sums.next_bin.next = self.state.q.val() == OtsuState::Next;

        // The best splits (limited and plain), and the threshold chosen.
        self.best.clear.next = self.state.q.val() == OtsuState::Latch;
        self.best.start.next = self.sums.keep_square.val();
        self.best.decide.next =
            (self.state.q.val() == OtsuState::Cross) & self.within_limit.q.val();
        self.best.t.next = self.t.q.val();
        self.best.square.next = self.sums.square_now.val();
        self.best.d_abs.next = self.sums.d_abs.val();
        self.best.d2.next = self.sums.d2.val();
        self.best.den.next = self.sums.den.val();
        self.best.w0.next = self.sums.w0_now.val();
        self.plain.clear.next = self.state.q.val() == OtsuState::Latch;
        self.plain.start.next = self.sums.keep_square.val();
        self.plain.decide.next = self.state.q.val() == OtsuState::Cross;
        self.plain.t.next = self.t.q.val();
        self.plain.square.next = self.sums.square_now.val();
        self.plain.d_abs.next = self.sums.d_abs.val();
        self.plain.d2.next = self.sums.d2.val();
        self.plain.den.next = self.sums.den.val();
        self.plain.w0.next = self.sums.w0_now.val();
        self.choice.reset.next = self.reset.val();
        self.choice.latch_used.next = (self.state.q.val() == OtsuState::Idle) & self.start.val();
        self.choice.guard_start.next =
            (self.state.q.val() == OtsuState::Next) & (self.t.q.val() == self.last_bin.val());
        self.choice.take.next = (self.state.q.val() == OtsuState::GuardWait)
            & !self.choice.guard_busy.val()
            & self.commit_flag.q.val();
        self.choice.found.next = self.best.found.val();
        self.choice.best_t.next = self.best.best_t.val();
        self.choice.best_last.next = self.best.best_last.val();
        self.choice.best_d_abs.next = self.best.best_d_abs.val();
        self.choice.best_den.next = self.best.best_den.val();
        self.choice.plain_found.next = self.plain.found.val();
        self.choice.plain_t.next = self.plain.best_t.val();
        self.choice.plain_last.next = self.plain.best_last.val();
        self.choice.plain_d_abs.next = self.plain.best_d_abs.val();
        self.choice.plain_den.next = self.plain.best_den.val();
        self.choice.plain_w0.next = self.plain.best_w0.val();
        self.choice.mean_t.next = self.sums.mean_t.val();

        self.done_reg.d.next = false;
        self.state_next.next = self.state.q.val();
        match self.state.q.val() {
            OtsuState::Idle => {
                if self.start.val() & self.enabled.val() {
                    self.state_next.next = OtsuState::Latch;
                    self.commit_flag.d.next = self.commit.val();
                }
            }
            OtsuState::Latch => {
                // The last pixel's count is written this clock; reading starts next.
                self.t.d.next = 0.into();
                self.state_next.next = OtsuState::Read;
            }
            OtsuState::Read => {
                self.state_next.next = OtsuState::Data;
            }
            OtsuState::Data => {
                self.state_next.next = OtsuState::Sum;
            }
            OtsuState::Sum => {
                self.state_next.next = OtsuState::Next;
                if self.t.q.val() <= self.t_hi.val() {
                    self.state_next.next = OtsuState::Products;
                }
            }
            OtsuState::Products => {
                self.state_next.next = OtsuState::Accumulate;
            }
            OtsuState::Accumulate => {
                if self.sums.accumulate.val() {
                    self.state_next.next = OtsuState::Next;
                    self.within_limit.d.next = self.sums.w0_now.val() <= self.object_limit.val();
                    if self.t.q.val() >= self.t_lo.val() {
                        self.state_next.next = OtsuState::StartSquare;
                    }
                }
            }
            OtsuState::StartSquare => {
                self.state_next.next = OtsuState::Square;
            }
            OtsuState::Square => {
                if self.keep_r.q.val() {
                    self.state_next.next = OtsuState::Cross;
                }
            }
            OtsuState::Cross => {
                if self.best.ready.val() & self.plain.ready.val() {
                    self.state_next.next = OtsuState::Next;
                }
            }
            OtsuState::Next => {
                self.t.d.next = self.t.q.val() + 1;
                self.state_next.next = OtsuState::Read;
                if self.t.q.val() == self.last_bin.val() {
                    self.state_next.next = OtsuState::Guard;
                }
            }
            OtsuState::Guard => {
                self.state_next.next = OtsuState::GuardWait;
            }
            OtsuState::GuardWait => {
                if !self.choice.guard_busy.val() {
                    self.done_reg.d.next = true;
                    self.state_next.next = OtsuState::Idle;
                }
            }
            _ => {
                self.state_next.next = OtsuState::Idle;
            }
        }
        if self.reset.val() {
            self.commit_flag.d.next = false;
        }
        // Static mode: the pass never starts, and synthesis sees it (a
        // constant state and an unread histogram are removed).
        if !self.enabled.val() {
            self.state_next.next = OtsuState::Idle;
        }
        // Through a local: a DFF's input read back here is a delta late in
        // rust-hdl's simulation.
        self.state.d.next = self.state_next.val();
        self.keep_r.d.next =
            (self.state_next.val() == OtsuState::Square) & !self.sums.square_busy_next.val();
        self.busy.next = self.state.q.val() != OtsuState::Idle;
        self.still_busy_next.next =
            (self.state.q.val() != OtsuState::Idle) & (self.state_next.val() != OtsuState::Idle);
        self.done.next = self.done_reg.q.val();
        self.threshold.next = self.choice.threshold.val();
        self.used.next = self.choice.used.val();
        self.trusted.next = self.choice.trusted.val();
        self.used_trusted.next = self.choice.used_trusted.val();
    }
}
