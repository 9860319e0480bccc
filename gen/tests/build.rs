//! `perch build` through the whole open ECP5 flow on a reduced chip (64x48,
//! K = 26, the static threshold, the default clocks: a few minutes, where the
//! full chip takes about twenty): yosys, nextpnr-ecp5 and ecppack make a
//! bitstream, the figures are read from nextpnr's report, and a deliberately
//! over-constrained camera clock (400 MHz, on a copy of the ULX3S board)
//! fails the build with its clock, slack and path named. The full chip's
//! figures are measured in docs/figures.md.

mod common;
use common::{perch, text};
use serde_json::Value;

/// The reduced chip: every block but Otsu's unit, a 64x48 frame, K = 26.
const SMALL: &str = "[frame]\nwidth = 64\nheight = 48\n[binarize]\nmode = \"static\"\n\
[region]\nvalid_radius = 10\nbar_diameter_min = 3\nbar_diameter_max = 16\n\
[hough]\nshift = 3\n[extract]\nhough_floor = 16\n";

#[test]
fn the_reduced_chip_builds_a_bitstream_and_an_over_constrained_clock_fails_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let config = dir.path().join("small.toml");
    std::fs::write(&config, SMALL).unwrap();
    // The ULX3S with PCLK asked at 400 MHz (and input timing that fits it).
    let boards = dir.path().join("boards");
    std::fs::create_dir(&boards).unwrap();
    let ulx3s = include_str!("../../constraints/ulx3s.toml");
    let fast = ulx3s
        .replace("name = \"ulx3s\"", "name = \"ulx3s-fast-pclk\"")
        .replace(
            "port = \"cam_pclk\"\nperiod_ns = 40.0",
            "port = \"cam_pclk\"\nperiod_ns = 2.5",
        )
        .replace(
            "setup_ns = 15.0\nhold_ns = 8.0",
            "setup_ns = 1.0\nhold_ns = 0.5",
        );
    assert_ne!(fast, ulx3s);
    std::fs::write(boards.join("ulx3s-fast-pclk.toml"), fast).unwrap();
    let out = dir.path().join("build");
    let run = perch(&[
        "build",
        "--config",
        config.to_str().unwrap(),
        "--boards",
        boards.to_str().unwrap(),
        "--board",
        "ulx3s-fast-pclk",
        "--out",
        out.to_str().unwrap(),
    ]);
    let said = text(&run);
    // The answer is no, and says why: the clock, its slack, its path.
    assert_eq!(run.status.code(), Some(1), "{said}");
    assert!(
        said.contains("timing fails: clock cam_pclk reaches")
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
    assert_eq!(clocks.len(), 2, "{summary}");
    let sys = clocks.iter().find(|c| c["clock"] == "sys_clk").unwrap();
    // nextpnr derives the system clock's constraint through the PLL (from the
    // oscillator's FREQUENCY), so it is 75 MHz to its float arithmetic.
    let asked = sys["constraint_mhz"].as_f64().unwrap();
    assert!((asked - 75.0).abs() < 75.0 * 1e-4, "{asked} MHz asked");
    assert_eq!(
        sys["constraint_mhz"].as_f64(),
        report["fmax"]["$glbnet$sys_clk"]["constraint"].as_f64()
    );
    assert_eq!(
        sys["achieved_mhz"].as_f64(),
        report["fmax"]["$glbnet$sys_clk"]["achieved"].as_f64()
    );
    // The system clock closes on the small chip at the board's 75 MHz.
    assert!(
        sys["achieved_mhz"].as_f64().unwrap() >= asked,
        "sys_clk: {sys}"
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
        .contains("critical path of cam_pclk"));
}
