//! `perch timing`: each block whose paths have set the system clock placed
//! and routed alone (`flows::trellis::blocks`), or one module of the user's
//! own Verilog; the table printed and written as `timing.txt`.

use crate::boards::board::Board;
use crate::flows::trellis::blocks::{table, time_blocks, time_module, Targets, Timed};
use crate::fpga::family::Family;
use anyhow::{bail, Context, Result};
use perch_hdl::Params;
use std::path::Path;

/// What `perch timing` was asked.
pub struct Request<'a> {
    /// The ECP5 board whose part the blocks are placed on.
    pub board: &'a Board,
    pub out: &'a Path,
    /// Only these of `BLOCKS` (by name); all when empty.
    pub only: &'a [String],
    /// Placer seeds 1..=`seeds` each, the best kept.
    pub seeds: u64,
    /// One module of the user's own Verilog instead of the chip's blocks.
    pub module: Option<(&'a Path, &'a str)>,
}

/// `perch timing`: `Ok(false)` when a block is too slow (exit 1).
pub fn run(params: &Params, req: &Request) -> Result<bool> {
    if req.board.family != Family::Ecp5 {
        bail!(
            "perch timing places blocks with nextpnr-ecp5: board `{}` has a {} part; give an ECP5 board (--board ulx3s)",
            req.board.name,
            req.board.family.name()
        );
    }
    std::fs::create_dir_all(req.out).with_context(|| format!("creating {}", req.out.display()))?;
    let targets = Targets::of(params);
    let timed = match req.module {
        Some((file, module)) => {
            let text = std::fs::read_to_string(file)
                .with_context(|| format!("reading {}", file.display()))?;
            std::fs::write(req.out.join("user.v"), text)?;
            let block = (module, module, None);
            vec![time_module(
                req.out,
                "user.v",
                req.board,
                block,
                targets,
                1..=req.seeds,
            )?]
        }
        None => time_blocks(req.out, params, req.board, req.only, req.seeds)?,
    };
    let text = table(&timed, req.board, targets, req.seeds);
    print!("{text}");
    std::fs::write(req.out.join("timing.txt"), &text)?;
    let failures: Vec<String> = timed.iter().flat_map(Timed::failures).collect();
    if !failures.is_empty() {
        eprintln!("perch timing: too slow: {}", failures.join("; "));
        return Ok(false);
    }
    Ok(true)
}
