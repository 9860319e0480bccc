//! `perch report`: the emitted Verilog synthesized with yosys for the
//! board's part, its resources against the part's capacity and against the
//! estimate `perch gen` checks; with a `[lens]`, the lens's share.

use crate::base::config::Config;
use crate::boards::board::BoardSource;
use crate::boards::design::BoardDesign;
use crate::flows::resources::{estimate_for, synthesize, table, Resources};
use crate::fpga::parts::Capacity;
use anyhow::Result;
use perch_hdl::params::LensParams;

/// `perch report`: synthesize the board's design and print the table;
/// `Ok(false)` when it does not fit with the margins.
pub fn report(config: &Config, boards: &BoardSource, board_name: &str) -> Result<bool> {
    let design = BoardDesign::resolve(config, boards, board_name)?;
    let (params, cap) = (&design.params, &design.capacity);
    let res = synthesize_design(&design)?;
    print!("{}", table(&res, cap));
    if !params.lens.is_none() {
        // The lens's share: the same configuration without it, synthesized too.
        let mut plain = config.clone();
        plain.params.lens = LensParams::default();
        let without = synthesize_design(&BoardDesign::resolve(&plain, boards, board_name)?)?;
        print!("{}", lens_share(&res, &without, cap));
    }
    let est = estimate_for(params, cap);
    println!(
        "The estimate `perch gen` checks: {} LUTs, {} flip-flops, {} 18 Kb RAMs.",
        est.luts, est.ffs, est.ramb16
    );
    let problems = res.fit_problems(cap);
    if problems.is_empty() {
        println!(
            "fits the {} with at least 20 % of LUTs and flip-flops free",
            cap.device
        );
    } else {
        println!(
            "does NOT fit the {} with the required margins:\n  {}",
            cap.device,
            problems.join("\n  ")
        );
    }
    Ok(problems.is_empty())
}

/// yosys's resources for a board's design.
fn synthesize_design(design: &BoardDesign) -> Result<Resources> {
    let dir = tempfile::tempdir()?;
    let file = dir.path().join("perch_top.v");
    std::fs::write(&file, &design.emitted.text)?;
    Ok(synthesize(&file, &design.capacity)?.0)
}

/// The table of what the lens costs: the chip without it, with it, the
/// difference.
fn lens_share(with: &Resources, without: &Resources, cap: &Capacity) -> String {
    let mut out = "\nThe lens's share (the same configuration with `lens.model = \"none\"`, \
                   synthesized too):\n\n| resource | without the lens | with it | the lens adds |\n\
                   |---|---:|---:|---:|\n"
        .to_string();
    let rows = [
        ("LUTs", without.luts as f64, with.luts as f64),
        ("flip-flops", without.ffs as f64, with.ffs as f64),
        (
            "block RAM (18 Kb equivalents)",
            without.ramb16_equivalents(),
            with.ramb16_equivalents(),
        ),
        (cap.dsp_cell, without.dsp as f64, with.dsp as f64),
    ];
    for (name, a, b) in rows {
        out += &format!("| {name} | {a} | {b} | {:+} |\n", b - a);
    }
    out
}
