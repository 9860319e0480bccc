//! Yaw control hardware against the model's filter and eq. (2).

use perch_hdl::{Params, IDX_FRAC};
use perch_sim::harness::yaw_control::YawSim;
use perch_sim::model::filter::{FilterOutcome, LowPass};
use perch_sim::model::pwm::{index_to_theta_q, pulse_us};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn run(p: &Params, seed: u64, steps: usize) {
    let k16 = (p.angles() as u32) << IDX_FRAC;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut hw = YawSim::new(p);
    assert_eq!(hw.pulse_us(), p.pwm.stable_us, "power-up pulse");
    let mut model = LowPass::new(p);
    let mut index: u32 = rng.gen_range(0..k16);
    let mut outcomes = [0usize; 3];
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
        assert_eq!(got.pulse_us, pulse_us(p, outcome), "step {i}: pulse");
        assert!(got.cycles < 200, "step {i}: {} cycles", got.cycles);
    }
    assert!(
        outcomes.iter().all(|&n| n > 10),
        "every outcome exercised: {outcomes:?}"
    );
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
