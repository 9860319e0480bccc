//! `perch report`: the emitted Verilog synthesized with yosys for the
//! board's part, its resources against the part's capacity and against the
//! estimate `perch gen` checks.

use crate::base::config::Config;
use crate::boards::board::BoardSource;
use crate::boards::design::BoardDesign;
use crate::flows::resources::{estimate_for, synthesize, table};
use anyhow::Result;

/// `perch report`: synthesize the board's design and print the table;
/// `Ok(false)` when it does not fit with the margins.
pub fn report(config: &Config, boards: &BoardSource, board_name: &str) -> Result<bool> {
    let design = BoardDesign::resolve(config, boards, board_name)?;
    let (params, cap) = (&design.params, &design.capacity);
    let dir = tempfile::tempdir()?;
    let file = dir.path().join("perch_top.v");
    std::fs::write(&file, &design.emitted.text)?;
    let (res, _) = synthesize(&file, cap)?;
    print!("{}", table(&res, cap));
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
