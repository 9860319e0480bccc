//! The board's own top in simulation: `perch sim --board NAME` runs the very
//! `perch_top` that `perch gen --board NAME` writes (the board's clock
//! primitive and its model, the oscillator at the board's frequency, the
//! core in reset until lock) on the reduced chip, for every built-in board;
//! and a top whose PLL has a wrong feedback divider fails.

use crate::common;
use common::{board_config, perch, scenes, text};
use perch::boards::board::BoardSource;
use perch::verify::sim_top::SimTop;
use perch_sim::scene::SceneKind;
use std::path::{Path, PathBuf};

/// `perch sim --board NAME` on two frames: both match, and the core's clock
/// runs at the board's system clock.
fn sim_on_board(name: &str) {
    let dir = tempfile::tempdir().unwrap();
    let (config, cfg) = board_config(dir.path());
    let top = SimTop::resolve(&config, &BoardSource::default(), name).unwrap();
    let images = scenes(
        &top.params,
        dir.path(),
        &[(SceneKind::Clean, 1), (SceneKind::Clean, 2)],
    );
    let mut args = vec!["sim", "--board", name, "--config", cfg.to_str().unwrap()];
    args.extend(images.iter().map(|i| i.to_str().unwrap()));
    let out = perch(&args);
    let all = text(&out);
    println!("{all}");
    assert!(out.status.success(), "{name}: {all}");
    assert!(
        all.contains("verilator: 2 of 2 frames match"),
        "{name}: {all}"
    );
    let period_ps = 1e12 / top.params.clock.system_hz as f64;
    assert!(
        all.contains(&format!("SYSCLK {period_ps:.1} ps")),
        "{name}: the core's clock at {period_ps:.1} ps: {all}"
    );
    assert!(!all.contains("MISMATCH"), "{name}: {all}");
    if name == "ulx3s" {
        // The GPDI port: black, then each frame's picture, each shown.
        assert_eq!(dvi_shown(&all), 3, "{all}");
    }
}

/// From `DVI n monitor frames; shown per picture: a b c`: how many pictures,
/// each shown at least once.
fn dvi_shown(all: &str) -> usize {
    let line = all
        .lines()
        .find(|l| l.starts_with("DVI ") && l.contains("shown per picture:"))
        .unwrap_or_else(|| panic!("no DVI summary: {all}"));
    let counts: Vec<usize> = line
        .split(':')
        .nth(1)
        .unwrap()
        .split_whitespace()
        .map(|n| n.parse().unwrap())
        .collect();
    assert!(counts.iter().all(|&n| n >= 1), "{line}");
    counts.len()
}

#[test]
fn a_dvi_symbol_the_model_does_not_send_fails() {
    let dir = tempfile::tempdir().unwrap();
    let (top, tb) = ulx3s_testbench(dir.path());
    let all = run_testbench(&tb);
    assert!(all.contains("PASS"), "{all}");
    assert_eq!(dvi_shown(&all), 2, "{all}");
    // The twin: the frame's picture with one symbol off (pixel (5, 3)'s red).
    let hex = tb.join("exp_dvi.hex");
    let mut lines: Vec<String> = std::fs::read_to_string(&hex)
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    let w = top.params.frame.width as usize;
    let at = w * top.params.frame.height as usize + 3 * w + 5;
    let word = u32::from_str_radix(&lines[at], 16).unwrap() ^ 1;
    lines[at] = format!("{word:08x}");
    std::fs::write(&hex, lines.join("\n") + "\n").unwrap();
    let all = run_testbench(&tb);
    assert!(
        all.contains("DVI MISMATCH monitor frame") && all.contains("pixel (5, 3)"),
        "{all}"
    );
    assert!(
        all.contains("DVI MISMATCH picture 1 was never shown"),
        "{all}"
    );
    assert!(all.contains("FAIL") && !all.contains("PASS"), "{all}");
}

#[test]
fn the_atlys_top_equals_the_model() {
    sim_on_board("atlys");
}

#[test]
fn the_nexys_a7_top_equals_the_model() {
    sim_on_board("nexys-a7");
}

#[test]
fn the_ulx3s_top_with_its_pll_equals_the_model() {
    sim_on_board("ulx3s");
}

