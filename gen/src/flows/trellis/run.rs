//! The open ECP5 flow run here (native yosys/nextpnr-ecp5/ecppack on PATH,
//! else the YoWASP builds), each step with a progress display and a
//! wall-clock limit, and its report read into the summary.

use super::report::parse_nextpnr_report;
use super::{commands, Step};
use crate::base::tools;
use crate::base::tools::{open_tool, run_open_tool, succeeded};
use crate::boards::board::Board;
use crate::flows::summary::Summary;
use crate::verilog;
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::Path;
use std::time::Duration;

/// Wall-clock limits per step (the full chip: synthesis about 6 min,
/// placement and routing about 10 min on two cores).
const SYNTH_LIMIT: Duration = Duration::from_secs(60 * 60);
const PNR_LIMIT: Duration = Duration::from_secs(120 * 60);
const PACK_LIMIT: Duration = Duration::from_secs(10 * 60);

/// What a run of the flow is asked besides the board: nextpnr's placer
/// seed and worker threads.
#[derive(Debug, Clone, Copy)]
pub struct RunOptions {
    pub seed: u64,
    pub threads: u32,
}

fn limit_of(step: &Step) -> Duration {
    match step.program {
        "yosys" => SYNTH_LIMIT,
        "nextpnr-ecp5" => PNR_LIMIT,
        _ => PACK_LIMIT,
    }
}

/// Run one step in `dir` with a spinner; its output is in its log file.
fn run_step(dir: &Path, step: &Step, index: usize, count: usize) -> Result<()> {
    let program = open_tool(step.program)?;
    let bar = ProgressBar::new_spinner();
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{prefix}] {msg} {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    bar.set_prefix(format!("{}/{count}", index + 1));
    bar.set_message(format!("{} ({program})", step.what));
    bar.enable_steady_tick(Duration::from_millis(250));
    let result = run_open_tool(dir, &program, &step.args, limit_of(step));
    bar.finish_and_clear();
    let done = result?;
    eprintln!(
        "perch build: {} done in {:.0} s",
        step.what,
        done.elapsed.as_secs_f64()
    );
    succeeded(&program, &done)
}

/// The open ECP5 flow in `dir` (which holds `perch gen`'s files).
pub fn run_trellis(
    dir: &Path,
    board: &Board,
    freq_mhz: f64,
    options: RunOptions,
) -> Result<Summary> {
    let mut steps = commands(board, freq_mhz, options.seed);
    // perch judges the timing itself, from the report: nextpnr writes it
    // (and the bitstream's configuration) even when timing fails.
    if let Some(pnr) = steps.iter_mut().find(|s| s.program == "nextpnr-ecp5") {
        pnr.args.push("--timing-allow-fail".into());
        pnr.args
            .extend(["--threads".into(), options.threads.to_string()]);
    }
    let count = steps.len();
    let mut pnr_program = String::new();
    for (i, step) in steps.iter().enumerate() {
        run_step(dir, step, i, count)?;
        if step.program == "nextpnr-ecp5" {
            pnr_program = tools::program_for(step.program).unwrap_or_default();
        }
    }
    let report = dir.join("perch_top.report.json");
    let json = std::fs::read_to_string(&report)
        .with_context(|| format!("nextpnr wrote no report ({})", report.display()))?;
    let (utilisation, clocks, critical_paths) = parse_nextpnr_report(&json)?;
    Ok(Summary {
        board: board.name.clone(),
        device: format!("{}-{} {}", board.part, board.speed, board.package),
        tool: pnr_program,
        seed: Some(options.seed),
        utilisation,
        clocks,
        critical_paths,
    })
}

/// The system clock was judged at the asked frequency: a constraint that
/// did not reach nextpnr is an error, not a summary that looks met.
pub fn check_judged_at(summary: &Summary, target_mhz: f64) -> Result<()> {
    let net = verilog::SYSTEM_CLOCK_NET;
    let Some(sys) = summary.clocks.iter().find(|c| c.clock == net) else {
        bail!("--target-mhz {target_mhz}: nextpnr's report has no clock {net}");
    };
    if (sys.constraint_mhz - target_mhz).abs() > target_mhz * 1e-4 {
        bail!(
            "--target-mhz {target_mhz}: nextpnr judged {net} at {:.2} MHz, not the {target_mhz} MHz asked",
            sys.constraint_mhz
        );
    }
    Ok(())
}
