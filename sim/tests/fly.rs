//! The closed loop with the golden model as the chip: the paper's Fig. 12
//! alignment at the default configuration, and the bar lost mid-flight.

use perch_hdl::Params;
use perch_sim::fly::{fly, summarize, Flight, Plant, Scenario};

#[test]
fn align_at_gain_045_settles_within_2_degrees_in_3_s_without_overshoot() {
    let p = Params::default();
    assert_eq!(p.pwm.max_speed_gain, 0.45);
    let rows = fly(
        &p,
        &Plant::default(),
        &Flight::new(Scenario::Align, 6.0, 1, None),
    )
    .unwrap();
    // No automatic rotation before the trigger.
    for r in rows.iter().filter(|r| !r.auto) {
        assert_eq!(r.pulse_us, p.pwm.stable_us, "{r:?}");
        assert_eq!(r.yaw_rate_dps, 0.0, "{r:?}");
        assert!((r.error_deg + 45.0).abs() < 1e-9, "{r:?}");
    }
    let s = &summarize(&rows)[0];
    println!("{s:?}");
    let settle = s.settle_s.expect("settles");
    assert!(settle <= 3.0, "settles {settle:.2} s after the trigger");
    assert!(s.overshoot_deg <= 2.0, "overshoot {:.2}°", s.overshoot_deg);
    assert!(
        rows.iter().all(|r| r.found),
        "the bar is found in every frame"
    );
}

#[test]
fn a_lost_bar_holds_t_stable_and_the_loop_recovers() {
    let p = Params::default();
    let rows = fly(
        &p,
        &Plant::default(),
        &Flight::new(Scenario::LostBar, 7.0, 2, None),
    )
    .unwrap();
    let lost: Vec<usize> = (0..rows.len()).filter(|&i| !rows[i].found).collect();
    assert!(
        lost.len() >= 30,
        "the bar is out of view for 1.5 s: {} frames",
        lost.len()
    );
    // Three frames into a loss (the last command has passed through the
    // PWM frame), the pulse is T_stable until the bar is back.
    for &i in &lost {
        if i >= 3 && (i - 3..i).all(|j| !rows[j].found) {
            assert_eq!(rows[i].pulse_us, p.pwm.stable_us, "{:?}", rows[i]);
        }
    }
    let s = &summarize(&rows)[0];
    assert!(s.final_error_deg.abs() <= 2.0, "{s:?}");
}

#[test]
fn the_same_seed_gives_the_same_run() {
    let p = perch_sim::configs::small_160x120();
    let flight = Flight::new(Scenario::SwingingBar, 1.5, 7, None);
    let a = perch_sim::fly::csv(&fly(&p, &Plant::default(), &flight).unwrap());
    let b = perch_sim::fly::csv(&fly(&p, &Plant::default(), &flight).unwrap());
    assert_eq!(a, b);
    assert!(a.starts_with("t_s,error_deg,found,detected_deg,pulse_us,mode,yaw_rate_dps"));
    // The seed is used: another one jitters the flight otherwise (the same
    // number of rows, some of them different), and the same again on a
    // second run.
    let other = Flight::new(Scenario::SwingingBar, 1.5, 8, None);
    let c = perch_sim::fly::csv(&fly(&p, &Plant::default(), &other).unwrap());
    assert_ne!(a, c, "seed 8 flies seed 7's flight");
    assert_eq!(a.lines().count(), c.lines().count());
    assert_eq!(
        c,
        perch_sim::fly::csv(&fly(&p, &Plant::default(), &other).unwrap())
    );
}

fn with_controller(controller: perch_hdl::Controller) -> Params {
    let mut p = Params::default();
    p.yaw.controller = controller;
    p.validate().unwrap();
    p
}

#[test]
fn in_the_wind_pid_holds_within_1_degree_where_p_does_not() {
    use perch_hdl::Controller;
    let flight = Flight::new(Scenario::Wind, 10.0, 1, None);
    let p_only = &summarize(&fly(&Params::default(), &Plant::default(), &flight).unwrap())[0];
    let pid = &summarize(
        &fly(
            &with_controller(Controller::Pid),
            &Plant::default(),
            &flight,
        )
        .unwrap(),
    )[0];
    println!("P {p_only:?}\nPID {pid:?}");
    assert!(p_only.final_error_deg.abs() > 2.0, "P: {p_only:?}");
    assert!(pid.final_error_deg.abs() <= 1.0, "PID: {pid:?}");
}

#[test]
fn under_a_swinging_bar_pd_follows_closer_than_p() {
    use perch_hdl::Controller;
    let flight = Flight::new(Scenario::SwingingBar, 10.0, 1, None);
    let p_only = &summarize(&fly(&Params::default(), &Plant::default(), &flight).unwrap())[0];
    let pd =
        &summarize(&fly(&with_controller(Controller::Pd), &Plant::default(), &flight).unwrap())[0];
    println!("P {p_only:?}\nPD {pd:?}");
    let rms = |s: &perch_sim::fly::Summary| s.rms_deg.expect("10 s is long enough");
    assert!(rms(pd) < rms(p_only) - 0.5, "P {p_only:?}, PD {pd:?}");
}

#[test]
fn releasing_the_trigger_returns_to_manual_neutral() {
    let p = Params::default();
    let rows = fly(
        &p,
        &Plant::default(),
        &Flight::new(Scenario::Align, 4.0, 3, Some(2.5)),
    )
    .unwrap();
    assert!(rows.iter().any(|r| r.auto && r.pulse_us != p.pwm.stable_us));
    // The release reaches the pin within a receiver period and a PWM frame.
    for r in rows.iter().filter(|r| r.t_s > 2.5 + 0.045) {
        assert!(!r.auto && r.pulse_us == p.pwm.stable_us, "{r:?}");
    }
    for r in rows
        .iter()
        .filter(|r| r.t_s < 1.0 || (1.045..2.5).contains(&r.t_s))
    {
        assert_eq!(r.auto, r.t_s > 1.0, "{r:?}");
    }
}
