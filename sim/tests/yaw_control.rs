//! Yaw control hardware against the model's filter and eq. (2).

use perch_hdl::Controller;
use perch_hdl::{Params, IDX_FRAC};
use perch_sim::harness::yaw_control::YawSim;
use perch_sim::model::filter::{FilterOutcome, LowPass};
use perch_sim::model::pwm::{index_to_theta_q, YawLaw};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Returns how many frames left Σe at its limit (either sign).
fn run(p: &Params, seed: u64, steps: usize) -> usize {
    let k16 = (p.angles() as u32) << IDX_FRAC;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut hw = YawSim::new(p);
    assert_eq!(hw.pulse_us(), p.pwm.stable_us, "power-up pulse");
    let mut model = LowPass::new(p);
    let mut law = YawLaw::default();
    let mut index: u32 = rng.gen_range(0..k16);
    let mut outcomes = [0usize; 3];
    let mut at_limit = 0;
    for i in 0..steps {
        // Mostly small drifts (wrapping across 0°/180°), sometimes a jump or no bar.
        let found = rng.gen_bool(0.85);
        if rng.gen_bool(0.15) {
            index = rng.gen_range(0..k16);
        } else {
            index = (index as i64 + rng.gen_range(-40..=40)).rem_euclid(k16 as i64) as u32;
        }
        let theta = found.then(|| index_to_theta_q(p, index));
        let outcome = model.step(p, theta);
        let got = hw.step(found, index);
        let (want_outcome, want_cmd) = match outcome {
            FilterOutcome::NoBar => (0, None),
            FilterOutcome::Jump => (1, None),
            FilterOutcome::Command(c) => (2, Some(c as u32)),
        };
        outcomes[want_outcome as usize] += 1;
        assert_eq!(got.outcome, want_outcome, "step {i}: index {index}");
        if let Some(c) = want_cmd {
            assert_eq!(got.command, c, "step {i}: filtered angle");
        }
        assert_eq!(got.pulse_us, law.step(p, outcome), "step {i}: pulse");
        let want_prev = law.prev_error.unwrap_or(0) as u32;
        assert_eq!(
            (got.prev_error, got.prev_valid, got.integral),
            (want_prev, law.prev_error.is_some(), law.integral as u32),
            "step {i}: controller registers"
        );
        at_limit += (law.integral.abs() == p.yaw_integral_limit_q() && law.integral != 0) as usize;
        assert!(got.cycles < 200, "step {i}: {} cycles", got.cycles);
    }
    assert!(
        outcomes.iter().all(|&n| n > 10),
        "every outcome exercised: {outcomes:?}"
    );
    at_limit
}

#[test]
fn yaw_control_equals_the_model_over_random_sequences() {
    run(&Params::default(), 1, 600);
}

#[test]
fn yaw_control_equals_the_model_reversed_and_with_other_windows() {
    let mut p = Params::default();
    p.pwm.reverse = true;
    p.filter.window = 8;
    p.filter.max_jump_deg = 25.0;
    p.validate().unwrap();
    run(&p, 2, 400);
    let mut p = Params::default();
    p.filter.window = 1;
    p.hough.shift = 5;
    p.pwm.max_speed_gain = 0.8;
    p.validate().unwrap();
    run(&p, 3, 400);
}

#[test]
fn pd_and_pid_control_equal_the_model() {
    let mut p = Params::default();
    p.yaw.controller = Controller::Pd;
    p.yaw.derivative_frames = 4.5;
    p.validate().unwrap();
    run(&p, 4, 400);
    // A small integral time and limit: the clamp is reached both ways.
    p.yaw.controller = Controller::Pid;
    p.yaw.integral_frames = 3.0;
    p.yaw.integral_limit_deg = 4.0;
    p.pwm.reverse = true;
    p.validate().unwrap();
    assert!(run(&p, 5, 400) > 20, "the integral reaches its limit");
    // A long integral time: the I gain's extra fraction bits matter.
    p.yaw.integral_frames = 700.0;
    p.yaw.integral_limit_deg = 90.0;
    p.pwm.reverse = false;
    p.validate().unwrap();
    run(&p, 6, 400);
}
