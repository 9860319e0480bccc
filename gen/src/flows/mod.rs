//! The vendor flows, one module each, each writing all of its files
//! (constraints included) for a board of its family.

pub mod fusesoc;
pub mod ise;
pub mod lut_levels;
pub mod program;
pub mod project;
pub mod resources;
pub mod smoke;
pub mod summary;
pub mod trellis;
pub mod vendor;
pub mod vivado;

use crate::boards::board::Board;
use crate::fpga::family::Family;
use crate::fpga::parts::device_flag;
use anyhow::{bail, Result};
use perch_hdl::Params;

/// The bitstream every flow writes in its folder.
pub const BITSTREAM: &str = "perch_top.bit";

/// A toolchain's flow.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    Ise,
    Vivado,
    Trellis,
}

impl Flow {
    pub const ALL: [Flow; 3] = [Flow::Ise, Flow::Vivado, Flow::Trellis];

    /// What the flow writes and runs (the command line's help).
    pub fn about(self) -> &'static str {
        match self {
            Flow::Ise => {
                "Xilinx ISE 14.7: UCF, XST script, build_ise.sh, xtclsh project script (Spartan-6)"
            }
            Flow::Vivado => "Vivado: XDC, build_vivado.tcl, build_vivado.sh (7-series)",
            Flow::Trellis => {
                "the open ECP5 flow: LPF, build_trellis.sh (yosys, nextpnr-ecp5, ecppack)"
            }
        }
    }

    /// The flow for a family.
    pub fn of(family: Family) -> Flow {
        match family {
            Family::Spartan6 => Flow::Ise,
            Family::Artix7 => Flow::Vivado,
            Family::Ecp5 => Flow::Trellis,
        }
    }

    /// Refuse a flow that cannot build the board's part, saying which can.
    pub fn check(self, board: &Board) -> Result<()> {
        let right = Flow::of(board.family);
        if self == right {
            return Ok(());
        }
        bail!(
            "board `{}` has a {} part ({}), which the {} flow does not build: use --flow {}",
            board.name,
            board.family.name(),
            board.part,
            self.name(),
            right.name()
        )
    }

    /// The flow's name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Flow::Ise => "ise",
            Flow::Vivado => "vivado",
            Flow::Trellis => "trellis",
        }
    }

    /// The flow as an edalize tool of a FuseSoC target, and its options
    /// for the board's part (YAML under the target's `tools:`).
    pub fn fusesoc_tool(self, board: &Board) -> (&'static str, String) {
        match self {
            Flow::Ise => (
                "ise",
                format!(
                    "      ise:\n        family: Spartan6\n        device: {}\n        package: {}\n        speed: {}\n",
                    board.part, board.package, board.speed
                ),
            ),
            Flow::Vivado => (
                "vivado",
                format!("      vivado:\n        part: {}\n", vivado::part(board)),
            ),
            Flow::Trellis => (
                "trellis",
                format!(
                    "      trellis:\n        nextpnr_options: [{}, --package, {}]\n",
                    device_flag(&board.part).unwrap_or("--85k"),
                    board.package
                ),
            ),
        }
    }

    /// Every file of the flow besides the Verilog: (name, contents).
    pub fn files(self, params: &Params, board: &Board) -> Vec<(&'static str, String)> {
        match self {
            Flow::Ise => ise::files(params, board),
            Flow::Vivado => vivado::files(params, board),
            Flow::Trellis => trellis::files(params, board),
        }
    }
}
