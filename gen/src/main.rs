//! `perch`: the command-line tool.

mod board;
mod cosim;
mod cosim_rust_hdl;
mod ise;
mod lut_levels;
mod report;
mod verilog;
mod vivado;
mod widths;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand, ValueEnum};
use perch_hdl::Params;
use perch_sim::model::filter::FilterOutcome;
use perch_sim::model::overlay;
use perch_sim::model::{geometry, Detector, Mode, Step};
use perch_sim::scene::{synthesize, SceneKind};
use perch_sim::{accuracy, Frame};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "perch",
    version,
    about = "FPGA bar detector for aerial perching: golden model, Verilog generator, simulations"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The simulator `perch sim` runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum SimulatorArg {
    /// The emitted Verilog in Verilator (default).
    Verilator,
    /// The emitted Verilog in Icarus Verilog (slow: reduced configurations).
    Icarus,
    /// The Rust description in rust-hdl's own simulator, for comparison.
    #[value(name = "rust-hdl")]
    RustHdl,
}

/// The vendor flow `perch gen` writes files for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum Flow {
    /// Xilinx ISE 14.7: UCF, XST script, build_ise.sh, xtclsh project script (Spartan-6).
    Ise,
    /// Vivado: XDC, build_vivado.tcl, build_vivado.sh (7-series).
    Vivado,
}

#[derive(Subcommand)]
enum Command {
    /// Write the chip's Verilog, the board's UCF and the ISE build files.
    Gen {
        #[arg(long)]
        config: Option<PathBuf>,
        /// Board definition in constraints/ (NAME.toml).
        #[arg(long, default_value = "atlys")]
        board: String,
        #[arg(long, default_value = "verilog-out")]
        out: PathBuf,
        /// Vendor flow: `ise` (Spartan-6) or `vivado` (7-series); default: the board's.
        #[arg(long, value_enum)]
        flow: Option<Flow>,
    },
    /// Synthesize the emitted Verilog with yosys (synth_xilinx -family xc6s) and
    /// print the resources against the XC6SLX45.
    Report {
        #[arg(long)]
        config: Option<PathBuf>,
        /// Board definition in constraints/ (its part sets the family and capacity).
        #[arg(long, default_value = "atlys")]
        board: String,
    },
    /// Co-simulate the emitted Verilog on camera images against the golden
    /// model, stage by stage (exit 1 on any mismatch).
    Sim {
        #[arg(long)]
        config: Option<PathBuf>,
        #[arg(long, value_enum, default_value = "verilator")]
        simulator: SimulatorArg,
        /// Write a waveform (VCD) of the whole run here (large: about a
        /// gigabyte per full-size frame).
        #[arg(long, value_name = "FILE")]
        vcd: Option<PathBuf>,
        /// Stop after this many milliseconds of simulated time (to measure a
        /// slow simulator's speed; frames not reached are reported missing).
        #[arg(long, value_name = "MS")]
        stop_after_ms: Option<u64>,
        /// The frames, in order (the low-pass filter carries over).
        #[arg(required = true, value_name = "IMAGE")]
        images: Vec<PathBuf>,
    },
    /// Write a self-checking Verilog-2001 testbench for perch_top.v, with the
    /// images and the model's results as $readmemh files.
    Testbench {
        #[arg(long)]
        config: Option<PathBuf>,
        #[arg(long = "image", required = true, value_name = "FILE")]
        images: Vec<PathBuf>,
        #[arg(long)]
        out: PathBuf,
    },
    /// Print the configuration as TOML (the defaults, or FILE after validation).
    Config {
        /// Configuration file (TOML); missing keys take the defaults.
        #[arg(long)]
        config: Option<PathBuf>,
    },
    /// Run the golden model on camera images (PNG, PGM, BMP, JPEG).
    Detect {
        #[arg(long)]
        config: Option<PathBuf>,
        /// Whole-image Hough transform, without the inner/outer split (Fig. 9/10).
        #[arg(long)]
        no_split: bool,
        /// Write the Fig. 3B output image and the Hough-space panel per image here.
        #[arg(long, value_name = "DIR")]
        overlay: Option<PathBuf>,
        /// One JSON object per image on stdout, in input order.
        #[arg(long)]
        json: bool,
        /// Treat the images as consecutive frames (the low-pass filter carries
        /// over); by default every image is a first frame.
        #[arg(long)]
        sequence: bool,
        #[arg(required = true, value_name = "IMAGE")]
        images: Vec<PathBuf>,
    },
    /// Accuracy on synthesized scenes with ground truth, per scene kind.
    Accuracy {
        #[arg(long)]
        config: Option<PathBuf>,
        /// Scenes of each kind (seeds 0..N).
        #[arg(long, default_value_t = 20)]
        per_kind: usize,
    },
    /// Write a synthesized scene as an 8-bit PNG (and print its ground truth).
    Scene {
        #[arg(long)]
        config: Option<PathBuf>,
        /// Scene kind: clean, noisy, clutter, two-bars, specular, trap,
        /// near-vertical, broken-inner, outside, clutter-only, cables.
        #[arg(long, default_value = "clean")]
        kind: String,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long)]
        out: PathBuf,
    },
}

