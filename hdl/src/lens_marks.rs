//! The overlay's geometry through a lens (`[lens]`): the painter's line and
//! rings where the pinhole view has them (`perch_sim::model::overlay`).
//!
//! Each pixel is placed by a lens unit of its own (`undistort`, on the
//! camera's clock: a pixel every other PCLK is what it takes) and its place
//! worked out on its whole doubled coordinates x2, y2 (as the inner test):
//! the side of the line (the sign of 2D = 2·D₀ + (x2 + W − 1)·2C +
//! (y2 + H − 1)·2S, D₀ the painter's D at the frame's first pixel), inside
//! the valid circle (x2² + y2² ≤ (2R_v)²), inside the inner circle (the
//! lens unit's). A mark is where a place differs from the left neighbour's
//! or, from a line buffer, the upper one's: one pixel wide, without gaps
//! where the lens squeezes the view.
//!
//! The products are rust-hdl's 16 x 16 multiplier on magnitudes, signs
//! put back after (four DSP slices; the frame's C and S and the
//! coordinates fit 16 bits, `validate` bounding the frame).

use crate::layout::FIHT2_BITS;
use crate::params::Params;
use crate::undistort::Undistorter;
use rust_hdl::prelude::*;

/// Address bits of the line buffer (a line of places; `frame.width` ≤ 4094).
const COL_BITS: usize = 12;

// A place: in view, below the line, inside the valid circle, inside the inner.
const IN_VIEW: u64 = 1;
const BELOW: u64 = 2;
const VALID: u64 = 4;
const INNER: u64 = 8;

#[derive(LogicBlock)]
pub struct LensMarks {
    pub clock: Signal<In, Clock>,
    /// Take a pixel (at most every other clock): the marks describe it from
    /// the next clock on.
    pub step: Signal<In, Bit>,
    pub line_start: Signal<In, Bit>,
    pub frame_start: Signal<In, Bit>,
    /// The frame's line as the painter holds it: drawn at all, 2C, 2S, D₀.
    pub found: Signal<In, Bit>,
    pub c2: Signal<In, Bits<32>>,
    pub s2: Signal<In, Bits<32>>,
    pub d_first: Signal<In, Bits<32>>,

    pub on_line: Signal<Out, Bit>,
    pub on_valid: Signal<Out, Bit>,
    pub on_inner: Signal<Out, Bit>,

    lens: Undistorter,
    above: RAM<Bits<4>, COL_BITS>,
    col: DFF<Bits<COL_BITS>>,
    left: DFF<Bits<4>>,
    has_left: DFF<Bit>,
    first_row: DFF<Bit>,

    p_wide: Signal<Local, Bits<32>>,
    q_wide: Signal<Local, Bits<32>>,
    x2: Signal<Local, Bits<16>>,
    y2: Signal<Local, Bits<16>>,
    mag_x: Signal<Local, Bits<16>>,
    mag_y: Signal<Local, Bits<16>>,
    radius_sq: Signal<Local, Bits<32>>,
    x_right: Signal<Local, Bits<16>>,
    y_down: Signal<Local, Bits<16>>,
    mag_c: Signal<Local, Bits<16>>,
    mag_s: Signal<Local, Bits<16>>,
    prod_c: Signal<Local, Bits<32>>,
    prod_s: Signal<Local, Bits<32>>,
    term_c: Signal<Local, Bits<32>>,
    term_s: Signal<Local, Bits<32>>,
    twice_d: Signal<Local, Bits<32>>,
    below: Signal<Local, Bit>,
    valid_in: Signal<Local, Bit>,
    inner_in: Signal<Local, Bit>,
    place_view: Signal<Local, Bits<4>>,
    place_below: Signal<Local, Bits<4>>,
    place_valid: Signal<Local, Bits<4>>,
    place_inner: Signal<Local, Bits<4>>,
    place: Signal<Local, Bits<4>>,
    upper: Signal<Local, Bits<4>>,
    has_upper: Signal<Local, Bit>,

    frac: Constant<Bits<5>>,
    fiht2_sign: Constant<Bits<32>>,
    fiht2_extend: Constant<Bits<32>>,
    width: Constant<Bits<16>>,
    height: Constant<Bits<16>>,
    valid_sq: Constant<Bits<32>>,
    zero16: Constant<Bits<16>>,
    zero32: Constant<Bits<32>>,
    sign32: Constant<Bits<32>>,
    in_view_bit: Constant<Bits<4>>,
    below_bit: Constant<Bits<4>>,
    valid_bit: Constant<Bits<4>>,
    inner_bit: Constant<Bits<4>>,
    none: Constant<Bits<4>>,
}

