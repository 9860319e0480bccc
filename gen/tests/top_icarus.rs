//! The emitted Verilog of a reduced configuration in Icarus, a frame
//! through the pins in automatic mode from the fast camera: every stage of
//! it and every PWM pulse on the pin equal the golden model (`perch sim
//! --simulator icarus`, the self-checking testbench), the frame a scene
//! rendered through the fisheye averaged down to the chip's size, the chip
//! through that lens (8 px grid: both lens units, the binarizer's and the
//! overlay's). The chip binarizes with the static threshold, which needs
//! no frame before: Otsu's pass (20,000 clocks a frame) would more than
//! double Icarus's run, and the small Otsu chip is judged in Verilator, at
//! RTL and at gate level (`cosim.rs`, `netlist.rs`). Without a lens the
//! small chip runs in Icarus through FuseSoC (`fusesoc.rs`).
//! rust-hdl's simulation of the small chip is `sim/tests/top.rs`.

use crate::common;
use common::{args, rendered_scaled, sim_matches};

#[test]
fn icarus_runs_a_scene_rendered_through_the_fisheye_through_the_small_chip_equal_to_the_model() {
    let dir = tempfile::tempdir().unwrap();
    let p = perch_sim::lensed::with_wide_lens(&perch_sim::configs::chip_64x48(), "fisheye", 8);
    let cfg = dir.path().join("small-fisheye.toml");
    std::fs::write(&cfg, p.to_toml()).unwrap();
    // The judged frame alone (the first is the frame before, for Otsu's).
    let images = rendered_scaled(&p, dir.path(), "rendered-fisheye", "steel-016").split_off(1);
    let mut a = vec![
        "sim",
        "--board",
        "none",
        "--simulator",
        "icarus",
        "--camera",
        "fast",
        "--config",
        cfg.to_str().unwrap(),
    ];
    a.extend(args(&images));
    let all = sim_matches(&a, "icarus", 1);
    let pulses: u32 = all
        .split("PWM pulses compared")
        .next()
        .and_then(|s| s.rsplit("; ").next())
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or_else(|| panic!("no pulse count in:\n{all}"));
    println!("{pulses} PWM pulses compared");
    assert!(pulses >= 5, "{pulses} pulses compared");
}
