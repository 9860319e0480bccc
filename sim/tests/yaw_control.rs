//! Yaw control hardware against the model's filter and eq. (2).

use perch_hdl::yaw_control::arith::{
    AngleOfIndex, CircleWrap, ControllerOperands, Eq2Output, LowPassArith, NextTerm,
};
use perch_hdl::yaw_control::filter::LowPassFilter;
use perch_hdl::yaw_control::history::ControllerHistory;
use perch_hdl::yaw_control::terms::TermSum;
use perch_hdl::yaw_control::SETTLE;
use perch_hdl::Controller;
use perch_hdl::{Params, IDX_FRAC};
use perch_sim::harness::tick;
use perch_sim::harness::yaw_control::YawSim;
use perch_sim::model::filter::{wrap_diff, FilterOutcome, LowPass, HALF_TURN_Q};
use perch_sim::model::pwm::{index_to_theta_q, pulse_from_sum, term, YawLaw};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rust_hdl::prelude::*;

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

// ---- The yaw control's arithmetic blocks, each against its part of the model ----

/// `block` with its inputs set, clocked until every pipeline register holds
/// the result (`SETTLE` clocks).
fn settled<B: Block>(block: &mut B, clock: fn(&mut B) -> &mut Signal<In, Clock>) {
    for _ in 0..SETTLE {
        tick(block, clock);
    }
}

/// A two's complement word as a signed value.
fn signed(v: u64, bits: u32) -> i64 {
    let v = v as i64;
    if v >= 1 << (bits - 1) {
        v - (1 << bits)
    } else {
        v
    }
}

fn word(v: i64) -> Bits<32> {
    ((v as u64) & 0xFFFF_FFFF).to_bits()
}

#[test]
fn circle_wrap_is_the_filters_difference_on_the_circle() {
    let mut b = CircleWrap::default();
    b.connect_all();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (mut below, mut above) = (0, 0);
    for _ in 0..300 {
        let (a, c) = (rng.gen_range(0..HALF_TURN_Q), rng.gen_range(0..HALF_TURN_Q));
        // slot − θ + 90°, as the filter's arithmetic feeds it.
        let x = a - c + HALF_TURN_Q / 2;
        below += (x < 0) as usize;
        above += (x >= HALF_TURN_Q) as usize;
        b.x.next = word(x as i64);
        settled(&mut b, |b| &mut b.clock);
        let got = signed(b.wrapped.val().index() as u64, 32) as i32 - HALF_TURN_Q / 2;
        assert_eq!(got, wrap_diff(a, c), "{a} − {c}");
    }
    assert!(
        below > 30 && above > 30,
        "both wraps: {below} below, {above} above"
    );
}

#[test]
fn angle_of_index_is_the_models_index_to_theta() {
    for p in [Params::default(), perch_sim::configs::small_160x120()] {
        let mut b = AngleOfIndex::default();
        b.connect_all();
        let half_q = (p.half_angles() as u64) << IDX_FRAC;
        let all = (p.angles() as u64) << IDX_FRAC;
        for index in (0..all).step_by(7).chain([0, half_q - 1, half_q, all - 1]) {
            let upper = index >= half_q;
            let u = if upper { index - half_q } else { index };
            b.product.next = (u * p.deg_per_index_q() as u64).to_bits();
            b.upper.next = upper;
            settled(&mut b, |b| &mut b.clock);
            let got = b.theta.val().index() as i32;
            assert_eq!(got, index_to_theta_q(&p, index as u32), "index {index}");
        }
    }
}

