//! `perch program`: a bitstream loaded into the board with openFPGALoader
//! (`flows::program`), the board's `perch build` output by default.

use crate::boards::board::BoardSource;
use crate::flows::program::{program, Target};
use crate::flows::BITSTREAM;
use anyhow::Result;
use std::path::{Path, PathBuf};

/// The bitstream `perch build --board NAME` writes by default.
pub fn default_bitstream(board_name: &str) -> PathBuf {
    Path::new("build").join(board_name).join(BITSTREAM)
}

pub fn run(
    boards: &BoardSource,
    board_name: &str,
    bitstream: Option<&Path>,
    target: Target,
) -> Result<()> {
    let board = boards.load(board_name)?;
    let file = bitstream.map_or_else(|| default_bitstream(board_name), Path::to_path_buf);
    program(&board, &file, target)
}
