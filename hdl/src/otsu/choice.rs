//! The end of Otsu's search (`perch_sim::model::otsu::{BestSplit,
//! fallback_of_mean}`): the best split so far, and the threshold the next
//! frame is binarized with.

use super::{CROSS_BITS, D2_BITS, DEN_BITS, D_BITS};
use crate::arith::WideMultiplier;
use crate::layout::{OTSU_BIN_BITS, OTSU_COUNT_BITS};
use crate::params::Params;
use rust_hdl::prelude::*;

// The comparison's halves below are 64 bits each.
const _: () = assert!(CROSS_BITS == 128);

/// The best split (`BestSplit::offer`): with `start`, the cross products
/// d²·den_best and d_best²·den of bin `t`'s split begin (`square`: its d²
/// as the squaring multiplier holds it); with `decide` once `ready`, the
/// split beats the best (den > 0, d²·den_best > d_best²·den) or, tying
/// right after it, extends its plateau `best_t..=best_last`; `best_w0` is
/// its object class (the split's `w0` when it beat). `clear` forgets it (a
/// new pass).
#[derive(LogicBlock, Default)]
pub struct BestSplit {
    pub clock: Signal<In, Clock>,
    pub clear: Signal<In, Bit>,
    pub start: Signal<In, Bit>,
    pub decide: Signal<In, Bit>,
    pub t: Signal<In, Bits<OTSU_BIN_BITS>>,
    pub square: Signal<In, Bits<D2_BITS>>,
    pub d_abs: Signal<In, Bits<D_BITS>>,
    pub d2: Signal<In, Bits<D2_BITS>>,
    pub den: Signal<In, Bits<DEN_BITS>>,
    pub w0: Signal<In, Bits<OTSU_COUNT_BITS>>,
    /// The cross products are made and compared.
    pub ready: Signal<Out, Bit>,
    pub found: Signal<Out, Bit>,
    pub best_t: Signal<Out, Bits<OTSU_BIN_BITS>>,
    pub best_last: Signal<Out, Bits<OTSU_BIN_BITS>>,
    pub best_d_abs: Signal<Out, Bits<D_BITS>>,
    pub best_den: Signal<Out, Bits<DEN_BITS>>,
    pub best_w0: Signal<Out, Bits<OTSU_COUNT_BITS>>,
    mul_l: WideMultiplier<D2_BITS, DEN_BITS, CROSS_BITS>,
    mul_r: WideMultiplier<D2_BITS, DEN_BITS, CROSS_BITS>,
    /// The cross products' comparison in two steps, each registered: their
    /// halves (a 64-bit carry chain each, not one of 128), then the whole.
    hi_gt: DFF<Bit>,
    hi_eq: DFF<Bit>,
    lo_gt: DFF<Bit>,
    lo_eq: DFF<Bit>,
    cross_gt: DFF<Bit>,
    cross_eq: DFF<Bit>,
    /// Both multipliers idle, one and two clocks ago: the comparison's two
    /// steps have taken the finished products.
    cross_idle: DFF<Bit>,
    cross_idle2: DFF<Bit>,
    /// den > 0, registered every clock (den is held while the products are
    /// made): the decision's enable, of some 150 flip-flops, leaves a
    /// register rather than a 38-input OR.
    den_any: DFF<Bit>,
    /// The products' halves.
    l_hi: Signal<Local, Bits<64>>,
    r_hi: Signal<Local, Bits<64>>,
    l_lo: Signal<Local, Bits<64>>,
    r_lo: Signal<Local, Bits<64>>,
    found_r: DFF<Bit>,
    best_t_r: DFF<Bits<OTSU_BIN_BITS>>,
    best_last_r: DFF<Bits<OTSU_BIN_BITS>>,
    best_d_abs_r: DFF<Bits<D_BITS>>,
    best_d2: DFF<Bits<D2_BITS>>,
    best_den_r: DFF<Bits<DEN_BITS>>,
    best_w0_r: DFF<Bits<OTSU_COUNT_BITS>>,
}

