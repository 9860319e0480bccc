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
//! Every bin is read once and zeroed behind the read, so the histogram is
//! empty for the next frame. Pixels wait while the pass runs (`busy`): the
//! pass is shorter than the front half's own post-frame work at the default.
//!
//! A pass follows every frame, whole or aborted (to clear the histogram);
//! only a whole frame's result is taken (`commit`). Reset returns the
//! threshold to the static one and voids a running pass's result.
//!
//! Here: the histogram and the pass's sums; in `choice`, the best split
//! and the threshold chosen from it.

pub mod choice;

use crate::arith::{sign_bit, zero, WideMultiplier};
use crate::layout::{OTSU_BINS, OTSU_BIN_BITS, OTSU_BIN_SHIFT, OTSU_COUNT_BITS};
use crate::params::{Params, ThresholdMode};
use choice::{BestSplit, ThresholdChoice};
use rust_hdl::prelude::*;

/// Widths of the pass: |A| < 2^27, |d| < 2^46, den < 2^36, d²·den < 2^128.
const A_BITS: usize = 28;
pub const D_BITS: usize = 47;
pub const D2_BITS: usize = 92;
pub const DEN_BITS: usize = 36;
pub const CROSS_BITS: usize = 128;
const SUM_BITS: usize = 27;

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
/// candidate bin also d² and the two cross products, per bin above it a
/// read, the sum and a clear.
pub fn pass_clocks(p: &Params) -> u64 {
    let lo = (p.binarize.otsu_min >> OTSU_BIN_SHIFT) as u64 - 1;
    let hi = (p.binarize.otsu_max >> OTSU_BIN_SHIFT) as u64 - 1;
    let accumulate = 4 + (OTSU_COUNT_BITS as u64 + 1) + 1;
    let candidate = accumulate + 1 + (D_BITS as u64 + 1) + (DEN_BITS as u64 + 1) + 1;
    let above = OTSU_BINS as u64 - 1 - hi;
    1 + lo * accumulate + (hi - lo + 1) * candidate + above * 4 + 1 + 11 + 1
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
    /// `busy` as it will be on the next clock (for a registered `ready`).
    pub busy_next: Signal<Out, Bit>,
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

    hist: RAM<Bits<OTSU_COUNT_BITS>, OTSU_BIN_BITS>,
    mul_ha: WideMultiplier<A_BITS, OTSU_COUNT_BITS, D_BITS>,
    mul_den: WideMultiplier<OTSU_COUNT_BITS, OTSU_COUNT_BITS, 38>,
    mul_sq: WideMultiplier<D_BITS, D_BITS, 94>,
    best: BestSplit,
    choice: ThresholdChoice,

    state: DFF<OtsuState>,
    inc_pending: DFF<Bit>,
    inc_bin: DFF<Bits<OTSU_BIN_BITS>>,
    n_count: DFF<Bits<OTSU_COUNT_BITS>>,
    s_total: DFF<Bits<SUM_BITS>>,
    n: DFF<Bits<OTSU_COUNT_BITS>>,
    a: DFF<Bits<A_BITS>>,
    d: DFF<Bits<D_BITS>>,
    w0: DFF<Bits<OTSU_COUNT_BITS>>,
    den: DFF<Bits<DEN_BITS>>,
    d_abs: DFF<Bits<D_BITS>>,
    d2: DFF<Bits<D2_BITS>>,
    t: DFF<Bits<OTSU_BIN_BITS>>,
    commit_flag: DFF<Bit>,
    done_reg: DFF<Bit>,
    /// The first bin with A(t) ≥ 0, and whether it has been passed.
    mean_t: DFF<Bits<OTSU_BIN_BITS>>,
    mean_seen: DFF<Bit>,
    /// h(t), registered: the block RAM's output has no time to spare.
    h_r: DFF<Bits<OTSU_COUNT_BITS>>,

    bin: Signal<Local, Bits<OTSU_BIN_BITS>>,
    h: Signal<Local, Bits<OTSU_COUNT_BITS>>,
    a_abs: Signal<Local, Bits<A_BITS>>,
    d_new: Signal<Local, Bits<D_BITS>>,
    d_now_abs: Signal<Local, Bits<D_BITS>>,

    enabled: Constant<Bit>,
    t_lo: Constant<Bits<OTSU_BIN_BITS>>,
    t_hi: Constant<Bits<OTSU_BIN_BITS>>,
    last_bin: Constant<Bits<OTSU_BIN_BITS>>,
    sign_a: Constant<Bits<A_BITS>>,
    sign_d: Constant<Bits<D_BITS>>,
    zero_a: Constant<Bits<A_BITS>>,
    zero_d: Constant<Bits<D_BITS>>,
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
            busy_next: Default::default(),
            done: Default::default(),
            threshold: Default::default(),
            used: Default::default(),
            trusted: Default::default(),
            used_trusted: Default::default(),
            best: Default::default(),
            choice: ThresholdChoice::new(p),
            hist: RAM::from((0..OTSU_BINS).map(|_| Bits::<OTSU_COUNT_BITS>::from(0u64))),
            mul_ha: Default::default(),
            mul_den: Default::default(),
            mul_sq: Default::default(),
            state: Default::default(),
            inc_pending: Default::default(),
            inc_bin: Default::default(),
            n_count: Default::default(),
            s_total: Default::default(),
            n: Default::default(),
            a: Default::default(),
            d: Default::default(),
            w0: Default::default(),
            den: Default::default(),
            d_abs: Default::default(),
            d2: Default::default(),
            t: Default::default(),
            commit_flag: Default::default(),
            done_reg: Default::default(),
            mean_t: Default::default(),
            mean_seen: Default::default(),
            h_r: Default::default(),
            bin: Default::default(),
            h: Default::default(),
            a_abs: Default::default(),
            d_new: Default::default(),
            d_now_abs: Default::default(),
            enabled: Constant::new(b.mode == ThresholdMode::Otsu),
            t_lo: Constant::new(bin(b.otsu_min)),
            t_hi: Constant::new(bin(b.otsu_max)),
            last_bin: Constant::new(((OTSU_BINS - 1) as u64).to_bits()),
            sign_a: sign_bit(),
            sign_d: sign_bit(),
            zero_a: zero(),
            zero_d: zero(),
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
            inc_pending,
            inc_bin,
            n_count,
            s_total,
            n,
            a,
            d,
            w0,
            den,
            d_abs,
            d2,
            t,
            commit_flag,
            done_reg,
            mean_t,
            mean_seen,
            h_r
        );
        self.hist.read_clock.next = self.clock.val();
        self.hist.write_clock.next = self.clock.val();
        self.mul_ha.clock.next = self.clock.val();
        self.mul_den.clock.next = self.clock.val();
        self.mul_sq.clock.next = self.clock.val();
        self.best.clock.next = self.clock.val();
        self.choice.clock.next = self.clock.val();

        self.bin.next = bit_cast::<OTSU_BIN_BITS, 10>(self.y10.val() >> 2);
        self.h.next = 0.into();
        if self.enabled.val() {
            self.h.next = self.hist.read_data.val();
        }
        if self.state.q.val() == OtsuState::Data {
            self.h_r.d.next = self.h.val();
        }
        self.a_abs.next = self.a.q.val();
        if (self.a.q.val() & self.sign_a.val()).any() {
            self.a_abs.next = self.zero_a.val() - self.a.q.val();
        }
        self.d_new.next = self.d.q.val() + self.mul_ha.product.val();
        if (self.a.q.val() & self.sign_a.val()).any() {
            self.d_new.next = self.d.q.val() - self.mul_ha.product.val();
        }
        self.d_now_abs.next = self.d.q.val();
        if (self.d.q.val() & self.sign_d.val()).any() {
            self.d_now_abs.next = self.zero_d.val() - self.d.q.val();
        }

        // The best split, and the threshold chosen from it.
        self.best.clear.next = self.state.q.val() == OtsuState::Latch;
        // Each child input assigned once: a glitch into a child whose
        // outputs come back here would run an event simulator forever.
        self.best.start.next = (self.state.q.val() == OtsuState::Square) & !self.mul_sq.busy.val();
        self.best.decide.next = self.state.q.val() == OtsuState::Cross;
        self.best.t.next = self.t.q.val();
        self.best.square.next = bit_cast::<D2_BITS, 94>(self.mul_sq.product.val());
        self.best.d_abs.next = self.d_abs.q.val();
        self.best.d2.next = self.d2.q.val();
        self.best.den.next = self.den.q.val();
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
        self.choice.mean_t.next = self.mean_t.q.val();

        // Defaults: the histogram counts pixels (read now, +1 written next clock).
        self.hist.read_address.next = self.bin.val();
        // (Never written in static mode, so synthesis removes the histogram.)
        self.hist.write_enable.next = self.inc_pending.q.val() & self.enabled.val();
        self.hist.write_address.next = self.inc_bin.q.val();
        self.hist.write_data.next = self.h.val() + 1;
        self.inc_pending.d.next = false;
        self.done_reg.d.next = false;
        self.mul_ha.start.next = false;
        self.mul_den.start.next = false;
        self.mul_sq.start.next = false;
        self.mul_ha.a.next = self.a_abs.val();
        self.mul_ha.b.next = self.h_r.q.val();
        self.mul_den.a.next = self.w0.q.val();
        self.mul_den.b.next = self.n.q.val() - self.w0.q.val();
        self.mul_sq.a.next = self.d_now_abs.val();
        self.mul_sq.b.next = self.d_now_abs.val();

        match self.state.q.val() {
            OtsuState::Idle => {
                if self.pix_valid.val() & self.enabled.val() {
                    self.inc_pending.d.next = true;
                    self.inc_bin.d.next = self.bin.val();
                    self.n_count.d.next = self.n_count.q.val() + 1;
                    self.s_total.d.next =
                        self.s_total.q.val() + bit_cast::<SUM_BITS, OTSU_BIN_BITS>(self.bin.val());
                }
                if self.start.val() & self.enabled.val() {
                    self.state.d.next = OtsuState::Latch;
                    self.commit_flag.d.next = self.commit.val();
                }
            }
            OtsuState::Latch => {
                // The last pixel's count is written this clock; reading starts next.
                self.n.d.next = self.n_count.q.val();
                self.a.d.next =
                    self.zero_a.val() - bit_cast::<A_BITS, SUM_BITS>(self.s_total.q.val());
                self.n_count.d.next = 0.into();
                self.s_total.d.next = 0.into();
                self.d.d.next = 0.into();
                self.w0.d.next = 0.into();
                self.t.d.next = 0.into();
                self.mean_t.d.next = 0.into();
                self.mean_seen.d.next = false;
                self.state.d.next = OtsuState::Read;
            }
            OtsuState::Read => {
                self.hist.read_address.next = self.t.q.val();
                self.state.d.next = OtsuState::Data;
            }
            OtsuState::Data => {
                // h(t) is here: zero its bin behind the read.
                self.hist.write_enable.next = self.enabled.val();
                self.hist.write_address.next = self.t.q.val();
                self.hist.write_data.next = 0.into();
                self.state.d.next = OtsuState::Sum;
            }
            OtsuState::Sum => {
                self.w0.d.next = self.w0.q.val() + self.h_r.q.val();
                // A(t) = N·t − S: the first t where it is not negative.
                if !self.mean_seen.q.val() & !(self.a.q.val() & self.sign_a.val()).any() {
                    self.mean_t.d.next = self.t.q.val();
                    self.mean_seen.d.next = true;
                }
                self.state.d.next = OtsuState::Next;
                if self.t.q.val() <= self.t_hi.val() {
                    self.state.d.next = OtsuState::Products;
                }
            }
            OtsuState::Products => {
                self.mul_ha.start.next = true;
                self.mul_den.start.next = true;
                self.state.d.next = OtsuState::Accumulate;
            }
            OtsuState::Accumulate => {
                if !self.mul_ha.busy.val() & !self.mul_den.busy.val() {
                    self.d.d.next = self.d_new.val();
                    self.den.d.next = bit_cast::<DEN_BITS, 38>(self.mul_den.product.val());
                    self.state.d.next = OtsuState::Next;
                    if self.t.q.val() >= self.t_lo.val() {
                        self.state.d.next = OtsuState::StartSquare;
                    }
                }
            }
            OtsuState::StartSquare => {
                self.d_abs.d.next = self.d_now_abs.val();
                self.mul_sq.start.next = true;
                self.state.d.next = OtsuState::Square;
            }
            OtsuState::Square => {
                if !self.mul_sq.busy.val() {
                    self.d2.d.next = bit_cast::<D2_BITS, 94>(self.mul_sq.product.val());
                    self.state.d.next = OtsuState::Cross;
                }
            }
            OtsuState::Cross => {
                if self.best.ready.val() {
                    self.state.d.next = OtsuState::Next;
                }
            }
            OtsuState::Next => {
                self.a.d.next =
                    self.a.q.val() + bit_cast::<A_BITS, OTSU_COUNT_BITS>(self.n.q.val());
                self.t.d.next = self.t.q.val() + 1;
                self.state.d.next = OtsuState::Read;
                if self.t.q.val() == self.last_bin.val() {
                    self.state.d.next = OtsuState::Guard;
                }
            }
            OtsuState::Guard => {
                self.state.d.next = OtsuState::GuardWait;
            }
            OtsuState::GuardWait => {
                if !self.choice.guard_busy.val() {
                    self.done_reg.d.next = true;
                    self.state.d.next = OtsuState::Idle;
                }
            }
            _ => {
                self.state.d.next = OtsuState::Idle;
            }
        }
        if self.reset.val() {
            self.commit_flag.d.next = false;
        }
        // Static mode: the pass never starts, and synthesis sees it (a
        // constant state and an unread histogram are removed).
        if !self.enabled.val() {
            self.state.d.next = OtsuState::Idle;
        }
        self.busy.next = self.state.q.val() != OtsuState::Idle;
        self.busy_next.next = self.state.d.val() != OtsuState::Idle;
        self.done.next = self.done_reg.q.val();
        self.threshold.next = self.choice.threshold.val();
        self.used.next = self.choice.used.val();
        self.trusted.next = self.choice.trusted.val();
        self.used_trusted.next = self.choice.used_trusted.val();
    }
}
