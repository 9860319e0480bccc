//! The video output (Fig. 3B) on the camera's clock: the latest detection
//! and the binarizer's threshold handed over from the system clock, the
//! overlay drawn on the camera's pixels, and the VGA-style syncs; with
//! `video.dvi` also the DVI output (`dvi_out`), on the pixel clock.

use crate::dvi_out::DviOut;
use crate::overlay::VideoOverlay;
use crate::params::Params;
use crate::video_sync::VideoSync;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct VideoOut {
    /// The system clock, where the detection and the threshold come from.
    pub clock: Signal<In, Clock>,
    pub cam_pclk: Signal<In, Clock>,
    pub cam_href: Signal<In, Bit>,
    pub cam_vsync: Signal<In, Bit>,
    pub cam_data: Signal<In, Bits<10>>,
    /// A frame's detection is final: hand it over (once a frame).
    pub send: Signal<In, Bit>,
    pub found: Signal<In, Bit>,
    pub index_q: Signal<In, Bits<16>>,
    pub rho_q: Signal<In, Bits<16>>,
    /// The binarizer's threshold (sent when it changes).
    pub threshold: Signal<In, Bits<10>>,
    pub red: Signal<Out, Bits<8>>,
    pub green: Signal<Out, Bits<8>>,
    pub blue: Signal<Out, Bits<8>>,
    pub de: Signal<Out, Bit>,
    pub hsync: Signal<Out, Bit>,
    pub vsync: Signal<Out, Bit>,
    /// The DVI output's pixel clock and its three channels' TMDS symbols.
    pub dvi_clk: Signal<In, Clock>,
    pub tmds_blue: Signal<Out, Bits<10>>,
    pub tmds_green: Signal<Out, Bits<10>>,
    pub tmds_red: Signal<Out, Bits<10>>,

    pub overlay: VideoOverlay,
    pub dvi: DviOut,
    pub sync: VideoSync,
    /// The detection {found, index_q, rho_q} into the camera clock domain.
    pub to_video: VectorSynchronizer<Bits<33>>,
    /// The binarizer's threshold into the camera clock domain, sent when it changes.
    pub threshold_to_video: VectorSynchronizer<Bits<10>>,
    threshold_sent: DFF<Bits<10>>,
    detection_word: Signal<Local, Bits<33>>,
    found_bit: Constant<Bits<33>>,
}

impl VideoOut {
    pub fn new(p: &Params) -> VideoOut {
        VideoOut {
            clock: Default::default(),
            cam_pclk: Default::default(),
            cam_href: Default::default(),
            cam_vsync: Default::default(),
            cam_data: Default::default(),
            send: Default::default(),
            found: Default::default(),
            index_q: Default::default(),
            rho_q: Default::default(),
            threshold: Default::default(),
            red: Default::default(),
            green: Default::default(),
            blue: Default::default(),
            de: Default::default(),
            hsync: Default::default(),
            vsync: Default::default(),
            dvi_clk: Default::default(),
            tmds_blue: Default::default(),
            tmds_green: Default::default(),
            tmds_red: Default::default(),
            overlay: VideoOverlay::new(p),
            dvi: DviOut::new(p),
            sync: VideoSync::new(p),
            to_video: Default::default(),
            threshold_to_video: Default::default(),
            threshold_sent: Default::default(),
            detection_word: Default::default(),
            found_bit: Constant::new((1u64 << 32).to_bits()),
        }
    }
}

impl Logic for VideoOut {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, threshold_sent);
        self.detection_word.next =
            (bit_cast::<33, 16>(self.index_q.val()) << 16) | bit_cast::<33, 16>(self.rho_q.val());
        if self.found.val() {
            self.detection_word.next = (bit_cast::<33, 16>(self.index_q.val()) << 16)
                | bit_cast::<33, 16>(self.rho_q.val())
                | self.found_bit.val();
        }
        self.to_video.clock_in.next = self.clock.val();
        self.to_video.clock_out.next = self.cam_pclk.val();
        self.to_video.sig_in.next = self.detection_word.val();
        self.to_video.send.next = self.send.val() & !self.to_video.busy.val();
        self.overlay.pclk.next = self.cam_pclk.val();
        self.overlay.href.next = self.cam_href.val();
        self.overlay.vsync.next = self.cam_vsync.val();
        self.overlay.data.next = self.cam_data.val();
        self.overlay.found.next = self.to_video.sig_out.val().get_bit(32);
        self.overlay.index_q.next = bit_cast::<16, 33>(self.to_video.sig_out.val() >> 16);
        self.overlay.rho_q.next = bit_cast::<16, 33>(self.to_video.sig_out.val());
        self.threshold_to_video.clock_in.next = self.clock.val();
        self.threshold_to_video.clock_out.next = self.cam_pclk.val();
        self.threshold_to_video.sig_in.next = self.threshold.val();
        self.threshold_to_video.send.next = (self.threshold.val() != self.threshold_sent.q.val())
            & !self.threshold_to_video.busy.val();
        if self.threshold_to_video.send.val() {
            self.threshold_sent.d.next = self.threshold.val();
        }
        self.overlay.threshold.next = self.threshold_to_video.sig_out.val();
        self.red.next = self.overlay.red.val();
        self.green.next = self.overlay.green.val();
        self.blue.next = self.overlay.blue.val();
        self.sync.pclk.next = self.cam_pclk.val();
        self.sync.de.next = self.overlay.vid_href.val();
        self.sync.vsync.next = self.overlay.vid_vsync.val();
        self.de.next = self.overlay.vid_href.val();
        self.hsync.next = self.sync.hsync_out.val();
        self.vsync.next = self.sync.vsync_out.val();
        self.dvi.cam_pclk.next = self.cam_pclk.val();
        self.dvi.vid_href.next = self.overlay.vid_href.val();
        self.dvi.vid_vsync.next = self.overlay.vid_vsync.val();
        self.dvi.object.next = self.overlay.object.val();
        self.dvi.found.next = self.overlay.drawn_found.val();
        self.dvi.c2.next = self.overlay.drawn_c2.val();
        self.dvi.s2.next = self.overlay.drawn_s2.val();
        self.dvi.d_first.next = self.overlay.drawn_d_first.val();
        self.dvi.pix_clk.next = self.dvi_clk.val();
        self.tmds_blue.next = self.dvi.tmds_blue.val();
        self.tmds_green.next = self.dvi.tmds_green.val();
        self.tmds_red.next = self.dvi.tmds_red.val();
    }
}
