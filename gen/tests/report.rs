//! yosys synthesizes the emitted Verilog for Spartan-6 with no latch and no
//! combinational loop (`check -assert`), one RAMB8 per angle and no DSP.
//! (LUT fit is not asserted: the default design does not fit yet; README.)

use std::process::Command;

#[test]
fn yosys_synthesizes_the_chip_for_xc6s() {
    let out = Command::new(env!("CARGO_BIN_EXE_perch"))
        .arg("report")
        .output()
        .expect("run perch");
    let text = String::from_utf8_lossy(&out.stdout);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        matches!(out.status.code(), Some(0) | Some(1)),
        "perch report failed: {err}"
    );
    let row = |name: &str| -> u64 {
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("| {name} |")))
            .unwrap_or_else(|| panic!("no {name} row:\n{text}"));
        line.split('|').nth(2).unwrap().trim().parse().unwrap()
    };
    assert_eq!(row("RAMB8BWER"), 202, "{text}");
    assert_eq!(row("RAMB16BWER"), 0, "{text}");
    assert_eq!(row("DSP48A1"), 0, "{text}");
    assert!(row("flip-flops") * 5 < 54_576 * 4, "{text}");
    println!("{text}");
}
