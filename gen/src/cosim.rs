//! `perch sim` and `perch testbench`: the chip against the golden model,
//! frame by frame. The emitted Verilog runs the self-checking testbench in
//! Verilator or Icarus; the Rust description runs in rust-hdl's simulator
//! with the same stimulus and is judged by the same comparator
//! (`perch_sim::expect`).

use crate::testbench::{self, parse_output, Testbench, Verdict};
use crate::tools::{self, Finished, Tool};
use crate::verilog;
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use perch_hdl::Params;
use perch_sim::expect::{
    expectations, fault_expectations, first_difference, pulse_differences, pwm_frames,
    video_difference, video_expectations,
};
use perch_sim::faults::{self, stream_end_ps, Effect, Fault};
use perch_sim::harness::top::{run_chip, ChipStimulus};
use perch_sim::stimulus::{
    delivered, run_end_ps, tail_us, Camera, CameraTiming, RcScenario, Receiver,
};
use perch_sim::Frame;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The simulator `perch sim` runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Simulator {
    /// The emitted Verilog in Verilator (default).
    Verilator,
    /// The emitted Verilog in Icarus Verilog (slow: reduced configurations).
    Icarus,
    /// The Rust description in rust-hdl's own simulator, for comparison.
    #[value(name = "rust-hdl")]
    RustHdl,
}

impl Simulator {
    pub fn name(self) -> &'static str {
        match self {
            Simulator::Verilator => "verilator",
            Simulator::Icarus => "icarus",
            Simulator::RustHdl => "rust-hdl",
        }
    }
}

/// The simulation models of the Xilinx clock primitives, next to perch_top.v.
pub const MODELS_FILE: &str = "perch_models.v";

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
                std::process::Command::new(dir.join("obj_dir").join("sim_main")),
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
        std::fs::write(
            dir.join(MODELS_FILE),
            crate::verilog::xclk::models(with_bufg),
        )?;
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

/// The camera timing `perch sim` and `perch testbench` drive.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum CameraArg {
    /// The configuration's camera (VGA at 30 fps at 640x480).
    Vga30,
    /// Pixels as fast as the chip takes them, blanking cut to the post-frame work.
    Fast,
}

impl CameraArg {
    pub fn camera(self) -> Camera {
        match self {
            CameraArg::Vga30 => Camera::Vga30,
            CameraArg::Fast => Camera::Fast,
        }
    }
}

/// The testbench for a stream of `frames` with `plan`'s faults and the
/// model's expectations.
#[allow(clippy::too_many_arguments)]
pub fn make_testbench(
    params: &Params,
    design: testbench::Design,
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
fn run_receiver(
    p: &Params,
    timing: &CameraTiming,
    plan: &[Option<Fault>],
    rc: RcScenario,
) -> Receiver {
    Receiver::scenario(p, rc, timing, stream_end_ps(p, timing, plan), 1)
}

/// What the operator does with the receiver in `perch sim`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum RcArg {
    /// The trigger on throughout (automatic yaw).
    Auto,
    /// The trigger off; the manual stick moving, jittered: it must pass through.
    Manual,
    /// The trigger switched off mid PWM frame and on during the post-frame work.
    Switching,
    /// Silent past the timeout, then malformed pulses, then good again.
    Lost,
}

impl RcArg {
    pub fn scenario(self) -> RcScenario {
        match self {
            RcArg::Auto => RcScenario::Auto,
            RcArg::Manual => RcScenario::Manual,
            RcArg::Switching => RcScenario::Switching,
            RcArg::Lost => RcScenario::Lost,
        }
    }
}

/// The stream `perch sim` and `perch testbench` drive: the camera, the
/// receiver, the faults.
#[derive(Clone, Debug, clap::Args)]
pub struct StreamArgs {
    /// The camera's timing on the pins.
    #[arg(long, value_enum, default_value = "vga30")]
    pub camera: CameraArg,
    /// What the operator does with the receiver; every PWM pulse is compared.
    #[arg(long, value_enum, default_value = "auto")]
    pub rc: RcArg,
    /// Inject N camera faults into randomly chosen frames (never the first
    /// or the last, never two in a row: at least 2N + 1 images).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub faults: usize,
    /// The seed that chooses the faults' frames, kinds and places.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
}

