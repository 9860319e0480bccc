//! The PWM output and the receiver inputs, measured in simulation.

use perch_hdl::rc_pwm::{MicroTick, PulseCapture, PwmOut, YawSelect};
use perch_hdl::Params;
use perch_sim::harness::tick;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rust_hdl::prelude::*;

/// 2 MHz: two clocks per µs keeps simulations short and still exercises the divider.
fn params() -> Params {
    let mut p = Params::default();
    p.clock.system_hz = 2_000_000;
    p.pwm.period_us = 3000;
    p.rc.timeout_ms = 8;
    p.validate().unwrap();
    p
}

#[derive(LogicBlock)]
struct Rig {
    clock: Signal<In, Clock>,
    width: Signal<In, Bits<16>>,
    pin: Signal<In, Bit>,
    us: MicroTick,
    pwm: PwmOut,
    capture: PulseCapture,
}

impl Logic for Rig {
    #[hdl_gen]
    fn update(&mut self) {
        self.us.clock.next = self.clock.val();
        self.pwm.clock.next = self.clock.val();
        self.capture.clock.next = self.clock.val();
        self.pwm.us_tick.next = self.us.tick.val();
        self.capture.us_tick.next = self.us.tick.val();
        self.pwm.width_us.next = self.width.val();
        self.capture.pin.next = self.pin.val();
    }
}

fn rig(p: &Params) -> Rig {
    let mut r = Rig {
        clock: Default::default(),
        width: Default::default(),
        pin: Default::default(),
        us: MicroTick::new(p),
        pwm: PwmOut::new(p),
        capture: PulseCapture::new(p),
    };
    r.connect_all();
    r
}

#[test]
fn pwm_pulses_have_the_commanded_width_and_change_only_between_frames() {
    let p = params();
    let per_us = 2;
    let mut r = rig(&p);
    let widths = [p.c_minus_us(), 1400, p.pwm.stable_us, 1613, p.c_plus_us()];
    let mut measured = vec![];
    let (mut high, mut was_high) = (0u32, false);
    for &w in &widths {
        r.width.next = (w as u64).to_bits();
        // Change the command mid-frame: it must not cut the pulse in flight.
        for _ in 0..2 * p.pwm.period_us * per_us {
            tick(&mut r, |r| &mut r.clock);
            let now = r.pwm.pin.val();
            if now {
                high += 1;
            } else if was_high {
                measured.push(high / per_us);
                high = 0;
            }
            was_high = now;
        }
    }
    // Every pulse is one of the commanded widths, each commanded width appears.
    for w in widths {
        assert!(measured.contains(&w), "{w} us never seen in {measured:?}");
    }
    assert!(measured.iter().all(|m| widths.contains(m)), "{measured:?}");
}

#[test]
fn receiver_capture_handles_jitter_bad_widths_and_lost_signal() {
    let p = params();
    let per_us = 2u32;
    let mut r = rig(&p);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    // (pulse width µs or None for a missing pulse, then what the channel must show)
    let mut script: Vec<(Option<u32>, Option<u32>)> = vec![];
    for _ in 0..6 {
        let w = (1500 + rng.gen_range(-400i32..=400)) as u32;
        script.push((Some(w), Some(w)));
    }
    script.push((Some(500), None)); // too short: invalid at once
    script.push((Some(1200), Some(1200)));
    script.push((Some(2600), None)); // too long
    script.push((Some(1800), Some(1800)));
    script.push((None, Some(1800))); // one missing pulse: 4 ms gap, under the 8 ms timeout
    script.push((None, None)); // two more missing: 12 ms without a pulse: lost
    script.push((None, None));
    script.push((Some(1000), Some(1000))); // recovers
    let gap_us = 4000;
    for (i, (pulse, want)) in script.into_iter().enumerate() {
        // Jitter the phase against the µs tick by an odd number of clocks.
        for _ in 0..rng.gen_range(0..3) {
            tick(&mut r, |r| &mut r.clock);
        }
        let w = pulse.unwrap_or(0);
        r.pin.next = pulse.is_some();
        for _ in 0..w * per_us {
            tick(&mut r, |r| &mut r.clock);
        }
        r.pin.next = false;
        for _ in 0..(gap_us - w) * per_us {
            tick(&mut r, |r| &mut r.clock);
        }
        let valid = r.capture.valid.val();
        let width = r.capture.width_us.val().index() as u32;
        match want {
            Some(w) => {
                assert!(valid, "step {i}: channel should be valid");
                // A whole number of µs measures exactly, at any phase against the tick.
                assert_eq!(width, w, "step {i}: {width} us for a {w} us pulse");
            }
            None => assert!(!valid, "step {i}: channel should be invalid"),
        }
    }
}

#[test]
fn yaw_select_is_auto_only_on_a_valid_high_trigger_and_stable_without_signal() {
    let p = params();
    let mut s = YawSelect::new(&p);
    s.connect_all();
    for (trig_valid, trig_w, man_valid, want, auto) in [
        (true, 1900, true, 1234, true),
        (true, 1100, true, 1700, false),
        (false, 1900, true, 1700, false),
        (true, 1100, false, 1500, false),
        (false, 0, false, 1500, false),
        (true, p.rc.trigger_on_us, false, 1234, true),
    ] {
        s.auto_width.next = 1234u64.to_bits();
        s.manual_width.next = 1700u64.to_bits();
        s.manual_valid.next = man_valid;
        s.trigger_width.next = (trig_w as u64).to_bits();
        s.trigger_valid.next = trig_valid;
        assert!(simulate(&mut s, 100));
        assert_eq!(s.width_us.val().index() as u32, want);
        assert_eq!(s.auto_mode.val(), auto);
    }
}

