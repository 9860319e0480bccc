//! yosys synthesizes the emitted Verilog for Spartan-6 with no latch and no
//! combinational loop (`check -assert`), one RAMB16 per pipeline slice (two
//! angles), a DSP for each scan lane's chord weight and no other, and the
//! default design fits the XC6SLX45 with a fifth of
//! its LUTs and flip-flops free; so does the design with PID yaw control.

mod common;
use common::perch;

/// `perch report` with `args`: its printout and a reader of its table's rows.
fn report(args: &[&str]) -> (String, impl Fn(&str) -> u64) {
    let mut all = vec!["report"];
    all.extend_from_slice(args);
    let out = perch(&all);
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "perch report failed: {err}");
    let table = text.clone();
    let row = move |name: &str| -> u64 {
        let line = table
            .lines()
            .find(|l| l.starts_with(&format!("| {name} |")))
            .unwrap_or_else(|| panic!("no {name} row:\n{table}"));
        line.split('|').nth(2).unwrap().trim().parse().unwrap()
    };
    (text, row)
}

#[test]
fn the_pid_controller_with_the_static_threshold_fits_without_a_histogram() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("pid.toml");
    std::fs::write(
        &cfg,
        "[yaw]\ncontroller = \"pid\"\n[binarize]\nmode = \"static\"\n",
    )
    .unwrap();
    let (text, row) = report(&["--config", cfg.to_str().unwrap()]);
    assert_eq!(row("DSP48A1"), 2, "{text}");
    // Otsu's histogram is never written in static mode: synthesis removes it.
    assert_eq!(row("RAMB8BWER"), 0, "{text}");
    assert_eq!(row("RAMB16BWER"), 101, "{text}");
    assert!(row("flip-flops") * 5 < 54_576 * 4, "{text}");
    assert!(row("LUTs (LUT1..LUT6)") * 5 < 27_288 * 4, "{text}");
    println!("{text}");
}

#[test]
fn yosys_synthesizes_the_chip_for_xc6s() {
    let (text, row) = report(&[]);
    // 101 Hough banks, and Otsu's histogram (256 x 19) in a RAMB8BWER.
    assert_eq!(row("RAMB16BWER"), 101, "{text}");
    assert_eq!(row("RAMB8BWER"), 1, "{text}");
    // The two scan lanes' chord weights (issue 24), one multiplier each.
    assert_eq!(row("DSP48A1"), 2, "{text}");
    assert!(row("flip-flops") * 5 < 54_576 * 4, "{text}");
    assert!(row("LUTs (LUT1..LUT6)") * 5 < 27_288 * 4, "{text}");
    // The estimate `perch gen` checks is within 5 % of the synthesized count.
    let est = text
        .lines()
        .find_map(|l| l.strip_prefix("The estimate `perch gen` checks: "))
        .unwrap_or_else(|| panic!("no estimate line:\n{text}"));
    let est_luts: u64 = est.split(' ').next().unwrap().parse().unwrap();
    let luts = row("LUTs (LUT1..LUT6)");
    assert!(
        est_luts.abs_diff(luts) * 20 <= luts,
        "estimate {est_luts} vs {luts} LUTs"
    );
    // The speed proxy: the docs' figure (33 cells deep, carry and
    // multiplexer cells counted) with two cells of slack for yosys's
    // mapping, which varies with the rest of the netlist.
    let levels: u64 = text
        .lines()
        .find_map(|l| l.strip_prefix("Longest register-to-register path: "))
        .and_then(|l| l.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no path-depth line:\n{text}"));
    assert!((2..=35).contains(&levels), "{levels} cells deep:\n{text}");
    println!("{text}");
}
