//! FuseSoC cores (CAPI2) beside the files perch writes, so a FuseSoC or
//! edalize flow takes perch's Verilog without copying by hand:
//! - `perch gen`: the chip and the board's constraints, with a target for
//!   the board's own tool (ISE, Vivado, or the open ECP5 flow, trellis),
//!   `lint` (Verilator) and `sim` (Icarus, the smoke test);
//! - `perch testbench`: the chip, the primitive models and the
//!   self-checking testbench with its `$readmemh` files, with the targets
//!   `sim` (Icarus, the testbench prints PASS) and `lint` (Verilator).
//!
//! The YAML is written here (a few lines, no YAML crate): each file's name
//! and type, each target's file sets, top level and tool options.

use crate::boards::board::Board;
use crate::flows::smoke::{SMOKE_FILE, SMOKE_TOP};
use crate::flows::Flow;
use crate::verilog::xclk::MODELS_FILE;

/// The core's file name.
pub const CORE_FILE: &str = "perch.core";

/// The VLNV every core carries.
const VLNV: &str = "perch:perch:perch_top:0.1.0";

/// The file type FuseSoC gives a file perch writes, by its extension.
fn file_type(name: &str) -> &'static str {
    match name.rsplit('.').next() {
        Some("v") => "verilogSource",
        Some("ucf") => "UCF",
        Some("xdc") => "xdc",
        Some("lpf") => "LPF",
        // `$readmemh` data, copied beside the simulation.
        _ => "user",
    }
}

/// A file set's YAML: each file with its type (data files copied to the
/// work directory, where `$readmemh` looks for them).
fn fileset(name: &str, files: &[&str]) -> String {
    let mut out = format!("  {name}:\n    files:\n");
    for f in files {
        match file_type(f) {
            "user" => out.push_str(&format!("      - {f}: {{file_type: user, copyto: {f}}}\n")),
            t => out.push_str(&format!("      - {f}: {{file_type: {t}}}\n")),
        }
    }
    out
}

/// The core `perch gen` writes: `files` are what it wrote (the chip, the
/// constraints, the models and the smoke test; the vendor scripts stay out
/// of the core). Targets: the board's tool, `lint` (Verilator `-Wall` on
/// the chip and its clock primitives' models) and `sim` (Icarus: the smoke
/// test, `perch_smoke_tb`, prints SMOKE PASS).
pub fn board_core(board: &Board, files: &[&str]) -> String {
    let constraints: Vec<&str> = files
        .iter()
        .copied()
        .filter(|f| matches!(file_type(f), "UCF" | "xdc" | "LPF"))
        .collect();
    let mut out = format!(
        "CAPI=2:\nname: {VLNV}\ndescription: perch's bar-perching vision chip for the {} board\n\nfilesets:\n",
        board.name
    );
    out += &fileset("rtl", &["perch_top.v"]);
    out += &fileset("constraints", &constraints);
    out += &fileset("models", &[MODELS_FILE]);
    out += &fileset("smoke", &[SMOKE_FILE]);
    out += "\ntargets:\n  default:\n    filesets: [rtl]\n    toplevel: perch_top\n";
    let (tool, options) = Flow::of(board.family).fusesoc_tool(board);
    out += &format!(
        "  {}:\n    default_tool: {tool}\n    filesets: [rtl, constraints]\n    toplevel: perch_top\n    tools:\n{options}",
        board.name
    );
    out += &format!(
        "  sim:\n    default_tool: icarus\n    filesets: [smoke, rtl, models]\n    toplevel: {SMOKE_TOP}\n    \
            tools:\n      icarus:\n        iverilog_options: [-g2001]\n"
    );
    out += "  lint:\n    default_tool: verilator\n    filesets: [rtl, models]\n    toplevel: perch_top\n    \
            tools:\n      verilator:\n        mode: lint-only\n        verilator_options: [-Wall, --timing]\n";
    out
}

/// The core `perch testbench` writes beside its files.
pub fn testbench_core(files: &[&str]) -> String {
    let chip: Vec<&str> = files
        .iter()
        .copied()
        .filter(|f| *f == "perch_top.v" || *f == MODELS_FILE)
        .collect();
    let tb: Vec<&str> = files
        .iter()
        .copied()
        .filter(|f| !chip.contains(f))
        .collect();
    let mut out = format!(
        "CAPI=2:\nname: {VLNV}\ndescription: perch's chip with its self-checking testbench\n\nfilesets:\n"
    );
    out += &fileset("rtl", &chip);
    out += &fileset("tb", &tb);
    out += "\ntargets:\n  default:\n    filesets: [rtl]\n    toplevel: perch_top\n";
    out +=
        "  sim:\n    default_tool: icarus\n    filesets: [tb, rtl]\n    toplevel: perch_tb\n    \
            tools:\n      icarus:\n        iverilog_options: [-g2001]\n";
    out += "  lint:\n    default_tool: verilator\n    filesets: [rtl]\n    toplevel: perch_top\n    \
            tools:\n      verilator:\n        mode: lint-only\n        verilator_options: [--timing, -Wno-fatal]\n";
    out
}
