//! `perch build`: the board's flow end to end (`perch gen`'s files, then the
//! tools), and a summary read from the tools' own reports: utilisation
//! against the device, Fmax per clock against its constraint, and each
//! clock's critical path with its start and end registers named by their
//! instance path in the design (`core.front.slot`: the register `slot` of
//! the block the core calls `front`). The summary is printed and written as
//! `summary.txt` and `summary.json`; the answer is no (exit 1) when a clock
//! misses its constraint, naming the clock, the slack and the path.
//!
//! The open ECP5 flow runs here (`flows::trellis::run`). ISE and Vivado
//! run their generated scripts when the user has them (`flows::vendor`).

use crate::base::config::Config;
use crate::base::tools::{program_for, Tool};
use crate::boards::board::{adapt_params, Board, BoardSource};
use crate::flows::program::{arguments, program, Target};
use crate::flows::summary::Summary;
use crate::flows::trellis::run::{check_judged_at, run_trellis, RunOptions};
use crate::flows::{project, trellis, vendor, Flow, BITSTREAM};
use crate::fpga::clocks::dcm_system_clock_plan;
use crate::fpga::family::Family;
use anyhow::{bail, Result};
use perch_hdl::Params;
use std::path::PathBuf;

/// What `perch build` was asked.
#[derive(Debug, Clone)]
pub struct BuildOptions {
    /// Where the generated files, the tools' logs, the bitstream and the
    /// summary go (default: build/BOARD).
    pub out: Option<PathBuf>,
    /// nextpnr's placer seed and threads.
    pub run: RunOptions,
    /// Judge the system clock at this frequency (MHz; the open ECP5 flow).
    pub target_mhz: Option<f64>,
    /// Load the bitstream into the board once its clocks are met.
    pub program: Option<Target>,
}

/// `perch build`: `Ok(false)` when timing fails (exit 1).
pub fn build(
    config: &Config,
    boards: &BoardSource,
    board_name: &str,
    options: &BuildOptions,
) -> Result<bool> {
    let out = options
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("build").join(board_name));
    let board = boards.load(board_name)?;
    let flow = Flow::of(board.family);
    if options.target_mhz.is_some() && flow != Flow::Trellis {
        bail!(
            "--target-mhz is asked of nextpnr (the trellis flow); board `{}` builds with the {} \
             flow, which times the clock its constraint file gives: change the board's period_ns instead",
            board.name,
            flow.name()
        );
    }
    if let Some(target) = options.target_mhz {
        trellis::check_target(target).map_err(anyhow::Error::msg)?;
    }
    // Before hours of tools: the board can be programmed, and the loader is there.
    if let Some(target) = options.program {
        arguments(&board, &out.join(BITSTREAM), target)?;
        let loader = Tool::OpenFpgaLoader;
        if program_for(loader.program()).is_none() {
            bail!(
                "--program: {} is not on PATH: install it ({})",
                loader.program(),
                loader.install()
            );
        }
    }
    if !project::gen(config, boards, board_name, &out, None)? {
        return Ok(false);
    }
    let params = adapt_params(&config.params, &board, config.sets_system_hz)?;
    let freq = params.clock.system_hz as f64 / 1e6;
    if let Some(target) = options.target_mhz {
        let lpf = out.join("perch_top.lpf");
        let text = std::fs::read_to_string(&lpf)? + &trellis::target_lines(&params, target);
        std::fs::write(&lpf, text)?;
    }
    let summary = match flow {
        Flow::Trellis => run_trellis(&out, &board, freq, options.run)?,
        Flow::Ise | Flow::Vivado => vendor::run_vendor(&out, &board)?,
    };
    if let Some(target) = options.target_mhz {
        check_judged_at(&summary, target)?;
    }
    let text = summary.text();
    print!("{text}");
    std::fs::write(out.join("summary.txt"), &text)?;
    std::fs::write(
        out.join("summary.json"),
        serde_json::to_string_pretty(&summary)? + "\n",
    )?;
    if out.join(BITSTREAM).exists() {
        eprintln!("perch build: wrote {}", out.join(BITSTREAM).display());
    }
    let failures = summary.timing_failures();
    if !failures.is_empty() {
        eprintln!("perch build: timing fails: {}", failures.join("; "));
        if let Some(plan) = slower_clock_plan(&board, &params, &summary) {
            eprintln!("perch build: {plan}");
        }
        if options.program.is_some() {
            eprintln!("perch build: not programmed: a bitstream that misses its clocks");
        }
        return Ok(false);
    }
    if let Some(target) = options.program {
        program(&board, &out.join(BITSTREAM), target)?;
    }
    Ok(true)
}

/// On a Spartan-6 board, whose core runs from the oscillator itself: when
/// the report shows the system clock failing, the DCM plan that would
/// lower it (docs/figures.md, "What is and is not known about Spartan-6").
pub fn slower_clock_plan(board: &Board, params: &Params, summary: &Summary) -> Option<String> {
    if board.family != Family::Spartan6 {
        return None;
    }
    let sys_mhz = params.clock.system_hz as f64 / 1e6;
    let failing = summary
        .failing()
        .into_iter()
        .find(|c| (c.constraint_mhz - sys_mhz).abs() < sys_mhz * 1e-3)?;
    let reached_hz = (failing.achieved_mhz * 1e6) as u64;
    let plan = dcm_system_clock_plan(
        params.clock.system_hz as u64,
        reached_hz,
        params.camera.xclk_hz as u64,
    );
    Some(match plan {
        Some((m, d, hz)) => format!(
            "the core runs from the {sys_mhz:.0} MHz oscillator; the plan that would lower its \
             clock to what ISE reached: a DCM_SP's CLKFX at {sys_mhz:.0} MHz x {m}/{d} = {:.2} MHz \
             (XCLK's DCM still makes {:.0} MHz from it), the core held in reset until it locks, \
             as the ULX3S's PLL does. perch does not build it yet (it takes this board's \
             oscillator as the system clock); the post-frame work must still fit the camera's \
             blanking at that clock (docs/figures.md)",
            hz as f64 / 1e6,
            params.camera.xclk_hz as f64 / 1e6
        ),
        None => format!(
            "the core runs from the {sys_mhz:.0} MHz oscillator, and no DCM_SP ratio makes a \
             clock at most {:.2} MHz from which XCLK is exact",
            failing.achieved_mhz
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flows::summary::ClockTiming;

    #[test]
    fn a_failing_atlys_gets_the_dcm_plan_and_the_ulx3s_none() {
        let boards = BoardSource::default();
        let atlys = boards.load("atlys").unwrap();
        let p = adapt_params(&Params::default(), &atlys, false).unwrap();
        let clock = |mhz: f64| ClockTiming {
            clock: "clk".into(),
            achieved_mhz: mhz,
            constraint_mhz: 100.0,
        };
        let summary = |mhz| Summary {
            board: "atlys".into(),
            device: "xc6slx45".into(),
            tool: "ise".into(),
            seed: None,
            utilisation: vec![],
            clocks: vec![clock(mhz)],
            critical_paths: vec![],
        };
        let plan = slower_clock_plan(&atlys, &p, &summary(87.0)).unwrap();
        assert!(plan.contains("100 MHz x 21/25 = 84.00 MHz"), "{plan}");
        assert_eq!(slower_clock_plan(&atlys, &p, &summary(101.0)), None, "met");
        let ulx3s = boards.load("ulx3s").unwrap();
        assert_eq!(slower_clock_plan(&ulx3s, &p, &summary(87.0)), None);
    }
}
