//! `perch testbench --cocotb --board ulx3s` (issue 38): the reduced chip
//! on the ULX3S's own top, in Icarus under cocotb 2, judged by bus models
//! perch did not write (cocotbext-i2c, -uart, -dvi); and three mutants of
//! the chip, each failing the test of the output it breaks with that
//! test's message.
//!
//! The ULX3S's PLL makes nothing below 3.125 MHz, so the reduced chip runs
//! at 10 MHz here (XCLK 5 MHz, the small chip's ratio), with the telemetry
//! at 625,000 baud: 16 clocks a bit, so a bit one clock too long is 6.25 %
//! slow and a receiver's stop-bit sample, 9.5 bits after the start edge,
//! falls in the last data bit (0 in ASCII).

use crate::common;

use common::{perch, scenes, text};
use perch_sim::scene::SceneKind;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The reduced chip at the cocotb run's clocks, written to `dir`.
fn config(dir: &Path) -> PathBuf {
    let mut p = perch_sim::configs::chip_64x48();
    p.clock.system_hz = 10_000_000;
    p.camera.xclk_hz = 5_000_000;
    p.telemetry.baud = 625_000;
    // No pause after the camera's reset write, and two writes of the
    // three: Icarus under cocotb runs about 40 µs of this chip a second,
    // each test from power-up, and a write takes 0.3 ms at 100 kHz.
    p.camera.registers[0].delay_ms = 0;
    p.camera.registers.truncate(2);
    p.validate().unwrap();
    assert_eq!(p.uart_clocks_per_bit(), 16);
    let cfg = dir.join("cocotb.toml");
    std::fs::write(&cfg, p.to_toml()).unwrap();
    cfg
}