/// Load and validate the configuration, or the defaults.
fn load_params(path: Option<&Path>) -> Result<Params> {
    let Some(path) = path else {
        return Ok(Params::default());
    };
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read config {}", path.display()))?;
    Params::from_toml(&text).with_context(|| format!("invalid config {}", path.display()))
}

fn kind_by_name(name: &str) -> Option<SceneKind> {
    Some(match name {
        "clean" => SceneKind::Clean,
        "noisy" => SceneKind::Noisy,
        "clutter" => SceneKind::Clutter,
        "two-bars" => SceneKind::TwoBars,
        "specular" => SceneKind::Specular,
        "trap" => SceneKind::WashedOutTrap,
        "near-vertical" => SceneKind::NearVertical,
        "broken-inner" => SceneKind::BrokenInner,
        "outside" => SceneKind::Outside,
        "clutter-only" => SceneKind::ClutterOnly,
        "cables" => SceneKind::Cables,
        _ => return None,
    })
}

fn round2(v: f64) -> f64 {
    (v * 100.0).round() / 100.0
}

fn detection_json(params: &Params, file: &str, step: &Step) -> serde_json::Value {
    let r = &step.frame;
    let g = geometry(params, &r.extraction);
    let filter = match step.filter {
        FilterOutcome::NoBar => "no_bar",
        FilterOutcome::Jump => "jump",
        FilterOutcome::Command(_) => "command",
    };
    json!({
        "file": file,
        "found": r.extraction.found,
        "theta_deg": g.map(|g| round2(g.theta_deg)),
        "rho_px": g.map(|g| round2(g.rho_px)),
        "diameter_px": g.map(|g| round2(g.diameter_px)),
        "pwm_us": step.pulse_us,
        "filter": filter,
        "angle_index_q4": r.extraction.found.then_some(r.extraction.index_q),
        "rho_bins_q4": r.extraction.found.then_some(r.extraction.rho_q),
        "length_bins": r.extraction.found.then_some(r.extraction.length),
        "rows_averaged": r.extraction.rows,
        "max_vote": r.combined.max_vote,
        "hough_threshold": r.threshold,
    })
}

fn detection_line(params: &Params, file: &str, step: &Step) -> String {
    match geometry(params, &step.frame.extraction) {
        Some(g) => format!(
            "{file}: bar at theta {:.2} deg, rho {:.2} px, diameter {:.1} px; yaw pulse {} us",
            g.theta_deg, g.rho_px, g.diameter_px, step.pulse_us
        ),
        None => format!(
            "{file}: no bar; yaw pulse {} us (no rotation)",
            step.pulse_us
        ),
    }
}

fn write_overlays(
    params: &Params,
    dir: &Path,
    image: &Path,
    frame: &Frame,
    step: &Step,
) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let stem = image
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "image".into());
    let out = dir.join(format!("{stem}.overlay.png"));
    overlay::output_image(params, frame, &step.frame)
        .save(&out)
        .with_context(|| format!("cannot write {}", out.display()))?;
    let out = dir.join(format!("{stem}.hough.png"));
    overlay::hough_panel(params, &step.frame)
        .save(&out)
        .with_context(|| format!("cannot write {}", out.display()))?;
    Ok(())
}

