//! The front-half hardware against the golden model, cell for cell.

use perch_hdl::front_half::PhaseLengths;
use perch_sim::configs::{reduced, small_160x120};
use perch_sim::harness::front_half::FrontHalfSim;
use perch_sim::model::{add_suppress, binarize, hough};
use perch_sim::scene::{synthesize, SceneKind};

#[test]
fn front_half_equals_the_model_on_scenes_frame_after_frame() {
    let p = small_160x120();
    let mut hw = FrontHalfSim::new(&p);
    let t = std::time::Instant::now();
    for (kind, seed) in [(SceneKind::Clutter, 1), (SceneKind::TwoBars, 2)] {
        let scene = synthesize(&p, kind, seed);
        let got = hw.run_frame(&scene.frame);
        let classes = binarize::classify(&p, &scene.frame, p.binarize.y_threshold);
        let spaces = hough::vote(&p, &classes);
        let combined = add_suppress::add_suppress(&p, &spaces);
        assert_eq!(got.spaces.inner, spaces.inner, "{kind:?}: inner space");
        assert_eq!(got.spaces.outer, spaces.outer, "{kind:?}: outer space");
        assert_eq!(
            got.combined, combined,
            "{kind:?}: after addition and suppression"
        );
        assert!(!got.frame_error);
        assert_eq!(got.pixel_cycles, 2 * 160 * 120);
        assert_eq!(got.post_frame_cycles, PhaseLengths::new(&p).to_result());
        assert_eq!(got.clear_cycles, PhaseLengths::new(&p).clear);
    }
    println!("{} cycles in {:?}", hw.cycles, t.elapsed());

    // A frame cut short by the capture is void, and leaves the banks clean:
    // the next frame still equals the model.
    let broken = synthesize(&p, SceneKind::Clean, 4);
    assert!(hw.run_aborted(&broken.frame, 50).frame_error);
    let scene = synthesize(&p, SceneKind::Specular, 5);
    let got = hw.run_frame_read_back(&scene.frame);
    let spaces = hough::vote(
        &p,
        &binarize::classify(&p, &scene.frame, p.binarize.y_threshold),
    );
    let combined = add_suppress::add_suppress(&p, &spaces);
    assert!(!got.frame_error);
    assert_eq!(got.spaces, spaces);
    assert_eq!(got.combined, combined);
    // What the extraction will read: the combined space, written back by the scan.
    assert_eq!(got.read_back.as_ref(), Some(&combined.space));
}

#[test]
fn front_half_at_the_default_angle_count_saturating_on_an_all_dark_frame() {
    // K = 202 (ε = 2^-6) on an 80x60 frame; 4-bit counters so they saturate.
    // The all-dark frame votes every pixel: frame corners, |ρ| up to rho_max,
    // the same cell on consecutive clocks everywhere.
    let mut p = reduced(80, 60, 12, 6);
    p.hough.vote_bits = 4;
    p.extract.hough_floor = 16;
    p.validate().unwrap();
    assert_eq!(p.angles(), 202);
    let mut hw = FrontHalfSim::new(&p);
    let frames = [
        perch_sim::Frame::filled(80, 60, 0),
        synthesize(&p, SceneKind::Noisy, 3).frame,
    ];
    for frame in &frames {
        let got = hw.run_frame(frame);
        let spaces = hough::vote(&p, &binarize::classify(&p, frame, p.binarize.y_threshold));
        assert_eq!(got.spaces, spaces);
        assert_eq!(got.combined, add_suppress::add_suppress(&p, &spaces));
    }
}
