//! The whole chip in rust-hdl simulation against the golden model, frame
//! after frame: extraction results, and PWM pulse widths measured on the pin.

use perch_sim::configs::chip_64x48;
use perch_sim::expect::{
    expectations, first_difference, pulse_differences, pwm_frames, video_difference,
    video_expectations,
};
use perch_sim::harness::top::{run_chip, ChipStimulus};
use perch_sim::scene::{synthesize, SceneKind};
use perch_sim::stimulus::{CameraTiming, Receiver};

#[test]
fn chip_follows_the_model_frame_after_frame_in_auto_mode() {
    let p = chip_64x48();
    let frames: Vec<_> = [
        (SceneKind::Clean, 1),
        (SceneKind::Clean, 2),
        (SceneKind::Cables, 3),
        (SceneKind::NearVertical, 1),
    ]
    .iter()
    .map(|&(k, s)| synthesize(&p, k, s).frame)
    .collect();
    // The blanking must cover the post-frame work (about 4,500 clocks here).
    let stim = ChipStimulus {
        timing: CameraTiming {
            pclk_ps: 600_000,
            lead_cycles: perch_sim::stimulus::lead_cycles(&p, 600_000),
            vsync_cycles: 20,
            back_porch_cycles: 40,
            h_blank_cycles: 10,
            v_blank_cycles: 6000,
        },
        receiver: Receiver::automatic(&p, 1_000_000_000_000),
        tail_us: 6000,
        // The spaces are compared by `perch sim --simulator rust-hdl`
        // (gen/tests/cosim.rs); here the records after them, and the video.
        observe_spaces: false,
        stop_after: None,
        max_ns: None,
        vcd: None,
    };
    let t = std::time::Instant::now();
    let run = run_chip(&p, &frames, &stim).unwrap();
    println!("{} cycles in {:?}", run.cycles, t.elapsed());

    let want = expectations(&p, &frames);
    assert_eq!(run.records.len(), frames.len(), "one record per frame");
    for (i, (w, g)) in want.iter().zip(&run.records).enumerate() {
        assert_eq!(first_difference(&p, w, g), None, "frame {i}");
    }
    let auto = run.pulses.iter().filter(|q| q.auto).count();
    assert!(auto >= 2 * frames.len(), "{auto} pulses in automatic mode");
    let pwm = pwm_frames(&p, &stim.receiver, 0, run.pulses.len());
    assert_eq!(
        pulse_differences(&p, &want, &run.updates, &run.pulses, &pwm),
        vec![],
        "pulses on the pin against the command in force"
    );
    assert!(want.iter().any(|r| r.extraction.found) && want.iter().any(|r| !r.extraction.found));
    // The video: every pixel of every frame against the model's picture.
    let video = video_expectations(&p, &frames, &want);
    assert!(
        run.video.len() >= frames.len(),
        "{} video frames",
        run.video.len()
    );
    for (i, want) in video.iter().enumerate() {
        assert_eq!(
            video_difference(&p, want, &run.video[i]),
            None,
            "video frame {i}"
        );
    }
}
