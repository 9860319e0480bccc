//! The front half at the default configuration generates Verilog, and one
//! Hough bank (two angles) maps to one RAMB16BWER.

use perch_hdl::front_half::FrontHalf;
use perch_hdl::hough_bank::HoughBank;
use perch_hdl::Params;
use rust_hdl::prelude::*;
use std::process::Command;

#[test]
fn default_front_half_generates_verilog_with_one_ram_per_angle_pair() {
    let p = Params::default();
    let mut uut = FrontHalf::new(&p);
    uut.connect_all();
    let v = generate_verilog(&uut);
    assert!(v.contains("module top("));
    assert_eq!(
        v.matches(&format!(
            "reg[{}:0] mem[1023:0];",
            perch_hdl::COUNT_BITS - 1
        ))
        .count(),
        p.angles() / 2
    );
    // One module per FIHT2 slice (rust-hdl names every instance's module).
    let slices = v
        .lines()
        .filter_map(|l| l.strip_prefix("module top$slices$"))
        .filter(|rest| {
            rest.split('(')
                .next()
                .unwrap()
                .chars()
                .all(|c| c.is_ascii_digit())
        })
        .count();
    assert_eq!(slices, p.half_angles());
}

#[test]
fn one_hough_bank_is_one_ramb16_on_spartan6() {
    let p = Params::default();
    let mut bank = HoughBank::new(&p);
    bank.connect_all();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bank.v");
    std::fs::write(&file, generate_verilog(&bank)).unwrap();
    let out = Command::new("yosys")
        .arg("-p")
        .arg(format!(
            "read_verilog {}; synth_xilinx -family xc6s -top top; stat",
            file.display()
        ))
        .output()
        .expect("yosys not found: ./scripts/test-all.sh installs it");
    let log = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{log}");
    let total = log.rsplit("=== design hierarchy ===").next().unwrap();
    let count = |cell: &str| {
        total
            .lines()
            .filter_map(|l| {
                l.trim()
                    .strip_prefix(cell)
                    .map(|n| n.trim().parse::<u32>().unwrap_or(0))
            })
            .sum::<u32>()
    };
    assert_eq!(count("RAMB8BWER"), 0, "{total}");
    assert_eq!(count("RAMB16BWER"), 1, "{total}");
    assert_eq!(count("DSP48A1"), 0, "{total}");
}
