//! `perch timing`: each block whose paths have set the system clock, placed
//! and routed alone through the open ECP5 flow (yosys `synth_ecp5 -top` the
//! block's module of the emitted Verilog, nextpnr-ecp5 with the block's
//! ports placed freely), at a constraint with margin over the chip's clocks.
//! A block that got slow fails here by name in seconds, where the whole chip
//! takes half an hour to place. Alone a block is faster than in the chip
//! (no neighbours, short routes): the margin stands for that, and the whole
//! chip's figure stays `perch build`'s.

use super::report::parse_nextpnr_report;
use crate::base::tools::{open_tool, run_open_tool, succeeded};
use crate::boards::board::Board;
use crate::flows::summary::{ClockTiming, CriticalPath, Use};
use crate::fpga::parts::device_flag;
use crate::verilog;
use crate::verilog::paths::Netlist;
use anyhow::{anyhow, bail, Context, Result};
use perch_hdl::Params;
use std::path::Path;
use std::time::Duration;

/// How much faster than the chip's clocks a block alone must close.
pub const MARGIN: f64 = 1.15;

/// Wall-clock limit of one tool on one block.
const STEP_LIMIT: Duration = Duration::from_secs(20 * 60);

/// A block the check places alone: its name, where the core holds it (the
/// instance path, checked against the emitted text), and the name of its
/// camera-clock port, if it has one (its other clock is the system's).
pub struct Block {
    pub name: &'static str,
    pub instances: &'static [&'static str],
    pub camera_clock: Option<&'static str>,
}

/// The blocks whose paths have set the system clock on the placed chip.
pub const BLOCKS: &[Block] = &[
    Block {
        name: "yaw control",
        instances: &["yaw"],
        camera_clock: None,
    },
    Block {
        name: "extractor",
        instances: &["extractor"],
        camera_clock: None,
    },
    Block {
        name: "shape check",
        instances: &["shape"],
        camera_clock: None,
    },
    Block {
        name: "Otsu's unit",
        instances: &["front", "otsu"],
        camera_clock: None,
    },
    Block {
        name: "front half: lanes",
        instances: &["front", "lanes"],
        camera_clock: None,
    },
    Block {
        name: "video output",
        instances: &["video"],
        camera_clock: Some("cam_pclk"),
    },
    Block {
        name: "camera capture",
        instances: &["capture"],
        camera_clock: Some("pclk"),
    },
    Block {
        name: "telemetry",
        instances: &["telemetry"],
        camera_clock: None,
    },
];

/// The constraints a block is judged at (MHz).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Targets {
    pub system_mhz: f64,
    pub camera_mhz: f64,
}

impl Targets {
    /// The chip's system clock and the camera's (XCLK, which PCLK follows),
    /// each with `MARGIN`.
    pub fn of(params: &Params) -> Targets {
        Targets {
            system_mhz: params.clock.system_hz as f64 / 1e6 * MARGIN,
            camera_mhz: params.camera.xclk_hz as f64 / 1e6 * MARGIN,
        }
    }
}

/// One block's placed result.
#[derive(Debug, Clone)]
pub struct Timed {
    pub name: String,
    pub module: String,
    /// The placer seed of the placement kept.
    pub seed: u64,
    pub clocks: Vec<ClockTiming>,
    pub paths: Vec<CriticalPath>,
    pub utilisation: Vec<Use>,
}

impl Timed {
    /// Each clock that misses its constraint, as a sentence naming it.
    pub fn failures(&self) -> Vec<String> {
        self.clocks
            .iter()
            .filter(|c| !c.meets())
            .map(|c| {
                format!(
                    "{} ({}): clock {} reaches {:.2} MHz against {:.2} MHz asked, slack {:.2} ns",
                    self.name,
                    self.module,
                    c.clock,
                    c.achieved_mhz,
                    c.constraint_mhz,
                    c.slack_ns()
                )
            })
            .collect()
    }

    /// The least slack over the block's clocks (ns).
    pub fn worst_slack(&self) -> f64 {
        self.clocks
            .iter()
            .map(ClockTiming::slack_ns)
            .fold(f64::INFINITY, f64::min)
    }

    fn used(&self, resource: &str) -> u64 {
        self.utilisation
            .iter()
            .find(|u| u.resource == resource)
            .map_or(0, |u| u.used)
    }
}

/// Place and route `module` of the Verilog file `verilog` (in `dir`) alone
/// on `board`'s part, its system clock at `targets.system_mhz` and its
/// camera-clock port (if any) at `targets.camera_mhz`, once per placer seed
/// of `seeds`: the placement with the most slack stands (one placement's
/// Fmax moves by several per cent with the names alone).
pub fn time_module(
    dir: &Path,
    verilog: &str,
    board: &Board,
    block: (&str, &str, Option<&str>),
    targets: Targets,
    seeds: std::ops::RangeInclusive<u64>,
) -> Result<Timed> {
    let (name, module, camera_clock) = block;
    let json = format!("{module}.json");
    let script = format!("read_verilog {verilog}; synth_ecp5 -top {module} -json {json}");
    let log = format!("{module}.yosys.log");
    run_tool(dir, "yosys", &["-q", "-l", &log, "-p", &script])
        .with_context(|| format!("synthesizing {name} ({module})"))?;
    let lpf = format!("{module}.lpf");
    let lines = camera_clock.map_or(String::new(), |port| {
        format!("FREQUENCY PORT \"{port}\" {:.6} MHz;\n", targets.camera_mhz)
    });
    std::fs::write(dir.join(&lpf), lines)?;
    let mut best: Option<Timed> = None;
    for seed in seeds {
        let t = place(dir, board, block, targets, seed)?;
        if best
            .as_ref()
            .map_or(true, |b| t.worst_slack() > b.worst_slack())
        {
            best = Some(t);
        }
    }
    best.ok_or_else(|| anyhow!("{name}: no placer seed given"))
}

