//! The top a simulation runs (`perch sim`, `perch testbench`, `perch fly
//! --chip verilator`, `perch prove`): the very `perch_top` that `perch gen
//! --board NAME` writes, with the configuration adapted to that board (its
//! oscillator, its colour depth) and its clock primitive (the Spartan-6
//! DCM, the Artix-7 MMCM, the ECP5 PLL that makes the system clock and
//! holds the core in reset until it locks). The testbench drives the
//! board's oscillator at the board's frequency; the primitives' models
//! (`verilog::xclk::models`) make the rest, so a wrong divider, a reset
//! released before lock or a crossing on the wrong clock fails a test.
//!
//! `--board none` keeps the configuration's own clock with no board: the
//! core's pin is the system clock and XCLK comes from a Spartan-6 DCM at
//! the configuration's ratio, unchecked against the part's limits. That is
//! for reduced configurations (a 2 MHz system clock) that no board's
//! oscillator gives.

use crate::base::config::Config;
use crate::boards::board::BoardSource;
use crate::boards::design::BoardDesign;
use crate::fpga::clocks;
use crate::verify::testbench::TopClock;
use crate::verilog;
use crate::verilog::wrapper;
use anyhow::{Context, Result};
use perch_hdl::Params;

/// `--board none`: no board's top.
pub const NO_BOARD: &str = "none";

/// What a simulation runs.
pub struct SimTop {
    /// The configuration as the board adapts it (the model's too).
    pub params: Params,
    /// `perch_top.v`.
    pub verilog: String,
    pub clock: TopClock,
    /// The board, or `None` with `--board none`.
    pub board: Option<String>,
}

/// Which top a simulation runs: a board (or `NO_BOARD`), where boards are
/// looked up, and whether the configuration sets the system clock itself.
#[derive(Debug, Clone)]
pub struct TopChoice<'a> {
    pub board: String,
    pub boards: BoardSource<'a>,
    pub sets_system_hz: bool,
}

impl TopChoice<'_> {
    /// The top for `params` (the configuration, or one flight's variant of it).
    pub fn top(&self, params: &Params) -> Result<SimTop> {
        let config = Config {
            params: params.clone(),
            sets_system_hz: self.sets_system_hz,
        };
        SimTop::resolve(&config, &self.boards, &self.board)
    }
}

impl SimTop {
    /// The top of board `name` (or of none, `NO_BOARD`) for `config`.
    pub fn resolve(config: &Config, boards: &BoardSource, name: &str) -> Result<SimTop> {
        if name == NO_BOARD {
            return Ok(SimTop::without_board(&config.params));
        }
        let design = BoardDesign::resolve(config, boards, name).with_context(|| {
            format!(
                "simulating board `{name}`'s top (`--board {NO_BOARD}` simulates the core at the \
                 configuration's own clock, with no board)"
            )
        })?;
        let clock = if clocks::makes_system_clock_plan(design.plan) {
            let osc = design
                .board
                .input_hz(&design.params)
                .context("the board's PLL needs its oscillator's period_ns")?;
            TopClock::from_pll(osc, wrapper::has_dvi(&design.params, design.plan))
        } else {
            TopClock::direct(&design.params)
        };
        Ok(SimTop {
            params: design.params,
            verilog: design.emitted.text,
            clock,
            board: Some(name.to_string()),
        })
    }

    /// The configuration's own clock, no board.
    pub fn without_board(params: &Params) -> SimTop {
        SimTop {
            params: params.clone(),
            verilog: verilog::emit(params),
            clock: TopClock::direct(params),
            board: None,
        }
    }

    /// What the run simulates, for its messages.
    pub fn describe(&self) -> String {
        match &self.board {
            Some(b) => format!("board `{b}`'s top"),
            None => "the core with no board".to_string(),
        }
    }
}
