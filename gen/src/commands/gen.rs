//! `perch gen`: a board's project written (`flows::project`): the Verilog,
//! the constraints, the flow's scripts and the FuseSoC core.

use crate::base::config::Config;
use crate::boards::board::BoardSource;
use crate::flows::{project, Flow};
use anyhow::Result;
use std::path::Path;

/// `Ok(false)`: the design would not fit the board's part (nothing written).
pub fn run(
    config: &Config,
    boards: &BoardSource,
    board_name: &str,
    out: &Path,
    flow: Option<Flow>,
) -> Result<bool> {
    project::gen(config, boards, board_name, out, flow)
}
