//! At the default configuration, all post-frame work ends inside the camera's
//! vertical blanking, and the latency from the last pixel to the new PWM
//! command is what docs/figures.md states (asserted exactly).
//!
//! Camera timing assumed (OV7670-style VGA at 30 fps, 10-bit YUYV): 784 pixel
//! times per line (640 active), 510 lines per frame (480 active), two PCLK per
//! pixel: PCLK = 784 · 510 · 2 · 30 = 23.99 MHz, vertical blanking 30 lines =
//! 47,040 PCLK = 1.96 ms.

use perch_hdl::front_half::{PhaseLengths, CLOCKS_PER_PIXEL};
use perch_hdl::Params;
use perch_sim::harness::extract::{run_extractor, run_shape_check};
use perch_sim::harness::yaw_control::YawSim;
use perch_sim::model::add_suppress::add_suppress;
use perch_sim::model::binarize::classify;
use perch_sim::model::hough::vote;
use perch_sim::scene::{synthesize, SceneKind};

const LINE_PIXELS: u64 = 784;
const FRAME_LINES: u64 = 510;
const FPS: u64 = 30;

#[test]
fn post_frame_work_fits_the_vertical_blanking_at_the_default_configuration() {
    let p = Params::default();
    let clock = p.clock.system_hz as u64;
    let pclk = LINE_PIXELS * FRAME_LINES * 2 * FPS;
    let blank_lines = FRAME_LINES - p.frame.height as u64;
    let blanking_cycles = blank_lines * LINE_PIXELS * 2 * clock / pclk;

    let scene = synthesize(&p, SceneKind::Clutter, 1);
    let spaces = vote(&p, &classify(&p, &scene.frame, p.binarize.y_threshold));
    let combined = add_suppress(&p, &spaces);
    let extraction = run_extractor(&p, &combined.space, combined.max_vote);
    assert!(extraction.extraction.found);
    let (bar_like, shape_cycles) = run_shape_check(&p, &spaces.inner, &extraction.extraction);
    assert!(bar_like && shape_cycles <= perch_hdl::shape::max_clocks(&p));
    let mut yaw = YawSim::new(&p);
    let yaw_cycles = yaw.step(true, extraction.extraction.index_q).cycles;
    let phases = PhaseLengths::new(&p);
    let to_command = phases.to_result() + extraction.cycles + shape_cycles + yaw_cycles;
    // The banks are cleared once the yaw control has answered.
    let all_work = to_command + 1 + phases.clear;
    let us = |c: u64| c as f64 * 1e6 / clock as f64;
    println!(
        "front half {} + extraction {} + shape check {} + yaw {} = {} cycles ({:.1} us) from the last pixel to the new command; \
         all post-frame work {} cycles ({:.1} us); blanking {} cycles ({:.1} us); \
         at most {:.0} frames/s at one pixel every {} clocks",
        phases.to_result(),
        extraction.cycles,
        shape_cycles,
        yaw_cycles,
        to_command,
        us(to_command),
        all_work,
        us(all_work),
        blanking_cycles,
        us(blanking_cycles),
        clock as f64
            / (CLOCKS_PER_PIXEL * p.frame.width as u64 * p.frame.height as u64 + all_work) as f64,
        CLOCKS_PER_PIXEL
    );
    // The figures docs/figures.md states, exactly (this scene, the default):
    // a change to the hardware that moves one moves the docs with it.
    assert_eq!(
        (
            phases.to_result(),
            extraction.cycles,
            shape_cycles,
            yaw_cycles
        ),
        (52_945, 55_408, 26, 64)
    );
    assert_eq!((to_command, all_work), (108_443, 109_464));
    let fps = clock as f64
        / (CLOCKS_PER_PIXEL * p.frame.width as u64 * p.frame.height as u64 + all_work) as f64;
    assert_eq!(fps.floor(), 138.0, "{fps}");
    // The camera's pixels (one per two PCLK) arrive slower than the front half takes them.
    assert!(
        pclk / 2 * CLOCKS_PER_PIXEL * 5 < clock * 4,
        "camera pixel rate {} /s vs {} /s the front half takes",
        pclk / 2,
        clock / CLOCKS_PER_PIXEL
    );
    // Otsu's pass runs beside the front half's work and ends before it, so
    // the next frame's pixels never wait for it at the default.
    let otsu = perch_hdl::otsu::pass_clocks(&p);
    assert_eq!(p.binarize.mode, perch_hdl::ThresholdMode::Otsu);
    println!("Otsu's pass at most {otsu} cycles ({:.1} us)", us(otsu));
    assert!(
        otsu < phases.to_result(),
        "Otsu {otsu} vs front half {}",
        phases.to_result()
    );
    // The test stimulus's bound on the post-frame work covers it.
    let bound = perch_sim::stimulus::post_frame_clocks(&p);
    assert!(
        all_work <= bound,
        "post-frame work {all_work} vs the stimulus's bound {bound}"
    );
    // A fifth of the blanking stays free for the camera's own timing tolerance.
    assert!(
        all_work * 5 < blanking_cycles * 4,
        "post-frame work {all_work} vs blanking {blanking_cycles}"
    );
}
