//! `perch sim` and `perch testbench`: the chip against the golden model,
//! frame by frame. Four backends run one `Stimulus` and answer with one
//! `Verdicts`: the emitted Verilog with the self-checking testbench in
//! Verilator or Icarus, yosys's gate-level netlist of it likewise
//! (`verilog_sim`), and the Rust description in rust-hdl's simulator with
//! the same stimulus, judged by the same comparator (`rust_hdl`). One
//! printer (`print_verdicts`) writes what they say; the testbench's
//! printout has one parser (`testbench::parse_output`).

mod rust_hdl;
pub mod verilog_sim;

pub use verilog_sim::{build, build_and_run, make_testbench, run_limit, VERILATOR_FLAGS};

use crate::verify::gtkw;
use crate::verify::sim_top::SimTop;
use crate::verify::testbench::{TbReport, Verdict};
use anyhow::{bail, Result};
use perch_hdl::Params;
use perch_sim::faults::{self, Effect, Fault};
use perch_sim::stimulus::{Camera, RcScenario};
use perch_sim::Frame;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The simulator `perch sim` runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Simulator {
    Verilator,
    Icarus,
    RustHdl,
}

impl Simulator {
    pub const ALL: [Simulator; 3] = [Simulator::Verilator, Simulator::Icarus, Simulator::RustHdl];

    /// What it simulates (the command line's help).
    pub fn about(self) -> &'static str {
        match self {
            Simulator::Verilator => "the emitted Verilog in Verilator (default)",
            Simulator::Icarus => {
                "the emitted Verilog in Icarus Verilog (slow: reduced configurations)"
            }
            Simulator::RustHdl => {
                "the Rust description in rust-hdl's own simulator, for comparison"
            }
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Simulator::Verilator => "verilator",
            Simulator::Icarus => "icarus",
            Simulator::RustHdl => "rust-hdl",
        }
    }
}

/// The stream a co-simulation drives: the camera, the receiver, the faults.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stream {
    pub camera: Camera,
    pub rc: RcScenario,
    /// Camera faults injected into randomly chosen frames (never the first
    /// or the last, never two in a row).
    pub faults: usize,
    /// The seed that chooses the faults' frames, kinds and places.
    pub seed: u64,
}

impl Stream {
    /// The faults for `frames` frames.
    pub fn plan(&self, p: &Params, frames: usize) -> Result<Vec<Option<Fault>>> {
        if self.faults > 0 && self.camera == Camera::Fast {
            bail!(
                "--faults needs --camera vga30: the fast camera's blanking has no room for a late-detected fault's aborted pass"
            );
        }
        faults::plan(p, frames, self.faults, self.seed)
            .map_err(|e| anyhow::anyhow!("--faults: {e}"))
    }
}

/// How `perch sim` runs.
#[derive(Clone, Debug)]
pub struct SimRun {
    pub simulator: Simulator,
    pub stream: Stream,
    /// A waveform (VCD) of the whole run.
    pub vcd: Option<PathBuf>,
    /// The span its GTKWave save file opens on (ms of simulated time);
    /// the first frame when not given.
    pub view_ms: Option<(f64, f64)>,
    /// Simulated time after which the run stops.
    pub stop_after_ms: Option<u64>,
    /// yosys's gate-level netlist instead of the RTL.
    pub netlist: bool,
    /// Where the bytes the testbench received on `uart_tx` go.
    pub telemetry: Option<PathBuf>,
}

/// The first frame on the pins, from its VSYNC to the end of its blanking.
fn first_frame(params: &Params, camera: Camera) -> gtkw::View {
    let timing = camera.timing(params);
    let start_ps = timing.lead_cycles * timing.pclk_ps;
    gtkw::View {
        start_ps,
        end_ps: start_ps + timing.frame_cycles(params) * timing.pclk_ps,
    }
}

/// What every backend is given.
pub struct Stimulus<'a> {
    /// The configuration the top was made for (`top.params`).
    pub params: &'a Params,
    /// What the Verilog backends simulate (rust-hdl runs the core's Rust
    /// description at the same configuration).
    pub top: &'a SimTop,
    /// The frames as given; each backend sends them through the camera's
    /// data pins (`perch_sim::stimulus::delivered`).
    pub frames: &'a [Frame],
    /// One entry per frame: its fault, if any.
    pub plan: Vec<Option<Fault>>,
    pub camera: Camera,
    pub rc: RcScenario,
    pub vcd: Option<&'a Path>,
    pub limit_ms: Option<u64>,
}

/// What a backend says of a run: its report and how long it took.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Verdicts {
    pub report: TbReport,
    pub elapsed: Duration,
    /// Building the simulation, for the backends that build one.
    pub build: Option<Duration>,
}

