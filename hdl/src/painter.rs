//! The overlay's geometry (Fig. 3B), one pixel a step: whether the pixel
//! is on the detected line, on the valid circle, on the inner circle. The
//! camera's video (`overlay`) and the DVI output (`dvi_out`) each paint
//! with one, in their own clock domains.
//!
//! Circles are one-pixel rings, (2R − 1)² ≤ (2x)² + (2y)² ≤ (2R + 1)², with
//! the squares kept incrementally as in the binarizer. The line test is the
//! incremental linear form of `Params::overlay_line`, D = x2·C + y2·S − ρ:
//! +2C per pixel, +2S per line, E − ρ at the frame's first pixel, C, S, E from
//! a ROM by angle (`LineCoefficients`, combinational, from the detection);
//! no multiplier, no divider. The line is taken at the frame's first pixel,
//! so a frame is painted with one result throughout, and the painter keeps
//! what it took (`frame_*`), which the DVI output's painter is handed: one set
//! of ROMs for both.
//!
//! The camera's painter draws through a lens (`[lens]`) where the pinhole
//! view has the line and the rings (`lens_marks`, built only with a lens:
//! without one the Verilog is the same as before it existed). The DVI
//! output's paints a pixel every clock, faster than a lens unit places
//! them, and keeps the pinhole view's geometry.

use crate::layout::twos;
use crate::layout::{COORD_BITS, IDX_FRAC, LINE_FRAC, LINE_HALF_WIDTH};
use crate::lens_marks::LensMarks;
use crate::params::Params;
use rust_hdl::prelude::*;

/// Address bits of the line-coefficient ROMs (K ≤ 1024).
const ANGLE_BITS: usize = 10;

#[derive(LogicBlock)]
pub struct Painter {
    pub clock: Signal<In, Clock>,
    /// Take a pixel: the outputs describe it from the next clock on.
    pub step: Signal<In, Bit>,
    /// With `step`: the pixel is the first of its line ...
    pub line_start: Signal<In, Bit>,
    /// ... and of its frame (with `line_start`): the line is taken.
    pub frame_start: Signal<In, Bit>,
    /// The line: drawn at all, 2C, 2S, and D at the frame's first pixel.
    pub found: Signal<In, Bit>,
    pub c2_in: Signal<In, Bits<32>>,
    pub s2_in: Signal<In, Bits<32>>,
    pub d_first: Signal<In, Bits<32>>,

    pub on_line: Signal<Out, Bit>,
    pub on_valid: Signal<Out, Bit>,
    pub on_inner: Signal<Out, Bit>,
    /// The line the frame is painted with, as taken at its first pixel.
    pub frame_found: Signal<Out, Bit>,
    pub frame_c2: Signal<Out, Bits<32>>,
    pub frame_s2: Signal<Out, Bits<32>>,
    pub frame_d_first: Signal<Out, Bits<32>>,

    /// The marks through the lens: one for the camera's painter with a
    /// lens, none otherwise.
    pub lens: Vec<LensMarks>,
    line_on: DFF<Bit>,
    d0: DFF<Bits<32>>,
    c2: DFF<Bits<32>>,
    s2: DFF<Bits<32>>,
    x2: DFF<Bits<COORD_BITS>>,
    y2: DFF<Bits<COORD_BITS>>,
    sq_x: DFF<Bits<COORD_BITS>>,
    sq_y: DFF<Bits<COORD_BITS>>,
    d: DFF<Bits<32>>,
    d_line: DFF<Bits<32>>,

    radius_sq: Signal<Local, Bits<{ COORD_BITS + 1 }>>,
    d_biased: Signal<Local, Bits<32>>,

    x2_first: Constant<Bits<COORD_BITS>>,
    y2_first: Constant<Bits<COORD_BITS>>,
    sq_x_first: Constant<Bits<COORD_BITS>>,
    sq_y_first: Constant<Bits<COORD_BITS>>,
    valid_lo: Constant<Bits<{ COORD_BITS + 1 }>>,
    valid_hi: Constant<Bits<{ COORD_BITS + 1 }>>,
    inner_lo: Constant<Bits<{ COORD_BITS + 1 }>>,
    inner_hi: Constant<Bits<{ COORD_BITS + 1 }>>,
    line_bias: Constant<Bits<32>>,
    line_span: Constant<Bits<32>>,
}

/// A ring of radius `r` as bounds on (2x)² + (2y)².
fn ring(r: u32) -> (u64, u64) {
    let r2 = 2 * r as u64;
    ((r2 - 1) * (r2 - 1), (r2 + 1) * (r2 + 1))
}

