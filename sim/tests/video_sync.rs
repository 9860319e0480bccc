//! The video sync block against its model, PCLK by PCLK: HSYNC and VSYNC
//! on lines of the camera's timing, a line a fault cut short, and the
//! vertical blanking where HSYNC runs on at the measured line period.

use perch_hdl::video_sync::VideoSync;
use perch_hdl::Params;
use perch_sim::harness::tick;
use perch_sim::model::video_sync::sync;
use rust_hdl::prelude::*;

/// Data enable and VSYNC for two frames of `lines` lines of 2·W PCLK with
/// `blank` PCLK between them, the third line of the first frame cut to
/// half, and a vertical blanking of five line periods with VSYNC in it.
fn stimulus(p: &Params, lines: usize, blank: usize) -> (Vec<bool>, Vec<bool>) {
    let whole = 2 * p.frame.width as usize;
    let (mut de, mut vsync) = (vec![false; 40], vec![false; 40]);
    for frame in 0..2 {
        for line in 0..lines {
            let high = if frame == 0 && line == 2 {
                whole / 2
            } else {
                whole
            };
            de.extend(std::iter::repeat_n(true, high));
            de.extend(std::iter::repeat_n(false, blank + whole - high));
        }
        let vblank = 5 * (whole + blank);
        de.extend(std::iter::repeat_n(false, vblank));
        vsync.resize(de.len() - vblank, false);
        vsync.extend((0..vblank).map(|i| (whole + blank..2 * (whole + blank)).contains(&i)));
    }
    (de, vsync)
}

fn run(p: &Params, de: &[bool], vsync: &[bool]) -> (Vec<bool>, Vec<bool>) {
    let mut uut = VideoSync::new(p);
    uut.connect_all();
    let (mut h, mut v) = (vec![], vec![]);
    for t in 0..de.len() {
        uut.de.next = de[t];
        uut.vsync.next = vsync[t];
        assert!(simulate(&mut uut, 1000), "logic did not settle");
        h.push(uut.hsync_out.val());
        v.push(uut.vsync_out.val());
        tick(&mut uut, |u| &mut u.pclk);
    }
    (h, v)
}

/// Every PCLK equal, and the pulses counted: in the first timing the
/// whole pulse fits each line's blanking; in the second (the default
/// pulse on short lines) it is cut where the line period ends, and there
/// are none in the lines' blanking, which is shorter than the front porch.
#[test]
fn the_sync_block_equals_its_model_pclk_by_pclk() {
    for (front, width, active_low, want_fit) in [(2, 6, true, true), (16, 96, false, false)] {
        let mut p = perch_sim::configs::chip_64x48();
        p.video.hsync_front_px = front;
        p.video.hsync_width_px = width;
        p.video.hsync_active_low = active_low;
        p.validate().unwrap();
        let blank = 32;
        let (de, vsync) = stimulus(&p, 6, blank);
        let (hw_h, hw_v) = run(&p, &de, &vsync);
        let (model_h, model_v) = sync(&p, &de, &vsync);
        for t in 0..de.len() {
            assert_eq!(
                (hw_h[t], hw_v[t]),
                (model_h[t], model_v[t]),
                "PCLK {t} (front {front}, width {width})"
            );
        }
        // Pulses and their lengths, read off the model's output.
        let on: Vec<bool> = model_h.iter().map(|&s| s ^ active_low).collect();
        let mut pulses = vec![];
        let mut len = 0;
        for &s in &on {
            if s {
                len += 1;
            } else if len > 0 {
                pulses.push(len);
                len = 0;
            }
        }
        let full = 2 * width as usize;
        let line = 2 * p.frame.width as usize + blank;
        println!(
            "front {front} width {width}: {} pulses {pulses:?}",
            pulses.len()
        );
        if want_fit {
            // One per line of both frames (the cut line's included) plus the
            // blanking's run-on and the pulse before the first line, all whole.
            assert!(pulses.len() >= 12, "{pulses:?}");
            assert!(pulses.iter().all(|&l| l == full), "{pulses:?}");
        } else {
            // None in a whole line's blanking (shorter than the front
            // porch); in the vertical blanking each is cut at the line
            // period; the cut line's and the one before the first line end
            // where a line begins.
            let cut = (line - 2 * front as usize).min(full);
            assert!(
                pulses.iter().filter(|&&l| l == cut).count() >= 8,
                "{pulses:?}"
            );
            assert!(pulses.iter().all(|&l| l <= cut), "{pulses:?}");
        }
    }
}
