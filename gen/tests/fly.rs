//! `perch fly` through the command line: the emitted Verilog in the loop
//! flies exactly as the golden model does, every scenario runs, bad options
//! are named.

use crate::common;
use common::{perch, small, small_flight, text};

#[test]
fn verilator_in_the_loop_flies_exactly_as_the_model() {
    let dir = tempfile::tempdir().unwrap();
    let (p, cfg, plant) = small_flight(dir.path());
    let csv = |chip: &str| {
        let file = dir.path().join(format!("{chip}.csv"));
        let out = perch(&[
            "fly",
            "--config",
            &cfg,
            "--plant",
            &plant,
            "--chip",
            chip,
            "--board",
            "none",
            "--seconds",
            "2",
            "--csv",
            file.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{chip}: {}", text(&out));
        std::fs::read_to_string(file).unwrap()
    };
    let model = csv("model");
    let verilator = csv("verilator");
    assert_eq!(model, verilator);
    // Not a trivial flight: the trigger switches to automatic and the pulses vary.
    let rows: Vec<Vec<&str>> = model
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 60, "2 s at 30 fps");
    let auto: Vec<&Vec<&str>> = rows.iter().filter(|r| r[5] == "auto").collect();
    let widths: std::collections::BTreeSet<&str> = auto.iter().map(|r| r[4]).collect();
    assert!(auto.len() >= 25 && widths.len() >= 10, "{model}");
    assert!(rows
        .iter()
        .filter(|r| r[5] == "manual")
        .all(|r| r[4] == p.pwm.stable_us.to_string()));
}

/// Every scenario runs at the default configuration and summarizes each
/// gain it flies; the CSV has a row per camera frame; the plot is drawn; bad
/// arguments are named.
#[test]
fn every_scenario_flies_and_bad_options_are_named() {
    let dir = tempfile::tempdir().unwrap();
    for (scenario, gains) in [
        ("align", 1),
        ("gain-sweep", 7),
        ("wind", 1),
        ("swinging-bar", 1),
        ("lost-bar", 1),
    ] {
        let csv = dir.path().join(format!("{scenario}.csv"));
        let out = perch(&[
            "fly",
            "--scenario",
            scenario,
            "--seconds",
            "1.5",
            "--release-at",
            "1.4",
            "--csv",
            csv.to_str().unwrap(),
        ]);
        let all = text(&out);
        assert!(out.status.success(), "{scenario}: {all}");
        let summaries = all
            .lines()
            .filter(|l| l.starts_with(&format!("{scenario} gain ")))
            .count();
        assert_eq!(summaries, gains, "{scenario}: {all}");
        let rows = std::fs::read_to_string(&csv).unwrap();
        let mut lines = rows.lines();
        assert_eq!(
            lines.next(),
            Some("t_s,error_deg,found,detected_deg,pulse_us,mode,yaw_rate_dps,gain")
        );
        // 1.5 s at 30 fps, per gain.
        assert_eq!(lines.count(), 45 * gains, "{scenario}");
    }
    // The plot: the error line drawn over the white background and the
    // grey manual span.
    let png = dir.path().join("align.png");
    let out = perch(&["fly", "--seconds", "3", "--plot", png.to_str().unwrap()]);
    assert!(out.status.success(), "{}", text(&out));
    let img = image::open(&png).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (1000, 600));
    let coloured = img
        .pixels()
        .filter(|p| {
            let [r, g, b] = p.0;
            r.max(g).max(b) - r.min(g).min(b) > 60
        })
        .count();
    assert!(coloured > 500, "{coloured} coloured pixels");
    let bad_plant = dir.path().join("bad.toml");
    std::fs::write(&bad_plant, "lag_s = 0\n").unwrap();
    for (args, named) in [
        (
            vec!["--scenario", "loop-the-loop"],
            "unknown scenario `loop-the-loop`",
        ),
        (vec!["--seconds", "0.5"], "--seconds must be more than 1"),
        (
            vec!["--release-at", "0.5"],
            "--release-at must be after the trigger",
        ),
        (
            vec!["--plant", bad_plant.to_str().unwrap()],
            "plant key `lag_s`",
        ),
    ] {
        let mut all_args = vec!["fly"];
        all_args.extend(args);
        let out = perch(&all_args);
        assert_eq!(out.status.code(), Some(2), "{all_args:?}: {}", text(&out));
        assert!(text(&out).contains(named), "{all_args:?}: {}", text(&out));
    }
    // A configuration whose post-frame work is too long for the loop's timing.
    let (_, small_cfg) = small(dir.path());
    let out = perch(&[
        "fly",
        "--config",
        small_cfg.to_str().unwrap(),
        "--seconds",
        "1.5",
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(text(&out).contains("post-frame work"), "{}", text(&out));
}
