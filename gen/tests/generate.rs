//! `perch gen`: the committed verilog-out/ is what the generator writes now,
//! and real tools accept it.

use crate::common;
use common::perch;
use perch::base::tools::{self, Tool};
use perch::verify::cosim::{build_and_run, Simulator};
use perch_sim::scene::SceneKind;
use std::path::Path;
use std::time::Duration;

fn committed() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../verilog-out")
}

#[test]
fn verilog_out_is_what_perch_gen_writes_now() {
    let dir = tempfile::tempdir().unwrap();
    let out = perch(&["gen", "--out", dir.path().to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let names = |d: &Path| -> Vec<String> {
        let mut n: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        n.sort();
        n
    };
    let written = names(dir.path());
    assert_eq!(
        written,
        names(&committed()),
        "verilog-out/ holds what perch gen writes, no more"
    );
    assert_eq!(written.len(), 9, "{written:?}");
    for f in &written {
        let fresh = std::fs::read(dir.path().join(f)).unwrap();
        let kept = std::fs::read(committed().join(f)).unwrap_or_else(|_| {
            panic!("verilog-out/{f} is missing: run `cargo run --release -p perch -- gen`")
        });
        assert!(
            fresh == kept,
            "verilog-out/{f} is stale: run `cargo run --release -p perch -- gen` and commit"
        );
    }
    // Deterministic: a second run writes the same bytes.
    let again = tempfile::tempdir().unwrap();
    assert!(perch(&["gen", "--out", again.path().to_str().unwrap()])
        .status
        .success());
    assert_eq!(
        std::fs::read(again.path().join("perch_top.v")).unwrap(),
        std::fs::read(dir.path().join("perch_top.v")).unwrap()
    );
}

/// docs/design.md's figures for the emitted file (its module count and
/// size, "now N modules, X MB") are the committed file's, and the modules it
/// names are modules of it. A doc figure that drifts fails here.
#[test]
fn the_design_notes_count_the_emitted_modules_and_size() {
    let v = std::fs::read_to_string(committed().join("perch_top.v")).unwrap();
    let modules: Vec<&str> = v
        .lines()
        .filter_map(|l| l.strip_prefix("module "))
        .map(|l| l.split('(').next().unwrap().trim())
        .collect();
    let doc = std::fs::read_to_string(committed().join("../docs/design.md")).unwrap();
    let doc = doc.split_whitespace().collect::<Vec<_>>().join(" ");
    let at = doc
        .find("now ")
        .and_then(|i| doc[i..].find(" modules, ").map(|j| i + j));
    let at = at.expect("docs/design.md: `now N modules, X MB`");
    let n: usize = doc[..at].rsplit(' ').next().unwrap().parse().unwrap();
    let mb: f64 = doc[at + " modules, ".len()..]
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(n, modules.len(), "docs/design.md's module count");
    let size_mb = v.len() as f64 / 1e6;
    assert!(
        (size_mb - mb).abs() <= 0.05,
        "docs/design.md says {mb} MB, the file is {size_mb:.2} MB"
    );
    let named = &doc[at..at + doc[at..].find("module `perch_lane_hi`").unwrap() + 22];
    for name in ["perch_bank", "perch_unit", "perch_lanes", "perch_lane_hi"] {
        assert!(named.contains(&format!("`{name}`")), "{named}");
        assert!(
            modules.contains(&name),
            "{name} is not a module of perch_top.v"
        );
    }
    assert!(
        !modules.contains(&"perch_lane_lo"),
        "lane_lo is an instance, not a module"
    );
}

#[test]
fn icarus_compiles_the_emitted_verilog() {
    let dir = tempfile::tempdir().unwrap();
    let file = committed().join("perch_top.v");
    // The clock primitives' simulation models stand in for the vendor's.
    std::fs::write(
        dir.path().join("models.v"),
        perch::verilog::xclk::models(true),
    )
    .unwrap();
    let out = tools::run(
        Tool::Iverilog,
        &["-g2001", "-o", "a.out", file.to_str().unwrap(), "models.v"],
        dir.path(),
        Duration::from_secs(300),
    )
    .unwrap();
    assert!(out.success(), "{}", out.text());
}

#[test]
fn unknown_board_and_bad_config_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = perch(&[
        "gen",
        "--board",
        "nosuch",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("unknown board `nosuch`") && err.contains("atlys"),
        "{err}"
    );
    let cfg = dir.path().join("c.toml");
    let gen_with = |config: &str| {
        std::fs::write(&cfg, config).unwrap();
        perch(&[
            "gen",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            dir.path().to_str().unwrap(),
        ])
    };
    // The board wires 6 bits per colour whatever the configuration says.
    let out = gen_with("[video]\ncolor_bits = 4\n");
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stderr).contains("wires 6 bits per colour"));
    // An XCLK no clock primitive ratio makes.
    let out = gen_with("[camera]\nxclk_hz = 23456789\n");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("config key `camera.xclk_hz`"));
    // A system clock the board's oscillator does not give.
    let out = gen_with("[clock]\nsystem_hz = 50000000\n");
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("clock.system_hz = 50000000 disagrees with board `atlys`")
            && err.contains("(100000000 Hz)"),
        "{err}"
    );
}