impl Painter {
    /// The camera's painter: through the lens when there is one.
    pub fn through_lens(p: &Params) -> Painter {
        Painter {
            lens: (!p.lens.is_none())
                .then(|| LensMarks::new(p))
                .into_iter()
                .collect(),
            ..Painter::new(p)
        }
    }

    /// A painter of the pinhole view's geometry on the frame as it is.
    pub fn new(p: &Params) -> Painter {
        let (w, h) = (p.frame.width as i64, p.frame.height as i64);
        let (v_lo, v_hi) = ring(p.region.valid_radius);
        let (i_lo, i_hi) = ring(p.inner_radius());
        let c27 = |v: u64| Constant::new(v.to_bits::<{ COORD_BITS + 1 }>());
        Painter {
            clock: Default::default(),
            step: Default::default(),
            line_start: Default::default(),
            frame_start: Default::default(),
            found: Default::default(),
            c2_in: Default::default(),
            s2_in: Default::default(),
            d_first: Default::default(),
            on_line: Default::default(),
            on_valid: Default::default(),
            on_inner: Default::default(),
            frame_found: Default::default(),
            frame_c2: Default::default(),
            frame_s2: Default::default(),
            frame_d_first: Default::default(),
            lens: Vec::new(),
            line_on: Default::default(),
            d0: Default::default(),
            c2: Default::default(),
            s2: Default::default(),
            x2: Default::default(),
            y2: Default::default(),
            sq_x: Default::default(),
            sq_y: Default::default(),
            d: Default::default(),
            d_line: Default::default(),
            radius_sq: Default::default(),
            d_biased: Default::default(),
            x2_first: Constant::new(twos(1 - w)),
            y2_first: Constant::new(twos(1 - h)),
            sq_x_first: Constant::new((((w - 1) * (w - 1)) as u64).to_bits()),
            sq_y_first: Constant::new((((h - 1) * (h - 1)) as u64).to_bits()),
            valid_lo: c27(v_lo),
            valid_hi: c27(v_hi),
            inner_lo: c27(i_lo),
            inner_hi: c27(i_hi),
            line_bias: Constant::new(((LINE_HALF_WIDTH - 1) as u64).to_bits()),
            line_span: Constant::new(((2 * LINE_HALF_WIDTH - 1) as u64).to_bits()),
        }
    }
}

impl Logic for Painter {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, line_on, d0, c2, s2, x2, y2, sq_x, sq_y, d, d_line);
        if self.step.val() {
            if self.line_start.val() {
                self.x2.d.next = self.x2_first.val();
                self.sq_x.d.next = self.sq_x_first.val();
                if self.frame_start.val() {
                    self.line_on.d.next = self.found.val();
                    self.c2.d.next = self.c2_in.val();
                    self.s2.d.next = self.s2_in.val();
                    self.d0.d.next = self.d_first.val();
                    self.y2.d.next = self.y2_first.val();
                    self.sq_y.d.next = self.sq_y_first.val();
                    self.d_line.d.next = self.d_first.val();
                    self.d.d.next = self.d_first.val();
                } else {
                    self.y2.d.next = self.y2.q.val() + 2;
                    self.sq_y.d.next = self.sq_y.q.val() + (self.y2.q.val() << 2) + 4;
                    self.d_line.d.next = self.d_line.q.val() + self.s2.q.val();
                    self.d.d.next = self.d_line.q.val() + self.s2.q.val();
                }
            } else {
                self.x2.d.next = self.x2.q.val() + 2;
                self.sq_x.d.next = self.sq_x.q.val() + (self.x2.q.val() << 2) + 4;
                self.d.d.next = self.d.q.val() + self.c2.q.val();
            }
        }

        self.radius_sq.next = bit_cast::<{ COORD_BITS + 1 }, COORD_BITS>(self.sq_x.q.val())
            + bit_cast::<{ COORD_BITS + 1 }, COORD_BITS>(self.sq_y.q.val());
        self.d_biased.next = self.d.q.val() + self.line_bias.val();
        self.on_line.next = self.line_on.q.val() & (self.d_biased.val() < self.line_span.val());
        self.on_valid.next = (self.radius_sq.val() >= self.valid_lo.val())
            & (self.radius_sq.val() <= self.valid_hi.val());
        self.on_inner.next = (self.radius_sq.val() >= self.inner_lo.val())
            & (self.radius_sq.val() <= self.inner_hi.val());
        self.frame_found.next = self.line_on.q.val();
        self.frame_c2.next = self.c2.q.val();
        self.frame_s2.next = self.s2.q.val();
        self.frame_d_first.next = self.d0.q.val();
        for i in 0..self.lens.len() {
            self.lens[i].clock.next = self.clock.val();
            self.lens[i].step.next = self.step.val();
            self.lens[i].line_start.next = self.line_start.val();
            self.lens[i].frame_start.next = self.frame_start.val();
            self.lens[i].found.next = self.line_on.q.val();
            self.lens[i].c2.next = self.c2.q.val();
            self.lens[i].s2.next = self.s2.q.val();
            self.lens[i].d_first.next = self.d0.q.val();
            self.on_line.next = self.lens[i].on_line.val();
            self.on_valid.next = self.lens[i].on_valid.val();
            self.on_inner.next = self.lens[i].on_inner.val();
        }
    }
}

