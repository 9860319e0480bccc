//! `perch prove`: the safety properties proved on the emitted Verilog at
//! several configurations, and broken variants of the same text that must
//! fail (a proof that cannot fail proves nothing).

mod common;
use common::{perch, small, text};
use perch::prove::{prove, Outcome};
use perch_hdl::Params;

const NAMES: [&str; 4] = [
    "pwm-width",
    "pwm-period",
    "hough-saturates",
    "command-on-result",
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
        let mut args = vec!["prove", "--out", out.to_str().unwrap()];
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
    assert!(text(&bad).contains("--depth must be at least 1"));
}

/// The emitted text with `from` (which must be there, once) replaced.
fn broken(from: &str, to: &str) -> String {
    let v = perch::verilog::emit(&Params::default());
    assert_eq!(
        v.matches(from).count(),
        1,
        "the emitted Verilog no longer has `{from}`"
    );
    v.replace(from, to)
}

#[test]
fn broken_variants_fail_with_a_trace() {
    let p = Params::default();
    let dir = tempfile::tempdir().unwrap();
    // The yaw control's upper clamp removed: the width property is no longer
    // inductive (a reachable violation needs a whole yaw computation, about
    // 64 clocks, past this depth).
    let no_clamp = broken(
        "        else if (pulse_r$q > c_plus) begin\n            clamped_r$d = c_plus;\n        end\n",
        "",
    );
    // The Hough bank's saturation removed: a counter at its maximum wraps,
    // reachable within a few clocks.
    let no_saturation = broken("if (current < saturate) begin", "if (1'b1) begin");
    for (variant, fails) in [(no_clamp, "pwm-width"), (no_saturation, "hough-saturates")] {
        let out = dir.path().join(fails);
        let results = prove(&p, &variant, 5, &out).unwrap();
        perch::prove::report(&results);
        for (prop, o) in &results {
            if prop.name == fails {
                let vcd = match o {
                    Outcome::Reachable { vcd, .. } | Outcome::NotInductive { vcd, .. } => vcd,
                    Outcome::Proved { .. } => panic!("{fails} proved on a broken design"),
                };
                let trace = std::fs::read_to_string(vcd).unwrap();
                assert!(trace.contains("$enddefinitions"), "{}", vcd.display());
            } else {
                assert!(matches!(o, Outcome::Proved { .. }), "{}: {o:?}", prop.name);
            }
        }
        if fails == "hough-saturates" {
            let o = &results.iter().find(|(p, _)| p.name == fails).unwrap().1;
            assert!(matches!(o, Outcome::Reachable { .. }), "{o:?}");
        }
    }
}