/// `perch testbench --cocotb --board ulx3s` on one painted frame, into `dir/tb`.
fn export(dir: &Path) -> PathBuf {
    let cfg = config(dir);
    let p = perch::base::config::load(Some(&cfg)).unwrap().params;
    let images = scenes(&p, dir, &[(SceneKind::Clean, 1)]);
    let tb = dir.join("tb");
    let out = perch(&[
        "testbench",
        "--cocotb",
        "--board",
        "ulx3s",
        "--camera",
        "fast",
        "--config",
        cfg.to_str().unwrap(),
        "--image",
        images[0].to_str().unwrap(),
        "--out",
        tb.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", text(&out));
    assert!(text(&out).contains("make SIM=icarus"), "{}", text(&out));
    tb
}

/// `make SIM=icarus` in `tb` (with `args`): whether it succeeded, what it
/// printed, and results.xml (or the one test's results file).
fn make(tb: &Path, args: &[&str], results: &str) -> (bool, String, String) {
    let _ = std::fs::remove_file(tb.join(results));
    let out = Command::new("make")
        .arg("SIM=icarus")
        .args(args)
        .current_dir(tb)
        .output()
        .expect("run make (the test script installs it)");
    let all = text(&out);
    let xml = std::fs::read_to_string(tb.join(results)).unwrap_or_default();
    (out.status.success(), all, xml)
}

/// Each `<testcase ...>` of a JUnit file, and whether it holds a failure.
fn testcases(xml: &str) -> Vec<(String, bool)> {
    xml.split("<testcase ")
        .skip(1)
        .map(|case| {
            let name = case
                .split(" name=\"")
                .nth(1)
                .and_then(|s| s.split('"').next())
                .unwrap_or("")
                .to_string();
            let body = case.split("</testcase>").next().unwrap_or(case);
            (name, body.contains("<failure"))
        })
        .collect()
}

/// One test alone (`make sim COCOTB_TEST_FILTER=NAME`) on the chip in
/// `tb`: it must fail, with `want` in its output.
fn fails(tb: &Path, test: &str, want: &str) {
    let results = format!("results_{test}.xml");
    let (ok, all, xml) = make(
        tb,
        &[
            "sim",
            &format!("COCOTB_TEST_FILTER={test}"),
            &format!("COCOTB_RESULTS_FILE={results}"),
        ],
        &results,
    );
    assert!(!ok, "{test} passed a mutant:\n{all}");
    assert_eq!(testcases(&xml), [(test.to_string(), true)], "{xml}");
    assert!(all.contains(want), "{test}: want `{want}`:\n{all}");
}

/// `perch_top.v` in `tb` with `from` (found exactly once) made `to`.
fn mutate(tb: &Path, pristine: &str, from: &str, to: &str) {
    assert_eq!(pristine.matches(from).count(), 1, "`{from}` in perch_top.v");
    std::fs::write(tb.join("perch_top.v"), pristine.replace(from, to)).unwrap();
}

#[test]
fn the_cocotb_testbench_passes_and_each_mutant_fails_its_judge() {
    let dir = tempfile::tempdir().unwrap();
    let tb = export(dir.path());
    // The Makefile runs the tests perch declares, each once.
    let makefile = std::fs::read_to_string(tb.join("Makefile")).unwrap();
    let py = std::fs::read_to_string(tb.join("test_perch.py")).unwrap();
    for t in perch::verify::cocotb::TESTS {
        assert!(makefile.contains(t), "{t} in the Makefile");
        assert_eq!(py.matches(&format!("async def {t}(dut)")).count(), 1, "{t}");
    }
    assert_eq!(
        py.matches("@cocotb.test()").count(),
        perch::verify::cocotb::TESTS.len()
    );

    let (ok, all, xml) = make(&tb, &[], "results.xml");
    println!("{all}");
    assert!(ok, "the chip failed its cocotb testbench:\n{all}");
    let cases = testcases(&xml);
    let mut names: Vec<&str> = cases.iter().map(|(n, _)| n.as_str()).collect();
    let mut tests = perch::verify::cocotb::TESTS.to_vec();
    (names.sort(), tests.sort());
    assert_eq!(names, tests, "{xml}");
    assert!(cases.iter().all(|(_, failed)| !failed), "{xml}");
    // What each judge counted (expect.json holds the model's counts).
    let expect: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(tb.join("expect.json")).unwrap()).unwrap();
    let writes = expect["sccb"]["writes"].as_array().unwrap().len();
    let bytes = expect["uart"]["bytes"].as_array().unwrap().len();
    let pictures = expect["dvi"]["pictures"].as_array().unwrap().len();
    assert!(
        writes == 2 && bytes >= 30 && pictures >= 2,
        "{writes} {bytes} {pictures}"
    );
    assert!(
        all.contains(&format!("SCCB: {writes} writes, each the model's")),
        "{all}"
    );
    assert!(all.contains(&format!("telemetry: {bytes} bytes")), "{all}");
    assert!(
        all.contains("DVI: ") && all.contains("shown per picture: ["),
        "{all}"
    );

    let pristine = std::fs::read_to_string(tb.join("perch_top.v")).unwrap();
    // The camera's second register written one higher (0x11 = 0x41).
    mutate(
        &tb,
        &pristine,
        "8'h1: data = 34'h1140;",
        "8'h1: data = 34'h1141;",
    );
    fails(
        &tb,
        "test_sccb_writes",
        "SCCB write 1: register 0x11 = 0x41, the model 0x11 = 0x40",
    );
    // A UART bit one system clock too long (16 clocks a bit, 17 sent).
    mutate(
        &tb,
        &pristine,
        "localparam  baud_last = 16'hf;",
        "localparam  baud_last = 16'h10;",
    );
    fails(&tb, "test_telemetry_bytes", "framing error (stop bit low)");
    // Blue's control symbol for (C1, C0) = 01 (HSYNC's level) wrong.
    mutate(
        &tb,
        &pristine,
        "localparam  control$1 = 10'b10101011;",
        "localparam  control$1 = 10'b10101010;",
    );
    fails(&tb, "test_dvi_pictures", "monitor frame 0:");
}
