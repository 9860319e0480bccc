//! The video output with `video.dvi` in rust-hdl simulation: the camera's
//! pixels and the DVI output's pixel clock stepped together (a pixel clock
//! per camera word: a monitor frame of the reduced chips is shorter than a
//! camera frame, as the triple buffer needs), the system clock beside them
//! to hand each frame's detection over in the blanking before it.

use super::tick;
use crate::frame::Frame;
use crate::model::extract::Extraction;
use crate::stimulus::{camera_lines, dvp_stream, CameraTiming};
use perch_hdl::video_out::VideoOut;
use perch_hdl::Params;
use rust_hdl::prelude::*;

/// One clock of each domain, in turn.
fn step(uut: &mut VideoOut) {
    tick(uut, |u| &mut u.clock);
    tick(uut, |u| &mut u.cam_pclk);
    tick(uut, |u| &mut u.dvi_clk);
}

/// Stream each frame (with its binarizer threshold and the detection to
/// draw on it, handed over before the frame) and then `tail` pixel clocks
/// more; the DVI output's symbols, [blue, green, red], one per pixel clock
/// from the first.
pub fn run_dvi(params: &Params, frames: &[(Frame, u32, Extraction)], tail: usize) -> Vec<[u16; 3]> {
    let mut uut = VideoOut::new(params);
    uut.connect_all();
    let timing = CameraTiming::short(0);
    let mut out = vec![];
    let mut sample = |u: &VideoOut| {
        out.push(
            [u.tmds_blue.val(), u.tmds_green.val(), u.tmds_red.val()].map(|s| s.index() as u16),
        )
    };
    for (frame, threshold, detection) in frames {
        uut.threshold.next = (*threshold as u64).to_bits();
        uut.found.next = detection.found;
        uut.index_q.next = (detection.index_q as u64).to_bits();
        uut.rho_q.next = ((detection.rho_q as i64 as u64) & 0xFFFF).to_bits();
        uut.send.next = true;
        step(&mut uut);
        sample(&uut);
        uut.send.next = false;
        for c in dvp_stream(&camera_lines(params, std::slice::from_ref(frame)), &timing) {
            uut.cam_vsync.next = c.vsync;
            uut.cam_href.next = c.href;
            uut.cam_data.next = (c.data as u64).to_bits();
            step(&mut uut);
            sample(&uut);
        }
    }
    for _ in 0..tail {
        step(&mut uut);
        sample(&uut);
    }
    out
}
