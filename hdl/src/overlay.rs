//! The video overlay (Fig. 3B), in the camera's clock domain: every camera
//! pixel leaves as RGB for two PCLK, from two PCLK after its Y word, with
//! HREF and VSYNC delayed to frame the pixels (two PCLK; three for UYVY,
//! whose lines start with a chroma word): grey image, object pixels red, the detected line green,
//! the valid circle black, the inner circle yellow (that order of priority).
//!
//! Circles are one-pixel rings, (2R − 1)² ≤ (2x)² + (2y)² ≤ (2R + 1)², with
//! the squares kept incrementally as in the binarizer. The line test is the
//! incremental linear form of `Params::overlay_line`, D = x2·C + y2·S − ρ:
//! +2C per pixel, +2S per line, E − ρ at the frame's first pixel, C, S, E from
//! a ROM by angle; no multiplier, no divider. The detection result (from the
//! system clock domain, through a handshake synchronizer in the top) is taken
//! at each frame's first pixel, so a frame is drawn with one result
//! throughout: the one the chip finished in the vertical blanking before;
//! object pixels are drawn with the binarizer's threshold, taken likewise.

use crate::binarize::twos;
use crate::layout::{COORD_BITS, IDX_FRAC, LINE_FRAC, LINE_HALF_WIDTH};
use crate::params::{Params, YuvOrder};
use rust_hdl::prelude::*;

/// Address bits of the line-coefficient ROMs (K ≤ 1024).
const ANGLE_BITS: usize = 10;

#[derive(LogicBlock)]
pub struct VideoOverlay {
    pub pclk: Signal<In, Clock>,
    pub href: Signal<In, Bit>,
    pub vsync: Signal<In, Bit>,
    pub data: Signal<In, Bits<10>>,
    /// The latest detection (already in the PCLK domain).
    pub found: Signal<In, Bit>,
    pub index_q: Signal<In, Bits<16>>,
    pub rho_q: Signal<In, Bits<16>>,
    /// The binarizer's latest threshold (already in the PCLK domain).
    pub threshold: Signal<In, Bits<10>>,

    pub red: Signal<Out, Bits<8>>,
    pub green: Signal<Out, Bits<8>>,
    pub blue: Signal<Out, Bits<8>>,
    pub vid_href: Signal<Out, Bit>,
    pub vid_vsync: Signal<Out, Bit>,

    rom_c: ROM<Bits<32>, ANGLE_BITS>,
    rom_s: ROM<Bits<32>, ANGLE_BITS>,
    rom_e: ROM<Bits<32>, ANGLE_BITS>,
    vsync_d: DFF<Bit>,
    href_d1: DFF<Bit>,
    href_d2: DFF<Bit>,
    vsync_d1: DFF<Bit>,
    vsync_d2: DFF<Bit>,
    href_d3: DFF<Bit>,
    vsync_d3: DFF<Bit>,
    words: DFF<Bits<13>>,
    first_line: DFF<Bit>,
    line_on: DFF<Bit>,
    c2: DFF<Bits<32>>,
    s2: DFF<Bits<32>>,
    luma: DFF<Bits<10>>,
    /// E − ρ for the latest detection: D at the frame's first pixel.
    d_first: Signal<Local, Bits<32>>,
    x2: DFF<Bits<COORD_BITS>>,
    y2: DFF<Bits<COORD_BITS>>,
    sq_x: DFF<Bits<COORD_BITS>>,
    sq_y: DFF<Bits<COORD_BITS>>,
    d: DFF<Bits<32>>,
    d_line: DFF<Bits<32>>,
    r_out: DFF<Bits<8>>,
    g_out: DFF<Bits<8>>,
    b_out: DFF<Bits<8>>,

    y_word: Signal<Local, Bit>,
    angle_raw: Signal<Local, Bits<16>>,
    angle: Signal<Local, Bits<16>>,
    rho_line: Signal<Local, Bits<32>>,
    rho_shifted: Signal<Local, Bits<32>>,
    radius_sq: Signal<Local, Bits<{ COORD_BITS + 1 }>>,
    d_biased: Signal<Local, Bits<32>>,
    grey: Signal<Local, Bits<8>>,

