//! The front half at the default configuration generates Verilog with one
//! Hough RAM per angle pair (yosys maps one bank to one RAMB16BWER:
//! `gen/tests/generate.rs`).

use perch_hdl::front_half::FrontHalf;
use perch_hdl::Params;
use rust_hdl::prelude::*;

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
