//! `perch testbench`: a self-checking Verilog-2001 testbench for
//! perch_top.v, its frames and the model's results as $readmemh files, and
//! a FuseSoC core that runs it, for the user's own simulator; or, with
//! `--cocotb`, a cocotb testbench judged by cocotbext's bus models.

use crate::base::files::write_files;
use crate::flows::fusesoc::{testbench_core, CORE_FILE};
use crate::verify::cocotb;
use crate::verify::cosim::{make_testbench, Stream, VERILATOR_FLAGS};
use crate::verify::sim_top::SimTop;
use crate::verify::testbench;
use crate::verilog::xclk::{models, MODELS_FILE};
use anyhow::{Context, Result};
use perch_sim::Frame;
use std::path::Path;

/// `perch testbench`: perch_top.v, perch_tb.v and the $readmemh files in `out`.
pub fn write_testbench(top: &SimTop, frames: &[Frame], stream: &Stream, out: &Path) -> Result<()> {
    let plan = stream.plan(&top.params, frames.len())?;
    let (params, verilog) = (&top.params, top.verilog.clone());
    let tb = make_testbench(
        params,
        testbench::Design::Rtl(&verilog),
        &top.clock,
        frames,
        stream.camera,
        stream.rc,
        &plan,
        None,
        None,
    )?;
    let mut files = vec![
        ("perch_top.v".to_string(), verilog),
        (MODELS_FILE.to_string(), models(true)),
    ];
    files.extend(tb.files.iter().cloned());
    let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    let core = testbench_core(&names);
    files.push((CORE_FILE.to_string(), core));
    write_files(out, &files, "perch testbench")
        .with_context(|| format!("writing the testbench to {}", out.display()))?;
    eprintln!(
        "run it: cd {} && fusesoc --cores-root . run --target sim perch:perch:perch_top\n\
         \x20  or: iverilog -g2001 -o tb.vvp perch_tb.v perch_top.v {MODELS_FILE} && vvp -n tb.vvp\n\
         \x20  or: verilator {} --top-module perch_tb perch_tb.v perch_top.v {MODELS_FILE} && obj_dir/Vperch_tb\n\
         ({} system clock cycles; it prints PASS or the first mismatch per frame)",
        out.display(),
        VERILATOR_FLAGS.join(" "),
        tb.cycles
    );
    Ok(())
}

/// `perch testbench --cocotb`: the cocotb testbench in `out`.
pub fn write_cocotb(top: &SimTop, frames: &[Frame], stream: &Stream, out: &Path) -> Result<()> {
    let bench = cocotb::bench(top, frames, stream)?;
    write_files(out, &bench.files, "perch testbench --cocotb")
        .with_context(|| format!("writing the cocotb testbench to {}", out.display()))?;
    for (name, picture) in &bench.pictures {
        let path = out.join(name);
        picture
            .save(&path)
            .with_context(|| format!("cannot write {}", path.display()))?;
        eprintln!("perch testbench --cocotb: wrote {}", path.display());
    }
    eprintln!(
        "run it: cd {} && make SIM=icarus\n\
         (cocotb 2 and its bus models: pip install cocotb cocotbext-uart cocotbext-i2c cocotbext-dvi;\n\
         \x20each of {} in a simulation of its own, the verdicts in results.xml)",
        out.display(),
        cocotb::TESTS.join(", ")
    );
    Ok(())
}