impl StreamArgs {
    /// The faults for `frames` frames.
    pub fn plan(&self, p: &Params, frames: usize) -> Result<Vec<Option<Fault>>> {
        if self.faults > 0 && self.camera == CameraArg::Fast {
            bail!(
                "--faults needs --camera vga30: the fast camera's blanking has no room for a late-detected fault's aborted pass"
            );
        }
        faults::plan(p, frames, self.faults, self.seed)
            .map_err(|e| anyhow::anyhow!("--faults: {e}"))
    }
}

/// How `perch sim` runs.
#[derive(Clone, Debug, clap::Args)]
pub struct SimOptions {
    #[arg(long, value_enum, default_value = "verilator")]
    pub simulator: Simulator,
    #[command(flatten)]
    pub stream: StreamArgs,
    /// Write a waveform (VCD) of the whole run here (large: about a
    /// gigabyte per full-size frame).
    #[arg(long, value_name = "FILE")]
    pub vcd: Option<PathBuf>,
    /// Stop after this many milliseconds of simulated time (to measure a
    /// slow simulator's speed; frames not reached are reported missing).
    #[arg(long, value_name = "MS")]
    pub stop_after_ms: Option<u64>,
    /// Simulate yosys's gate-level netlist (synth_xilinx -family xc6s,
    /// Xilinx primitives) instead of the RTL: the same stimulus and checks,
    /// but for the Hough RAM words and registers synthesis renamed.
    #[arg(long)]
    pub netlist: bool,
    /// Write the bytes the testbench received on `uart_tx` here (decode
    /// them with `perch telemetry`).
    #[arg(long, value_name = "FILE")]
    pub telemetry: Option<PathBuf>,
}

