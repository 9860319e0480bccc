//! A board's project: validate the board and the fit, then write the
//! Verilog, the flow's files and the FuseSoC core (`perch gen`, and the
//! first step of `perch build`).

use crate::base::config::Config;
use crate::base::files::write_files;
use crate::boards::board::BoardSource;
use crate::boards::design::BoardDesign;
use crate::flows::resources::estimate_for;
use crate::flows::smoke::{smoke_testbench, SMOKE_FILE};
use crate::flows::{fusesoc, Flow};
use crate::verilog::xclk::{models, MODELS_FILE};
use anyhow::Result;
use std::path::Path;

/// `Ok(false)`: the design would not fit the part (nothing written).
pub fn gen(
    config: &Config,
    boards: &BoardSource,
    board_name: &str,
    out: &Path,
    flow: Option<Flow>,
) -> Result<bool> {
    let design = BoardDesign::resolve(config, boards, board_name)?;
    let (board, params, cap) = (&design.board, &design.params, &design.capacity);
    let flow = flow.unwrap_or(Flow::of(board.family));
    flow.check(board)?;
    let problems = estimate_for(params, cap).fit_problems(cap);
    if !problems.is_empty() {
        eprintln!(
            "perch gen: the design would not fit the {} (estimate; `perch report` synthesizes):\n  {}\n\
             nothing written. Fewer Hough angles fit: raise hough.shift (K = {} now).",
            cap.device,
            problems.join("\n  "),
            params.angles()
        );
        return Ok(false);
    }
    let unrewritten = &design.emitted.unrewritten;
    if !unrewritten.is_empty() {
        eprintln!(
            "perch gen: warning: {} statement(s) keep rust-hdl's operand widths (the rewriter \
             cannot parse them; Verilog may widen their arithmetic), first: {}",
            unrewritten.len(),
            unrewritten[0]
        );
    }
    let mut files = vec![("perch_top.v", design.emitted.text.clone())];
    files.extend(flow.files(params, board));
    // For the core's `lint` and `sim` targets (the vendor tools have their
    // own primitives): the clock primitives' models and the smoke test.
    files.push((MODELS_FILE, models(true)));
    files.push((SMOKE_FILE, smoke_testbench(params, design.plan)));
    let names: Vec<&str> = files.iter().map(|(n, _)| *n).collect();
    let core = fusesoc::board_core(board, &names);
    files.push((fusesoc::CORE_FILE, core));
    write_files(out, &files, "perch gen")?;
    Ok(true)
}