#[test]
fn low_pass_arith_is_the_filters_relative_angles_mean_and_command() {
    let mut p = Params::default();
    p.filter.window = 8;
    p.validate().unwrap();
    let mut b = LowPassArith::new(&p);
    b.connect_all();
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let mut wrapped = 0;
    for trial in 0..60 {
        let base = rng.gen_range(0..HALF_TURN_Q);
        let spread = if trial % 2 == 0 { 10 << 8 } else { 80 << 8 };
        let mut model = LowPass::new(&p);
        model.window = (0..8)
            .map(|_| (base + rng.gen_range(-spread..spread)).rem_euclid(HALF_TURN_Q))
            .collect();
        model.filled = true;
        model.next = rng.gen_range(0..8);
        let theta = (base + rng.gen_range(-spread..spread)).rem_euclid(HALF_TURN_Q);
        b.theta.next = (theta as u64).to_bits();
        // Each slot relative to θ, summed as the sequencer sums them.
        let mut sum = 0i64;
        let mut replaced = 0i64;
        for (i, &slot) in model.window.iter().enumerate() {
            b.slot.next = (slot as u64).to_bits();
            settled(&mut b, |b| &mut b.clock);
            let rel = signed(b.rel.val().index() as u64, 32);
            assert_eq!(rel, wrap_diff(slot, theta) as i64, "slot {slot}, θ {theta}");
            sum += rel;
            if i == model.next {
                replaced = rel;
            }
        }
        b.sum.next = word(sum);
        b.replaced_rel.next = word(replaced);
        settled(&mut b, |b| &mut b.clock);
        let mean_abs = b.mean_abs.val().index() as i32;
        assert_eq!(mean_abs, model.mean_rel(theta).abs(), "trial {trial}");
        let command = b.command.val().index() as i32;
        // The model's command with the jump test out of the way.
        p.filter.max_jump_deg = 90.0;
        let FilterOutcome::Command(want) = model.step(&p, Some(theta)) else {
            panic!("no command");
        };
        assert_eq!(command, want, "trial {trial}");
        wrapped += (theta + mean_abs > HALF_TURN_Q || theta < mean_abs) as usize;
    }
    assert!(wrapped > 3, "commands across 0°/180°: {wrapped}");
}

#[test]
fn controller_operands_are_the_laws() {
    let mut p = Params::default();
    p.yaw.controller = Controller::Pid;
    p.yaw.integral_frames = 3.0;
    p.yaw.integral_limit_deg = 4.0;
    p.validate().unwrap();
    let limit = p.yaw_integral_limit_q();
    let mut b = ControllerOperands::new(&p);
    b.connect_all();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut clamped = [0; 2];
    for _ in 0..300 {
        let law = YawLaw {
            prev_error: Some(rng.gen_range(-(90 << 8)..(90 << 8))),
            integral: rng.gen_range(-limit..=limit),
        };
        let theta = rng.gen_range(0..HALF_TURN_Q);
        b.command.next = (theta as u64).to_bits();
        b.prev_error.next = word(law.prev_error.unwrap() as i64);
        b.integral.next = word(law.integral);
        settled(&mut b, |b| &mut b.clock);
        let want = law.operands(&p, theta);
        let got = (
            signed(b.error.val().index() as u64, 32) as i32,
            signed(b.delta.val().index() as u64, 32) as i32,
            signed(b.integral_next.val().index() as u64, 32),
        );
        assert_eq!(
            got,
            (want.error, want.delta, want.integral),
            "θ {theta}, {law:?}"
        );
        clamped[0] += (want.integral == limit) as usize;
        clamped[1] += (want.integral == -limit) as usize;
    }
    assert!(
        clamped.iter().all(|&n| n > 5),
        "the clamp both ways: {clamped:?}"
    );
}

#[test]
fn eq2_output_is_the_sum_of_terms_and_the_clamped_pulse() {
    let mut p = Params::default();
    p.yaw.controller = Controller::Pid;
    p.validate().unwrap();
    for reverse in [false, true] {
        p.pwm.reverse = reverse;
        let mut b = Eq2Output::new(&p);
        b.connect_all();
        let mut rng = ChaCha8Rng::seed_from_u64(10 + reverse as u64);
        let mut clamps = [0; 2];
        for i in 0..300 {
            let x: i64 = rng.gen_range(-(1 << 20)..(1 << 20));
            let gain: i64 = rng.gen_range(0..(1 << 16));
            let integral = i % 3 == 2;
            let shift = if integral {
                Params::YAW_I_EXTRA_FRAC
            } else {
                0
            };
            let acc: i64 = rng.gen_range(-(1i64 << 40)..(1i64 << 40)) >> rng.gen_range(0..24);
            b.product.next = ((x.unsigned_abs() * gain as u64) as u64).to_bits();
            b.integral_term.next = integral;
            b.negative.next = x < 0;
            b.acc.next = (acc as u64).to_bits();
            settled(&mut b, |b| &mut b.clock);
            let acc_next = b.acc_next.val().to_u64() as i64;
            assert_eq!(acc_next, acc + term(x, gain, shift), "x {x}, gain {gain}");
            let pulse = b.pulse.val().index() as u32;
            let want = pulse_from_sum(&p, acc);
            assert_eq!(pulse, want, "sum {acc}");
            clamps[0] += (want == p.c_minus_us()) as usize;
            clamps[1] += (want == p.c_plus_us()) as usize;
        }
        assert!(clamps.iter().all(|&n| n > 5), "both clamps: {clamps:?}");
    }
}

