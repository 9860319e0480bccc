//! `perch build` for the vendor flows: run the generated script when the
//! vendor's tools are on PATH (ISE's `xst`, `vivado`), then read the
//! summary from their own reports (`ise::report`, `vivado::report`).

use crate::base::tools::{program_for, run_script};
use crate::boards::board::Board;
use crate::flows::ise::report::{parse_mrp, parse_twr};
use crate::flows::summary::Summary;
use crate::flows::vivado::report::{parse_vivado_timing, parse_vivado_utilization};
use crate::flows::Flow;
use anyhow::{bail, Context, Result};
use std::path::Path;
use std::time::Duration;

/// A vendor build of the whole chip (hours on a slow machine).
const VENDOR_LIMIT: Duration = Duration::from_secs(6 * 3600);

/// Run the vendor script in `dir` (when the tool is there) and read its reports.
pub fn run_vendor(dir: &Path, board: &Board) -> Result<Summary> {
    let flow = Flow::of(board.family);
    let (tool, script) = match flow {
        Flow::Ise => ("xst", "build_ise.sh"),
        _ => ("vivado", "build_vivado.sh"),
    };
    if program_for(tool).is_none() && std::env::var_os("XILINX").is_none() {
        bail!(
            "board `{}` builds with {}, which is not on PATH here: perch gen wrote its files and \
             {script} in {}; run it where the tool is installed (perch build does, and reads its reports)",
            board.name,
            if flow == Flow::Ise { "ISE 14.7" } else { "Vivado" },
            dir.display()
        );
    }
    let done = run_script(dir, script, VENDOR_LIMIT, |l| eprintln!("{l}"))?;
    if !done.success() {
        bail!("{script} failed ({}):\n{}", done.status, done.stderr);
    }
    let read = |name: &str| {
        std::fs::read_to_string(dir.join(name)).with_context(|| format!("{script} wrote no {name}"))
    };
    let (utilisation, (clocks, critical_paths)) = match flow {
        Flow::Ise => (
            parse_mrp(&read("perch_top_map.mrp")?),
            parse_twr(&read("perch_top.twr")?),
        ),
        _ => (
            parse_vivado_utilization(&read("perch_top_utilization.rpt")?),
            parse_vivado_timing(&read("perch_top_timing.rpt")?),
        ),
    };
    if clocks.is_empty() {
        bail!(
            "no clock's timing found in the {tool} reports in {}",
            dir.display()
        );
    }
    Ok(Summary {
        board: board.name.clone(),
        device: format!("{}{} {}", board.part, board.speed, board.package),
        tool: tool.to_string(),
        seed: None,
        utilisation,
        clocks,
        critical_paths,
    })
}