/// Run the frames; print one line per frame and a summary. `Ok(false)` on a mismatch.
pub fn sim(
    params: &Params,
    images: &[PathBuf],
    frames: &[Frame],
    options: &SimOptions,
) -> Result<bool> {
    let (simulator, stream) = (options.simulator, &options.stream);
    let camera = stream.camera.camera();
    let (vcd, limit_ms) = (options.vcd.as_deref(), options.stop_after_ms);
    let plan = stream.plan(params, frames.len())?;
    if simulator == Simulator::RustHdl {
        if options.netlist {
            bail!("--netlist runs in a Verilog simulator: --simulator verilator or icarus");
        }
        if stream.faults > 0 {
            bail!("--faults runs in the Verilog testbench: --simulator verilator or icarus");
        }
        if options.telemetry.is_some() {
            bail!(
                "--telemetry is captured by the Verilog testbench: --simulator verilator or icarus"
            );
        }
        return sim_rust_hdl(
            params,
            images,
            frames,
            camera,
            stream.rc.scenario(),
            vcd,
            limit_ms,
        );
    }
    let mut verilog = verilog::emit(params);
    let dir = tempfile::tempdir()?;
    let mut sources = vec!["perch_tb.v".to_string(), "perch_top.v".to_string()];
    if options.netlist {
        eprintln!("perch sim: synthesizing the netlist with yosys (synth_xilinx -family xc6s)...");
        let t = std::time::Instant::now();
        verilog = crate::netlist::synthesize(&verilog, "perch_top")?;
        eprintln!("perch sim: netlist in {:.0} s", t.elapsed().as_secs_f64());
        sources.extend(crate::netlist::write_models(dir.path())?);
    }
    let design = match options.netlist {
        true => testbench::Design::Netlist(&verilog),
        false => testbench::Design::Rtl(&verilog),
    };
    let vcd_abs = vcd.map(|v| std::path::absolute(v).unwrap_or_else(|_| v.to_path_buf()));
    let vcd_name = vcd_abs.as_ref().map(|v| v.display().to_string());
    let tb = make_testbench(
        params,
        design,
        frames,
        camera,
        stream.rc.scenario(),
        &plan,
        vcd_name.as_deref(),
        limit_ms,
    )?;
    if !tb.uncompared.is_empty() {
        eprintln!(
            "perch sim: not in the netlist by name, so not compared: {}",
            tb.uncompared.join(", ")
        );
    }
    std::fs::write(dir.path().join("perch_top.v"), &verilog)?;
    for (name, text) in &tb.files {
        std::fs::write(dir.path().join(name), text)?;
    }
    let bar = ProgressBar::new(frames.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{spinner} {msg} [{bar:30}] {pos}/{len} frames, {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(format!("building with {}", simulator.name()));
    bar.enable_steady_tick(Duration::from_millis(200));
    // Progress: the frames the testbench has given a verdict.
    let mut judged = std::collections::BTreeSet::new();
    let (run, build) = build_and_run(
        simulator,
        dir.path(),
        "perch_tb",
        &sources.iter().map(String::as_str).collect::<Vec<_>>(),
        vcd.is_some(),
        match options.netlist {
            true => netlist_run_limit(simulator, tb.cycles),
            false => run_limit(simulator, tb.cycles),
        },
        |line| {
            bar.set_message("simulating");
            if let Some(frame) = line
                .strip_prefix("FRAME ")
                .and_then(|r| r.split(' ').next())
            {
                judged.insert(frame.to_string());
                bar.set_position(judged.len() as u64);
            }
        },
    )?;
    bar.finish_and_clear();
    if !run.success() && !run.stdout.contains("CYCLES") {
        bail!("the simulation stopped ({}):\n{}", run.status, run.text());
    }
    if let Some(out) = &options.telemetry {
        let captured = dir.path().join(crate::bringup_tb::UART_CAPTURE);
        std::fs::copy(&captured, out)
            .with_context(|| format!("writing the telemetry capture to {}", out.display()))?;
        eprintln!("perch sim: wrote {}", out.display());
    }
    let report = parse_output(&run.stdout, tb.frames);
    let mut handled = 0;
    for (i, v) in report.frames.iter().enumerate() {
        let file = images[i].display();
        let Some(fault) = plan[i] else {
            match v {
                Verdict::Match => println!("frame {i} ({file}): match"),
                Verdict::Mismatch(m) => println!("frame {i} ({file}): MISMATCH {m}"),
                Verdict::Missing => {
                    println!("frame {i} ({file}): MISSING (never reached the yaw control)")
                }
            }
            continue;
        };
        let what = format!("fault {} ({})", fault.kind.name(), fault.describe());
        match fault_verdict(params, &fault, v, report.frames.get(i + 1)) {
            Ok(how) => {
                handled += 1;
                println!("frame {i} ({file}): {what}: handled ({how})");
            }
            Err(why) => println!("frame {i} ({file}): {what}: NOT HANDLED: {why}"),
        }
    }
    for line in &report.other {
        println!("{line}");
    }
    let secs = run.elapsed.as_secs_f64();
    println!(
        "{}: {} of {} frames match{}; {} PWM pulses compared; {} simulated cycles in {:.1} s ({:.0} cycles/s), build {:.1} s",
        simulator.name(),
        report
            .frames
            .iter()
            .zip(&plan)
            .filter(|(v, f)| f.is_none() && **v == Verdict::Match)
            .count(),
        plan.iter().filter(|f| f.is_none()).count(),
        match stream.faults {
            0 => String::new(),
            n => format!(", {handled} of {n} faults handled"),
        },
        report.pulses,
        report.cycles,
        secs,
        report.cycles as f64 / secs.max(1e-9),
        build.as_secs_f64()
    );
    if let Some(v) = vcd {
        println!("waveform: {}", v.display());
    }
    Ok(report.pass)
}

/// A faulty frame's verdict from its own and the next frame's: handled
/// when the frame did what the model says of its fault (no result, or the
/// result standing; the abort; the LEDs and the PWM) and the next frame,
/// good, matched bit for bit. `Ok`: how it was handled.
fn fault_verdict(
    p: &Params,
    fault: &Fault,
    own: &Verdict,
    next: Option<&Verdict>,
) -> Result<&'static str, String> {
    match own {
        Verdict::Mismatch(m) => return Err(m.clone()),
        Verdict::Missing => return Err("no verdict (the run ended first)".into()),
        Verdict::Match => {}
    }
    match next {
        Some(Verdict::Match) => {}
        Some(Verdict::Mismatch(m)) => return Err(format!("the next frame: {m}")),
        _ => return Err("the next frame has no verdict".into()),
    }
    Ok(match fault.effect(p) {
        Effect::Aborted => "frame aborted, banks cleared, yaw command kept, error LED on",
        Effect::Late => "seen only after the last pixel: the frame's result stands, error LED on",
        Effect::Swallowed => "merged into the frame before and dropped, error LED on",
        Effect::Intact => "nothing lost: the frame matches",
        Effect::Reset => "frame aborted, the chip back to its power-up state",
    })
}

/// `perch sim --simulator rust-hdl`: the Rust description through the same
/// pins with the same stimulus, judged by the same comparator.
fn sim_rust_hdl(
    params: &Params,
    images: &[PathBuf],
    frames: &[Frame],
    camera: Camera,
    rc: RcScenario,
    vcd: Option<&Path>,
    limit_ms: Option<u64>,
) -> Result<bool> {
    let frames: &[Frame] = &frames
        .iter()
        .map(|f| delivered(params, f))
        .collect::<Vec<_>>();
    let expect = expectations(params, frames);
    let timing = camera.timing(params);
    let receiver = run_receiver(params, &timing, &vec![None; frames.len()], rc);
    // On until a receiver that goes on longer is through.
    let end_ps = run_end_ps(params, &timing, frames.len());
    let rc_tail_us = receiver
        .overrun_ps(params, end_ps)
        .map_or(0, |t| t.saturating_sub(end_ps) / 1_000_000);
    let stim = ChipStimulus {
        timing,
        receiver: receiver.clone(),
        tail_us: tail_us(params) + rc_tail_us,
        observe_spaces: true,
        stop_after: (rc == RcScenario::Auto).then_some(frames.len()),
        max_ns: limit_ms.map(|ms| ms * 1_000_000),
        vcd: vcd.map(Path::to_path_buf),
    };
    eprintln!("perch sim: rust-hdl's simulator (slow: about a minute per full-size frame)...");
    let start = std::time::Instant::now();
    let run = run_chip(params, frames, &stim).context("writing the waveform")?;
    let secs = start.elapsed().as_secs_f64();
    let pwm = pwm_frames(params, &receiver, 0, run.pulses.len());
    let pulses = pulse_differences(params, &expect, &run.updates, &run.pulses, &pwm);
    let video = video_expectations(params, frames, &expect);
    let mut matched = 0;
    for (i, want) in expect.iter().enumerate() {
        let file = images[i].display();
        let verdict = match run.records.get(i) {
            None => Some("never reached the yaw control".to_string()),
            Some(got) => first_difference(params, want, got)
                .or_else(|| {
                    pulses
                        .iter()
                        .find(|(f, _)| *f == Some(i))
                        .map(|(_, d)| d.clone())
                })
                .or_else(|| match run.video.get(i) {
                    None => Some("no video output".into()),
                    Some(v) => video_difference(params, &video[i], v),
                }),
        };
        match verdict {
            None => {
                matched += 1;
                println!("frame {i} ({file}): match");
            }
            Some(d) => println!("frame {i} ({file}): MISMATCH {d}"),
        }
    }
    let before_first: Vec<&String> = pulses
        .iter()
        .filter(|(f, _)| f.is_none())
        .map(|(_, d)| d)
        .collect();
    for d in &before_first {
        println!("PWM MISMATCH before the first frame: {d}");
    }
    let compared = run.pulses.len();
    println!(
        "rust-hdl: {matched} of {} frames match; {compared} PWM pulses compared; {} simulated cycles in {secs:.1} s ({:.0} cycles/s)",
        frames.len(),
        run.cycles,
        run.cycles as f64 / secs.max(1e-9)
    );
    if let Some(v) = vcd {
        println!("waveform: {}", v.display());
    }
    Ok(matched == frames.len() && before_first.is_empty() && compared > 0)
}

/// `perch testbench`: perch_top.v, perch_tb.v and the $readmemh files in `out`.
pub fn write_testbench(
    params: &Params,
    frames: &[Frame],
    stream: &StreamArgs,
    out: &Path,
) -> Result<()> {
    let plan = stream.plan(params, frames.len())?;
    let verilog = verilog::emit(params);
    let tb = make_testbench(
        params,
        testbench::Design::Rtl(&verilog),
        frames,
        stream.camera.camera(),
        stream.rc.scenario(),
        &plan,
        None,
        None,
    )?;
    let mut files = vec![
        ("perch_top.v".to_string(), verilog),
        (MODELS_FILE.to_string(), verilog::xclk::models(true)),
    ];
    files.extend(tb.files.iter().cloned());
    crate::generate::write_files(out, &files, "perch testbench")
        .with_context(|| format!("writing the testbench to {}", out.display()))?;
    eprintln!(
        "run it: cd {} && iverilog -g2001 -o tb.vvp perch_tb.v perch_top.v {MODELS_FILE} && vvp -n tb.vvp\n\
         \x20  or: verilator {} --top-module perch_tb perch_tb.v perch_top.v {MODELS_FILE} && obj_dir/Vperch_tb\n\
         ({} system clock cycles; it prints PASS or the first mismatch per frame)",
        out.display(),
        VERILATOR_FLAGS.join(" "),
        tb.cycles
    );
    Ok(())
}
