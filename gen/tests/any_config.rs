//! No panic on any configuration: every value `Params::validate` accepts
//! builds (`perch gen`'s path, the testbench), and every refusal names its
//! key. Random configurations (proptest) and every key at its limits.

use perch::board::BoardSource;
use perch::config::Config;
use perch::cosim::make_testbench;
use perch::generate::gen;
use perch::verilog;
use perch_hdl::{Controller, Params};
use perch_sim::stimulus::{Camera, RcScenario};
use perch_sim::Frame;
use proptest::prelude::*;

/// Either a refusal naming its key, or `perch gen` (Atlys) and a one-frame
/// testbench without a panic; a named error from either is allowed (a
/// design too big for the part, a board that cannot carry it).
fn builds_or_names_the_key(p: &Params) -> Result<(), String> {
    if let Err(e) = p.validate() {
        let m = e.to_string();
        return match m.starts_with("config key `") && m.contains(": ") {
            true => Ok(()),
            false => Err(format!("a refusal that names no key: {m}")),
        };
    }
    let dir = tempfile::tempdir().unwrap();
    let config = Config {
        params: p.clone(),
        sets_system_hz: true,
    };
    if let Err(e) = gen(&config, &BoardSource::default(), "atlys", dir.path(), None) {
        let m = format!("{e:#}");
        if m.is_empty() {
            return Err("perch gen failed without a message".into());
        }
    }
    let (w, h) = (p.frame.width as usize, p.frame.height as usize);
    let frame = Frame::filled(w, h, 512);
    let v = verilog::emit(p);
    if let Err(e) = make_testbench(
        p,
        perch::testbench::Design::Rtl(&v),
        &[frame],
        Camera::Vga30,
        RcScenario::Auto,
        &[None],
        None,
        None,
    ) {
        return Err(format!(
            "an accepted configuration's testbench failed: {e:#}"
        ));
    }
    Ok(())
}

fn controller() -> impl Strategy<Value = Controller> {
    prop_oneof![
        Just(Controller::P),
        Just(Controller::Pd),
        Just(Controller::Pid)
    ]
}

prop_compose! {
    /// A configuration drawn inside each key's range (cross checks may still
    /// refuse it), then, one time in three, one key set to a wild value.
    fn any_params()(
        wh in (16u32..=260, 32u32..=160),
        threshold in 1u32..=1023,
        dmin in 1u32..=8,
        dspan in 0u32..=16,
        radius_frac in 0f64..1.0,
        shift in 3u32..=5,
        frac_bits in 0u32..=8,
        vote_bits in 4u32..=11,
        inner_ratio in 0.01f64..1.0,
        hough_ratio in 0.01f64..1.0,
        floor_frac in 0f64..1.0,
        blunt in 0f64..1.0,
        window_log in 0u32..=4,
        jump in 0.5f64..90.0,
        period in 2500u32..=100_000,
        pwm_fracs in (0f64..0.5, 0f64..1.0, 0.2f64..0.8),
        gain in 0f64..0.3,
        reverse in any::<bool>(),
        controller in controller(),
        yaw in (0f64..30.0, 1f64..3000.0, 0f64..90.0),
        rc in (1u32..2000, 0f64..1.0, 0f64..1.0),
        timeout in 1u32..=16_777,
        color_bits in 1u32..=8,
        mhz in 2u32..=200,
        wild in prop_oneof![2 => Just(None), 1 => (0usize..32, any::<u32>(), -1e6f64..1e6).prop_map(Some)],
    ) -> Params {
        let mut p = Params::default();
        p.frame.width = 2 * wh.0;
        p.frame.height = wh.1;
        p.binarize.y_threshold = threshold;
        p.region.bar_diameter_min = dmin;
        p.region.bar_diameter_max = dmin + dspan;
        let room = (p.frame.width.min(p.frame.height) / 2).saturating_sub(p.region.bar_diameter_max.div_ceil(2));
        p.region.valid_radius = 1 + (room.saturating_sub(1) as f64 * radius_frac) as u32;
        p.hough.shift = shift;
        p.hough.frac_bits = frac_bits;
        p.hough.vote_bits = vote_bits;
        p.hough.inner_vote_ratio = inner_ratio;
        p.extract.hough_ratio = hough_ratio;
        p.extract.hough_floor = 1 + ((2 * p.vote_max() - 1) as f64 * floor_frac) as u32;
        p.extract.blunt_gain = blunt;
        p.filter.window = 1 << window_log;
        p.filter.max_jump_deg = jump;
        let pw = &mut p.pwm;
        pw.period_us = period;
        pw.min_us = 1 + (period as f64 * pwm_fracs.0) as u32;
        let top = (period - 1).min(65_535);
        pw.max_us = pw.min_us + 2 + ((top - pw.min_us - 2) as f64 * pwm_fracs.1) as u32;
        pw.stable_us = pw.min_us + 1 + ((pw.max_us - pw.min_us - 2) as f64 * pwm_fracs.2) as u32;
        pw.max_speed_gain = gain;
        pw.reverse = reverse;
        p.yaw.controller = controller;
        (p.yaw.derivative_frames, p.yaw.integral_frames, p.yaw.integral_limit_deg) = yaw;
        p.rc.valid_min_us = rc.0;
        let rc_top = (period - 1).min(65_534);
        p.rc.valid_max_us = rc.0 + ((rc_top.saturating_sub(rc.0)) as f64 * rc.1) as u32;
        p.rc.trigger_on_us = rc.0 + ((p.rc.valid_max_us - rc.0) as f64 * rc.2) as u32;
        p.rc.timeout_ms = timeout;
        p.video.color_bits = color_bits;
        p.clock.system_hz = mhz * 1_000_000;
        if let Some((key, n, x)) = wild {
            set_wild(&mut p, key, n, x);
        }
        p
    }
}

