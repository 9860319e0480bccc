//! The video overlay (Fig. 3B), in the camera's clock domain: every camera
//! pixel leaves as RGB for two PCLK, from two PCLK after its Y word, with
//! HREF and VSYNC delayed to frame the pixels (two PCLK; three for UYVY,
//! whose lines start with a chroma word): grey image, object pixels red, the detected line green,
//! the valid circle black, the inner circle yellow (that order of priority).
//!
//! The rings and the line are the painter's (`painter`), through the lens
//! when there is one. The detection result (from the
//! system clock domain, through a handshake synchronizer in the top) is taken
//! at each frame's first pixel, so a frame is drawn with one result
//! throughout: the one the chip finished in the vertical blanking before;
//! object pixels are drawn with the binarizer's threshold, taken likewise.

use crate::painter::{LineCoefficients, Painter};
use crate::params::{Params, YuvOrder};
use rust_hdl::prelude::*;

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
    /// The pixel leaving is an object pixel (below the frame's threshold).
    pub object: Signal<Out, Bit>,
    /// The line drawn on the frame (the painter's, taken at its first pixel).
    pub drawn_found: Signal<Out, Bit>,
    pub drawn_c2: Signal<Out, Bits<32>>,
    pub drawn_s2: Signal<Out, Bits<32>>,
    pub drawn_d_first: Signal<Out, Bits<32>>,

    pub line: LineCoefficients,
    pub painter: Painter,
    vsync_d: DFF<Bit>,
    href_d1: DFF<Bit>,
    href_d2: DFF<Bit>,
    vsync_d1: DFF<Bit>,
    vsync_d2: DFF<Bit>,
    href_d3: DFF<Bit>,
    vsync_d3: DFF<Bit>,
    words: DFF<Bits<13>>,
    first_line: DFF<Bit>,
    luma: DFF<Bits<10>>,
    r_out: DFF<Bits<8>>,
    g_out: DFF<Bits<8>>,
    b_out: DFF<Bits<8>>,
    object_out: DFF<Bit>,

    y_word: Signal<Local, Bit>,
    grey: Signal<Local, Bits<8>>,

    y_phase: Constant<Bit>,
    /// The threshold of the frame being drawn, taken at its first pixel.
    frame_threshold: DFF<Bits<10>>,
    grey_shift: Constant<Bits<5>>,
    grey_up: Constant<Bits<5>>,
    full: Constant<Bits<8>>,
}

impl VideoOverlay {
    pub fn new(p: &Params) -> VideoOverlay {
        let bits = p.video.color_bits;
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
            object: Default::default(),
            drawn_found: Default::default(),
            drawn_c2: Default::default(),
            drawn_s2: Default::default(),
            drawn_d_first: Default::default(),
            line: LineCoefficients::new(p),
            painter: Painter::through_lens(p),
            vsync_d: Default::default(),
            href_d1: Default::default(),
            href_d2: Default::default(),
            vsync_d1: Default::default(),
            vsync_d2: Default::default(),
            href_d3: Default::default(),
            vsync_d3: Default::default(),
            words: Default::default(),
            first_line: Default::default(),
            luma: Default::default(),
            r_out: Default::default(),
            g_out: Default::default(),
            b_out: Default::default(),
            object_out: Default::default(),
            y_word: Default::default(),
            grey: Default::default(),
            y_phase: Constant::new(p.frame.yuv_order == YuvOrder::Uyvy),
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
            frame_threshold,
            luma,
            r_out,
            g_out,
            b_out,
            object_out
        );
        self.vsync_d.d.next = self.vsync.val();
        self.href_d1.d.next = self.href.val();
        self.href_d2.d.next = self.href_d1.q.val();
        self.vsync_d1.d.next = self.vsync.val();
        self.vsync_d2.d.next = self.vsync_d1.q.val();
        self.href_d3.d.next = self.href_d2.q.val();
        self.vsync_d3.d.next = self.vsync_d2.q.val();

        if self.vsync.val() & !self.vsync_d.q.val() {
            // A new frame: the latest detection is taken at its first pixel.
            self.first_line.d.next = true;
        }

        // Per camera word: count; a Y word is a pixel, painted by the painter
        // (the first of a line while the word count is below 2; the frame's
        // first takes the latest detection, after the whole vertical
        // blanking, which the post-frame work fits in).
        self.y_word.next = self.href.val() & (self.words.q.val().get_bit(0) == self.y_phase.val());
        if self.href.val() {
            self.words.d.next = self.words.q.val() + 1;
        } else {
            self.words.d.next = 0.into();
        }
        self.painter.clock.next = self.pclk.val();
        self.painter.step.next = self.y_word.val();
        self.painter.line_start.next = self.words.q.val() < 2;
        self.painter.frame_start.next = self.first_line.q.val();
        self.line.index_q.next = self.index_q.val();
        self.line.rho_q.next = self.rho_q.val();
        self.painter.found.next = self.found.val();
        self.painter.c2_in.next = self.line.c2.val();
        self.painter.s2_in.next = self.line.s2.val();
        self.painter.d_first.next = self.line.d_first.val();
        if self.y_word.val() {
            self.luma.d.next = self.data.val();
            if (self.words.q.val() < 2) & self.first_line.q.val() {
                self.first_line.d.next = false;
                self.frame_threshold.d.next = self.threshold.val();
            }
        }

        // The colour of the pixel in the registers, latched on the next word.
        self.grey.next =
            bit_cast::<8, 10>(self.luma.q.val() >> self.grey_shift.val()) << self.grey_up.val();
        if !self.y_word.val() {
            self.object_out.d.next = self.luma.q.val() < self.frame_threshold.q.val();
            if self.painter.on_line.val() {
                self.r_out.d.next = 0.into();
                self.g_out.d.next = self.full.val();
                self.b_out.d.next = 0.into();
            } else if self.painter.on_valid.val() {
                self.r_out.d.next = 0.into();
                self.g_out.d.next = 0.into();
                self.b_out.d.next = 0.into();
            } else if self.painter.on_inner.val() {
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
        self.object.next = self.object_out.q.val();
        self.drawn_found.next = self.painter.frame_found.val();
        self.drawn_c2.next = self.painter.frame_c2.val();
        self.drawn_s2.next = self.painter.frame_s2.val();
        self.drawn_d_first.next = self.painter.frame_d_first.val();
        // HREF and VSYNC delayed to the pixels: two PCLK, three when Y comes second.
        self.vid_href.next = self.href_d2.q.val();
        self.vid_vsync.next = self.vsync_d2.q.val();
        if self.y_phase.val() {
            self.vid_href.next = self.href_d3.q.val();
            self.vid_vsync.next = self.vsync_d3.q.val();
        }
    }
}
