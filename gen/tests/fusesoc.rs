//! The FuseSoC cores perch writes, run through FuseSoC (PyPI) and edalize:
//! the exported testbench's `lint` (Verilator) and `sim` (Icarus) targets on
//! the small chip, the testbench's PASS through them and its FAIL on a
//! corrupted expectation; each board's core set up for its own tool.

mod common;

use common::{export_small_testbench, perch, text};
use perch::base::tools::{run, Tool};
use perch_sim::scene::SceneKind;
use std::path::Path;
use std::time::Duration;

const CORE: &str = "perch:perch:perch_top";

/// `fusesoc --cores-root ROOT run --build-root BUILD ARGS... perch:perch:perch_top`.
fn fusesoc(root: &Path, build: &Path, args: &[&str]) -> perch::base::tools::Finished {
    let mut all = vec![
        "--cores-root",
        root.to_str().unwrap(),
        "run",
        "--build-root",
        build.to_str().unwrap(),
    ];
    all.extend(args);
    all.push(CORE);
    run(Tool::Fusesoc, &all, root, Duration::from_secs(900)).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn fusesoc_lints_and_simulates_the_exported_testbench() {
    let dir = tempfile::tempdir().unwrap();
    let (_, tb, printed) = export_small_testbench(dir.path(), &[(SceneKind::Clean, 1)]);
    assert!(
        printed.contains("fusesoc --cores-root . run --target sim"),
        "{printed}"
    );

    let lint = fusesoc(&tb, &dir.path().join("build-lint"), &["--target", "lint"]);
    assert!(lint.success(), "{}", lint.text());
    let sim = fusesoc(&tb, &dir.path().join("build-sim"), &["--target", "sim"]);
    assert!(sim.success(), "{}", sim.text());
    assert!(sim.stdout.contains("PASS"), "{}", sim.text());

    // A corrupted expectation (the first record word's last digit): the
    // same target now reports the mismatch instead of PASS.
    let rec = tb.join("exp_rec.hex");
    let mut words = std::fs::read_to_string(&rec).unwrap();
    let at = words.find(|c: char| c.is_ascii_hexdigit()).unwrap();
    let digit = words.as_bytes()[at] as char;
    let flipped = if digit == '0' { '1' } else { '0' };
    words.replace_range(at..at + 1, &flipped.to_string());
    std::fs::write(&rec, words).unwrap();
    let broken = fusesoc(&tb, &dir.path().join("build-broken"), &["--target", "sim"]);
    assert!(
        !broken.stdout.contains("PASS") && broken.stdout.contains("MISMATCH"),
        "{}",
        broken.text()
    );
}

#[test]
fn each_boards_core_sets_up_for_its_own_tool() {
    let dir = tempfile::tempdir().unwrap();
    let project = "perch_perch_perch_top_0.1.0";
    for (board, tool, file, wants) in [
        (
            "atlys",
            "ise",
            "tcl",
            ["project set device xc6slx45", "perch_top.ucf"],
        ),
        (
            "nexys-a7",
            "vivado",
            "tcl",
            ["set_property part xc7a100tcsg324-1", "perch_top.xdc"],
        ),
        (
            "ulx3s",
            "trellis",
            "Makefile",
            ["--85k --package CABGA381", "perch_top.lpf"],
        ),
    ] {
        let out_dir = dir.path().join(board);
        let out = perch(&["gen", "--board", board, "--out", out_dir.to_str().unwrap()]);
        assert!(out.status.success(), "{board}: {}", text(&out));
        let core = std::fs::read_to_string(out_dir.join("perch.core")).unwrap();
        assert!(core.contains(&format!("default_tool: {tool}")), "{core}");
        let build = dir.path().join(format!("build-{board}"));
        let setup = fusesoc(&out_dir, &build, &["--setup", "--target", board]);
        assert!(setup.success(), "{board}: {}", setup.text());
        // edalize's project for the board's tool: its part and constraints.
        let work = build.join(project).join(format!("{board}-{tool}"));
        let name = match file {
            "tcl" => format!("{project}.tcl"),
            _ => file.to_string(),
        };
        let script = std::fs::read_to_string(work.join(&name))
            .unwrap_or_else(|e| panic!("{board}: {}: {e}", work.join(&name).display()));
        for want in wants {
            assert!(
                script.contains(want),
                "{board}: `{want}` not in {name}:\n{script}"
            );
        }
    }
}
