//! The pass's sums, bin by bin (the model's `otsu::threshold` loop):
//! A(t) = N·t − S, d(t) = d(t−1) + h(t)·A(t), w0 = Σh, den = w0·(N − w0),
//! |d| and d² for the best split's comparison, and the first bin with
//! A(t) ≥ 0 (the mean, for the fallback). One multiplier bit per clock.

use super::histogram::SUM_BITS;
use super::{A_BITS, D2_BITS, DEN_BITS, D_BITS};
use crate::arith::{sign_bit, zero, WideMultiplier};
use crate::layout::{OTSU_BIN_BITS, OTSU_COUNT_BITS};
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct PassSums {
    pub clock: Signal<In, Clock>,
    /// The pass begins with the frame's N and S: A = −S, d = w0 = 0.
    pub start_pass: Signal<In, Bit>,
    pub count: Signal<In, Bits<OTSU_COUNT_BITS>>,
    pub total: Signal<In, Bits<SUM_BITS>>,
    /// Bin t's count h(t): into w0 (`add_bin`), then the products h·|A| and
    /// w0·(N − w0) (`products`), into d and den when they end (`accumulate`).
    pub h: Signal<In, Bits<OTSU_COUNT_BITS>>,
    pub t: Signal<In, Bits<OTSU_BIN_BITS>>,
    pub add_bin: Signal<In, Bit>,
    pub products: Signal<In, Bit>,
    pub accumulate: Signal<In, Bit>,
    /// |d| into the squaring multiplier, and d² kept when it ends.
    pub square: Signal<In, Bit>,
    pub keep_square: Signal<In, Bit>,
    /// The next bin: A += N.
    pub next_bin: Signal<In, Bit>,
    pub products_busy: Signal<Out, Bit>,
    pub square_busy: Signal<Out, Bit>,
    /// `square_busy` on the next clock.
    pub square_busy_next: Signal<Out, Bit>,
    /// The squaring multiplier's product as it ends, and the kept values.
    pub square_now: Signal<Out, Bits<D2_BITS>>,
    pub d_abs: Signal<Out, Bits<D_BITS>>,
    pub d2: Signal<Out, Bits<D2_BITS>>,
    pub den: Signal<Out, Bits<DEN_BITS>>,
    pub mean_t: Signal<Out, Bits<OTSU_BIN_BITS>>,
    /// w0, the pixels in bins 0..=t (after `add_bin`).
    pub w0_now: Signal<Out, Bits<OTSU_COUNT_BITS>>,

    mul_ha: WideMultiplier<A_BITS, OTSU_COUNT_BITS, D_BITS>,
    mul_den: WideMultiplier<OTSU_COUNT_BITS, OTSU_COUNT_BITS, 38>,
    mul_sq: WideMultiplier<D_BITS, D_BITS, 94>,
    n: DFF<Bits<OTSU_COUNT_BITS>>,
    a: DFF<Bits<A_BITS>>,
    d: DFF<Bits<D_BITS>>,
    w0: DFF<Bits<OTSU_COUNT_BITS>>,
    den_r: DFF<Bits<DEN_BITS>>,
    d_abs_r: DFF<Bits<D_BITS>>,
    d2_r: DFF<Bits<D2_BITS>>,
    /// The first bin with A(t) ≥ 0, and whether it has been passed.
    mean_r: DFF<Bits<OTSU_BIN_BITS>>,
    mean_seen: DFF<Bit>,
    a_negative: Signal<Local, Bit>,
    a_abs: Signal<Local, Bits<A_BITS>>,
    d_new: Signal<Local, Bits<D_BITS>>,
    d_now_abs: Signal<Local, Bits<D_BITS>>,
    sign_a: Constant<Bits<A_BITS>>,
    sign_d: Constant<Bits<D_BITS>>,
    zero_a: Constant<Bits<A_BITS>>,
    zero_d: Constant<Bits<D_BITS>>,
}

