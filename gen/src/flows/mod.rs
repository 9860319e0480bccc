//! The vendor flows, one module each, each writing all of its files
//! (constraints included) for a board of its family.

pub mod ise;
pub mod vivado;

use crate::board::{Board, Family};
use anyhow::{bail, Result};
use perch_hdl::Params;

/// A vendor flow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Flow {
    /// Xilinx ISE 14.7: UCF, XST script, build_ise.sh, xtclsh project script (Spartan-6).
    Ise,
    /// Vivado: XDC, build_vivado.tcl, build_vivado.sh (7-series).
    Vivado,
}

impl Flow {
    /// The flow for a family.
    pub fn of(family: Family) -> Flow {
        match family {
            Family::Spartan6 => Flow::Ise,
            Family::Artix7 => Flow::Vivado,
        }
    }

    /// Refuse a flow that cannot build the board's part, saying which can.
    pub fn check(self, board: &Board) -> Result<()> {
        let right = Flow::of(board.family);
        if self == right {
            return Ok(());
        }
        match self {
            Flow::Vivado => bail!(
                "board `{}` has a Spartan-6 ({}), which Vivado does not support: use --flow ise",
                board.name,
                board.part
            ),
            Flow::Ise => bail!(
                "board `{}` has a {} part ({}): perch writes Vivado files for it, use --flow vivado",
                board.name,
                board.family.name(),
                board.part
            ),
        }
    }

    /// Every file of the flow besides the Verilog: (name, contents).
    pub fn files(self, params: &Params, board: &Board) -> Vec<(&'static str, String)> {
        match self {
            Flow::Ise => ise::files(params, board),
            Flow::Vivado => vivado::files(params, board),
        }
    }
}