    y_phase: Constant<Bit>,
    k_angles: Constant<Bits<16>>,
    round_index: Constant<Bits<16>>,
    index_shift: Constant<Bits<5>>,
    rho_shift: Constant<Bits<5>>,
    sign16: Constant<Bits<16>>,
    sext16: Constant<Bits<32>>,
    zero32: Constant<Bits<32>>,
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
    /// The threshold of the frame being drawn, taken at its first pixel.
    frame_threshold: DFF<Bits<10>>,
    grey_shift: Constant<Bits<5>>,
    grey_up: Constant<Bits<5>>,
    full: Constant<Bits<8>>,
}

fn ring(r: u32) -> (u64, u64) {
    let r2 = 2 * r as u64;
    ((r2 - 1) * (r2 - 1), (r2 + 1) * (r2 + 1))
}

impl VideoOverlay {
    pub fn new(p: &Params) -> VideoOverlay {
        let (w, h) = (p.frame.width as i64, p.frame.height as i64);
        let k = p.angles();
        let rom = |pick: fn((i64, i64, i64)) -> i64| {
            ROM::<Bits<32>, ANGLE_BITS>::from((0..1usize << ANGLE_BITS).map(|n| {
                let v = if n < k { pick(p.overlay_line(n)) } else { 0 };
                twos::<32>(v)
            }))
        };
        let bits = p.video.color_bits;
        let (v_lo, v_hi) = ring(p.region.valid_radius);
        let (i_lo, i_hi) = ring(p.inner_radius());
        let c27 = |v: u64| Constant::new(v.to_bits::<{ COORD_BITS + 1 }>());
        VideoOverlay {
            pclk: Default::default(),
            href: Default::default(),
            vsync: Default::default(),
            data: Default::default(),
            found: Default::default(),
            index_q: Default::default(),
            rho_q: Default::default(),
            threshold: Default::default(),
            red: Default::default(),
            green: Default::default(),
            blue: Default::default(),
            vid_href: Default::default(),
            vid_vsync: Default::default(),
            rom_c: rom(|t| 2 * t.0),
            rom_s: rom(|t| 2 * t.1),
            rom_e: rom(|t| t.2),
            vsync_d: Default::default(),
            href_d1: Default::default(),
            href_d2: Default::default(),
            vsync_d1: Default::default(),
            vsync_d2: Default::default(),
            href_d3: Default::default(),
            vsync_d3: Default::default(),
            words: Default::default(),
            first_line: Default::default(),
            line_on: Default::default(),
            c2: Default::default(),
            s2: Default::default(),
            d_first: Default::default(),
            luma: Default::default(),
            x2: Default::default(),
            y2: Default::default(),
            sq_x: Default::default(),
            sq_y: Default::default(),
            d: Default::default(),
            d_line: Default::default(),
            r_out: Default::default(),
            g_out: Default::default(),
            b_out: Default::default(),
            y_word: Default::default(),
            angle_raw: Default::default(),
            angle: Default::default(),
            rho_line: Default::default(),
            rho_shifted: Default::default(),
            radius_sq: Default::default(),
            d_biased: Default::default(),
            grey: Default::default(),
            y_phase: Constant::new(p.frame.yuv_order == YuvOrder::Uyvy),
            k_angles: Constant::new((k as u64).to_bits()),
            round_index: Constant::new((1u64 << (IDX_FRAC - 1)).to_bits()),
            index_shift: Constant::new((IDX_FRAC as u64).to_bits()),
            rho_shift: Constant::new(((LINE_FRAC + 1 - IDX_FRAC) as u64).to_bits()),
            sign16: Constant::new((1u64 << 15).to_bits()),
            sext16: Constant::new(0xFFFF_0000u64.to_bits()),
            zero32: Constant::new(0u64.to_bits()),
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
            frame_threshold: Default::default(),
            grey_shift: Constant::new(((10 - bits) as u64).to_bits()),
            grey_up: Constant::new(((8 - bits) as u64).to_bits()),
            full: Constant::new((((1u64 << bits) - 1) << (8 - bits)).to_bits()),
        }
    }
}

