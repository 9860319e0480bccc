//! `perch prove`: the emitted Verilog's safety properties proved with yosys
//! and ABC (`verify::prove`), one verdict per property.

use crate::verify::prove::{prove, report};
use crate::verify::sim_top::SimTop;
use anyhow::{bail, Result};
use std::path::PathBuf;

/// What `perch prove` was asked.
#[derive(Clone, Debug)]
pub struct ProveOptions {
    /// The deepest induction tried (clocks).
    pub depth: usize,
    /// How far from power-up (clocks) bmc3 looks for a trace when the
    /// induction does not close.
    pub search: usize,
    /// Where counterexample traces (AIGER witnesses, with their maps) are written.
    pub out: PathBuf,
}

/// Prove the emitted Verilog's properties; print a verdict per property.
/// `Ok(false)` when one is not proved.
pub fn run(top: &SimTop, args: &ProveOptions) -> Result<bool> {
    if args.depth == 0 || args.search == 0 {
        bail!("--depth and --search must be at least 1");
    }
    let results = prove(
        &top.params,
        &top.verilog,
        args.depth,
        args.search,
        &args.out,
    )?;
    Ok(report(&results))
}