impl LensMarks {
    pub fn new(p: &Params) -> LensMarks {
        let rv2 = 2 * p.region.valid_radius as u64;
        let k = |v: u64| Constant::new(v.to_bits::<4>());
        LensMarks {
            clock: Default::default(),
            step: Default::default(),
            line_start: Default::default(),
            frame_start: Default::default(),
            found: Default::default(),
            c2: Default::default(),
            s2: Default::default(),
            d_first: Default::default(),
            on_line: Default::default(),
            on_valid: Default::default(),
            on_inner: Default::default(),
            lens: Undistorter::new(p),
            above: RAM::from((0..1usize << COL_BITS).map(|_| Bits::<4>::from(0u64))),
            col: Default::default(),
            left: Default::default(),
            has_left: Default::default(),
            first_row: Default::default(),
            p_wide: Default::default(),
            q_wide: Default::default(),
            x2: Default::default(),
            y2: Default::default(),
            mag_x: Default::default(),
            mag_y: Default::default(),
            radius_sq: Default::default(),
            x_right: Default::default(),
            y_down: Default::default(),
            mag_c: Default::default(),
            mag_s: Default::default(),
            prod_c: Default::default(),
            prod_s: Default::default(),
            term_c: Default::default(),
            term_s: Default::default(),
            twice_d: Default::default(),
            below: Default::default(),
            valid_in: Default::default(),
            inner_in: Default::default(),
            place_view: Default::default(),
            place_below: Default::default(),
            place_valid: Default::default(),
            place_inner: Default::default(),
            place: Default::default(),
            upper: Default::default(),
            has_upper: Default::default(),
            frac: Constant::new((p.hough.frac_bits as u64).to_bits()),
            fiht2_sign: Constant::new((1u64 << (FIHT2_BITS - 1)).to_bits()),
            fiht2_extend: Constant::new((u32::MAX as u64 & !((1u64 << FIHT2_BITS) - 1)).to_bits()),
            width: Constant::new((p.frame.width as u64).to_bits()),
            height: Constant::new((p.frame.height as u64).to_bits()),
            valid_sq: Constant::new((rv2 * rv2).to_bits()),
            zero16: Constant::new(0u64.to_bits()),
            zero32: Constant::new(0u64.to_bits()),
            sign32: Constant::new((1u64 << 31).to_bits()),
            in_view_bit: k(IN_VIEW),
            below_bit: k(BELOW),
            valid_bit: k(VALID),
            inner_bit: k(INNER),
            none: k(0),
        }
    }
}