/// The detected line's coefficients for the painter, by the rounded angle
/// index (index K is index 0 with ρ negated): 2C, 2S and D = E − ρ at the
/// frame's first pixel, from ROMs (combinational).
#[derive(LogicBlock)]
pub struct LineCoefficients {
    pub index_q: Signal<In, Bits<16>>,
    pub rho_q: Signal<In, Bits<16>>,
    pub c2: Signal<Out, Bits<32>>,
    pub s2: Signal<Out, Bits<32>>,
    pub d_first: Signal<Out, Bits<32>>,

    rom_c: ROM<Bits<32>, ANGLE_BITS>,
    rom_s: ROM<Bits<32>, ANGLE_BITS>,
    rom_e: ROM<Bits<32>, ANGLE_BITS>,
    angle_raw: Signal<Local, Bits<16>>,
    angle: Signal<Local, Bits<16>>,
    rho_line: Signal<Local, Bits<32>>,
    rho_shifted: Signal<Local, Bits<32>>,
    k_angles: Constant<Bits<16>>,
    round_index: Constant<Bits<16>>,
    index_shift: Constant<Bits<5>>,
    rho_shift: Constant<Bits<5>>,
    sign16: Constant<Bits<16>>,
    sext16: Constant<Bits<32>>,
    zero32: Constant<Bits<32>>,
}

impl LineCoefficients {
    pub fn new(p: &Params) -> LineCoefficients {
        let k = p.angles();
        let rom = |pick: fn((i64, i64, i64)) -> i64| {
            ROM::<Bits<32>, ANGLE_BITS>::from((0..1usize << ANGLE_BITS).map(|n| {
                let v = if n < k { pick(p.overlay_line(n)) } else { 0 };
                twos::<32>(v)
            }))
        };
        LineCoefficients {
            index_q: Default::default(),
            rho_q: Default::default(),
            c2: Default::default(),
            s2: Default::default(),
            d_first: Default::default(),
            rom_c: rom(|t| 2 * t.0),
            rom_s: rom(|t| 2 * t.1),
            rom_e: rom(|t| t.2),
            angle_raw: Default::default(),
            angle: Default::default(),
            rho_line: Default::default(),
            rho_shifted: Default::default(),
            k_angles: Constant::new((k as u64).to_bits()),
            round_index: Constant::new((1u64 << (IDX_FRAC - 1)).to_bits()),
            index_shift: Constant::new((IDX_FRAC as u64).to_bits()),
            rho_shift: Constant::new(((LINE_FRAC + 1 - IDX_FRAC) as u64).to_bits()),
            sign16: Constant::new((1u64 << 15).to_bits()),
            sext16: Constant::new(0xFFFF_0000u64.to_bits()),
            zero32: Constant::new(0u64.to_bits()),
        }
    }
}

impl Logic for LineCoefficients {
    #[hdl_gen]
    fn update(&mut self) {
        self.angle_raw.next =
            (self.index_q.val() + self.round_index.val()) >> self.index_shift.val();
        self.rho_shifted.next = bit_cast::<32, 16>(self.rho_q.val()) << self.rho_shift.val();
        if (self.rho_q.val() & self.sign16.val()).any() {
            self.rho_shifted.next =
                (bit_cast::<32, 16>(self.rho_q.val()) | self.sext16.val()) << self.rho_shift.val();
        }
        self.angle.next = self.angle_raw.val();
        self.rho_line.next = self.rho_shifted.val();
        if self.angle_raw.val() == self.k_angles.val() {
            self.angle.next = 0.into();
            self.rho_line.next = self.zero32.val() - self.rho_shifted.val();
        }
        self.rom_c.address.next = bit_cast::<10, 16>(self.angle.val());
        self.rom_s.address.next = bit_cast::<10, 16>(self.angle.val());
        self.rom_e.address.next = bit_cast::<10, 16>(self.angle.val());
        self.c2.next = self.rom_c.data.val();
        self.s2.next = self.rom_s.data.val();
        self.d_first.next = self.rom_e.data.val() - self.rho_line.val();
    }
}