/// Key number `key` of the configuration set to `n` (integers) or `x` (reals).
fn set_wild(p: &mut Params, key: usize, n: u32, x: f64) {
    match key {
        0 => p.frame.width = n,
        1 => p.frame.height = n,
        2 => p.binarize.y_threshold = n,
        3 => p.region.valid_radius = n,
        4 => p.region.bar_diameter_min = n,
        5 => p.region.bar_diameter_max = n,
        6 => p.hough.shift = n,
        7 => p.hough.frac_bits = n,
        8 => p.hough.vote_bits = n,
        9 => p.hough.inner_vote_ratio = x,
        10 => p.extract.hough_ratio = x,
        11 => p.extract.hough_floor = n,
        12 => p.extract.blunt_gain = x,
        13 => p.filter.window = n,
        14 => p.filter.max_jump_deg = x,
        15 => p.pwm.period_us = n,
        16 => p.pwm.min_us = n,
        17 => p.pwm.max_us = n,
        18 => p.pwm.stable_us = n,
        19 => p.pwm.max_speed_gain = x,
        20 => p.yaw.derivative_frames = x,
        21 => p.yaw.integral_frames = x,
        22 => p.yaw.integral_limit_deg = x,
        23 => p.rc.valid_min_us = n,
        24 => p.rc.valid_max_us = n,
        25 => p.rc.timeout_ms = n,
        26 => p.rc.trigger_on_us = n,
        27 => p.video.color_bits = n,
        28 => p.clock.system_hz = n,
        29 => p.frame.width = n % 5000,
        30 => p.rc.timeout_ms = n % 30_000,
        _ => p.pwm.max_us = n % 140_000,
    }
}

/// 48 random configurations: none panics, every refusal names its key, and
/// at least a quarter are accepted and built (the test would prove little
/// if validation refused them all).
#[test]
fn any_configuration_builds_or_is_refused_by_name() {
    use proptest::test_runner::{Config as RunConfig, TestRunner};
    let accepted = std::cell::Cell::new(0);
    let cases = 48;
    let mut runner = TestRunner::new(RunConfig {
        cases,
        ..RunConfig::default()
    });
    runner
        .run(&any_params(), |p| {
            let r = builds_or_names_the_key(&p);
            prop_assert!(r.is_ok(), "{}\n{}", r.unwrap_err(), p.to_toml());
            if p.validate().is_ok() {
                accepted.set(accepted.get() + 1);
            }
            Ok(())
        })
        .unwrap();
    println!("{} of {cases} accepted", accepted.get());
    assert!(
        accepted.get() * 4 >= cases,
        "{} of {cases} accepted",
        accepted.get()
    );
}

/// The keys whose limits come from the hardware's widths, at those limits
/// (accepted, and it builds) and one beyond (refused by name).
#[test]
fn every_width_limit_builds_and_one_beyond_is_refused() {
    let mut p = perch_sim::configs::chip_64x48();
    // At the limits.
    p.pwm.period_us = 100_000;
    p.pwm.min_us = 1000;
    p.pwm.max_us = 65_535;
    p.pwm.stable_us = 33_000;
    p.pwm.max_speed_gain = 0.1;
    p.rc.valid_min_us = 1;
    p.rc.valid_max_us = 65_534;
    p.rc.trigger_on_us = 65_534;
    p.rc.timeout_ms = 16_777;
    p.video.color_bits = 1;
    p.validate().unwrap();
    builds_or_names_the_key(&p).unwrap();
    let mut wide = perch_sim::configs::chip_64x48();
    wide.frame.width = 4094;
    wide.hough.frac_bits = 4;
    wide.video.color_bits = 8;
    wide.validate().unwrap();
    builds_or_names_the_key(&wide).unwrap();

    // One beyond each: refused, the key named.
    let beyond: [(&str, fn(&mut Params)); 8] = [
        ("pwm.max_us", |p| p.pwm.max_us = 65_536),
        ("rc.valid_max_us", |p| p.rc.valid_max_us = 65_535),
        ("rc.valid_min_us", |p| p.rc.valid_min_us = 0),
        ("rc.timeout_ms", |p| p.rc.timeout_ms = 16_778),
        ("rc.trigger_on_us", |p| {
            p.rc.trigger_on_us = p.rc.valid_max_us + 1
        }),
        ("video.color_bits", |p| p.video.color_bits = 9),
        ("video.color_bits", |p| p.video.color_bits = 0),
        ("frame.width", |p| p.frame.width = 4096),
    ];
    for (key, set) in beyond {
        let mut q = p.clone();
        set(&mut q);
        let e = q.validate().expect_err(key).to_string();
        assert!(e.starts_with(&format!("config key `{key}`")), "{key}: {e}");
    }
    // A manual pulse must fit the PWM frame.
    let mut q = perch_sim::configs::chip_64x48();
    q.rc.valid_max_us = q.pwm.period_us;
    let e = q.validate().expect_err("valid_max_us = period").to_string();
    assert!(
        e.contains("rc.valid_max_us") && e.contains("below pwm.period_us"),
        "{e}"
    );
}