impl Logic for VideoOverlay {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            pclk,
            vsync_d,
            href_d1,
            href_d2,
            vsync_d1,
            vsync_d2,
            href_d3,
            vsync_d3,
            words,
            first_line,
            line_on,
            frame_threshold,
            c2,
            s2,
            luma,
            x2,
            y2,
            sq_x,
            sq_y,
            d,
            d_line,
            r_out,
            g_out,
            b_out
        );
        self.vsync_d.d.next = self.vsync.val();
        self.href_d1.d.next = self.href.val();
        self.href_d2.d.next = self.href_d1.q.val();
        self.vsync_d1.d.next = self.vsync.val();
        self.vsync_d2.d.next = self.vsync_d1.q.val();
        self.href_d3.d.next = self.href_d2.q.val();
        self.vsync_d3.d.next = self.vsync_d2.q.val();

        // The detected line's coefficients, by the rounded angle index (index K is
        // index 0 with ρ negated).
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
        self.d_first.next = self.rom_e.data.val() - self.rho_line.val();

        if self.vsync.val() & !self.vsync_d.q.val() {
            // A new frame: the latest detection is taken at its first pixel.
            self.first_line.d.next = true;
        }

        // Per camera word: count; a Y word is a pixel.
        self.y_word.next = self.href.val() & (self.words.q.val().get_bit(0) == self.y_phase.val());
        if self.href.val() {
            self.words.d.next = self.words.q.val() + 1;
        } else {
            self.words.d.next = 0.into();
        }
        if self.y_word.val() {
            self.luma.d.next = self.data.val();
            if self.words.q.val() < 2 {
                // The first pixel of a line.
                self.x2.d.next = self.x2_first.val();
                self.sq_x.d.next = self.sq_x_first.val();
                if self.first_line.q.val() {
                    // The frame's first pixel: take the latest detection
                    // (after the whole vertical blanking, which the
                    // post-frame work fits in).
                    self.first_line.d.next = false;
                    self.line_on.d.next = self.found.val();
                    self.frame_threshold.d.next = self.threshold.val();
                    self.c2.d.next = self.rom_c.data.val();
                    self.s2.d.next = self.rom_s.data.val();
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

        // The colour of the pixel in the registers, latched on the next word.
        self.radius_sq.next = bit_cast::<{ COORD_BITS + 1 }, COORD_BITS>(self.sq_x.q.val())
            + bit_cast::<{ COORD_BITS + 1 }, COORD_BITS>(self.sq_y.q.val());
        self.d_biased.next = self.d.q.val() + self.line_bias.val();
        self.grey.next =
            bit_cast::<8, 10>(self.luma.q.val() >> self.grey_shift.val()) << self.grey_up.val();
        if !self.y_word.val() {
            if self.line_on.q.val() & (self.d_biased.val() < self.line_span.val()) {
                self.r_out.d.next = 0.into();
                self.g_out.d.next = self.full.val();
                self.b_out.d.next = 0.into();
            } else if (self.radius_sq.val() >= self.valid_lo.val())
                & (self.radius_sq.val() <= self.valid_hi.val())
            {
                self.r_out.d.next = 0.into();
                self.g_out.d.next = 0.into();
                self.b_out.d.next = 0.into();
            } else if (self.radius_sq.val() >= self.inner_lo.val())
                & (self.radius_sq.val() <= self.inner_hi.val())
            {
                self.r_out.d.next = self.full.val();
                self.g_out.d.next = self.full.val();
                self.b_out.d.next = 0.into();
            } else if self.luma.q.val() < self.frame_threshold.q.val() {
                self.r_out.d.next = self.full.val();
                self.g_out.d.next = 0.into();
                self.b_out.d.next = 0.into();
            } else {
                self.r_out.d.next = self.grey.val();
                self.g_out.d.next = self.grey.val();
                self.b_out.d.next = self.grey.val();
            }
        }
        self.red.next = self.r_out.q.val();
        self.green.next = self.g_out.q.val();
        self.blue.next = self.b_out.q.val();
        // HREF and VSYNC delayed to the pixels: two PCLK, three when Y comes second.
        self.vid_href.next = self.href_d2.q.val();
        self.vid_vsync.next = self.vsync_d2.q.val();
        if self.y_phase.val() {
            self.vid_href.next = self.href_d3.q.val();
            self.vid_vsync.next = self.vsync_d3.q.val();
        }
    }
}
