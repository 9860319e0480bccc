//! `perch build` through the whole open ECP5 flow on a reduced chip (64x48,
//! K = 26, the static threshold, the default clocks: a few minutes, where the
//! full chip takes about twenty): yosys, nextpnr-ecp5 and ecppack make a
//! bitstream, the figures are read from nextpnr's report, and the system
//! clock judged at 400 MHz (`--target-mhz 400`) fails the build with its
//! clock, slack and path named. The full chip's figures are measured in
//! docs/figures.md.

use crate::common;
use common::{perch, text};
use serde_json::Value;

/// The reduced chip: every block but Otsu's unit, a 64x48 frame, K = 26.
const SMALL: &str = "[frame]\nwidth = 64\nheight = 48\n[binarize]\nmode = \"static\"\n\
[region]\nvalid_radius = 10\nbar_diameter_min = 3\nbar_diameter_max = 16\n\
[hough]\nshift = 3\n[extract]\nhough_floor = 16\n";

#[test]
fn the_reduced_chip_builds_a_bitstream_and_a_system_clock_asked_too_fast_fails_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("small.toml");
    std::fs::write(&config, SMALL).unwrap();
    let out = dir.path().join("build");
    // A stand-in openFPGALoader on PATH, recording its arguments: with
    // --program a build that misses its clock is not loaded.
    let bin = common::stand_in(dir.path(), "done", 0);
    let record = bin.join("args.txt");
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap());
    let with_loader = |args: &[&str]| common::perch_with_path(args, &path);
    let run = with_loader(&[
        "build",
        "--config",
        config.to_str().unwrap(),
        "--board",
        "ulx3s",
        "--target-mhz",
        "400",
        "--out",
        out.to_str().unwrap(),
        "--program",
    ]);
    let said = text(&run);
    assert!(
        said.contains("not programmed: a bitstream that misses its clocks"),
        "{said}"
    );
    assert!(!record.exists(), "the loader ran on a failing build");
    // The answer is no, and says why: the clock, its slack, its path.
    assert_eq!(run.status.code(), Some(1), "{said}");
    assert!(
        said.contains("timing fails: clock sys_clk reaches")
            && said.contains("against 400.00 MHz asked: slack -")
            && said.contains("its critical path")
            && said.contains("from core."),
        "{said}"
    );
    // The bitstream is there all the same.
    let bit = std::fs::metadata(out.join("perch_top.bit")).expect("perch_top.bit");
    assert!(bit.len() > 100_000, "{} bytes", bit.len());
    // The figures are nextpnr's: its report, read back.
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("perch_top.report.json")).unwrap())
            .unwrap();
    let clocks = summary["clocks"].as_array().unwrap();
    // The system clock, the camera's, and the DVI output's pixel and serial clocks.
    let names: Vec<&str> = clocks
        .iter()
        .map(|c| c["clock"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        ["cam_pclk", "dvi_pix_clk", "dvi_ser_clk", "sys_clk"],
        "{summary}"
    );
    let sys = clocks.iter().find(|c| c["clock"] == "sys_clk").unwrap();
    // The asked frequency is the constraint nextpnr judged (not the board's
    // it derives through the PLL), read back from its own report.
    assert_eq!(sys["constraint_mhz"].as_f64(), Some(400.0), "{sys}");
    assert_eq!(
        sys["constraint_mhz"].as_f64(),
        report["fmax"]["$glbnet$sys_clk"]["constraint"].as_f64()
    );
    // The same figure, to JSON's float round trip (serde_json reads a
    // decimal to within a unit in the last place).
    let (ours, theirs) = (
        sys["achieved_mhz"].as_f64().unwrap(),
        report["fmax"]["$glbnet$sys_clk"]["achieved"]
            .as_f64()
            .unwrap(),
    );
    assert!(
        (ours - theirs).abs() <= theirs * 1e-12,
        "{ours} vs {theirs}"
    );
    // The camera clock keeps the board's 25 MHz and closes.
    let cam = clocks.iter().find(|c| c["clock"] == "cam_pclk").unwrap();
    let asked = cam["constraint_mhz"].as_f64().unwrap();
    assert!((asked - 25.0).abs() < 25.0 * 1e-4, "{cam}");
    assert!(cam["achieved_mhz"].as_f64().unwrap() >= asked, "{cam}");
    // The bitstream's PLL still makes the board's system clock: the LPF says so.
    let board_hz = perch::boards::board::BoardSource::default()
        .load("ulx3s")
        .unwrap()
        .system_clock_hz
        .unwrap();
    let lpf = std::fs::read_to_string(out.join("perch_top.lpf")).unwrap();
    assert!(
        lpf.contains("FREQUENCY NET \"sys_clk\" 400.000000 MHz;")
            && lpf.contains(&format!(
                "(the PLL still makes {:.6} MHz)",
                board_hz as f64 / 1e6
            )),
        "{lpf}"
    );
    let comb = summary["utilisation"]
        .as_array()
        .unwrap()
        .iter()
        .find(|u| u["resource"] == "TRELLIS_COMB")
        .unwrap();
    assert_eq!(
        comb["used"].as_u64(),
        report["utilization"]["TRELLIS_COMB"]["used"].as_u64()
    );
    assert!(std::fs::read_to_string(out.join("summary.txt"))
        .unwrap()
        .contains("critical path of sys_clk"));
    // `perch program` loads that bitstream into the board by its name.
    let bit = out.join("perch_top.bit");
    let run = with_loader(&["program", "--board", "ulx3s", bit.to_str().unwrap()]);
    assert!(run.status.success(), "{}", text(&run));
    let args = std::fs::read_to_string(&record).unwrap();
    assert_eq!(args, format!("-b\nulx3s\n{}\n", bit.display()));
}

/// `--target-mhz` refused before anything is built: a frequency the ECP5's
/// PLL could not make (both values named), and a board whose flow is not
/// nextpnr's.
#[test]
fn a_target_the_pll_cannot_make_or_a_vendor_flow_is_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("build");
    let run = |board: &str, mhz: &str| {
        perch(&[
            "build",
            "--board",
            board,
            "--target-mhz",
            mhz,
            "--out",
            out.to_str().unwrap(),
        ])
    };
    for mhz in ["450", "2", "0"] {
        let r = run("ulx3s", mhz);
        let said = text(&r);
        assert_ne!(r.status.code(), Some(0), "{said}");
        assert!(
            said.contains(&format!(
                "--target-mhz {mhz}: the ECP5's EHXPLLL makes its outputs at 3.125..=400 MHz"
            )),
            "{said}"
        );
    }
    let r = run("atlys", "100");
    let said = text(&r);
    assert_ne!(r.status.code(), Some(0), "{said}");
    assert!(
        said.contains("board `atlys` builds with the ise flow"),
        "{said}"
    );
    assert!(!out.exists(), "nothing is written for a refused build");
}
