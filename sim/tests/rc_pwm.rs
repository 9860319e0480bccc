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