/// Run `stim` in `run`'s backend.
fn run_backend(run: &SimRun, stim: &Stimulus) -> Result<Verdicts> {
    match run.simulator {
        Simulator::RustHdl => rust_hdl::run(stim),
        sim => verilog_sim::run(sim, run.netlist, run.telemetry.as_deref(), stim),
    }
}

/// Run the frames; print one line per frame and a summary. `Ok(false)` on a mismatch.
pub fn sim(top: &SimTop, images: &[PathBuf], frames: &[Frame], run: &SimRun) -> Result<bool> {
    let params = &top.params;
    let stream = &run.stream;
    let plan = stream.plan(params, frames.len())?;
    if run.simulator == Simulator::RustHdl {
        let refuse = |what: &str| {
            bail!("{what} runs in the Verilog testbench: --simulator verilator or icarus")
        };
        if run.netlist {
            return refuse("--netlist");
        }
        if stream.faults > 0 {
            return refuse("--faults");
        }
        if run.telemetry.is_some() {
            return refuse("--telemetry (captured by the testbench)");
        }
    }
    if run.netlist && top.verilog.contains("EHXPLLL") {
        bail!(
            "--netlist synthesizes for the Spartan-6 (synth_xilinx): {} has an ECP5 PLL; \
             simulate its RTL, or --board atlys",
            top.describe()
        );
    }
    let stim = Stimulus {
        params,
        top,
        frames,
        plan,
        camera: stream.camera,
        rc: stream.rc,
        vcd: run.vcd.as_deref(),
        limit_ms: run.stop_after_ms,
    };
    let verdicts = run_backend(run, &stim)?;
    let pass = print_verdicts(params, images, &stim.plan, run.simulator, &verdicts);
    if let Some(v) = &run.vcd {
        println!("waveform: {}", v.display());
        // The emitted Verilog's signals, grouped (rust-hdl's VCD names its
        // own hierarchy, so it gets none).
        if run.simulator != Simulator::RustHdl && v.exists() {
            let view = match run.view_ms {
                Some((a, b)) => gtkw::View {
                    start_ps: (a * 1e9) as u64,
                    end_ps: (b * 1e9) as u64,
                },
                None => first_frame(params, stream.camera),
            };
            let (save, missing) = gtkw::write_beside(params, &top.verilog, v, view)?;
            println!("GTKWave save file: {0} (open: gtkwave {0})", save.display());
            if !missing.is_empty() {
                eprintln!(
                    "perch sim: not in the waveform, so not in the save file: {}",
                    missing.join(", ")
                );
            }
        }
    }
    Ok(pass)
}

/// Print a run's verdicts: one line per frame (a faulty frame: handled or
/// not, as `fault_verdict` judges), the run-wide lines, the summary.
/// Whether the run passed.
fn print_verdicts(
    params: &Params,
    images: &[PathBuf],
    plan: &[Option<Fault>],
    simulator: Simulator,
    verdicts: &Verdicts,
) -> bool {
    let v = &verdicts.report;
    let mut handled = 0;
    for (i, verdict) in v.frames.iter().enumerate() {
        let file = images[i].display();
        let Some(fault) = plan[i] else {
            match verdict {
                Verdict::Match => println!("frame {i} ({file}): match"),
                Verdict::Mismatch(m) => println!("frame {i} ({file}): MISMATCH {m}"),
                Verdict::Missing => {
                    println!("frame {i} ({file}): MISSING (never reached the yaw control)")
                }
            }
            continue;
        };
        let what = format!("fault {} ({})", fault.kind.name(), fault.describe());
        match fault_verdict(params, &fault, verdict, v.frames.get(i + 1)) {
            Ok(how) => {
                handled += 1;
                println!("frame {i} ({file}): {what}: handled ({how})");
            }
            Err(why) => println!("frame {i} ({file}): {what}: NOT HANDLED: {why}"),
        }
    }
    for line in &v.other {
        println!("{line}");
    }
    let faults = plan.iter().flatten().count();
    let good = plan.iter().filter(|f| f.is_none()).count();
    let matched = v
        .frames
        .iter()
        .zip(plan)
        .filter(|(v, f)| f.is_none() && **v == Verdict::Match)
        .count();
    let secs = verdicts.elapsed.as_secs_f64();
    println!(
        "{}: {matched} of {good} frames match{}; {} PWM pulses compared; {} simulated cycles in {secs:.1} s ({:.0} cycles/s){}",
        simulator.name(),
        match faults {
            0 => String::new(),
            n => format!(", {handled} of {n} faults handled"),
        },
        v.pulses,
        v.cycles,
        v.cycles as f64 / secs.max(1e-9),
        verdicts
            .build
            .map_or(String::new(), |b| format!(", build {:.1} s", b.as_secs_f64())),
    );
    v.pass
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