/// Returns whether every image was processed.
fn detect(
    params: &Params,
    mode: Mode,
    overlay_dir: Option<&Path>,
    json_out: bool,
    sequence: bool,
    images: &[PathBuf],
) -> Result<bool> {
    let mut detector = Detector::new(params, mode);
    let mut all_ok = true;
    for image in images {
        let file = image.display().to_string();
        let frame = match Frame::load(image, params) {
            Ok(f) => f,
            Err(e) => {
                eprintln!("perch: error: {e}");
                all_ok = false;
                continue;
            }
        };
        if !sequence {
            detector = Detector::new(params, mode);
        }
        let step = detector.step(&frame);
        if json_out {
            println!("{}", detection_json(params, &file, &step));
        } else {
            println!("{}", detection_line(params, &file, &step));
        }
        if let Some(dir) = overlay_dir {
            if let Err(e) = write_overlays(params, dir, image, &frame, &step) {
                eprintln!("perch: error: {file}: {e:#}");
                all_ok = false;
            }
        }
    }
    Ok(all_ok)
}

/// Every image as a frame of the configuration's size; the first that is
/// not (unreadable, corrupt, the wrong size) is a bad-input error.
fn load_frames(params: &Params, images: &[PathBuf]) -> Result<Vec<Frame>> {
    images
        .iter()
        .map(|i| Frame::load(i, params).map_err(|e| anyhow::anyhow!("{e}")))
        .collect()
}

/// `perch gen`: validate the board and the fit, then write every file.
/// `Ok(false)`: the design would not fit the part (nothing written).
fn gen(params: &Params, board_name: &str, out: &Path, flow: Option<Flow>) -> Result<bool> {
    let (board, facts) = board::load_board(board_name)?;
    let params = &board::adapt_params(params, &board)?;
    let errors = board::validate(params, &board, &facts);
    if !errors.is_empty() {
        anyhow::bail!(
            "board `{board_name}` does not fit perch_top:\n  {}",
            errors.join("\n  ")
        );
    }
    let flow = flow.unwrap_or(if board.family == "spartan6" {
        Flow::Ise
    } else {
        Flow::Vivado
    });
    match (flow, board.family.as_str()) {
        (Flow::Vivado, "spartan6") => anyhow::bail!(
            "board `{board_name}` has a Spartan-6 ({}), which Vivado does not support: use --flow ise",
            board.part
        ),
        (Flow::Ise, "artix7") => anyhow::bail!(
            "board `{board_name}` has a 7-series part ({}): perch writes Vivado files for it, use --flow vivado",
            board.part
        ),
        _ => {}
    }
    let cap = report::capacity_of(&board.part).with_context(|| {
        format!(
            "board `{board_name}`: no capacity known for part {} (perch knows xc6slx45, xc7a100t)",
            board.part
        )
    })?;
    let estimate = report::estimate(params);
    let problems = estimate.fit_problems(&cap);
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
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    let mut files = vec![("perch_top.v", verilog::emit(params))];
    match flow {
        Flow::Ise => files.extend([
            ("perch_top.ucf", board::ucf(params, &board)),
            ("perch_top.prj", ise::prj()),
            ("perch_top.xst", ise::xst(&board)),
            ("build_ise.sh", ise::build_script(&board)),
            ("perch_top.tcl", ise::xtclsh_script(&board)),
        ]),
        Flow::Vivado => files.extend([
            ("perch_top.xdc", board::xdc(params, &board)),
            ("build_vivado.tcl", vivado::tcl(&board)),
            ("build_vivado.sh", vivado::build_script()),
        ]),
    }
    for (name, text) in &files {
        let path = out.join(name);
        std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
        eprintln!("perch gen: wrote {}", path.display());
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        for (name, _) in files.iter().filter(|(n, _)| n.ends_with(".sh")) {
            let script = out.join(name);
            std::fs::set_permissions(&script, std::fs::Permissions::from_mode(0o755))?;
        }
    }
    Ok(true)
}

