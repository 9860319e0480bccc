//! A board's design: the board, the configuration adapted to it and the
//! chip emitted for it.

use crate::base::config::Config;
use crate::boards::board::{adapt_params, validate, Board, BoardSource};
use crate::fpga::clocks::XclkPlan;
use crate::fpga::parts;
use crate::fpga::parts::Capacity;
use crate::verilog;
use crate::verilog::Emitted;
use anyhow::{Context, Result};
use perch_hdl::Params;

/// A board's design: the board, the configuration adapted to it (its
/// oscillator, its colour depth), the part's capacity and the emitted
/// Verilog with XCLK from the board's clock primitive. The one way from a
/// board and a configuration to the chip: `perch gen`, `perch report` and
/// (through `gen`) `perch build` take it.
pub struct BoardDesign {
    pub board: Board,
    pub params: Params,
    pub capacity: Capacity,
    /// How the board's clock primitive makes XCLK (and on ECP5 the system clock).
    pub plan: XclkPlan,
    pub emitted: Emitted,
}

impl BoardDesign {
    /// Load `board_name`, adapt and check the configuration against it
    /// (pins, clocks, the part's capacity known) and emit the chip.
    pub fn resolve(config: &Config, boards: &BoardSource, board_name: &str) -> Result<BoardDesign> {
        let board = boards.load(board_name)?;
        let params = adapt_params(&config.params, &board, config.sets_system_hz)?;
        let errors = validate(&params, &board);
        if !errors.is_empty() {
            anyhow::bail!(
                "board `{board_name}` does not fit perch_top:\n  {}",
                errors.join("\n  ")
            );
        }
        let capacity = parts::capacity_of(&board.part).with_context(|| {
            format!(
                "board `{board_name}`: no capacity known for part {} (perch knows {})",
                board.part,
                parts::PARTS.map(|c| c.device).join(", ")
            )
        })?;
        let plan = board
            .clock_plan(&params)
            .map_err(|e| anyhow::anyhow!("board `{board_name}`: {e}"))?;
        let emitted = verilog::emit_with(&params, plan);
        Ok(BoardDesign {
            board,
            params,
            capacity,
            plan,
            emitted,
        })
    }
}
