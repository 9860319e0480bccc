//! `perch gen`: validate the board and the fit, then write the Verilog and
//! the flow's files.

use crate::board::{adapt_params, validate, BoardSource};
use crate::config::Config;
use crate::flows::Flow;
use crate::{report, verilog};
use anyhow::{Context, Result};
use std::path::Path;

/// `Ok(false)`: the design would not fit the part (nothing written).
pub fn gen(
    config: &Config,
    boards: &BoardSource,
    board_name: &str,
    out: &Path,
    flow: Option<Flow>,
) -> Result<bool> {
    let board = boards.load(board_name)?;
    let params = &adapt_params(&config.params, &board, config.sets_system_hz)?;
    let errors = validate(params, &board);
    if !errors.is_empty() {
        anyhow::bail!(
            "board `{board_name}` does not fit perch_top:\n  {}",
            errors.join("\n  ")
        );
    }
    let flow = flow.unwrap_or(Flow::of(board.family));
    flow.check(&board)?;
    let cap = report::capacity_of(&board.part).with_context(|| {
        format!(
            "board `{board_name}`: no capacity known for part {} (perch knows {})",
            board.part,
            report::PARTS.map(|c| c.device).join(", ")
        )
    })?;
    let problems = report::estimate_for(params, &cap).fit_problems(&cap);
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
    let plan = board.clock_plan(params).map_err(|e| anyhow::anyhow!(e))?;
    let emitted = verilog::emit_with(params, plan);
    if !emitted.unrewritten.is_empty() {
        eprintln!(
            "perch gen: warning: {} statement(s) keep rust-hdl's operand widths (the rewriter \
             cannot parse them; Verilog may widen their arithmetic), first: {}",
            emitted.unrewritten.len(),
            emitted.unrewritten[0]
        );
    }
    let mut files = vec![("perch_top.v", emitted.text)];
    files.extend(flow.files(params, &board));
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
