//! The whole chip in rust-hdl simulation against the golden model, frame
//! after frame: extraction results, and PWM pulse widths measured on the pin.

use perch_sim::configs::chip_64x48;
use perch_sim::harness::camera_capture::DvpTiming;
use perch_sim::harness::top::{run_chip, ChipStimulus, RcPulses};
use perch_sim::model::extract::Extraction;
use perch_sim::model::overlay::video_pixels;
use perch_sim::model::{Detector, Mode};
use perch_sim::scene::{synthesize, SceneKind};

#[test]
fn chip_pwm_follows_the_model_frame_after_frame_in_auto_mode() {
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
    let timing = DvpTiming {
        vsync_cycles: 20,
        back_porch_cycles: 40,
        h_blank_cycles: 10,
        v_blank_cycles: 6000,
    };
    let stim = ChipStimulus {
        pclk_ns: 600,
        timing,
        trigger: RcPulses {
            width_us: 1900,
            period_us: 5000,
        },
        manual: RcPulses {
            width_us: 1300,
            period_us: 5000,
        },
        tail_us: 6000,
        observe_spaces: false,
        stop_after: None,
        max_ns: None,
    };
    let t = std::time::Instant::now();
    let run = run_chip(&p, &frames, &stim);
    println!("{} cycles in {:?}", run.cycles, t.elapsed());

    let mut model = Detector::new(&p, Mode::Split);
    let steps: Vec<_> = frames.iter().map(|f| model.step(f)).collect();
    assert_eq!(
        run.extractions.len(),
        frames.len(),
        "one extraction per frame"
    );
    assert_eq!(run.yaw_updates.len(), frames.len());
    for (i, step) in steps.iter().enumerate() {
        assert_eq!(
            run.extractions[i].1, step.frame.extraction,
            "frame {i}: extraction"
        );
        assert_eq!(
            run.yaw_updates[i].1, step.pulse_us,
            "frame {i}: commanded pulse"
        );
        // The first pulse starting after the update carries the new width.
        let updated = run.yaw_updates[i].0;
        let pulse = run
            .pwm_pulses
            .iter()
            .find(|(start, _)| *start > updated)
            .expect("a pulse after the update");
        assert_eq!(
            pulse.1, step.pulse_us,
            "frame {i}: pulse measured on the pin"
        );
    }
    assert!(
        steps.iter().any(|s| s.frame.extraction.found)
            && steps.iter().any(|s| !s.frame.extraction.found)
    );

    // The video: each frame drawn with the detection of the frame before it
    // (handed to the camera clock in the blanking, taken at VSYNC).
    assert!(
        run.video.len() >= frames.len(),
        "{} video frames",
        run.video.len()
    );
    for (i, frame) in frames.iter().enumerate() {
        let drawn = if i == 0 {
            Extraction::default()
        } else {
            steps[i - 1].frame.extraction
        };
        let want = video_pixels(&p, frame, &drawn);
        assert_eq!(
            run.video[i].len(),
            want.len(),
            "video frame {i}: pixel count"
        );
        let bad = (0..want.len())
            .filter(|&j| run.video[i][j] != want[j])
            .count();
        assert_eq!(
            bad, 0,
            "video frame {i}: {bad} pixels differ from the model's picture"
        );
    }
}