impl Logic for BestSplit {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            hi_gt,
            hi_eq,
            lo_gt,
            lo_eq,
            cross_gt,
            cross_eq,
            cross_idle,
            cross_idle2,
            den_any,
            found_r,
            best_t_r,
            best_last_r,
            best_d_abs_r,
            best_d2,
            best_den_r,
            best_w0_r
        );
        self.mul_l.clock.next = self.clock.val();
        self.mul_r.clock.next = self.clock.val();
        self.mul_l.start.next = self.start.val();
        self.mul_r.start.next = self.start.val();
        self.mul_l.a.next = self.square.val();
        self.mul_l.b.next = self.best_den_r.q.val();
        self.mul_r.a.next = self.best_d2.q.val();
        self.mul_r.b.next = self.den.val();
        self.l_hi.next = bit_cast::<64, CROSS_BITS>(self.mul_l.product.val() >> 64);
        self.r_hi.next = bit_cast::<64, CROSS_BITS>(self.mul_r.product.val() >> 64);
        self.l_lo.next = bit_cast::<64, CROSS_BITS>(self.mul_l.product.val());
        self.r_lo.next = bit_cast::<64, CROSS_BITS>(self.mul_r.product.val());
        self.hi_gt.d.next = self.l_hi.val() > self.r_hi.val();
        self.hi_eq.d.next = self.l_hi.val() == self.r_hi.val();
        self.lo_gt.d.next = self.l_lo.val() > self.r_lo.val();
        self.lo_eq.d.next = self.l_lo.val() == self.r_lo.val();
        self.cross_gt.d.next = self.hi_gt.q.val() | (self.hi_eq.q.val() & self.lo_gt.q.val());
        self.cross_eq.d.next = self.hi_eq.q.val() & self.lo_eq.q.val();
        self.cross_idle.d.next = !self.mul_l.busy.val() & !self.mul_r.busy.val();
        self.cross_idle2.d.next = self.cross_idle.q.val();
        self.den_any.d.next = self.den.val().any();
        self.ready.next = !self.mul_l.busy.val()
            & !self.mul_r.busy.val()
            & self.cross_idle.q.val()
            & self.cross_idle2.q.val();
        if self.decide.val() & self.ready.val() {
            if self.den_any.q.val() & self.cross_gt.q.val() {
                self.found_r.d.next = true;
                self.best_t_r.d.next = self.t.val();
                self.best_last_r.d.next = self.t.val();
                self.best_d_abs_r.d.next = self.d_abs.val();
                self.best_d2.d.next = self.d2.val();
                self.best_den_r.d.next = self.den.val();
                self.best_w0_r.d.next = self.w0.val();
            } else if self.den_any.q.val()
                & self.found_r.q.val()
                & self.cross_eq.q.val()
                & (self.t.val() == self.best_last_r.q.val() + 1)
            {
                self.best_last_r.d.next = self.t.val();
            }
        }
        if self.clear.val() {
            self.found_r.d.next = false;
            self.best_t_r.d.next = 0.into();
            self.best_last_r.d.next = 0.into();
            self.best_d_abs_r.d.next = 0.into();
            self.best_d2.d.next = 0.into();
            self.best_den_r.d.next = 1.into();
            self.best_w0_r.d.next = 0.into();
        }
        self.found.next = self.found_r.q.val();
        self.best_t.next = self.best_t_r.q.val();
        self.best_last.next = self.best_last_r.q.val();
        self.best_d_abs.next = self.best_d_abs_r.q.val();
        self.best_den.next = self.best_den_r.q.val();
        self.best_w0.next = self.best_w0_r.q.val();
    }
}

