//! The gate-level netlist: yosys's `synth_xilinx -family xc6s` of the
//! emitted Verilog, written back as Verilog of Xilinx primitives, and what
//! a simulator needs besides to run it (yosys's `cells_sim.v` for the LUTs,
//! carry chains, flip-flops and DSP48A1; perch's RAMB16BWER and RAMB8BWER
//! models).

use crate::base::tools::{self, Tool};
use crate::fpga::family::Family;
use crate::verilog::ramb16bwer;
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// perch's model of Spartan-6's 9 Kb block RAM (the 18 Kb one is
/// `verilog::ramb16bwer`).
pub const RAMB8BWER_MODEL: &str = include_str!("../verilog/ramb8bwer.v");

/// How long `yosys-config` may take to answer.
const CONFIG_LIMIT: Duration = Duration::from_secs(60);

/// How long synthesis may take (the full chip takes minutes).
const SYNTH_LIMIT: Duration = Duration::from_secs(3600);

/// The netlist of `verilog`'s module `top` (the hierarchy kept, so that the
/// blocks' names survive), as Verilog.
pub fn synthesize(verilog: &str, top: &str) -> Result<String> {
    let dir = tempfile::tempdir()?;
    std::fs::write(dir.path().join("rtl.v"), verilog)?;
    let script = format!(
        "read_verilog rtl.v; {}; write_verilog -noattr netlist.v",
        Family::Spartan6.synth_command(top)
    );
    let run = tools::run(Tool::Yosys, &["-q", "-p", &script], dir.path(), SYNTH_LIMIT)?;
    if !run.success() {
        bail!("yosys could not synthesize {top}:\n{}", run.text());
    }
    std::fs::read_to_string(dir.path().join("netlist.v")).context("reading yosys's netlist")
}

/// yosys's simulation models of the Xilinx primitives (`cells_sim.v`).
pub fn cells_sim() -> Result<PathBuf> {
    let share = tools::run(
        Tool::YosysConfig,
        &["--datdir"],
        Path::new("."),
        CONFIG_LIMIT,
    )
    .ok()
    .filter(|o| o.success())
    .map(|o| PathBuf::from(o.stdout.trim()));
    let candidates = share
        .into_iter()
        .chain(["/usr/share/yosys", "/usr/local/share/yosys"].map(PathBuf::from));
    for dir in candidates {
        let f = dir.join("xilinx").join("cells_sim.v");
        if f.exists() {
            return Ok(f);
        }
    }
    bail!("yosys's xilinx/cells_sim.v not found (looked under yosys-config --datdir, /usr/share/yosys, /usr/local/share/yosys)")
}

/// Write the primitives' models next to a netlist in `dir`: `cells_sim.v`
/// (copied), `ramb16bwer.v` and `ramb8bwer.v`; the file names to compile.
pub fn write_models(dir: &Path) -> Result<Vec<String>> {
    std::fs::copy(cells_sim()?, dir.join("cells_sim.v")).context("copying cells_sim.v")?;
    std::fs::write(dir.join("ramb16bwer.v"), ramb16bwer::MODEL)?;
    std::fs::write(dir.join("ramb8bwer.v"), RAMB8BWER_MODEL)?;
    Ok(vec![
        "cells_sim.v".into(),
        "ramb16bwer.v".into(),
        "ramb8bwer.v".into(),
    ])
}
