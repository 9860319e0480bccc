//! `perch gen`: validate the board and the fit, then write the Verilog and
//! the flow's files.

use crate::base::config::Config;
use crate::boards::board::{adapt_params, validate, Board, BoardSource};
use crate::flows::resources as report;
use crate::flows::resources::Capacity;
use crate::flows::Flow;
use crate::verilog;
use crate::verilog::xclk::XclkPlan;
use crate::verilog::Emitted;
use anyhow::{Context, Result};
use perch_hdl::Params;
use std::path::Path;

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
        let capacity = report::capacity_of(&board.part).with_context(|| {
            format!(
                "board `{board_name}`: no capacity known for part {} (perch knows {})",
                board.part,
                report::PARTS.map(|c| c.device).join(", ")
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
    let problems = report::estimate_for(params, cap).fit_problems(cap);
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
    let names: Vec<&str> = files.iter().map(|(n, _)| *n).collect();
    let core = crate::flows::fusesoc::board_core(board, &names);
    files.push((crate::flows::fusesoc::CORE_FILE, core));
    write_files(out, &files, "perch gen")?;
    Ok(true)
}

/// Write `files` into `dir` (created if need be), shell scripts executable;
/// each file named on standard error as `who: wrote PATH`.
pub fn write_files<S: AsRef<str>>(dir: &Path, files: &[(S, String)], who: &str) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    for (name, text) in files {
        let path = dir.join(name.as_ref());
        std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
        #[cfg(unix)]
        if name.as_ref().ends_with(".sh") {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755))?;
        }
        eprintln!("{who}: wrote {}", path.display());
    }
    Ok(())
}