impl Logic for LensMarks {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, col, left, has_left, first_row);
        self.lens.clock.next = self.clock.val();
        self.lens.valid.next = self.step.val();
        self.lens.sol.next = self.step.val() & self.line_start.val();
        self.lens.sof.next = self.step.val() & self.line_start.val() & self.frame_start.val();
        self.above.read_clock.next = self.clock.val();
        self.above.write_clock.next = self.clock.val();

        // The pixel's whole doubled coordinates: the FIHT2 start values
        // sign-extended, shifted down by F.
        self.p_wide.next = bit_cast::<32, FIHT2_BITS>(self.lens.p0.val());
        if (bit_cast::<32, FIHT2_BITS>(self.lens.p0.val()) & self.fiht2_sign.val()).any() {
            self.p_wide.next =
                bit_cast::<32, FIHT2_BITS>(self.lens.p0.val()) | self.fiht2_extend.val();
        }
        self.q_wide.next = bit_cast::<32, FIHT2_BITS>(self.lens.q0.val());
        if (bit_cast::<32, FIHT2_BITS>(self.lens.q0.val()) & self.fiht2_sign.val()).any() {
            self.q_wide.next =
                bit_cast::<32, FIHT2_BITS>(self.lens.q0.val()) | self.fiht2_extend.val();
        }
        self.x2.next = bit_cast::<16, 32>(self.p_wide.val() >> self.frac.val());
        self.y2.next = bit_cast::<16, 32>(self.q_wide.val() >> self.frac.val());

        // Inside the valid circle: x2² + y2² ≤ (2R_v)².
        self.mag_x.next = self.x2.val();
        if self.x2.val().get_bit(15) {
            self.mag_x.next = self.zero16.val() - self.x2.val();
        }
        self.mag_y.next = self.y2.val();
        if self.y2.val().get_bit(15) {
            self.mag_y.next = self.zero16.val() - self.y2.val();
        }
        self.radius_sq.next =
            self.mag_x.val() * self.mag_x.val() + self.mag_y.val() * self.mag_y.val();

        // The side of the line: 2D = (2D₀ − 2C − 2S) + (x2 + W)·2C + (y2 + H)·2S,
        // x2 + W and y2 + H (`x_right`, `y_down`) ≥ 0 in view.
        self.x_right.next = self.x2.val() + self.width.val();
        self.y_down.next = self.y2.val() + self.height.val();
        self.mag_c.next = bit_cast::<16, 32>(self.c2.val());
        if self.c2.val().get_bit(31) {
            self.mag_c.next = bit_cast::<16, 32>(self.zero32.val() - self.c2.val());
        }
        self.mag_s.next = bit_cast::<16, 32>(self.s2.val());
        if self.s2.val().get_bit(31) {
            self.mag_s.next = bit_cast::<16, 32>(self.zero32.val() - self.s2.val());
        }
        self.prod_c.next = self.x_right.val() * self.mag_c.val();
        self.prod_s.next = self.y_down.val() * self.mag_s.val();
        self.term_c.next = self.prod_c.val();
        if self.c2.val().get_bit(31) {
            self.term_c.next = self.zero32.val() - self.prod_c.val();
        }
        self.term_s.next = self.prod_s.val();
        if self.s2.val().get_bit(31) {
            self.term_s.next = self.zero32.val() - self.prod_s.val();
        }
        self.twice_d.next = (self.d_first.val() << 1) - self.c2.val() - self.s2.val()
            + self.term_c.val()
            + self.term_s.val();
        // Its sign (as a compare, which reads every bit: lint-clean).
        self.below.next = self.twice_d.val() >= self.sign32.val();
        self.valid_in.next =
            self.lens.in_view.val() & (self.radius_sq.val() <= self.valid_sq.val());
        self.inner_in.next = self.lens.in_view.val() & self.lens.inner.val();

        // The place, packed for the line buffer.
        self.place_view.next = self.none.val();
        if self.lens.in_view.val() {
            self.place_view.next = self.in_view_bit.val();
        }
        self.place_below.next = self.none.val();
        if self.below.val() {
            self.place_below.next = self.below_bit.val();
        }
        self.place_valid.next = self.none.val();
        if self.valid_in.val() {
            self.place_valid.next = self.valid_bit.val();
        }
        self.place_inner.next = self.none.val();
        if self.inner_in.val() {
            self.place_inner.next = self.inner_bit.val();
        }
        self.place.next = self.place_view.val()
            | self.place_below.val()
            | self.place_valid.val()
            | self.place_inner.val();

        // The line buffer holds the line above: read at the pixel's column
        // when it is taken (and held), this place written there when the
        // next pixel is.
        self.above.read_address.next = self.col.q.val();
        self.above.write_address.next = self.col.q.val();
        self.above.write_data.next = self.place.val();
        self.above.write_enable.next = self.step.val();
        if self.step.val() {
            self.left.d.next = self.place.val();
            self.has_left.d.next = !self.line_start.val();
            self.col.d.next = self.col.q.val() + 1;
            self.above.read_address.next = self.col.q.val() + 1;
            if self.line_start.val() {
                self.col.d.next = 0.into();
                self.above.read_address.next = 0.into();
                self.first_row.d.next = self.frame_start.val();
            }
        }
        self.upper.next = self.above.read_data.val();
        self.has_upper.next = !self.first_row.q.val();

        self.on_line.next = self.found.val()
            & self.lens.in_view.val()
            & ((self.has_left.q.val()
                & self.left.q.val().get_bit(0)
                & (self.left.q.val().get_bit(1) != self.below.val()))
                | (self.has_upper.val()
                    & self.upper.val().get_bit(0)
                    & (self.upper.val().get_bit(1) != self.below.val())));
        self.on_valid.next = (self.has_left.q.val()
            & (self.left.q.val().get_bit(2) != self.valid_in.val()))
            | (self.has_upper.val() & (self.upper.val().get_bit(2) != self.valid_in.val()));
        self.on_inner.next = (self.has_left.q.val()
            & (self.left.q.val().get_bit(3) != self.inner_in.val()))
            | (self.has_upper.val() & (self.upper.val().get_bit(3) != self.inner_in.val()));
    }
}
