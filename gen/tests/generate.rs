//! `perch gen`: the committed verilog-out/ is what the generator writes now,
//! and real tools accept it.

use std::path::Path;
use std::process::Command;

mod common;

fn perch(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_perch"))
        .args(args)
        .output()
        .expect("run perch")
}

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
    for f in [
        "perch_top.v",
        "perch_top.ucf",
        "perch_top.prj",
        "perch_top.xst",
        "build_ise.sh",
        "perch_top.tcl",
    ] {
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

#[test]
fn icarus_compiles_the_emitted_verilog() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new("iverilog")
        .args(["-g2001", "-o"])
        .arg(dir.path().join("a.out"))
        .arg(committed().join("perch_top.v"))
        .output()
        .expect("iverilog not found: ./scripts/test-all.sh installs it");
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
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
    std::fs::write(&cfg, "[video]\ncolor_bits = 4\n").unwrap();
    let out = perch(&[
        "gen",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("`vid_r<7>`, which is not a port bit"));
}

/// Verilator's full lint on the emitted Verilog: not one warning. The only
/// waivers are the two the file states in its header (README, "Lint") and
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
    for file in [committed().join("perch_top.v"), nexys.join("perch_top.v")] {
        let out = Command::new("verilator")
            .args(["--lint-only", "-Wall", "--top-module", "perch_top"])
            .arg(&file)
            .output()
            .expect("verilator not found: ./scripts/test-all.sh installs it");
        let text = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.success() && !text.contains("%Warning") && !text.contains("%Error"),
            "{}:\n{}",
            file.display(),
            text.lines().take(40).collect::<Vec<_>>().join("\n")
        );
    }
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
        err.contains("Vivado does not support") && err.contains("--flow ise"),
        "{err}"
    );
    let out = perch(&["gen", "--board", "nexys-a7", "--flow", "ise", "--out", d]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("use --flow vivado"));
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
    let cfg = dir.path().join("small.toml");
    std::fs::write(
        &cfg,
        "[frame]\nwidth = 64\nheight = 48\n[region]\nvalid_radius = 10\nbar_diameter_min = 3\nbar_diameter_max = 16\n\
         [hough]\nshift = 4\n[extract]\nhough_floor = 16\n[pwm]\nperiod_us = 2500\n[clock]\nsystem_hz = 1000000\n[video]\ncolor_bits = 8\n",
    )
    .unwrap();
    let out = perch(&[
        "gen",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let tb = format!(
        r#"`timescale 1ns/1ps
module tb;
  reg clk = 0, reset_n = 0, pclk = 0, href = 0, vsync = 0, rc_yaw = 0, rc_trigger = 0;
  reg [9:0] d = 0;
{dut}  always #500 clk = ~clk;
  always #700 pclk = ~pclk;
  integer rise = -1, pulses = 0;
  always @(posedge pwm) rise = $time;
  // A pulse is a rising edge followed by a falling one (not x -> 0 at start-up).
  always @(negedge pwm) if (rise >= 0) begin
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
        dut = common::DUT
    );
    let text = common::icarus_run(dir.path(), &tb);
    let pulses: Vec<&str> = text.lines().filter(|l| l.starts_with("PULSE")).collect();
    assert_eq!(pulses, ["PULSE 1500"; 3], "{text}");
}
