//! The video overlay in rust-hdl simulation on the camera clock.

use super::tick;
use crate::frame::Frame;
use crate::model::extract::Extraction;
use crate::stimulus::{camera_lines, dvp_stream, CameraTiming};
use perch_hdl::overlay::VideoOverlay;
use perch_hdl::Params;
use rust_hdl::prelude::*;

/// Stream each frame (with the binarizer's threshold and the detection to
/// draw) and collect the RGB pixels the overlay puts out while its delayed
/// HREF is high, one per pixel.
pub fn run_overlay(params: &Params, frames: &[(Frame, u32, Extraction)]) -> Vec<Vec<[u8; 3]>> {
    let mut uut = VideoOverlay::new(params);
    uut.connect_all();
    // Only the PCLK edges matter here (the overlay runs on PCLK alone).
    let timing = CameraTiming::short(0);
    let mut out = vec![];
    for (frame, threshold, detection) in frames {
        uut.threshold.next = (*threshold as u64).to_bits();
        uut.found.next = detection.found;
        uut.index_q.next = (detection.index_q as u64).to_bits();
        uut.rho_q.next = ((detection.rho_q as i64 as u64) & 0xFFFF).to_bits();
        let mut pixels = vec![];
        let mut phase = 0usize;
        for c in dvp_stream(&camera_lines(params, std::slice::from_ref(frame)), &timing) {
            uut.vsync.next = c.vsync;
            uut.href.next = c.href;
            uut.data.next = (c.data as u64).to_bits();
            tick(&mut uut, |u| &mut u.pclk);
            if uut.vid_href.val() {
                if phase % 2 == 0 {
                    pixels.push(
                        [uut.red.val(), uut.green.val(), uut.blue.val()].map(|v| v.index() as u8),
                    );
                }
                phase += 1;
            } else {
                phase = 0;
            }
        }
        out.push(pixels);
    }
    out
}
