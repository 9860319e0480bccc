//! The DVI output (`video.dvi`; the ULX3S's GPDI port): the overlay of each
//! camera frame sent at `Params::dvi_timing` on the board's 25 MHz pixel
//! clock, TMDS-encoded, each camera frame shown for about two monitor frames.
//!
//! On the camera's clock the overlay's object bit of each pixel of even
//! column and even line (a bit for each 2x2 block: a quarter of the block
//! RAM, which the placed chip's 100 MHz needs) is written to one of the
//! frame store's three buffers, in turn. A frame written
//! whole is published to the pixel clock (a handshake synchronizer) with
//! the detection the overlay drew on it; a frame cut short is written over.
//! On the pixel clock each monitor frame shows the latest published buffer,
//! taken in its last blanking clock: object pixels red, the others white,
//! the line and the circles painted by a `Painter` of its own (the picture
//! `perch_sim::model::overlay::dvi_pixels` draws); black until a frame is
//! published. A monitor frame lasts less than a camera frame, so the buffer
//! being read is never the one being written: the writer takes the buffer
//! after the latest, and the reader holds the latest or the one before.
//! The symbols leave three pixel clocks after the counters (store and
//! painter, colour, encoder); the serializer is the board top's.

use crate::frame_store::{FrameStore, STORE_ADDR_BITS};
use crate::painter::Painter;
use crate::params::{Params, VGA_640X480_60};
use crate::tmds::TmdsEncoder;
use rust_hdl::prelude::*;

/// Bits of the word published to the pixel clock.
const PUBLISHED_BITS: usize = 99;

/// Bits of the pixel clock's position counters (800 pixel clocks a line, 525 lines).
const POS_BITS: usize = 10;

#[derive(LogicBlock)]
pub struct DviOut {
    pub cam_pclk: Signal<In, Clock>,
    /// The overlay's framing of its pixels (a pixel every two PCLK while high) ...
    pub vid_href: Signal<In, Bit>,
    pub vid_vsync: Signal<In, Bit>,
    /// ... whether each is an object pixel ...
    pub object: Signal<In, Bit>,
    /// ... and the line it draws on the frame (its painter's, taken at the
    /// frame's first pixel: drawn at all, 2C, 2S, D at the first pixel).
    pub found: Signal<In, Bit>,
    pub c2: Signal<In, Bits<32>>,
    pub s2: Signal<In, Bits<32>>,
    pub d_first: Signal<In, Bits<32>>,

    pub pix_clk: Signal<In, Clock>,
    pub tmds_blue: Signal<Out, Bits<10>>,
    pub tmds_green: Signal<Out, Bits<10>>,
    pub tmds_red: Signal<Out, Bits<10>>,

    pub store: FrameStore,
    /// {buffer + 1 (2 bits; 0: none yet), found, 2C, 2S, D} into the pixel
    /// clock domain.
    pub to_pixels: VectorSynchronizer<Bits<PUBLISHED_BITS>>,
    pub painter: Painter,
    pub blue: TmdsEncoder,
    pub green: TmdsEncoder,
    pub red: TmdsEncoder,

    // The camera's side.
    vsync_seen: DFF<Bit>,
    phase: DFF<Bit>,
    write_buffer: DFF<Bits<2>>,
    write_base: DFF<Bits<STORE_ADDR_BITS>>,
    written: DFF<Bits<STORE_ADDR_BITS>>,
    /// The pixel's column and line are odd (only even ones are stored).
    col_odd: DFF<Bit>,
    row_odd: DFF<Bit>,
    href_seen: DFF<Bit>,
    /// The frame in the write buffer is whole (and published): the next
    /// frame takes the next buffer. The buffer advances at the next frame's
    /// start, not at once, because the synchronizer reads its input again
    /// when it finishes the handshake.
    frame_whole: DFF<Bit>,
    write_now: Signal<Local, Bit>,
    last_pixel: Signal<Local, Bit>,
    published: Signal<Local, Bits<PUBLISHED_BITS>>,
    code_found: Signal<Local, Bits<3>>,