#[test]
fn every_builtin_board_is_simulated_here() {
    let here = include_str!("board_top.rs");
    let boards = BoardSource::default().known().unwrap();
    assert_eq!(boards.len(), 3, "{boards:?}");
    for b in boards {
        assert!(
            here.contains(&format!("sim_on_board(\"{b}\")")),
            "board `{b}` has no `perch sim --board` test"
        );
    }
}

/// `perch testbench --board ulx3s` on one clean frame of the small chip,
/// into `dir/tb`: the top as the board adapts it, and the folder.
fn ulx3s_testbench(dir: &Path) -> (SimTop, PathBuf) {
    let (config, cfg) = board_config(dir);
    let top = SimTop::resolve(&config, &BoardSource::default(), "ulx3s").unwrap();
    let images = scenes(&top.params, dir, &[(SceneKind::Clean, 1)]);
    let tb = dir.join("tb");
    let out = perch(&[
        "testbench",
        "--board",
        "ulx3s",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        tb.to_str().unwrap(),
        "--image",
        images[0].to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out));
    (top, tb)
}

/// The exported testbench in `tb`, built and run in Verilator: its printout.
fn run_testbench(tb: &Path) -> String {
    let (run, _) = perch::verify::cosim::build_and_run(
        perch::verify::cosim::Simulator::Verilator,
        tb,
        "perch_tb",
        &["perch_tb.v", "perch_top.v"],
        false,
        std::time::Duration::from_secs(600),
        |_| {},
    )
    .unwrap();
    run.text()
}

#[test]
fn a_pll_with_a_wrong_feedback_divider_fails() {
    let dir = tempfile::tempdir().unwrap();
    let (top, tb) = ulx3s_testbench(dir.path());
    // The twin: the PLL's feedback divider one more than the plan's.
    let path = tb.join("perch_top.v");
    let verilog = std::fs::read_to_string(&path).unwrap();
    // The system clock's PLL (the DVI output has one of its own).
    let xclk = verilog
        .find("module perch_xclk(")
        .expect("the ULX3S top has perch_xclk");
    let module_end = xclk + verilog[xclk..].find("endmodule").unwrap();
    assert_eq!(verilog[xclk..module_end].matches(".CLKFB_DIV(").count(), 1);
    let at = xclk
        + verilog[xclk..]
            .find(".CLKFB_DIV(")
            .expect("the ULX3S top has its PLL")
        + 11;
    let end = at + verilog[at..].find(')').unwrap();
    let divider: u32 = verilog[at..end].parse().unwrap();
    let twin = format!("{}{}{}", &verilog[..at], divider + 1, &verilog[end..]);
    std::fs::write(&path, twin).unwrap();
    let all = run_testbench(&tb);
    let want = 1e12 / top.params.clock.system_hz as f64;
    let got = want * divider as f64 / (divider + 1) as f64;
    let measured: f64 = all
        .split("SYSCLK MISMATCH period ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no SYSCLK mismatch: {all}"));
    assert!(
        (measured - got).abs() < got * 0.002,
        "the core's clock at {measured} ps, the twin's PLL makes {got:.1} ps: {all}"
    );
    assert!(all.contains("FAIL") && !all.contains("PASS"), "{all}");
}

#[test]
fn a_clock_the_board_cannot_make_and_a_netlist_of_an_ecp5_top_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    // The 2 MHz chip on the default board (its 100 MHz oscillator).
    let (p, small) = common::small(dir.path());
    let images = scenes(&p, dir.path(), &[(SceneKind::Clean, 1)]);
    let out = perch(&[
        "sim",
        "--config",
        small.to_str().unwrap(),
        images[0].to_str().unwrap(),
    ]);
    let all = text(&out);
    assert_eq!(out.status.code(), Some(2), "{all}");
    assert!(
        all.contains("board `atlys`") && all.contains("--board none"),
        "{all}"
    );
    // yosys's synth_xilinx netlist of the ULX3S top.
    let (_, cfg) = board_config(dir.path());
    let out = perch(&[
        "sim",
        "--board",
        "ulx3s",
        "--netlist",
        "--config",
        cfg.to_str().unwrap(),
        images[0].to_str().unwrap(),
    ]);
    let all = text(&out);
    assert_eq!(out.status.code(), Some(2), "{all}");
    assert!(
        all.contains("--netlist synthesizes for the Spartan-6"),
        "{all}"
    );
}
