//! `perch sim` and `perch testbench`: the emitted Verilog against the golden
//! model (the testbench and the runners are `perch_sim::cosim`).

use crate::verilog;
use crate::SimulatorArg;
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use perch_hdl::Params;
use perch_sim::cosim::{self, CameraTiming, Simulator, Verdict};
use perch_sim::Frame;
use std::path::{Path, PathBuf};

/// Run the frames; print one line per frame and a summary. `Ok(false)` on a mismatch.
pub fn sim(
    params: &Params,
    images: &[PathBuf],
    frames: &[Frame],
    simulator: SimulatorArg,
    vcd: Option<&Path>,
    limit_ms: Option<u64>,
) -> Result<bool> {
    let sim = match simulator {
        SimulatorArg::Verilator => Simulator::Verilator,
        SimulatorArg::Icarus => Simulator::Icarus,
        SimulatorArg::RustHdl => {
            if vcd.is_some() {
                bail!(
                    "--vcd needs --simulator verilator or icarus (rust-hdl's own VCD is not wired)"
                );
            }
            return crate::cosim_rust_hdl::sim(params, images, frames, limit_ms);
        }
    };
    let verilog = verilog::emit(params);
    let expect = cosim::expectations(params, frames);
    let timing = CameraTiming::for_params(params);
    let vcd_abs = vcd.map(|v| std::path::absolute(v).unwrap_or_else(|_| v.to_path_buf()));
    let vcd_name = vcd_abs.as_ref().map(|v| v.display().to_string());
    let tb = cosim::testbench(
        params,
        &verilog,
        frames,
        &expect,
        &timing,
        vcd_name.as_deref(),
        limit_ms,
    )
    .map_err(|e| anyhow::anyhow!(e))?;
    let dir = tempfile::tempdir()?;
    let bar = ProgressBar::new(frames.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg} [{bar:30}] {pos}/{len} frames, {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(format!("building with {}", name(sim)));
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    // Progress: the frames the testbench has given a verdict.
    let mut judged = std::collections::BTreeSet::new();
    let outcome = cosim::run_testbench(&tb, &verilog, sim, dir.path(), vcd.is_some(), |line| {
        bar.set_message("simulating");
        if let Some(frame) = line
            .strip_prefix("FRAME ")
            .and_then(|r| r.split(' ').next())
        {
            judged.insert(frame.to_string());
            bar.set_position(judged.len() as u64);
        }
    })
    .map_err(|e| anyhow::anyhow!(e))?;
    bar.finish_and_clear();
    let report = &outcome.report;
    for (i, v) in report.frames.iter().enumerate() {
        let file = images[i].display();
        match v {
            Verdict::Match => println!("frame {i} ({file}): match"),
            Verdict::Mismatch(m) => println!("frame {i} ({file}): MISMATCH {m}"),
            Verdict::Missing => {
                println!("frame {i} ({file}): MISSING (never reached the yaw control)")
            }
        }
    }
    for line in &report.other {
        println!("{line}");
    }
    let secs = outcome.run.as_secs_f64();
    println!(
        "{}: {} of {} frames match; {} PWM pulses compared; {} simulated cycles in {:.1} s ({:.0} cycles/s), build {:.1} s",
        name(sim),
        report.frames.iter().filter(|v| **v == Verdict::Match).count(),
        frames.len(),
        report.pulses,
        report.cycles,
        secs,
        report.cycles as f64 / secs.max(1e-9),
        outcome.build.as_secs_f64()
    );
    if let Some(v) = vcd {
        println!("waveform: {}", v.display());
    }
    Ok(report.pass)
}

fn name(sim: Simulator) -> &'static str {
    match sim {
        Simulator::Verilator => "verilator",
        Simulator::Icarus => "icarus",
    }
}

/// `perch testbench`: perch_top.v, perch_tb.v and the $readmemh files in `out`.
pub fn write_testbench(params: &Params, frames: &[Frame], out: &Path) -> Result<()> {
    let verilog = verilog::emit(params);
    let expect = cosim::expectations(params, frames);
    let timing = CameraTiming::for_params(params);
    let tb = cosim::testbench(params, &verilog, frames, &expect, &timing, None, None)
        .map_err(|e| anyhow::anyhow!(e))?;
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut files = vec![("perch_top.v".to_string(), verilog)];
    files.extend(tb.files.iter().cloned());
    for (name, text) in &files {
        let path = out.join(name);
        std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
        eprintln!("perch testbench: wrote {}", path.display());
    }
    eprintln!(
        "run it: cd {} && iverilog -g2001 -o tb.vvp perch_tb.v perch_top.v && vvp -n tb.vvp\n\
         \x20  or: verilator --binary --timescale 1ns/1ps -Wno-fatal -Wno-lint -Wno-style --top-module perch_tb perch_tb.v perch_top.v && obj_dir/Vperch_tb\n\
         ({} system clock cycles; it prints PASS or the first mismatch per frame)",
        out.display(),
        tb.cycles
    );
    Ok(())
}