impl Default for PassSums {
    fn default() -> PassSums {
        PassSums {
            clock: Default::default(),
            start_pass: Default::default(),
            count: Default::default(),
            total: Default::default(),
            h: Default::default(),
            t: Default::default(),
            add_bin: Default::default(),
            products: Default::default(),
            accumulate: Default::default(),
            square: Default::default(),
            keep_square: Default::default(),
            next_bin: Default::default(),
            products_busy: Default::default(),
            square_busy: Default::default(),
            square_busy_next: Default::default(),
            square_now: Default::default(),
            d_abs: Default::default(),
            d2: Default::default(),
            den: Default::default(),
            mean_t: Default::default(),
            w0_now: Default::default(),
            mul_ha: Default::default(),
            mul_den: Default::default(),
            mul_sq: Default::default(),
            n: Default::default(),
            a: Default::default(),
            d: Default::default(),
            w0: Default::default(),
            den_r: Default::default(),
            d_abs_r: Default::default(),
            d2_r: Default::default(),
            mean_r: Default::default(),
            mean_seen: Default::default(),
            a_negative: Default::default(),
            a_abs: Default::default(),
            d_new: Default::default(),
            d_now_abs: Default::default(),
            sign_a: sign_bit(),
            sign_d: sign_bit(),
            zero_a: zero(),
            zero_d: zero(),
        }
    }
}

impl Logic for PassSums {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, n, a, d, w0, den_r, d_abs_r, d2_r, mean_r, mean_seen);
        self.mul_ha.clock.next = self.clock.val();
        self.mul_den.clock.next = self.clock.val();
        self.mul_sq.clock.next = self.clock.val();
        self.a_negative.next = (self.a.q.val() & self.sign_a.val()).any();
        self.a_abs.next = self.a.q.val();
        if self.a_negative.val() {
            self.a_abs.next = self.zero_a.val() - self.a.q.val();
        }
        self.d_new.next = self.d.q.val() + self.mul_ha.product.val();
        if self.a_negative.val() {
            self.d_new.next = self.d.q.val() - self.mul_ha.product.val();
        }
        self.d_now_abs.next = self.d.q.val();
        if (self.d.q.val() & self.sign_d.val()).any() {
            self.d_now_abs.next = self.zero_d.val() - self.d.q.val();
        }
        self.mul_ha.start.next = self.products.val();
        self.mul_ha.a.next = self.a_abs.val();
        self.mul_ha.b.next = self.h.val();
        self.mul_den.start.next = self.products.val();
        self.mul_den.a.next = self.w0.q.val();
        self.mul_den.b.next = self.n.q.val() - self.w0.q.val();
        self.mul_sq.start.next = self.square.val();
        self.mul_sq.a.next = self.d_now_abs.val();
        self.mul_sq.b.next = self.d_now_abs.val();

        if self.start_pass.val() {
            self.n.d.next = self.count.val();
            self.a.d.next = self.zero_a.val() - bit_cast::<A_BITS, SUM_BITS>(self.total.val());
            self.d.d.next = 0.into();
            self.w0.d.next = 0.into();
            self.mean_r.d.next = 0.into();
            self.mean_seen.d.next = false;
        }
        if self.add_bin.val() {
            self.w0.d.next = self.w0.q.val() + self.h.val();
            if !self.mean_seen.q.val() & !self.a_negative.val() {
                self.mean_r.d.next = self.t.val();
                self.mean_seen.d.next = true;
            }
        }
        if self.accumulate.val() {
            self.d.d.next = self.d_new.val();
            self.den_r.d.next = bit_cast::<DEN_BITS, 38>(self.mul_den.product.val());
        }
        if self.square.val() {
            self.d_abs_r.d.next = self.d_now_abs.val();
        }
        if self.keep_square.val() {
            self.d2_r.d.next = bit_cast::<D2_BITS, 94>(self.mul_sq.product.val());
        }
        if self.next_bin.val() {
            self.a.d.next = self.a.q.val() + bit_cast::<A_BITS, OTSU_COUNT_BITS>(self.n.q.val());
        }
        self.products_busy.next = self.mul_ha.busy.val() | self.mul_den.busy.val();
        self.square_busy.next = self.mul_sq.busy.val();
        self.square_busy_next.next = self.mul_sq.busy_next.val();
        self.square_now.next = bit_cast::<D2_BITS, 94>(self.mul_sq.product.val());
        self.d_abs.next = self.d_abs_r.q.val();
        self.d2.next = self.d2_r.q.val();
        self.den.next = self.den_r.q.val();
        self.mean_t.next = self.mean_r.q.val();
        self.w0_now.next = self.w0.q.val();
    }
}