#[test]
fn next_term_takes_the_laws_terms_in_order_with_their_gains() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for controller in [Controller::P, Controller::Pd, Controller::Pid] {
        let mut p = Params::default();
        p.yaw.controller = controller;
        p.validate().unwrap();
        let mut b = NextTerm::new(&p);
        b.connect_all();
        let law = YawLaw {
            prev_error: Some(rng.gen_range(-(90 << 8)..(90 << 8))),
            integral: rng.gen_range(-(10 << 8)..(10 << 8)),
        };
        let op = law.operands(&p, rng.gen_range(0..HALF_TURN_Q));
        b.error.next = word(op.error as i64);
        b.delta.next = word(op.delta as i64);
        b.integral.next = word(op.integral);
        // The operands' magnitudes are registered: a clock, then the terms.
        tick(&mut b, |b| &mut b.clock);
        // The law's terms: P always, D with PD and PID, I with PID.
        let mut want = vec![(0u64, op.error as i64, p.pwm_gain_q())];
        if controller != Controller::P {
            want.push((1, op.delta as i64, p.yaw_d_gain_q()));
        }
        if controller == Controller::Pid {
            want.push((2, op.integral, p.yaw_i_gain_q()));
        }
        let mut got = vec![];
        let mut beginning = true;
        let mut term = 0u64;
        loop {
            b.beginning.next = beginning;
            b.term.next = term.to_bits();
            assert!(simulate(&mut b, 100));
            let which = b.which.val().index() as u64;
            let magnitude = b.magnitude.val().index() as i64;
            let signed = if b.negative.val() {
                -magnitude
            } else {
                magnitude
            };
            got.push((which, signed, b.gain.val().index() as i64));
            // After the first, each term is judged by the one before.
            beginning = false;
            term = which;
            b.beginning.next = false;
            b.term.next = term.to_bits();
            assert!(simulate(&mut b, 100));
            if !b.more.val() {
                break;
            }
        }
        assert_eq!(got, want, "{controller:?}");
    }
}

// ---- The yaw control's children: the filter, the controller's memory, eq. (2)'s sum ----

/// One clock with `set` applied, then back to idle inputs (`unset`), then
/// `SETTLE` clocks for the pipeline.
fn pulse<B: Block>(b: &mut B, clock: fn(&mut B) -> &mut Signal<In, Clock>, set: fn(&mut B, bool)) {
    set(b, true);
    tick(b, clock);
    set(b, false);
    settled(b, clock);
}

#[test]
fn low_pass_filter_is_the_models_window_jump_and_command() {
    for window in [4, 16] {
        let mut p = Params::default();
        p.filter.window = window;
        p.validate().unwrap();
        let mut b = LowPassFilter::new(&p);
        b.connect_all();
        let mut model = LowPass::new(&p);
        let mut rng = ChaCha8Rng::seed_from_u64(12 + window as u64);
        let mut theta = rng.gen_range(0..HALF_TURN_Q);
        let (mut fills, mut jumps, mut commands) = (0, 0, 0);
        for step in 0..200 {
            if step == 100 {
                // A reset empties the window: the next angle fills it again.
                pulse(&mut b, |b| &mut b.clock, |b, on| b.reset.next = on);
                model = LowPass::new(&p);
            }
            theta = if rng.gen_bool(0.1) {
                rng.gen_range(0..HALF_TURN_Q)
            } else {
                (theta + rng.gen_range(-(4 << 8)..(4 << 8))).rem_euclid(HALF_TURN_Q)
            };
            b.theta.next = (theta as u64).to_bits();
            settled(&mut b, |b| &mut b.clock);
            if !b.filled.val() {
                pulse(&mut b, |b| &mut b.clock, |b, on| b.fill.next = on);
                fills += 1;
            } else {
                // The pass: a step on each ready, until it is done.
                b.run.next = true;
                let mut steps = 0;
                loop {
                    b.ready.next = true;
                    assert!(simulate(&mut b, 100));
                    let done = b.done.val();
                    tick(&mut b, |b| &mut b.clock);
                    b.ready.next = false;
                    settled(&mut b, |b| &mut b.clock);
                    steps += 1;
                    if done {
                        break;
                    }
                }
                b.run.next = false;
                // Each slot, the replaced one, the mean.
                assert_eq!(steps, window as usize + 2, "step {step}");
            }
            let want = model.step(&p, Some(theta as i32));
            let got = if b.jump.val() {
                jumps += 1;
                FilterOutcome::Jump
            } else {
                commands += 1;
                FilterOutcome::Command(b.command.val().index() as i32)
            };
            assert_eq!(got, want, "step {step}, θ {theta}");
            let slots: Vec<i32> = b.window.slots[..window as usize]
                .iter()
                .map(|r| r.q.val().index() as i32)
                .collect();
            assert_eq!(slots, model.window, "step {step}: window");
            assert_eq!(
                b.window.next_slot.q.val().index(),
                model.next,
                "step {step}"
            );
        }
        assert_eq!(fills, 2, "the first angle, and the first after the reset");
        assert!(
            jumps > 5 && commands > 100,
            "jumps {jumps}, commands {commands}"
        );
    }
}

