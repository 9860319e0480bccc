//! The Verilog backends: the emitted RTL (or yosys's gate-level netlist of
//! it) with the self-checking testbench, in Verilator or Icarus; building
//! a testbench for a simulator, and the limits a run may take.

use super::{Simulator, Stimulus, Verdicts};
use crate::base::tools::{self, Finished, Tool};
use crate::verify::bringup_tb;
use crate::verify::netlist;
use crate::verify::testbench::{self, judged_frame, parse_output, Testbench, TopClock};
use crate::verilog::xclk;
use crate::verilog::xclk::MODELS_FILE;
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use perch_hdl::Params;
use perch_sim::expect::fault_expectations;
use perch_sim::faults::{stream_end_ps, Fault};
use perch_sim::stimulus::{delivered, Camera, CameraTiming, RcScenario, Receiver};
use perch_sim::Frame;
use std::path::Path;
use std::time::Duration;

/// How long building a testbench may take (Verilator compiles C++).
const BUILD_LIMIT: Duration = Duration::from_secs(1200);

/// Build `sources` (in `dir`, top module `top`) with a Verilog simulator and
/// run the result there for at most `limit`; `on_line` sees each printed line.
pub fn build_and_run(
    sim: Simulator,
    dir: &Path,
    top: &str,
    sources: &[&str],
    trace: bool,
    limit: Duration,
    on_line: impl FnMut(&str),
) -> Result<(Finished, Duration)> {
    let (mut runner, run_name, built) = build(sim, dir, top, sources, trace)?;
    let run = tools::run_streaming(runner.current_dir(dir), &run_name, None, limit, on_line)?;
    Ok((run, built))
}

/// How perch builds a testbench with Verilator (and tells a user to). The
/// optimisation flags are measured: a full-size two-frame testbench ran in
/// 63 s instead of 100 s (Verilator's -O3 and no assertions; the generated
/// C++ at -O2 rather than its -Os default).
pub const VERILATOR_FLAGS: [&str; 14] = [
    "--binary",
    "-O3",
    "--x-assign",
    "fast",
    "--x-initial",
    "fast",
    "--no-assert",
    "-MAKEFLAGS",
    "OPT_FAST=-O2",
    "-Wno-fatal",
    "-Wno-lint",
    "-Wno-style",
    "--timescale",
    "1ns/1ps",
];

/// Build `sources` with a Verilog simulator: the command that runs the
/// result (in `dir`), its name for messages, and the build's time.
pub fn build(
    sim: Simulator,
    dir: &Path,
    top: &str,
    sources: &[&str],
    trace: bool,
) -> Result<(std::process::Command, String, Duration)> {
    let (tool, mut args, mut runner, run_name): (Tool, Vec<&str>, std::process::Command, String) =
        match sim {
            Simulator::Verilator => (
                Tool::Verilator,
                VERILATOR_FLAGS
                    .iter()
                    .copied()
                    .chain(tools::verilator_cache_flags().iter().copied())
                    .chain([
                        "-j",
                        "0",
                        "--top-module",
                        top,
                        "--Mdir",
                        "obj_dir",
                        "-o",
                        "sim_main",
                    ])
                    .collect(),
                tools::built(&dir.join("obj_dir").join("sim_main")),
                "the Verilator simulation".into(),
            ),
            Simulator::Icarus => {
                let mut vvp = Tool::Vvp.command();
                vvp.args(["-n", "sim.vvp"]);
                (
                    Tool::Iverilog,
                    vec!["-g2001", "-s", top, "-o", "sim.vvp"],
                    vvp,
                    "the Icarus simulation (vvp)".into(),
                )
            }
            Simulator::RustHdl => bail!("rust-hdl runs the Rust description, not Verilog"),
        };
    if trace && sim == Simulator::Verilator {
        args.push("--trace");
    }
    args.extend_from_slice(sources);
    // perch_top's clock primitives need their simulation models (yosys's
    // cells_sim.v, with a netlist, has its own BUFG).
    if sources.contains(&"perch_top.v") {
        let with_bufg = !sources.contains(&"cells_sim.v");
        std::fs::write(dir.join(MODELS_FILE), xclk::models(with_bufg))?;
        args.push(MODELS_FILE);
    }
    let build = tools::run(tool, &args, dir, BUILD_LIMIT)?;
    if !build.success() {
        let err = build.text();
        let tail: Vec<&str> = err
            .lines()
            .filter(|l| l.contains("rror"))
            .take(20)
            .collect();
        bail!(
            "{} could not build the testbench:\n{}",
            tool.program(),
            tail.join("\n")
        );
    }
    runner.current_dir(dir);
    Ok((runner, run_name, build.elapsed))
}

/// Wall time a run may take: generous for the simulator's speed (Icarus about
/// 1,000 cycles/s on the full chip, Verilator about 500,000).
pub fn run_limit(sim: Simulator, cycles: u64) -> Duration {
    let per_s = match sim {
        Simulator::Icarus => 200,
        _ => 50_000,
    };
    Duration::from_secs(120 + cycles / per_s)
}

