//! The closed loop with the golden model as the chip: the paper's Fig. 12
//! alignment at the default configuration, and the bar lost mid-flight.

use perch_hdl::Params;
use perch_sim::fly::{fly, summarize, Plant, Scenario};

#[test]
fn align_at_gain_045_settles_within_2_degrees_in_3_s_without_overshoot() {
    let p = Params::default();
    assert_eq!(p.pwm.max_speed_gain, 0.45);
    let rows = fly(&p, &Plant::default(), Scenario::Align, 6.0, 1);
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
    let rows = fly(&p, &Plant::default(), Scenario::LostBar, 7.0, 2);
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
    let a = perch_sim::fly::csv(&fly(&p, &Plant::default(), Scenario::SwingingBar, 1.5, 7));
    let b = perch_sim::fly::csv(&fly(&p, &Plant::default(), Scenario::SwingingBar, 1.5, 7));
    assert_eq!(a, b);
    assert!(a.starts_with("t_s,error_deg,found,detected_deg,pulse_us,mode,yaw_rate_dps"));
}