#[test]
fn controller_history_is_the_laws_memory() {
    for controller in [Controller::P, Controller::Pid] {
        let mut p = Params::default();
        p.yaw.controller = controller;
        p.yaw.integral_frames = 3.0;
        p.yaw.integral_limit_deg = 4.0;
        p.validate().unwrap();
        let mut b = ControllerHistory::new(&p);
        b.connect_all();
        let mut law = YawLaw::default();
        let mut rng = ChaCha8Rng::seed_from_u64(13);
        let (mut forgot, mut remembered) = (0, 0);
        for i in 0..300 {
            let outcome = if rng.gen_bool(0.2) {
                b.forget.next = true;
                tick(&mut b, |b| &mut b.clock);
                b.forget.next = false;
                forgot += 1;
                FilterOutcome::NoBar
            } else {
                let theta = rng.gen_range(0..HALF_TURN_Q);
                let op = law.operands(&p, theta);
                b.integral_next.next = word(op.integral);
                b.error.next = word(op.error as i64);
                pulse(&mut b, |b| &mut b.clock, |b, on| b.integrate.next = on);
                pulse(&mut b, |b| &mut b.clock, |b, on| b.remember.next = on);
                remembered += 1;
                FilterOutcome::Command(theta)
            };
            law.step(&p, outcome);
            let got = (
                b.prev_error.q.val().index() as u32,
                b.prev_valid.q.val(),
                b.integral.q.val().index() as u32,
            );
            let want = (
                law.prev_error.unwrap_or(0) as u32,
                law.prev_error.is_some(),
                law.integral as u32,
            );
            assert_eq!(got, want, "{controller:?} step {i}");
        }
        assert!(
            forgot > 30 && remembered > 200,
            "{forgot} forgotten, {remembered} kept"
        );
    }
}

#[test]
fn term_sum_is_eq2s_pulse_one_multiply_per_term() {
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    for controller in [Controller::P, Controller::Pd, Controller::Pid] {
        let mut p = Params::default();
        p.yaw.controller = controller;
        p.validate().unwrap();
        let mut b = TermSum::new(&p);
        b.connect_all();
        let mut clamped = 0;
        for trial in 0..60 {
            let law = YawLaw {
                prev_error: Some(rng.gen_range(-(90 << 8)..(90 << 8))),
                integral: rng.gen_range(-(10 << 8)..(10 << 8)),
            };
            let theta = rng.gen_range(0..HALF_TURN_Q);
            let op = law.operands(&p, theta);
            b.error.next = word(op.error as i64);
            b.delta.next = word(op.delta as i64);
            b.integral.next = word(op.integral);
            // The operands' magnitudes are registered a clock before the terms.
            tick(&mut b, |b| &mut b.clock);
            // The multiplier, as the parent's: a·b from `start`, ready after `SETTLE`.
            let mut multiplies = 0;
            b.first.next = true;
            loop {
                assert!(simulate(&mut b, 100));
                assert!(b.start.val(), "a term to multiply");
                let product = b.mul_a.val().to_u64() * b.mul_b.val().to_u64();
                tick(&mut b, |b| &mut b.clock);
                b.first.next = false;
                b.add.next = false;
                b.product.next = product.to_bits();
                settled(&mut b, |b| &mut b.clock);
                multiplies += 1;
                b.add.next = true;
                assert!(simulate(&mut b, 100));
                let more = b.more.val();
                if !more {
                    assert!(!b.start.val());
                    tick(&mut b, |b| &mut b.clock);
                    b.add.next = false;
                    break;
                }
            }
            settled(&mut b, |b| &mut b.clock);
            settled(&mut b, |b| &mut b.clock);
            let want_terms = match controller {
                Controller::P => 1,
                Controller::Pd => 2,
                Controller::Pid => 3,
            };
            assert_eq!(multiplies, want_terms, "{controller:?}");
            let mut model = law;
            let want = model.step(&p, FilterOutcome::Command(theta));
            let pulse = b.pulse.val().index() as u32;
            assert_eq!(
                pulse, want,
                "{controller:?} trial {trial}: θ {theta}, {law:?}"
            );
            clamped += (want == p.c_minus_us() || want == p.c_plus_us()) as usize;
        }
        assert!(clamped < 60, "{controller:?}: not every pulse clamped");
    }
}