    // The pixel clock's side.
    h: DFF<Bits<POS_BITS>>,
    v: DFF<Bits<POS_BITS>>,
    shown: DFF<Bits<PUBLISHED_BITS>>,
    read_at: DFF<Bits<STORE_ADDR_BITS>>,
    /// The stored row the line reads (each is read for two lines).
    row_start: DFF<Bits<STORE_ADDR_BITS>>,
    active_d: DFF<Bit>,
    hsync_d: DFF<Bit>,
    vsync_d: DFF<Bit>,
    de_out: DFF<Bit>,
    hsync_out: DFF<Bit>,
    vsync_out: DFF<Bit>,
    r_out: DFF<Bits<8>>,
    g_out: DFF<Bits<8>>,
    b_out: DFF<Bits<8>>,
    active: Signal<Local, Bit>,
    frame_end: Signal<Local, Bit>,
    next_base: Signal<Local, Bits<STORE_ADDR_BITS>>,
    hsync_level: Signal<Local, Bit>,
    vsync_level: Signal<Local, Bit>,

    enabled: Constant<Bit>,
    frame_pixels: Constant<Bits<STORE_ADDR_BITS>>,
    base1: Constant<Bits<STORE_ADDR_BITS>>,
    base2: Constant<Bits<STORE_ADDR_BITS>>,
    width: Constant<Bits<POS_BITS>>,
    h_last_active: Constant<Bits<POS_BITS>>,
    height: Constant<Bits<POS_BITS>>,
    h_last: Constant<Bits<POS_BITS>>,
    v_last: Constant<Bits<POS_BITS>>,
    hsync_from: Constant<Bits<POS_BITS>>,
    hsync_to: Constant<Bits<POS_BITS>>,
    vsync_from: Constant<Bits<POS_BITS>>,
    vsync_to: Constant<Bits<POS_BITS>>,
    sync_low: Constant<Bit>,
    full: Constant<Bits<8>>,
}

impl DviOut {
    pub fn new(p: &Params) -> DviOut {
        // Without `video.dvi` the logic is dead (its outputs constant): any
        // frame size then takes VESA's timing, which the counters hold.
        let t = if p.video.dvi {
            p.dvi_timing()
        } else {
            VGA_640X480_60
        };
        // Stored bits per frame: one per 2x2 block of pixels.
        let pixels = (t.h_active / 2 * (t.v_active / 2)) as u64;
        let pos = |v: usize| Constant::new((v as u64).to_bits::<POS_BITS>());
        let addr = |v: u64| Constant::new(v.to_bits::<STORE_ADDR_BITS>());
        DviOut {
            cam_pclk: Default::default(),
            vid_href: Default::default(),
            vid_vsync: Default::default(),
            object: Default::default(),
            found: Default::default(),
            c2: Default::default(),
            s2: Default::default(),
            d_first: Default::default(),
            pix_clk: Default::default(),
            tmds_blue: Default::default(),
            tmds_green: Default::default(),
            tmds_red: Default::default(),
            store: FrameStore::new(p),
            to_pixels: Default::default(),
            painter: Painter::new(p),
            blue: Default::default(),
            green: Default::default(),
            red: Default::default(),
            vsync_seen: Default::default(),
            phase: Default::default(),
            write_buffer: Default::default(),
            write_base: Default::default(),
            written: Default::default(),
            col_odd: Default::default(),
            row_odd: Default::default(),
            href_seen: Default::default(),
            frame_whole: Default::default(),
            write_now: Default::default(),
            last_pixel: Default::default(),
            published: Default::default(),
            code_found: Default::default(),
            h: Default::default(),
            v: Default::default(),
            shown: Default::default(),
            read_at: Default::default(),
            row_start: Default::default(),
            active_d: Default::default(),
            hsync_d: Default::default(),
            vsync_d: Default::default(),
            de_out: Default::default(),
            hsync_out: Default::default(),
            vsync_out: Default::default(),
            r_out: Default::default(),
            g_out: Default::default(),
            b_out: Default::default(),
            active: Default::default(),
            frame_end: Default::default(),
            next_base: Default::default(),
            hsync_level: Default::default(),
            vsync_level: Default::default(),
            enabled: Constant::new(p.video.dvi),
            frame_pixels: addr(pixels),
            base1: addr(pixels),
            base2: addr(2 * pixels),
            width: pos(t.h_active),
            h_last_active: pos(t.h_active - 1),
            height: pos(t.v_active),
            h_last: pos(t.h_total() - 1),
            v_last: pos(t.v_total() - 1),
            hsync_from: pos(t.h_active + t.h_front),
            hsync_to: pos(t.h_active + t.h_front + t.h_sync),
            vsync_from: pos(t.v_active + t.v_front),
            vsync_to: pos(t.v_active + t.v_front + t.v_sync),
            sync_low: Constant::new(t.sync_low),
            full: Constant::new(0xFFu64.to_bits()),
        }
    }
}

