//! Binarizer and region classifier: a pixel is object when Y10 < threshold
//! (an input: the static one, or Otsu's of the frame before, constant over a frame),
//! and inner when x² + y² ≤ R_i². Coordinates are doubled (2x = 2col + 1 − W)
//! and the squares are kept incrementally along the line and down the frame,
//! (2x + 2)² = (2x)² + 4·(2x) + 4, so no multiplier is needed.
//!
//! Latency one clock: the registers hold the current pixel; the outputs (object,
//! inner, FIHT2 start values x2 << F and y2 << F) are combinational from them.
//!
//! With a lens (`[lens]`) the lens unit (`undistort`) gives the pixel's
//! position in the pinhole view instead, and whether that view holds it (a
//! pixel it does not is no object); without one the unit is not built and
//! the Verilog is the same as before it existed.

use crate::layout::{twos, COORD_BITS, FIHT2_BITS};
use crate::params::Params;
use crate::undistort::Undistorter;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct Binarizer {
    pub clock: Signal<In, Clock>,
    /// A pixel is present this clock.
    pub valid: Signal<In, Bit>,
    /// The pixel is the first of its frame.
    pub sof: Signal<In, Bit>,
    /// The pixel is the first of its line.
    pub sol: Signal<In, Bit>,
    pub y10: Signal<In, Bits<10>>,
    /// Object when Y10 is below this (static, or Otsu's of the frame before).
    pub threshold: Signal<In, Bits<10>>,

    pub out_valid: Signal<Out, Bit>,
    pub object: Signal<Out, Bit>,
    pub inner: Signal<Out, Bit>,
    /// FIHT2 start values p_0 = (2x) << F, p_{K/2} = (2y) << F.
    pub p0: Signal<Out, Bits<FIHT2_BITS>>,
    pub q0: Signal<Out, Bits<FIHT2_BITS>>,

    /// The lens unit: one with a lens, none without.
    pub lens: Vec<Undistorter>,
    pix_valid: DFF<Bit>,
    luma: DFF<Bits<10>>,
    x2: DFF<Bits<COORD_BITS>>,
    y2: DFF<Bits<COORD_BITS>>,
    sq_x: DFF<Bits<COORD_BITS>>,
    sq_y: DFF<Bits<COORD_BITS>>,
    radius_sq: Signal<Local, Bits<{ COORD_BITS + 1 }>>,
    x_shifted: Signal<Local, Bits<COORD_BITS>>,
    y_shifted: Signal<Local, Bits<COORD_BITS>>,

    x2_first: Constant<Bits<COORD_BITS>>,
    y2_first: Constant<Bits<COORD_BITS>>,
    sq_x_first: Constant<Bits<COORD_BITS>>,
    sq_y_first: Constant<Bits<COORD_BITS>>,
    /// (2 R_i)²
    inner_sq: Constant<Bits<{ COORD_BITS + 1 }>>,
    frac: Constant<Bits<5>>,
}

impl Binarizer {
    pub fn new(p: &Params) -> Binarizer {
        let (w, h) = (p.frame.width as i64, p.frame.height as i64);
        let r2 = 2 * p.inner_radius() as i64;
        Binarizer {
            clock: Default::default(),
            valid: Default::default(),
            sof: Default::default(),
            sol: Default::default(),
            y10: Default::default(),
            threshold: Default::default(),
            out_valid: Default::default(),
            object: Default::default(),
            inner: Default::default(),
            p0: Default::default(),
            q0: Default::default(),
            lens: (!p.lens.is_none())
                .then(|| Undistorter::new(p))
                .into_iter()
                .collect(),
            pix_valid: Default::default(),
            luma: Default::default(),
            x2: Default::default(),
            y2: Default::default(),
            sq_x: Default::default(),
            sq_y: Default::default(),
            radius_sq: Default::default(),
            x_shifted: Default::default(),
            y_shifted: Default::default(),
            x2_first: Constant::new(twos(1 - w)),
            y2_first: Constant::new(twos(1 - h)),
            sq_x_first: Constant::new((((w - 1) * (w - 1)) as u64).to_bits()),
            sq_y_first: Constant::new((((h - 1) * (h - 1)) as u64).to_bits()),
            inner_sq: Constant::new(((r2 * r2) as u64).to_bits()),
            frac: Constant::new((p.hough.frac_bits as u64).to_bits()),
        }
    }
}

impl Logic for Binarizer {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, pix_valid, luma, x2, y2, sq_x, sq_y);
        self.pix_valid.d.next = self.valid.val();
        if self.valid.val() {
            self.luma.d.next = self.y10.val();
            if self.sof.val() {
                self.x2.d.next = self.x2_first.val();
                self.sq_x.d.next = self.sq_x_first.val();
                self.y2.d.next = self.y2_first.val();
                self.sq_y.d.next = self.sq_y_first.val();
            } else if self.sol.val() {
                self.x2.d.next = self.x2_first.val();
                self.sq_x.d.next = self.sq_x_first.val();
                self.y2.d.next = self.y2.q.val() + 2;
                self.sq_y.d.next = self.sq_y.q.val() + (self.y2.q.val() << 2) + 4;
            } else {
                self.x2.d.next = self.x2.q.val() + 2;
                self.sq_x.d.next = self.sq_x.q.val() + (self.x2.q.val() << 2) + 4;
            }
        }
        self.radius_sq.next = bit_cast::<{ COORD_BITS + 1 }, COORD_BITS>(self.sq_x.q.val())
            + bit_cast::<{ COORD_BITS + 1 }, COORD_BITS>(self.sq_y.q.val());
        self.out_valid.next = self.pix_valid.q.val();
        self.object.next = self.pix_valid.q.val() & (self.luma.q.val() < self.threshold.val());
        self.inner.next = self.radius_sq.val() <= self.inner_sq.val();
        self.x_shifted.next = self.x2.q.val() << self.frac.val();
        self.y_shifted.next = self.y2.q.val() << self.frac.val();
        self.p0.next = bit_cast::<FIHT2_BITS, COORD_BITS>(self.x_shifted.val());
        self.q0.next = bit_cast::<FIHT2_BITS, COORD_BITS>(self.y_shifted.val());
        for i in 0..self.lens.len() {
            self.lens[i].clock.next = self.clock.val();
            self.lens[i].valid.next = self.valid.val();
            self.lens[i].sof.next = self.sof.val();
            self.lens[i].sol.next = self.sol.val();
            self.object.next = self.pix_valid.q.val()
                & (self.luma.q.val() < self.threshold.val())
                & self.lens[i].in_view.val();
            self.inner.next = self.lens[i].inner.val();
            self.p0.next = self.lens[i].p0.val();
            self.q0.next = self.lens[i].q0.val();
        }
    }
}