/// One placement of `block`'s synthesized module (`time_module`'s files).
fn place(
    dir: &Path,
    board: &Board,
    block: (&str, &str, Option<&str>),
    targets: Targets,
    seed: u64,
) -> Result<Timed> {
    let (name, module, camera_clock) = block;
    let device = device_flag(&board.part)
        .ok_or_else(|| anyhow!("board `{}`: {} is not an ECP5 part", board.name, board.part))?;
    let (json, lpf) = (format!("{module}.json"), format!("{module}.lpf"));
    let report = format!("{module}.seed{seed}.report.json");
    let log = format!("{module}.seed{seed}.nextpnr.log");
    let (freq, seed_arg) = (format!("{}", targets.system_mhz), seed.to_string());
    let args = [
        device,
        "--package",
        &board.package,
        "--speed",
        &board.speed,
        "--json",
        &json,
        "--lpf",
        &lpf,
        "--freq",
        &freq,
        "--seed",
        &seed_arg,
        "--report",
        &report,
        "--lpf-allow-unconstrained",
        "--timing-allow-fail",
        "--threads",
        "1",
        "-q",
        "-l",
        &log,
    ];
    run_tool(dir, "nextpnr-ecp5", &args)
        .with_context(|| format!("placing and routing {name} ({module}), seed {seed}"))?;
    let text = std::fs::read_to_string(dir.join(&report))
        .with_context(|| format!("nextpnr wrote no report for {module}"))?;
    let (utilisation, clocks, paths) = parse_nextpnr_report(&text)?;
    if clocks.is_empty() {
        bail!("{name} ({module}): nextpnr timed no clock: the block has no path between registers to check");
    }
    if let Some(port) = camera_clock {
        if !clocks.iter().any(|c| c.clock == port) {
            bail!("{name} ({module}): nextpnr timed no clock {port}, the block's camera clock");
        }
    }
    Ok(Timed {
        name: name.to_string(),
        module: module.to_string(),
        seed,
        clocks,
        paths,
        utilisation,
    })
}

/// Run an open ECP5 tool (native, else YoWASP's) in `dir`.
fn run_tool(dir: &Path, native: &str, args: &[&str]) -> Result<()> {
    let program = open_tool(native)?;
    let done = run_open_tool(dir, &program, args, STEP_LIMIT)?;
    succeeded(&program, &done)
}

/// Each of `BLOCKS` of the chip `params` describes, in `dir`, in order.
pub fn time_blocks(
    dir: &Path,
    params: &Params,
    board: &Board,
    only: &[String],
    seeds: u64,
) -> Result<Vec<Timed>> {
    if let Some(o) = only.iter().find(|o| !BLOCKS.iter().any(|b| b.name == **o)) {
        let names: Vec<&str> = BLOCKS.iter().map(|b| b.name).collect();
        bail!("--block `{o}`: the blocks are {}", names.join(", "));
    }
    let chosen = BLOCKS
        .iter()
        .filter(|b| only.is_empty() || only.iter().any(|o| o == b.name));
    let verilog = verilog::emit(params);
    std::fs::write(dir.join("perch_top.v"), &verilog)?;
    let netlist = Netlist::read(&verilog);
    let targets = Targets::of(params);
    let mut out = vec![];
    for b in chosen {
        let module = netlist.module_of(b.instances).ok_or_else(|| {
            anyhow!(
                "the emitted Verilog has no instance core.{}",
                b.instances.join(".")
            )
        })?;
        eprintln!("perch timing: {} ({module}) ...", b.name);
        let block = (b.name, module, b.camera_clock);
        out.push(time_module(
            dir,
            "perch_top.v",
            board,
            block,
            targets,
            1..=seeds,
        )?);
    }
    Ok(out)
}

/// The table `perch timing` prints: a line per block and clock, each
/// clock's critical path under it.
pub fn table(timed: &[Timed], board: &Board, targets: Targets, seeds: u64) -> String {
    let mut out = format!(
        "perch timing: each block placed and routed alone on the {}-{} {} (nextpnr-ecp5, the best of \
         placer seeds 1..={seeds}), the system clock asked at {:.2} MHz, the camera's at {:.2} MHz\n\n",
        board.part, board.speed, board.package, targets.system_mhz, targets.camera_mhz
    );
    out += &format!(
        "{:<22} {:<16} {:<10} {:>9} {:>9} {:>10} {:>6} {:>6} {:>4}  verdict\n",
        "block", "module", "clock", "Fmax MHz", "asked", "slack ns", "LUT4", "FF", "seed"
    );
    for t in timed {
        for c in &t.clocks {
            out += &format!(
                "{:<22} {:<16} {:<10} {:>9.2} {:>9.2} {:>+10.2} {:>6} {:>6} {:>4}  {}\n",
                t.name,
                t.module,
                c.clock,
                c.achieved_mhz,
                c.constraint_mhz,
                c.slack_ns(),
                t.used("TRELLIS_COMB"),
                t.used("TRELLIS_FF"),
                t.seed,
                if c.meets() { "met" } else { "TOO SLOW" }
            );
            if let Some(p) = t.paths.iter().find(|p| p.clock == c.clock) {
                out += &format!(
                    "    its critical path: {:.2} ns ({:.2} ns logic, {:.2} ns routing, {} cells) from {} to {}\n",
                    p.delay_ns, p.logic_ns, p.routing_ns, p.cells, p.from, p.to
                );
            }
        }
    }
    out
}