#[test]
fn pwm_on_the_pin_follows_eq2_for_angles_across_0_to_180_and_for_no_bar() {
    use perch_hdl::IDX_FRAC;
    use perch_sim::harness::yaw_control::YawSim;
    use perch_sim::model::filter::FilterOutcome;
    use perch_sim::model::pwm::{index_to_theta_q, YawLaw};
    let p = params();
    let per_us = 2;
    let k = p.angles() as u32;
    let mut checked = vec![];
    for n in (0..k).step_by(9).chain([k - 1]) {
        let index_q = n << IDX_FRAC;
        // A fresh filter: the first angle is the command.
        let width = YawSim::new(&p).step(true, index_q).pulse_us;
        let want =
            YawLaw::default().step(&p, FilterOutcome::Command(index_to_theta_q(&p, index_q)));
        assert_eq!(width, want, "index {n}");
        checked.push(width);
    }
    let no_bar = YawSim::new(&p).step(false, 0).pulse_us;
    assert_eq!(no_bar, p.pwm.stable_us);
    checked.push(no_bar);
    // Each width on the pin, measured over one PWM frame after it is latched.
    let mut r = rig(&p);
    for &w in &checked {
        r.width.next = (w as u64).to_bits();
        let (mut high, mut was_high, mut seen) = (0u32, false, vec![]);
        for _ in 0..3 * p.pwm.period_us * per_us {
            tick(&mut r, |r| &mut r.clock);
            let now = r.pwm.pin.val();
            if now {
                high += 1;
            } else if was_high {
                seen.push(high / per_us);
                high = 0;
            }
            was_high = now;
        }
        assert_eq!(seen.last(), Some(&w), "pulses seen {seen:?}");
    }
    assert!(checked.contains(&p.c_plus_us()) && checked.contains(&p.c_minus_us()));
    assert!(checked
        .iter()
        .any(|&w| w > p.c_minus_us() && w < p.c_plus_us() && w != p.pwm.stable_us));
}

/// The receiver scenarios exercise what they claim over four frames, on the
/// small chip and at the default configuration (judged by the model of the
/// chip's receiver that the co-simulations compare the pins against), and
/// the pulse judge catches a wrong mode, a wrong width and a missing pulse.
#[test]
fn receiver_scenarios_do_what_they_say_and_the_judge_catches_bad_pulses() {
    use perch_sim::expect::{pulse_differences, pwm_frames, Pulse, PwmFrame};
    use perch_sim::stimulus::{run_end_ps, CameraTiming, RcScenario, Receiver};
    let scenarios = |p: &Params| -> [Vec<PwmFrame>; 3] {
        let timing = CameraTiming::for_params(p);
        let end = run_end_ps(p, &timing, 4);
        let frames_of = |rc| {
            let r = Receiver::scenario(p, rc, &timing, end, 1);
            let n = (r.end_ps().max(end) / (p.pwm.period_us as u64 * 1_000_000)) as usize;
            pwm_frames(p, &r, 0, n)
        };
        let [manual, switching, lost] =
            [RcScenario::Manual, RcScenario::Switching, RcScenario::Lost].map(frames_of);
        let widths: std::collections::BTreeSet<u32> = manual.iter().map(|f| f.manual_us).collect();
        assert!(
            manual.iter().all(|f| !f.auto) && widths.len() >= 5,
            "{manual:?}"
        );
        let changes = switching
            .windows(2)
            .filter(|w| w[0].auto != w[1].auto)
            .count();
        assert!(changes >= 2, "{switching:?}");
        // Automatic, then (after the timeout) manual with no manual signal:
        // T_stable; then automatic again.
        let safe = lost
            .iter()
            .position(|f| !f.auto)
            .expect("the timeout is reached");
        assert_eq!(lost[safe].manual_us, p.pwm.stable_us);
        assert!(
            lost[..safe].iter().all(|f| f.auto) && lost.last().unwrap().auto,
            "{lost:?}"
        );
        [manual, switching, lost]
    };
    scenarios(&Params::default());
    let p = perch_sim::configs::chip_64x48();
    let [manual, _, _] = scenarios(&p);

    // The judge: pulses as the model says are fine; a wrong mode, a wrong
    // width and a missing pulse are each reported.
    let per_frame = p.pwm.period_us as u64 * 2;
    let good: Vec<Pulse> = manual
        .iter()
        .enumerate()
        .map(|(j, f)| Pulse {
            start: (j as u64 + 1) * per_frame,
            width_us: f.manual_us,
            auto: false,
        })
        .collect();
    assert_eq!(pulse_differences(&p, &[], &[], &good, &manual), vec![]);
    let mut bad = good.clone();
    bad[2].auto = true;
    bad[4].width_us += 1;
    bad.remove(6);
    let found = pulse_differences(&p, &[], &[], &bad, &manual);
    assert!(
        found[0].1.contains("hardware automatic, model manual"),
        "{found:?}"
    );
    assert!(found[1].1.contains("us, model"), "{found:?}");
    assert!(found[2].1.contains("not one PWM frame"), "{found:?}");
}
