//! A bitstream loaded into the board with openFPGALoader: into the FPGA's
//! configuration memory (SRAM, lost at power-off) by default, or written
//! to the board's configuration flash. The board file names the board as
//! openFPGALoader knows it (`[program] openfpgaloader_board`), which brings
//! its cable and its part.

use crate::base::tools::{self, Tool};
use crate::boards::board::Board;
use anyhow::{bail, Result};
use std::path::Path;
use std::time::Duration;

/// A flash write of a large ECP5 image takes a minute or two.
const PROGRAM_LIMIT: Duration = Duration::from_secs(10 * 60);

/// Where the bitstream goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    Sram,
    Flash,
}

/// openFPGALoader's arguments for `bitstream` on `board`, or why the board
/// cannot be programmed by perch.
pub fn arguments(board: &Board, bitstream: &Path, target: Target) -> Result<Vec<String>> {
    let Some(program) = &board.program else {
        bail!(
            "board `{}` has no openFPGALoader board name (`[program] openfpgaloader_board` in its \
             board file), so perch cannot program it: load {} with the board vendor's tool",
            board.name,
            bitstream.display()
        );
    };
    let mut args = vec!["-b".to_string(), program.openfpgaloader_board.clone()];
    if target == Target::Flash {
        args.push("-f".into());
    }
    args.push(bitstream.display().to_string());
    Ok(args)
}

/// Load `bitstream` into `board`; the command line printed first.
pub fn program(board: &Board, bitstream: &Path, target: Target) -> Result<()> {
    let args = arguments(board, bitstream, target)?;
    if !bitstream.is_file() {
        bail!(
            "no bitstream at {}: `perch build --board {}` writes it",
            bitstream.display(),
            board.name
        );
    }
    let program = Tool::OpenFpgaLoader.program();
    eprintln!("perch program: {program} {}", args.join(" "));
    let strs: Vec<&str> = args.iter().map(String::as_str).collect();
    let dir = bitstream.parent().filter(|d| !d.as_os_str().is_empty());
    let done = tools::run(
        Tool::OpenFpgaLoader,
        &strs,
        dir.unwrap_or(Path::new(".")),
        PROGRAM_LIMIT,
    )
    .map_err(|e| anyhow::anyhow!("{e}"))?;
    if !done.success() {
        let said = done.text();
        let tail: Vec<&str> = said.lines().rev().take(8).collect();
        bail!(
            "{program} could not program board `{}` ({}): is it plugged in by its USB port, powered, \
             and may this user open it (udev rules)? Its last lines:\n{}",
            board.name,
            done.status,
            tail.into_iter().rev().collect::<Vec<_>>().join("\n")
        );
    }
    eprintln!(
        "perch program: {} loaded into board `{}` ({})",
        bitstream.display(),
        board.name,
        match target {
            Target::Sram => "SRAM: until power-off",
            Target::Flash => "flash: from every power-up",
        }
    );
    Ok(())
}