fn run(cli: Cli) -> Result<bool> {
    match cli.command {
        Command::Gen {
            config,
            board,
            out,
            flow,
        } => {
            let params = load_params(config.as_deref())?;
            gen(&params, &board, &out, flow)
        }
        Command::Report { config, board } => {
            let (board, _) = board::load_board(&board)?;
            let params = board::adapt_params(&load_params(config.as_deref())?, &board)?;
            let cap = report::capacity_of(&board.part)
                .with_context(|| format!("no capacity known for part {}", board.part))?;
            let dir = tempfile::tempdir()?;
            let file = dir.path().join("perch_top.v");
            std::fs::write(&file, verilog::emit(&params))?;
            let (res, _) = report::synthesize(&file, &cap)?;
            print!("{}", report::table(&res, &cap));
            let est = report::estimate(&params);
            println!(
                "The estimate `perch gen` checks: {} LUTs, {} flip-flops, {} 18 Kb RAMs.",
                est.luts, est.ffs, est.ramb16
            );
            let problems = res.fit_problems(&cap);
            if problems.is_empty() {
                println!(
                    "fits the {} with at least 20 % of LUTs and flip-flops free",
                    cap.device
                );
            } else {
                println!(
                    "does NOT fit the {} with the required margins:\n  {}",
                    cap.device,
                    problems.join("\n  ")
                );
            }
            Ok(problems.is_empty())
        }
        Command::Sim {
            config,
            simulator,
            vcd,
            stop_after_ms,
            images,
        } => {
            let params = load_params(config.as_deref())?;
            let frames = load_frames(&params, &images)?;
            cosim::sim(
                &params,
                &images,
                &frames,
                simulator,
                vcd.as_deref(),
                stop_after_ms,
            )
        }
        Command::Testbench {
            config,
            images,
            out,
        } => {
            let params = load_params(config.as_deref())?;
            let frames = load_frames(&params, &images)?;
            cosim::write_testbench(&params, &frames, &out)?;
            Ok(true)
        }
        Command::Config { config } => {
            print!("{}", load_params(config.as_deref())?.to_toml());
            Ok(true)
        }
        Command::Detect {
            config,
            no_split,
            overlay,
            json,
            sequence,
            images,
        } => {
            let params = load_params(config.as_deref())?;
            let mode = if no_split { Mode::Whole } else { Mode::Split };
            detect(&params, mode, overlay.as_deref(), json, sequence, &images)
        }
        Command::Accuracy { config, per_kind } => {
            let params = load_params(config.as_deref())?;
            let split = accuracy::score(&params, per_kind, Mode::Split, &SceneKind::ALL);
            let whole = accuracy::score(&params, per_kind, Mode::Whole, &SceneKind::ALL);
            print!("{}", accuracy::table(&split, &whole));
            Ok(true)
        }
        Command::Scene {
            config,
            kind,
            seed,
            out,
        } => {
            let params = load_params(config.as_deref())?;
            let kind =
                kind_by_name(&kind).with_context(|| format!("unknown scene kind `{kind}`"))?;
            let scene = synthesize(&params, kind, seed);
            let f = &scene.frame;
            let bytes: Vec<u8> = f.y.iter().map(|&v| (v >> 2) as u8).collect();
            image::GrayImage::from_raw(f.width as u32, f.height as u32, bytes)
                .expect("frame size")
                .save(&out)
                .with_context(|| format!("cannot write {}", out.display()))?;
            match scene.truth {
                Some(b) => println!(
                    "{}: {} seed {seed}: bar theta {:.2} deg, rho {:.2} px, diameter {:.1} px",
                    out.display(),
                    kind.name(),
                    b.theta_deg,
                    b.rho_px,
                    b.diameter_px
                ),
                None => println!(
                    "{}: {} seed {seed}: no bar to find",
                    out.display(),
                    kind.name()
                ),
            }
            Ok(true)
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("perch: error: {e:#}");
            ExitCode::from(2)
        }
    }
}