impl Logic for DviOut {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            cam_pclk,
            vsync_seen,
            phase,
            write_buffer,
            write_base,
            written,
            frame_whole,
            col_odd,
            row_odd,
            href_seen
        );
        dff_setup!(
            self, pix_clk, h, v, shown, read_at, row_start, active_d, hsync_d, vsync_d, de_out,
            hsync_out, vsync_out, r_out, g_out, b_out
        );

        // The camera's side: a pixel every two PCLK while the overlay's HREF is high.
        self.vsync_seen.d.next = self.vid_vsync.val();
        if self.vid_href.val() {
            self.phase.d.next = !self.phase.q.val();
        } else {
            self.phase.d.next = false;
        }
        // Only the pixels of even column and even line are stored.
        self.href_seen.d.next = self.vid_href.val();
        if self.vid_href.val() & !self.phase.q.val() {
            self.col_odd.d.next = !self.col_odd.q.val();
        }
        if !self.vid_href.val() {
            self.col_odd.d.next = false;
        }
        if !self.vid_href.val() & self.href_seen.q.val() {
            self.row_odd.d.next = !self.row_odd.q.val();
        }
        self.write_now.next = self.vid_href.val()
            & !self.phase.q.val()
            & !self.col_odd.q.val()
            & !self.row_odd.q.val()
            & (self.written.q.val() < self.frame_pixels.val());
        self.last_pixel.next =
            self.write_now.val() & ((self.written.q.val() + 1) == self.frame_pixels.val());
        self.store.write_clock.next = self.cam_pclk.val();
        self.store.write_address.next = self.write_base.q.val() + self.written.q.val();
        self.store.write_data.next = self.object.val();
        self.store.write_enable.next = self.write_now.val();
        if self.write_now.val() {
            self.written.d.next = self.written.q.val() + 1;
        }
        if self.last_pixel.val() {
            self.frame_whole.d.next = true;
        }
        if self.vid_vsync.val() & !self.vsync_seen.q.val() {
            // A new frame, written from its start: into the next buffer, in
            // turn, when the last one was whole (else over it: a frame cut
            // short is never shown).
            self.written.d.next = 0.into();
            self.row_odd.d.next = false;
            self.frame_whole.d.next = false;
            if self.frame_whole.q.val() {
                if self.write_buffer.q.val() == 2 {
                    self.write_buffer.d.next = 0.into();
                    self.write_base.d.next = 0.into();
                } else if self.write_buffer.q.val() == 1 {
                    self.write_buffer.d.next = 2.into();
                    self.write_base.d.next = self.base2.val();
                } else {
                    self.write_buffer.d.next = 1.into();
                    self.write_base.d.next = self.base1.val();
                }
            }
        }
        self.code_found.next = bit_cast::<3, 2>(self.write_buffer.q.val() + 1) << 1;
        if self.found.val() {
            self.code_found.next = (bit_cast::<3, 2>(self.write_buffer.q.val() + 1) << 1) | 1;
        }
        self.published.next = (bit_cast::<PUBLISHED_BITS, 3>(self.code_found.val()) << 96)
            | (bit_cast::<PUBLISHED_BITS, 32>(self.c2.val()) << 64)
            | (bit_cast::<PUBLISHED_BITS, 32>(self.s2.val()) << 32)
            | bit_cast::<PUBLISHED_BITS, 32>(self.d_first.val());
        self.to_pixels.clock_in.next = self.cam_pclk.val();
        self.to_pixels.clock_out.next = self.pix_clk.val();
        self.to_pixels.sig_in.next = self.published.val();
        self.to_pixels.send.next = self.last_pixel.val() & !self.to_pixels.busy.val();

        // The pixel clock's side: the position, and the latest buffer taken
        // in the frame's last clock.
        self.frame_end.next =
            (self.h.q.val() == self.h_last.val()) & (self.v.q.val() == self.v_last.val());
        if self.h.q.val() == self.h_last.val() {
            self.h.d.next = 0.into();
            if self.v.q.val() == self.v_last.val() {
                self.v.d.next = 0.into();
            } else {
                self.v.d.next = self.v.q.val() + 1;
            }
        } else {
            self.h.d.next = self.h.q.val() + 1;
        }
        // Buffer codes 1, 2, 3 (bits 97 and 98): bases 0, one frame, two.
        self.next_base.next = 0.into();
        if self.to_pixels.sig_out.val().get_bit(98) {
            self.next_base.next = self.base1.val();
            if self.to_pixels.sig_out.val().get_bit(97) {
                self.next_base.next = self.base2.val();
            }
        }
        if self.frame_end.val() {
            self.shown.d.next = self.to_pixels.sig_out.val();
            self.read_at.d.next = self.next_base.val();
            self.row_start.d.next = self.next_base.val();
        }
        // Each stored bit is a 2x2 block: the next bit after an odd column;
        // at a line's end the same row again after an even line, the next after an odd one.
        self.active.next =
            (self.h.q.val() < self.width.val()) & (self.v.q.val() < self.height.val());
        if self.active.val() & self.h.q.val().get_bit(0) {
            self.read_at.d.next = self.read_at.q.val() + 1;
            if self.h.q.val() == self.h_last_active.val() {
                if self.v.q.val().get_bit(0) {
                    self.row_start.d.next = self.read_at.q.val() + 1;
                } else {
                    self.read_at.d.next = self.row_start.q.val();
                }
            }
        }
        self.store.read_clock.next = self.pix_clk.val();
        self.store.read_address.next = self.read_at.q.val();
        self.painter.clock.next = self.pix_clk.val();
        self.painter.step.next = self.active.val();
        self.painter.line_start.next = self.h.q.val() == 0;
        self.painter.frame_start.next = self.v.q.val() == 0;
        self.painter.found.next = self.shown.q.val().get_bit(96);
        self.painter.c2_in.next = bit_cast::<32, PUBLISHED_BITS>(self.shown.q.val() >> 64);
        self.painter.s2_in.next = bit_cast::<32, PUBLISHED_BITS>(self.shown.q.val() >> 32);
        self.painter.d_first.next = bit_cast::<32, PUBLISHED_BITS>(self.shown.q.val());
        self.hsync_level.next = ((self.h.q.val() >= self.hsync_from.val())
            & (self.h.q.val() < self.hsync_to.val()))
            != self.sync_low.val();
        // VSYNC's edges on HSYNC's leading edge (CEA-861; `VideoTiming::at`).
        self.vsync_level.next = (((self.v.q.val() > self.vsync_from.val())
            | ((self.v.q.val() == self.vsync_from.val())
                & (self.h.q.val() >= self.hsync_from.val())))
            & ((self.v.q.val() < self.vsync_to.val())
                | ((self.v.q.val() == self.vsync_to.val())
                    & (self.h.q.val() < self.hsync_from.val()))))
            != self.sync_low.val();
        self.active_d.d.next = self.active.val();
        self.hsync_d.d.next = self.hsync_level.val();
        self.vsync_d.d.next = self.vsync_level.val();

        // A clock later: the store's bit and the painter's geometry of the pixel.
        self.de_out.d.next = self.active_d.q.val();
        self.hsync_out.d.next = self.hsync_d.q.val();
        self.vsync_out.d.next = self.vsync_d.q.val();
        if !self.shown.q.val().get_bit(97) & !self.shown.q.val().get_bit(98) {
            self.r_out.d.next = 0.into();
            self.g_out.d.next = 0.into();
            self.b_out.d.next = 0.into();
        } else if self.painter.on_line.val() {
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
        } else if self.store.read_data.val() {
            self.r_out.d.next = self.full.val();
            self.g_out.d.next = 0.into();
            self.b_out.d.next = 0.into();
        } else {
            self.r_out.d.next = self.full.val();
            self.g_out.d.next = self.full.val();
            self.b_out.d.next = self.full.val();
        }

        // The encoders: HSYNC and VSYNC on blue's control bits.
        self.blue.clock.next = self.pix_clk.val();
        self.green.clock.next = self.pix_clk.val();
        self.red.clock.next = self.pix_clk.val();
        self.blue.de.next = self.de_out.q.val();
        self.green.de.next = self.de_out.q.val();
        self.red.de.next = self.de_out.q.val();
        self.blue.c0.next = self.hsync_out.q.val();
        self.blue.c1.next = self.vsync_out.q.val();
        self.green.c0.next = false;
        self.green.c1.next = false;
        self.red.c0.next = false;
        self.red.c1.next = false;
        self.blue.data.next = self.b_out.q.val();
        self.green.data.next = self.g_out.q.val();
        self.red.data.next = self.r_out.q.val();
        // Without `video.dvi` the outputs are constant and synthesis drops the rest.
        self.tmds_blue.next = 0.into();
        self.tmds_green.next = 0.into();
        self.tmds_red.next = 0.into();
        if self.enabled.val() {
            self.tmds_blue.next = self.blue.symbol.val();
            self.tmds_green.next = self.green.symbol.val();
            self.tmds_red.next = self.red.symbol.val();
        }
    }
}