/// The same for a gate-level netlist, about 100 times slower than the RTL
/// (measured 1,000-6,500 cycles/s in Verilator): a fifth of the RTL's margin.
fn netlist_run_limit(sim: Simulator, cycles: u64) -> Duration {
    run_limit(sim, cycles * 20)
}

/// The testbench for a stream of `frames` with `plan`'s faults and the
/// model's expectations.
#[allow(clippy::too_many_arguments)]
pub fn make_testbench(
    params: &Params,
    design: testbench::Design,
    clock: &TopClock,
    frames: &[Frame],
    camera: Camera,
    rc: RcScenario,
    plan: &[Option<Fault>],
    vcd: Option<&str>,
    limit_ms: Option<u64>,
) -> Result<Testbench> {
    // What the chip sees through the camera's data pins.
    let frames: Vec<Frame> = frames.iter().map(|f| delivered(params, f)).collect();
    let expect = fault_expectations(params, &frames, plan);
    let timing = camera.timing(params);
    let receiver = run_receiver(params, &timing, plan, rc);
    testbench::testbench(
        params,
        design,
        clock,
        &frames,
        plan,
        &expect,
        &timing,
        &receiver,
        rc.telemetry_mode(),
        vcd,
        limit_ms,
    )
    .map_err(|e| anyhow::anyhow!(e))
}

/// The receiver of a run of the stream `plan` describes (the same seed every time).
pub(crate) fn run_receiver(
    p: &Params,
    timing: &CameraTiming,
    plan: &[Option<Fault>],
    rc: RcScenario,
) -> Receiver {
    Receiver::scenario(p, rc, timing, stream_end_ps(p, timing, plan), 1)
}

/// A run of the testbench for `stim` in `sim` (the netlist's with `netlist`),
/// the telemetry bytes it received copied to `telemetry` when asked.
pub(super) fn run(
    sim: Simulator,
    netlist: bool,
    telemetry: Option<&Path>,
    stim: &Stimulus,
) -> Result<Verdicts> {
    let params = stim.params;
    let mut verilog = stim.top.verilog.clone();
    let dir = tempfile::tempdir()?;
    let mut sources = vec!["perch_tb.v".to_string(), "perch_top.v".to_string()];
    if netlist {
        eprintln!("perch sim: synthesizing the netlist with yosys (synth_xilinx -family xc6s)...");
        let t = std::time::Instant::now();
        verilog = netlist::synthesize(&verilog, "perch_top")?;
        eprintln!("perch sim: netlist in {:.0} s", t.elapsed().as_secs_f64());
        sources.extend(netlist::write_models(dir.path())?);
    }
    let design = match netlist {
        true => testbench::Design::Netlist(&verilog),
        false => testbench::Design::Rtl(&verilog),
    };
    let vcd_abs = stim
        .vcd
        .map(|v| std::path::absolute(v).unwrap_or_else(|_| v.to_path_buf()));
    let vcd_name = vcd_abs.as_ref().map(|v| v.display().to_string());
    let tb = make_testbench(
        params,
        design,
        &stim.top.clock,
        stim.frames,
        stim.camera,
        stim.rc,
        &stim.plan,
        vcd_name.as_deref(),
        stim.limit_ms,
    )?;
    if netlist {
        eprintln!(
            "perch sim: {}",
            testbench::netlist_fields_line(tb.compared, &tb.uncompared)
        );
    }
    std::fs::write(dir.path().join("perch_top.v"), &verilog)?;
    for (name, text) in &tb.files {
        std::fs::write(dir.path().join(name), text)?;
    }
    let bar = ProgressBar::new(stim.frames.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg} [{bar:30}] {pos}/{len} frames, {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(format!("building with {}", sim.name()));
    bar.enable_steady_tick(Duration::from_millis(200));
    // Progress: the frames the testbench has given a verdict.
    let mut judged = std::collections::BTreeSet::new();
    let (run, build) = build_and_run(
        sim,
        dir.path(),
        "perch_tb",
        &sources.iter().map(String::as_str).collect::<Vec<_>>(),
        stim.vcd.is_some(),
        match netlist {
            true => netlist_run_limit(sim, tb.cycles),
            false => run_limit(sim, tb.cycles),
        },
        |line| {
            bar.set_message("simulating");
            if let Some(frame) = judged_frame(line) {
                judged.insert(frame);
                bar.set_position(judged.len() as u64);
            }
        },
    )?;
    bar.finish_and_clear();
    if !run.success() && !run.stdout.contains("CYCLES") {
        bail!("the simulation stopped ({}):\n{}", run.status, run.text());
    }
    if let Some(out) = telemetry {
        let captured = dir.path().join(bringup_tb::UART_CAPTURE);
        std::fs::copy(&captured, out)
            .with_context(|| format!("writing the telemetry capture to {}", out.display()))?;
        eprintln!("perch sim: wrote {}", out.display());
    }
    Ok(Verdicts {
        report: parse_output(&run.stdout, tb.frames),
        elapsed: run.elapsed,
        build: Some(build),
    })
}