/// The threshold in force: the configured one (static mode, after reset),
/// Otsu's split, or the fallback. With `guard_start` the contrast guards'
/// products otsu_min_contrast·den of both best splits begin; with `take`
/// (a whole frame's pass, `guard_busy` low: the guards made and their
/// verdicts registered a clock after) the next frame's threshold is
/// chosen (`otsu_threshold`): the plain best plateau's middle when found,
/// 4·|d| ≥ its product (`BestSplit::threshold`) and its object class
/// within `Params::otsu_plain_limit`; else the limited best's, found and
/// passing its guard; else the fallback below the mean bin `mean_t`
/// (`fallback_of_mean`, untrusted). `latch_used` keeps the
/// threshold a frame was binarized with as it ends.
#[derive(LogicBlock)]
pub struct ThresholdChoice {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    pub latch_used: Signal<In, Bit>,
    pub guard_start: Signal<In, Bit>,
    pub take: Signal<In, Bit>,
    pub found: Signal<In, Bit>,
    pub best_t: Signal<In, Bits<OTSU_BIN_BITS>>,
    pub best_last: Signal<In, Bits<OTSU_BIN_BITS>>,
    pub best_d_abs: Signal<In, Bits<D_BITS>>,
    pub best_den: Signal<In, Bits<DEN_BITS>>,
    /// The plain split (no object limit), and its object class.
    pub plain_found: Signal<In, Bit>,
    pub plain_t: Signal<In, Bits<OTSU_BIN_BITS>>,
    pub plain_last: Signal<In, Bits<OTSU_BIN_BITS>>,
    pub plain_d_abs: Signal<In, Bits<D_BITS>>,
    pub plain_den: Signal<In, Bits<DEN_BITS>>,
    pub plain_w0: Signal<In, Bits<OTSU_COUNT_BITS>>,
    pub mean_t: Signal<In, Bits<OTSU_BIN_BITS>>,
    pub guard_busy: Signal<Out, Bit>,
    pub threshold: Signal<Out, Bits<10>>,
    pub trusted: Signal<Out, Bit>,
    pub used: Signal<Out, Bits<10>>,
    pub used_trusted: Signal<Out, Bit>,
    mul_guard: WideMultiplier<DEN_BITS, 10, 46>,
    mul_plain_guard: WideMultiplier<DEN_BITS, 10, 46>,
    use_otsu: DFF<Bit>,
    otsu_value: DFF<Bits<10>>,
    /// The fallback is in force (the last committed split failed).
    use_fallback: DFF<Bit>,
    fallback_value: DFF<Bits<10>>,
    used_reg: DFF<Bits<10>>,
    used_trusted_reg: DFF<Bit>,
    /// The threshold in force, registered from the next clock's choice
    /// (the same value on every clock as the choice's registers give): the
    /// binarizer's comparison, across the die, starts at a register.
    current_r: DFFWithInit<Bits<10>>,
    current: Signal<Local, Bits<10>>,
    /// Each guard's verdict, registered every clock: `take` reads a
    /// register, not the 49-bit comparison behind the product (`guard_busy`
    /// is held a clock after the products end, so the verdict is theirs).
    passes_r: DFF<Bit>,
    plain_passes_r: DFF<Bit>,
    /// The products were still being made on the last clock.
    settling: DFF<Bit>,
    /// Each split's threshold (its plateau's middle), registered every
    /// clock: the splits are fixed long before `take`.
    split_value_r: DFF<Bits<10>>,
    plain_split_value_r: DFF<Bits<10>>,
    either_passes: Signal<Local, Bit>,
    /// The next clock's choice registers, and the threshold they give.
    use_otsu_n: Signal<Local, Bit>,
    use_fallback_n: Signal<Local, Bit>,
    otsu_value_n: Signal<Local, Bits<10>>,
    fallback_value_n: Signal<Local, Bits<10>>,
    current_next: Signal<Local, Bits<10>>,
    scaled_d: Signal<Local, Bits<49>>,
    guard_rhs: Signal<Local, Bits<49>>,
    passes: Signal<Local, Bit>,
    plateau_sum: Signal<Local, Bits<9>>,
    plain_scaled_d: Signal<Local, Bits<49>>,
    plain_guard_rhs: Signal<Local, Bits<49>>,
    plain_passes: Signal<Local, Bit>,
    plain_plateau_sum: Signal<Local, Bits<9>>,
    /// 4·mean_t − otsu_min_contrast, two's complement.
    below_mean: Signal<Local, Bits<12>>,
    fallback_now: Signal<Local, Bits<10>>,
    static_threshold: Constant<Bits<10>>,
    contrast: Constant<Bits<10>>,
    contrast12: Constant<Bits<12>>,
    otsu_min12: Constant<Bits<12>>,
    otsu_max12: Constant<Bits<12>>,
    otsu_min: Constant<Bits<10>>,
    otsu_max: Constant<Bits<10>>,
    plain_limit: Constant<Bits<OTSU_COUNT_BITS>>,
}

