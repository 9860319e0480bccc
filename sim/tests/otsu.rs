//! Otsu's unit (rust-hdl) against the model's Otsu threshold, frame by frame:
//! the threshold each frame is binarized with and the one it leaves, aborted
//! frames, reset, and the pass within its clock bound.

use perch_hdl::otsu::pass_clocks;
use perch_hdl::{Params, ThresholdMode};
use perch_sim::configs::small_160x120 as small;
use perch_sim::harness::otsu::{run_otsu, OtsuInput};
use perch_sim::model::otsu::{next_threshold, Histogram, Threshold};
use perch_sim::scene::{synthesize, SceneKind};
use perch_sim::Frame;

fn otsu_params() -> Params {
    let mut p = small();
    p.binarize.mode = ThresholdMode::Otsu;
    p
}

fn frames(p: &Params) -> Vec<Frame> {
    let (w, h) = (p.frame.width as usize, p.frame.height as usize);
    let mut v: Vec<Frame> = [
        SceneKind::Dusk,
        SceneKind::Haze,
        SceneKind::Clean,
        SceneKind::EmptySky,
        SceneKind::Noisy,
        SceneKind::ClutterOnly,
    ]
    .iter()
    .enumerate()
    .map(|(i, &k)| synthesize(p, k, i as u64).frame)
    .collect();
    // Flat (no split at all), and two levels too close for the contrast.
    v.push(Frame::filled(w, h, 500));
    let mut close = Frame::filled(w, h, 600);
    close.y.iter_mut().step_by(3).for_each(|y| *y = 560);
    v.push(close);
    v
}

/// The model's thresholds through a sequence: (used, next) per frame.
fn model_chain(p: &Params, inputs: &[OtsuInput]) -> Vec<(Threshold, Threshold)> {
    let mut current = Threshold::configured(p);
    let mut out = vec![];
    for input in inputs {
        match input {
            OtsuInput::Reset => current = Threshold::configured(p),
            OtsuInput::Frame { y, whole } => {
                let f = Frame::new(p.frame.width as usize, p.frame.height as usize, y.clone());
                let used = current;
                if *whole {
                    current = next_threshold(p, &Histogram::of(&f));
                }
                out.push((used, current));
            }
        }
    }
    out
}

fn check(p: &Params, inputs: &[OtsuInput]) {
    let got = run_otsu(p, inputs);
    let want = model_chain(p, inputs);
    assert_eq!(got.len(), want.len());
    for (i, (g, w)) in got.iter().zip(&want).enumerate() {
        assert_eq!((g.used, g.next), *w, "frame {i}");
        assert!(g.cycles <= pass_clocks(p), "frame {i}: {} clocks", g.cycles);
    }
}

#[test]
fn thresholds_equal_the_model_frame_by_frame() {
    let p = otsu_params();
    let inputs: Vec<OtsuInput> = frames(&p)
        .into_iter()
        .map(|f| OtsuInput::Frame {
            y: f.y,
            whole: true,
        })
        .collect();
    let want = model_chain(&p, &inputs);
    // The sequence exercises Otsu's thresholds and both fallbacks (the
    // frame's mean less the contrast, untrusted), each a different value.
    let nexts: Vec<Threshold> = want.iter().map(|w| w.1).collect();
    assert!(nexts.iter().filter(|t| t.trusted).count() >= 4, "{nexts:?}");
    assert_eq!(
        nexts[6],
        Threshold {
            // Every pixel in bin 125: 4·125 − 128.
            value: 372,
            trusted: false
        },
        "flat frame"
    );
    assert_eq!(
        nexts[7],
        Threshold {
            // Bins 150 and 140, two to one: mean bin 146.7, up to 147.
            value: 4 * 147 - 128,
            trusted: false
        },
        "contrast below the minimum"
    );
    check(&p, &inputs);
}

#[test]
fn aborted_frames_and_reset_keep_to_the_model() {
    let p = otsu_params();
    let f = frames(&p);
    let frame = |i: usize, whole| OtsuInput::Frame {
        y: f[i].y.clone(),
        whole,
    };
    // An aborted frame's histogram is cleared and not taken; reset returns
    // the static threshold.
    check(
        &p,
        &[
            frame(0, true),
            frame(1, false),
            frame(2, true),
            OtsuInput::Reset,
            frame(1, true),
            frame(0, true),
        ],
    );
}

#[test]
fn other_bounds_and_no_contrast_floor() {
    let mut p = otsu_params();
    p.binarize.otsu_min = 4;
    p.binarize.otsu_max = 1020;
    p.binarize.otsu_min_contrast = 0;
    p.validate().unwrap();
    let inputs: Vec<OtsuInput> = frames(&p)
        .into_iter()
        .take(5)
        .map(|f| OtsuInput::Frame {
            y: f.y,
            whole: true,
        })
        .collect();
    check(&p, &inputs);
}

#[test]
fn static_mode_never_runs_a_pass() {
    let p = small();
    assert_eq!(p.binarize.mode, ThresholdMode::Static);
    let f = frames(&p);
    let got = run_otsu(
        &p,
        &[OtsuInput::Frame {
            y: f[0].y.clone(),
            whole: true,
        }],
    );
    assert_eq!(got[0].next, Threshold::configured(&p));
    assert_eq!(got[0].cycles, 0, "{got:?}");
}
