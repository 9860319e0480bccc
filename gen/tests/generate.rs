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