impl ThresholdChoice {
    pub fn new(p: &Params) -> ThresholdChoice {
        let b = &p.binarize;
        ThresholdChoice {
            clock: Default::default(),
            reset: Default::default(),
            latch_used: Default::default(),
            guard_start: Default::default(),
            take: Default::default(),
            found: Default::default(),
            best_t: Default::default(),
            best_last: Default::default(),
            best_d_abs: Default::default(),
            best_den: Default::default(),
            plain_found: Default::default(),
            plain_t: Default::default(),
            plain_last: Default::default(),
            plain_d_abs: Default::default(),
            plain_den: Default::default(),
            plain_w0: Default::default(),
            mean_t: Default::default(),
            guard_busy: Default::default(),
            threshold: Default::default(),
            trusted: Default::default(),
            used: Default::default(),
            used_trusted: Default::default(),
            mul_guard: Default::default(),
            mul_plain_guard: Default::default(),
            use_otsu: Default::default(),
            otsu_value: Default::default(),
            use_fallback: Default::default(),
            fallback_value: Default::default(),
            used_reg: Default::default(),
            used_trusted_reg: Default::default(),
            current_r: DFFWithInit::new((b.y_threshold as u64).to_bits()),
            current: Default::default(),
            passes_r: Default::default(),
            plain_passes_r: Default::default(),
            settling: Default::default(),
            split_value_r: Default::default(),
            plain_split_value_r: Default::default(),
            either_passes: Default::default(),
            use_otsu_n: Default::default(),
            use_fallback_n: Default::default(),
            otsu_value_n: Default::default(),
            fallback_value_n: Default::default(),
            current_next: Default::default(),
            scaled_d: Default::default(),
            guard_rhs: Default::default(),
            passes: Default::default(),
            plateau_sum: Default::default(),
            plain_scaled_d: Default::default(),
            plain_guard_rhs: Default::default(),
            plain_passes: Default::default(),
            plain_plateau_sum: Default::default(),
            below_mean: Default::default(),
            fallback_now: Default::default(),
            static_threshold: Constant::new((b.y_threshold as u64).to_bits()),
            contrast: Constant::new((b.otsu_min_contrast as u64).to_bits()),
            contrast12: Constant::new((b.otsu_min_contrast as u64).to_bits()),
            otsu_min12: Constant::new((b.otsu_min as u64).to_bits()),
            otsu_max12: Constant::new((b.otsu_max as u64).to_bits()),
            otsu_min: Constant::new((b.otsu_min as u64).to_bits()),
            otsu_max: Constant::new((b.otsu_max as u64).to_bits()),
            plain_limit: Constant::new((p.otsu_plain_limit() as u64).to_bits()),
        }
    }
}

