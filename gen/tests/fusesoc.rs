//! The FuseSoC cores perch writes, run through FuseSoC (PyPI) and edalize:
//! the exported testbench's `lint` (Verilator) and `sim` (Icarus) targets on
//! the small chip, the testbench's PASS through them and its FAIL on a
//! corrupted expectation (the first SCCB write's); each board's core set up
//! for its own tool.

use crate::common;

use common::{export_small_testbench_with, perch, text};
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
    // The fast camera: Icarus runs the testbench twice, and the VGA timing
    // is the exported testbench's in `cosim.rs` and `bringup.rs`.
    let (_, tb, printed) =
        export_small_testbench_with(dir.path(), &[(SceneKind::Clean, 1)], "fast");
    assert!(
        printed.contains("fusesoc --cores-root . run --target sim"),
        "{printed}"
    );

    let lint = fusesoc(&tb, &dir.path().join("build-lint"), &["--target", "lint"]);
    assert!(lint.success(), "{}", lint.text());
    let sim = fusesoc(&tb, &dir.path().join("build-sim"), &["--target", "sim"]);
    assert!(sim.success(), "{}", sim.text());
    assert!(sim.stdout.contains("PASS"), "{}", sim.text());

    // A corrupted expectation: the camera's first register write one
    // higher. The same target now reports the mismatch instead of PASS. The
    // write is on the bus within the first millisecond, so the broken run
    // stops there (END_MS, the testbench's own end): Icarus takes about
    // 350 cycles a second here.
    let sccb = tb.join("exp_sccb.hex");
    let table = std::fs::read_to_string(&sccb).unwrap();
    // Each word: the address, the register, the value, the pause; the
    // value's low digit (the sixth) made one higher.
    let first = table.lines().next().unwrap();
    let digit = first[5..6].chars().next().unwrap().to_digit(16).unwrap();
    let wrong = format!("{}{:x}{}", &first[..5], (digit + 1) % 16, &first[6..]);
    std::fs::write(&sccb, table.replacen(first, &wrong, 1)).unwrap();
    let bench = tb.join("perch_tb.v");
    let text_tb = std::fs::read_to_string(&bench).unwrap();
    let end = text_tb
        .lines()
        .find(|l| l.trim_start().starts_with("localparam END_MS = "))
        .expect("the testbench's END_MS")
        .to_string();
    std::fs::write(
        &bench,
        text_tb.replacen(&end, "  localparam END_MS = 1;", 1),
    )
    .unwrap();
    let broken = fusesoc(&tb, &dir.path().join("build-broken"), &["--target", "sim"]);
    assert!(
        !broken.stdout.contains("PASS") && broken.stdout.contains("SCCB MISMATCH write 0"),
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

/// The core `perch gen` writes carries `lint` and `sim` besides the
/// board's target. `lint` (Verilator -Wall on the chip and its clock
/// primitives' models) passes on the committed verilog-out/ and fails on a
/// copy with a truncating assignment; `sim` (Icarus, `perch_smoke_tb`) on
/// the small chip, generated for an Atlys whose oscillator is its 2 MHz
/// clock, prints SMOKE PASS (XCLK's period, the first yaw pulse at
/// T_stable), and SMOKE FAIL with T_stable's expectation corrupted.
#[test]
fn the_generated_core_lints_and_runs_its_smoke_test() {
    let dir = tempfile::tempdir().unwrap();
    let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("../verilog-out");
    let out = dir.path().join("out");
    std::fs::create_dir_all(&out).unwrap();
    for f in std::fs::read_dir(&committed).unwrap() {
        let f = f.unwrap().path();
        std::fs::copy(&f, out.join(f.file_name().unwrap())).unwrap();
    }
    let lint = fusesoc(&out, &dir.path().join("build-lint"), &["--target", "lint"]);
    assert!(lint.success(), "{}", lint.text());
    // The twin: a 4-bit wire from a wider port.
    let top = std::fs::read_to_string(out.join("perch_top.v")).unwrap();
    let at = top.find("    // Open drain").unwrap();
    let broken = format!(
        "{}    wire [3:0] twin_narrow = cam_data;\n{}",
        &top[..at],
        &top[at..]
    );
    std::fs::write(out.join("perch_top.v"), broken).unwrap();
    let lint = fusesoc(
        &out,
        &dir.path().join("build-lint-twin"),
        &["--target", "lint"],
    );
    assert!(!lint.success(), "{}", lint.text());
    assert!(lint.text().contains("WIDTH"), "{}", lint.text());

    // The smoke test on the small chip at 2 MHz.
    let mut p = perch_sim::configs::chip_64x48();
    p.camera.xclk_hz = 8_000_000;
    p.validate().unwrap();
    let cfg = dir.path().join("small.toml");
    std::fs::write(&cfg, p.to_toml()).unwrap();
    let boards = dir.path().join("boards");
    std::fs::create_dir_all(&boards).unwrap();
    let atlys = include_str!("../../constraints/atlys.toml");
    let clk = "port = \"clk\"\nperiod_ns = 10.0";
    assert_eq!(atlys.matches(clk).count(), 1, "the Atlys's system clock");
    let slow = atlys
        .replace("name = \"atlys\"", "name = \"slow\"")
        .replace(clk, "port = \"clk\"\nperiod_ns = 500.0");
    std::fs::write(boards.join("slow.toml"), slow).unwrap();
    let small = dir.path().join("small");
    let gen = perch(&[
        "gen",
        "--config",
        cfg.to_str().unwrap(),
        "--boards",
        boards.to_str().unwrap(),
        "--board",
        "slow",
        "--out",
        small.to_str().unwrap(),
    ]);
    assert!(gen.status.success(), "{}", text(&gen));
    let sim = fusesoc(&small, &dir.path().join("build-sim"), &["--target", "sim"]);
    assert!(sim.success(), "{}", sim.text());
    let verdicts: Vec<&str> = sim.stdout.lines().filter(|l| l.contains("SMOKE")).collect();
    assert_eq!(verdicts.len(), 1, "{}", sim.text());
    assert!(
        verdicts[0].starts_with("SMOKE PASS: XCLK 125.000 ns, the first yaw pulse 1500 us"),
        "{}",
        sim.text()
    );
    let tb = small.join("perch_smoke_tb.v");
    let text_tb = std::fs::read_to_string(&tb).unwrap();
    let stable = "localparam integer STABLE_US = 1500;";
    assert_eq!(text_tb.matches(stable).count(), 1);
    std::fs::write(
        &tb,
        text_tb.replace(stable, "localparam integer STABLE_US = 1501;"),
    )
    .unwrap();
    let sim = fusesoc(
        &small,
        &dir.path().join("build-sim-twin"),
        &["--target", "sim"],
    );
    assert!(
        sim.stdout
            .contains("SMOKE FAIL: the first yaw pulse is 1500 us, not T_stable (1501 us)"),
        "{}",
        sim.text()
    );
}
