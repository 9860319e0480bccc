//! `perch prove`: the safety properties proved on the emitted Verilog at
//! several configurations, and broken variants of the same text that must
//! fail (a proof that cannot fail proves nothing).

use crate::common;
use common::{perch, small, text};
use perch::verify::prove::Outcome;
use perch_hdl::layout::PWM_COUNT_BITS;
use perch_hdl::Params;

const NAMES: [&str; 5] = [
    "pwm-width",
    "pwm-period",
    "hough-saturates",
    "command-on-result",
    "bank-cells",
];

#[test]
fn the_properties_are_proved_at_three_configurations() {
    let dir = tempfile::tempdir().unwrap();
    let (_, small_cfg) = small(dir.path());
    let pid = dir.path().join("pid.toml");
    std::fs::write(
        &pid,
        "[yaw]\ncontroller = \"pid\"\n[pwm]\nreverse = true\nmax_speed_gain = 0.8\n",
    )
    .unwrap();
    for cfg in [None, Some(small_cfg.as_path()), Some(pid.as_path())] {
        let out = dir.path().join("cex");
        let mut args = vec!["prove", "--board", "none", "--out", out.to_str().unwrap()];
        if let Some(c) = cfg {
            args.extend(["--config", c.to_str().unwrap()]);
        }
        let run = perch(&args);
        let all = text(&run);
        println!("{cfg:?}:\n{all}");
        assert!(run.status.success(), "{all}");
        for name in NAMES {
            assert!(all.contains(&format!("PROVED {name}: ")), "{name}:\n{all}");
        }
        assert!(!all.contains("FAILED"), "{all}");
        assert!(
            !out.exists(),
            "no counterexample is written when all are proved"
        );
    }
    let bad = perch(&["prove", "--depth", "0"]);
    assert_eq!(bad.status.code(), Some(2), "{}", text(&bad));
    assert!(text(&bad).contains("--depth and --search must be at least 1"));
}

/// `p`'s emitted text with `from` (which must be there, once) replaced.
fn broken(p: &Params, from: &str, to: &str) -> String {
    let v = perch::verilog::emit(p);
    assert_eq!(
        v.matches(from).count(),
        1,
        "the emitted Verilog no longer has `{from}`"
    );
    v.replace(from, to)
}

/// A broken twin: the configuration, the text replaced and its
/// replacement, the property that must fail.
struct Twin {
    what: &'static str,
    params: Params,
    from: String,
    to: String,
    fails: &'static str,
}

fn twins() -> Vec<Twin> {
    let p = Params::default();
    let small = perch_sim::configs::chip_64x48();
    vec![
        Twin {
            what: "the yaw control's upper clamp removed",
            params: p.clone(),
            from: "        else if (pulse_r$q > c_plus) begin\n            clamped_r$d = c_plus;\n        end\n".into(),
            to: String::new(),
            fails: "pwm-width",
        },
        Twin {
            what: "the Hough bank's saturation removed",
            params: p.clone(),
            from: "if (current < saturate) begin".into(),
            to: "if (1'b1) begin".into(),
            fails: "hough-saturates",
        },
        Twin {
            what: "the Hough bank's test that a cell is below the last rho bin removed",
            params: p.clone(),
            from: " & (cell_index < bin_count);".into(),
            to: ";".into(),
            fails: "bank-cells",
        },
        Twin {
            what: "the yaw control's answer (done) dropped after the clamp",
            params: p.clone(),
            from: "r_pulse$d = perch_trunc_32_16(terms$pulse);\n                        r_done$d = 1'b1;\n".into(),
            to: "r_pulse$d = perch_trunc_32_16(terms$pulse);\n".into(),
            fails: "command-on-result",
        },
        Twin {
            what: "a microsecond one clock short",
            params: p.clone(),
            from: "    localparam  last = 10'b1100011;\n".into(),
            to: "    localparam  last = 10'b1100010;\n".into(),
            fails: "pwm-period",
        },
        Twin {
            what: "a PWM frame one microsecond long (the small chip: 2 clocks a microsecond)",
            from: format!("    localparam  last = {PWM_COUNT_BITS}'b{:b};\n", small.pwm.period_us - 1),
            to: format!("    localparam  last = {PWM_COUNT_BITS}'b{:b};\n", small.pwm.period_us),
            params: small.clone(),
            fails: "pwm-period",
        },
    ]
}

/// Each broken twin fails its property with a trace from power-up (not a
/// failed induction). (The other properties are proved on the real design
/// by the test above.)
#[test]
fn broken_twins_fail_with_a_reachable_trace() {
    let dir = tempfile::tempdir().unwrap();
    let mut failed = 0;
    for twin in twins() {
        let variant = broken(&twin.params, &twin.from, &twin.to);
        let out = dir.path().join(twin.fails);
        let prop = perch::verify::prove::properties(&twin.params)
            .into_iter()
            .find(|p| p.name == twin.fails)
            .unwrap();
        let t = std::time::Instant::now();
        let o = perch::verify::prove::check(&prop, &variant, 1, 6000, &out).unwrap();
        println!(
            "{}: {} {o:?} in {:.0} s",
            twin.what,
            twin.fails,
            t.elapsed().as_secs_f64()
        );
        let Outcome::Reachable { depth, witness } = &o else {
            panic!(
                "{}: {} not refuted by a trace: {o:?}",
                twin.what, twin.fails
            );
        };
        // The witness: its header, the power-up state, one line of inputs
        // per clock up to the violation, its end.
        let trace = std::fs::read_to_string(witness).unwrap();
        assert_eq!(trace.lines().count(), depth + 5, "{}", witness.display());
        assert!(witness.with_extension("aim").exists());
        failed += 1;
    }
    assert_eq!(failed, twins().len());
}