impl Logic for ThresholdChoice {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            use_otsu,
            otsu_value,
            use_fallback,
            fallback_value,
            used_reg,
            used_trusted_reg,
            current_r,
            passes_r,
            plain_passes_r,
            settling,
            split_value_r,
            plain_split_value_r
        );
        self.mul_guard.clock.next = self.clock.val();
        self.mul_guard.start.next = self.guard_start.val();
        self.mul_guard.a.next = self.best_den.val();
        self.mul_guard.b.next = self.contrast.val();
        self.mul_plain_guard.clock.next = self.clock.val();
        self.mul_plain_guard.start.next = self.guard_start.val();
        self.mul_plain_guard.a.next = self.plain_den.val();
        self.mul_plain_guard.b.next = self.contrast.val();
        self.current.next = self.current_r.q.val();
        self.scaled_d.next = bit_cast::<49, D_BITS>(self.best_d_abs.val()) << 2;
        self.guard_rhs.next = bit_cast::<49, 46>(self.mul_guard.product.val());
        self.passes.next = self.found.val() & (self.scaled_d.val() >= self.guard_rhs.val());
        self.plateau_sum.next = bit_cast::<9, OTSU_BIN_BITS>(self.best_t.val())
            + bit_cast::<9, OTSU_BIN_BITS>(self.best_last.val());
        self.plain_scaled_d.next = bit_cast::<49, D_BITS>(self.plain_d_abs.val()) << 2;
        self.plain_guard_rhs.next = bit_cast::<49, 46>(self.mul_plain_guard.product.val());
        self.plain_passes.next = self.plain_found.val()
            & (self.plain_scaled_d.val() >= self.plain_guard_rhs.val())
            & (self.plain_w0.val() <= self.plain_limit.val());
        self.passes_r.d.next = self.passes.val();
        self.plain_passes_r.d.next = self.plain_passes.val();
        self.either_passes.next = self.passes_r.q.val() | self.plain_passes_r.q.val();
        self.plain_plateau_sum.next = bit_cast::<9, OTSU_BIN_BITS>(self.plain_t.val())
            + bit_cast::<9, OTSU_BIN_BITS>(self.plain_last.val());
        self.split_value_r.d.next = (bit_cast::<10, 9>(self.plateau_sum.val() >> 1) + 1) << 2;
        self.plain_split_value_r.d.next =
            (bit_cast::<10, 9>(self.plain_plateau_sum.val() >> 1) + 1) << 2;
        // The fallback: below the mean by the contrast, within the bounds
        // (12 bits: 4·255 − 1023 is negative, and its sign is the top bit).
        self.below_mean.next =
            (bit_cast::<12, OTSU_BIN_BITS>(self.mean_t.val()) << 2) - self.contrast12.val();
        self.fallback_now.next = bit_cast::<10, 12>(self.below_mean.val());
        if self.below_mean.val().get_bit(11) | (self.below_mean.val() < self.otsu_min12.val()) {
            self.fallback_now.next = self.otsu_min.val();
        } else if self.below_mean.val() > self.otsu_max12.val() {
            self.fallback_now.next = self.otsu_max.val();
        }
        if self.latch_used.val() {
            self.used_reg.d.next = self.current.val();
            self.used_trusted_reg.d.next = !self.use_fallback.q.val();
        }
        self.use_otsu_n.next = self.use_otsu.q.val();
        self.use_fallback_n.next = self.use_fallback.q.val();
        self.otsu_value_n.next = self.otsu_value.q.val();
        self.fallback_value_n.next = self.fallback_value.q.val();
        if self.take.val() {
            self.use_otsu_n.next = self.either_passes.val();
            self.use_fallback_n.next = !self.either_passes.val();
            self.fallback_value_n.next = self.fallback_now.val();
            self.otsu_value_n.next = self.split_value_r.q.val();
            if self.plain_passes_r.q.val() {
                self.otsu_value_n.next = self.plain_split_value_r.q.val();
            }
        }
        if self.reset.val() {
            self.use_otsu_n.next = false;
            self.use_fallback_n.next = false;
        }
        self.use_otsu.d.next = self.use_otsu_n.val();
        self.use_fallback.d.next = self.use_fallback_n.val();
        self.otsu_value.d.next = self.otsu_value_n.val();
        self.fallback_value.d.next = self.fallback_value_n.val();
        // The threshold those registers give, from the decision itself
        // (shorter than through them): unchanged but for `take` and `reset`.
        self.current_next.next = self.current_r.q.val();
        if self.take.val() {
            self.current_next.next = self.fallback_value_n.val();
            if self.either_passes.val() {
                self.current_next.next = self.otsu_value_n.val();
            }
        }
        if self.reset.val() {
            self.current_next.next = self.static_threshold.val();
        }
        self.current_r.d.next = self.current_next.val();
        self.settling.d.next = self.mul_guard.busy.val() | self.mul_plain_guard.busy.val();
        self.guard_busy.next =
            self.mul_guard.busy.val() | self.mul_plain_guard.busy.val() | self.settling.q.val();
        self.threshold.next = self.current.val();
        self.trusted.next = !self.use_fallback.q.val();
        self.used.next = self.used_reg.q.val();
        self.used_trusted.next = self.used_trusted_reg.q.val();
    }
}