/// Verilator's full lint on the emitted Verilog: not one warning. The only
/// waivers are the two the file states in its header (docs/design.md, "Lint") and
/// the generator's marks on block outputs the parent never reads.
#[test]
fn verilator_lint_wall_is_silent_on_the_emitted_verilog() {
    let dir = tempfile::tempdir().unwrap();
    let nexys = dir.path().join("nexys");
    let out = perch(&[
        "gen",
        "--board",
        "nexys-a7",
        "--out",
        nexys.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The Nexys A7's chip with a lens unit (the barrel lens: over the
    // Atlys's LUT margin, so `perch gen` refuses it there).
    let lensed = dir.path().join("lensed");
    let cfg = dir.path().join("barrel.toml");
    std::fs::write(&cfg, perch_sim::lensed::wide_lenses()[0].1.to_toml()).unwrap();
    let out = perch(&[
        "gen",
        "--board",
        "nexys-a7",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        lensed.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // With the clock primitives' simulation models (themselves lint-clean).
    std::fs::write(
        dir.path().join("models.v"),
        perch::verilog::xclk::models(true),
    )
    .unwrap();
    for file in [
        committed().join("perch_top.v"),
        nexys.join("perch_top.v"),
        lensed.join("perch_top.v"),
    ] {
        let text = lint(
            dir.path(),
            &[file.to_str().unwrap(), "models.v"],
            "perch_top",
        );
        assert!(
            text.is_empty(),
            "{}:\n{}",
            file.display(),
            text.lines().take(40).collect::<Vec<_>>().join("\n")
        );
    }
}

/// Verilator's full lint of module `module` in `files`: its warnings and
/// errors, or nothing.
fn lint(dir: &Path, files: &[&str], module: &str) -> String {
    let mut args = vec!["--lint-only", "-Wall", "--timing", "--top-module", module];
    args.extend_from_slice(files);
    let out = tools::run(Tool::Verilator, &args, dir, Duration::from_secs(300)).unwrap();
    let clean =
        out.status.success() && !out.stderr.contains("%Warning") && !out.stderr.contains("%Error");
    if clean {
        String::new()
    } else {
        out.stderr
    }
}

/// The fixed Verilog perch brings in with `include_str!` (the primitives'
/// models, the DVI serializer): each file, each module in it, lint-clean
/// alone (the serializer with the ECP5 cells' models), its waivers stated
/// in the file. A copy with a truncating assignment added is not.
#[test]
fn every_fixed_verilog_file_is_lint_clean_on_its_own() {
    let dir = tempfile::tempdir().unwrap();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/verilog");
    let mut files: Vec<_> = std::fs::read_dir(&src)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "v"))
        .collect();
    files.sort();
    let mut modules = 0;
    for file in &files {
        let text = std::fs::read_to_string(file).unwrap();
        let names: Vec<&str> = text
            .lines()
            .filter_map(|l| l.strip_prefix("module "))
            .map(|l| {
                l.split(|c: char| !c.is_alphanumeric() && c != '_')
                    .next()
                    .unwrap()
            })
            .collect();
        assert!(!names.is_empty(), "{}: no module", file.display());
        // A file built on the ECP5's cells is linted with their models.
        let ecp5 = src.join("ecp5_models.v");
        let mut with = vec![file.to_str().unwrap()];
        if text.contains("ODDRX1F ") && !text.contains("module ODDRX1F") {
            with.push(ecp5.to_str().unwrap());
        }
        for m in names {
            let warnings = lint(dir.path(), &with, m);
            assert!(warnings.is_empty(), "{} {m}:\n{warnings}", file.display());
            modules += 1;
        }
    }
    assert_eq!(files.len(), 6, "{files:?}");
    assert_eq!(modules, 11);
    // The broken twin: a 13-bit address into 4 bits in the RAMB8BWER model.
    let model = std::fs::read_to_string(src.join("ramb8bwer.v")).unwrap();
    let at = model.find("    parameter integer DATA_WIDTH_A").unwrap();
    let twin = dir.path().join("twin.v");
    std::fs::write(
        &twin,
        format!(
            "{}    wire [3:0] twin_narrow = ADDRAWRADDR;\n{}",
            &model[..at],
            &model[at..]
        ),
    )
    .unwrap();
    let warnings = lint(dir.path(), &[twin.to_str().unwrap()], "RAMB8BWER");
    assert!(
        warnings.contains("%Warning-WIDTH") && warnings.contains("twin_narrow"),
        "{warnings}"
    );
}

#[test]
fn a_design_that_would_not_fit_is_refused_and_nothing_written() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("c.toml");
    std::fs::write(&cfg, "[hough]\nshift = 7\n").unwrap(); // K = 404: twice the default
    let out_dir = dir.path().join("out");
    let out = perch(&[
        "gen",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("would not fit the XC6SLX45")
            && err.contains("LUTs exceed 80 %")
            && err.contains("18 Kb block RAMs exceed the 116 available")
            && err.contains("raise hough.shift"),
        "{err}"
    );
    assert!(
        !out_dir.exists(),
        "files were written for a design that does not fit"
    );
    // The larger Artix-7 takes it.
    let out = perch(&[
        "gen",
        "--config",
        cfg.to_str().unwrap(),
        "--board",
        "nexys-a7",
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn vivado_flow_for_the_artix7_board_and_refused_for_spartan6() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path().to_str().unwrap();
    let out = perch(&["gen", "--board", "atlys", "--flow", "vivado", "--out", d]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("which the vivado flow does not build") && err.contains("--flow ise"),
        "{err}"
    );
    let out = perch(&["gen", "--board", "nexys-a7", "--flow", "ise", "--out", d]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("use --flow vivado"));
    let out = perch(&["gen", "--board", "ulx3s", "--flow", "vivado", "--out", d]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains(
        "ECP5 part (LFE5U-85F), which the vivado flow does not build: use --flow trellis"
    ));
    assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none());

    let out = perch(&["gen", "--board", "nexys-a7", "--out", d]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let read = |f: &str| std::fs::read_to_string(dir.path().join(f)).unwrap();
    let tcl = read("build_vivado.tcl");
    for step in [
        "read_verilog perch_top.v",
        "read_xdc perch_top.xdc",
        "synth_design -top perch_top -part xc7a100tcsg324-1",
        "opt_design",
        "place_design",
        "route_design",
        "report_utilization",
        "report_timing_summary",
        "write_bitstream",
    ] {
        assert!(tcl.contains(step), "build_vivado.tcl lacks `{step}`");
    }
    assert!(read("build_vivado.sh").contains("vivado -mode batch"));
    // The board's 4-bit VGA sets the colour depth of the top-level ports.
    assert!(read("perch_top.v").contains("output wire [3:0] vid_r"));
    assert!(read("perch_top.xdc").contains("[get_ports { vid_b[3] }]"));
    assert!(!dir.path().join("perch_top.ucf").exists());
}

/// A first run of the emitted Verilog (not only rust-hdl's simulation of the
/// description): with no receiver signal the PWM pin idles at T_stable.
#[test]
fn icarus_runs_the_emitted_chip_and_the_pwm_idles_at_t_stable() {
    let dir = tempfile::tempdir().unwrap();
    // A 1 MHz system clock keeps Icarus quick (no board: the Verilog alone).
    let p = perch_hdl::Params::from_toml(
        "[frame]\nwidth = 64\nheight = 48\n[region]\nvalid_radius = 10\nbar_diameter_min = 3\nbar_diameter_max = 16\n\
         [hough]\nshift = 4\n[extract]\nhough_floor = 16\n[pwm]\nperiod_us = 2500\n[clock]\nsystem_hz = 1000000\n\
         [telemetry]\nbaud = 100000\n",
    )
    .unwrap();
    std::fs::write(dir.path().join("perch_top.v"), perch::verilog::emit(&p)).unwrap();
    let tb = format!(
        r#"`timescale 1ns/1ps
module tb;
{dut}  always #500 clk = ~clk;
  always #700 cam_pclk = ~cam_pclk;
  integer rise = -1, pulses = 0;
  always @(posedge pwm_yaw) rise = $time;
  // A pulse is a rising edge followed by a falling one (not x -> 0 at start-up).
  always @(negedge pwm_yaw) if (rise >= 0) begin
    $display("PULSE %0d", ($time - rise) / 1000);
    pulses = pulses + 1;
    if (pulses == 3) $finish;
  end
  initial begin
    #5000 reset_n = 1;
    #20000000 $display("TIMEOUT");
    $finish;
  end
endmodule
"#,
        dut = perch::base::ports::testbench_dut(&p)
    );
    std::fs::write(dir.path().join("tb.v"), tb).unwrap();
    let (run, _) = build_and_run(
        Simulator::Icarus,
        dir.path(),
        "tb",
        &["tb.v", "perch_top.v"],
        false,
        Duration::from_secs(300),
        |_| {},
    )
    .unwrap();
    let pulses: Vec<&str> = run
        .stdout
        .lines()
        .filter(|l| l.starts_with("PULSE"))
        .collect();
    assert_eq!(pulses, ["PULSE 1500"; 3], "{}", run.text());
}

/// One Hough bank (two angles) maps to one 18 Kb block RAM on Spartan-6.
#[test]
fn one_hough_bank_is_one_ramb16_on_spartan6() {
    use rust_hdl::prelude::*;
    let mut bank = perch_hdl::hough_bank::HoughBank::new(&perch_hdl::Params::default());
    bank.connect_all();
    let r = perch::flows::resources::synthesize_block(
        &generate_verilog(&bank),
        "top",
        perch::fpga::family::Family::Spartan6,
    )
    .unwrap();
    let count = |cell: &str| r.cells.get(cell).copied().unwrap_or(0);
    assert_eq!(count("RAMB8BWER"), 0, "{:?}", r.cells);
    assert_eq!(count("RAMB16BWER"), 1, "{:?}", r.cells);
    assert_eq!(count("DSP48A1"), 0, "{:?}", r.cells);
}

/// Every statement of the emitted Verilog went through the width rewriter
/// (`gen/src/verilog/widths.rs`): none is left with rust-hdl's 32-bit literals
/// and mask casts, at the default, the small chip and the Nexys A7 depth.
#[test]
fn the_width_rewriter_leaves_no_statement_unrewritten() {
    let mut four_bit = perch_hdl::Params::default();
    four_bit.video.color_bits = 4;
    let [(_, barrel), (_, fisheye)] = perch_sim::lensed::wide_lenses();
    for p in [
        perch_hdl::Params::default(),
        perch_sim::configs::chip_64x48(),
        four_bit,
        barrel,
        fisheye,
    ] {
        let e = perch::verilog::emit_checked(&p);
        assert_eq!(e.unrewritten, Vec::<String>::new());
    }
}

/// An installed `perch` (the binary copied out of the build, run elsewhere)
/// generates both boards: the board files are inside it.
#[test]
fn a_copied_binary_generates_both_boards_without_the_source_tree() {
    let dir = tempfile::tempdir().unwrap();
    let bin = dir.path().join("perch");
    std::fs::copy(env!("CARGO_BIN_EXE_perch"), &bin).unwrap();
    let work = dir.path().join("work");
    std::fs::create_dir(&work).unwrap();
    for (board, file) in [("atlys", "perch_top.ucf"), ("nexys-a7", "perch_top.xdc")] {
        let out = std::process::Command::new(&bin)
            .args(["gen", "--board", board, "--out", board])
            .current_dir(&work)
            .env_clear()
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{board}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(work.join(board).join(file).exists(), "{board}: no {file}");
    }
    assert_eq!(
        std::fs::read(work.join("atlys/perch_top.v")).unwrap(),
        std::fs::read(committed().join("perch_top.v")).unwrap()
    );
    let out = std::process::Command::new(&bin)
        .args(["gen", "--board", "zedboard"])
        .current_dir(&work)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        err.contains("the boards perch knows: atlys, nexys-a7"),
        "{err}"
    );
}

/// The testbenches perch writes, Verilator `-Wall` clean, their waivers
/// stated at their head (testbench style: blocking assignments, widening,
/// narrow indices): `perch_tb` (with faults, for the small chip) and the
/// closed loop's `perch_fly_tb`, which between them hold every fixed part
/// (`gen/src/verify/testbench/*.v`, each found verbatim). A copy that reads a net
/// nobody declared is not clean.
#[test]
fn every_testbench_and_its_fixed_parts_are_lint_clean() {
    let dir = tempfile::tempdir().unwrap();
    let (p, cfg) = common::small(dir.path());
    let mut images = common::scenes(
        &p,
        dir.path(),
        &[(SceneKind::Clean, 1), (SceneKind::Dusk, 2)],
    );
    images = [
        images.clone(),
        images.clone(),
        images.clone(),
        images[..1].to_vec(),
    ]
    .concat();
    let out_dir = dir.path().join("tb");
    let mut args = vec![
        "testbench",
        "--board",
        "none",
        "--config",
        cfg.to_str().unwrap(),
        "--faults",
        "3",
    ];
    args.extend(["--out", out_dir.to_str().unwrap(), "--image"]);
    args.extend(common::args(&images));
    let out = perch(&args);
    assert!(out.status.success(), "{}", common::text(&out));
    let perch_tb = std::fs::read_to_string(out_dir.join("perch_tb.v")).unwrap();
    // The closed loop's timing wants the 50 Hz PWM frame.
    let mut fly = p.clone();
    fly.pwm.period_us = 20_000;
    let verilog = perch::verilog::emit(&fly);
    let timing = perch_sim::fly::FlyTiming::new(&fly, 2.0).unwrap();
    let flight = perch_sim::fly::Flight::new(perch_sim::fly::Scenario::Align, 2.0, 1, None);
    let clock = perch::verify::testbench::TopClock::direct(&fly);
    let fly_tb =
        perch::verify::fly_chip::fly_testbench(&fly, &verilog, &clock, &timing, &flight).unwrap();
    std::fs::write(out_dir.join("perch_fly_tb.v"), &fly_tb).unwrap();
    // The ULX3S's, with the DVI output's check.
    let (_, board_cfg) = common::board_config(dir.path());
    let dvi_dir = dir.path().join("tb_ulx3s");
    let mut args = vec![
        "testbench",
        "--board",
        "ulx3s",
        "--config",
        board_cfg.to_str().unwrap(),
    ];
    args.extend(["--out", dvi_dir.to_str().unwrap(), "--image"]);
    args.extend(common::args(&images[..1]));
    let out = perch(&args);
    assert!(out.status.success(), "{}", common::text(&out));
    let dvi_tb = std::fs::read_to_string(dvi_dir.join("perch_tb.v")).unwrap();
    let warnings = lint(
        &dvi_dir,
        &["perch_tb.v", "perch_top.v", "perch_models.v"],
        "perch_tb",
    );
    assert!(warnings.is_empty(), "the ULX3S's perch_tb.v:\n{warnings}");
    let parts = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/verify/testbench");
    let mut fixed: Vec<_> = std::fs::read_dir(&parts)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "v"))
        .collect();
    fixed.sort();
    assert_eq!(fixed.len(), 5, "{fixed:?}");
    for file in &fixed {
        let text = std::fs::read_to_string(file).unwrap();
        assert!(
            perch_tb.contains(&text) || fly_tb.contains(&text) || dvi_tb.contains(&text),
            "{} is in no testbench",
            file.display()
        );
    }
    // The core's smoke test (`perch gen`'s `sim` target), its fixed part in it.
    let (m, d) =
        perch::fpga::clocks::dcm_ratio(p.clock.system_hz as u64, p.camera.xclk_hz as u64).unwrap();
    let plan = perch::fpga::clocks::XclkPlan::Dcm {
        multiply: m,
        divide: d,
    };
    let smoke = perch::flows::smoke::smoke_testbench(&p, plan);
    let smoke_part = include_str!("../src/flows/smoke_tb.v");
    assert!(
        smoke.contains(smoke_part),
        "flows/smoke_tb.v is not in the smoke test"
    );
    std::fs::write(out_dir.join("perch_smoke_tb.v"), &smoke).unwrap();
    let dut = ["perch_top.v", "perch_models.v"];
    for (tb, top) in [
        ("perch_tb.v", "perch_tb"),
        ("perch_fly_tb.v", "perch_fly_tb"),
        ("perch_smoke_tb.v", "perch_smoke_tb"),
    ] {
        let warnings = lint(&out_dir, &[&[tb][..], &dut[..]].concat(), top);
        assert!(warnings.is_empty(), "{tb}:\n{warnings}");
    }
    // The broken twin.
    let at = perch_tb.rfind("endmodule").unwrap();
    let twin = format!(
        "{}  wire twin = no_such_net;\n{}",
        &perch_tb[..at],
        &perch_tb[at..]
    );
    std::fs::write(out_dir.join("twin_tb.v"), twin).unwrap();
    let warnings = lint(
        &out_dir,
        &[&["twin_tb.v"][..], &dut[..]].concat(),
        "perch_tb",
    );
    assert!(warnings.contains("no_such_net"), "{warnings}");
}
