//! `perch`: the command line (clap) and the dispatch to the library.

use anyhow::Result;
use clap::{Parser, Subcommand};
use perch::board::BoardSource;
use perch::config::{self, load_params};
use perch::cosim::{self, SimOptions};
use perch::flows::Flow;
use perch::{generate, golden, report};
use perch_sim::model::Mode;
use perch_sim::Frame;
use std::path::PathBuf;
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

/// Which board, and where to look for it.
#[derive(clap::Args)]
struct BoardArgs {
    /// The board: a built-in one (atlys, nexys-a7, ulx3s) or NAME.toml in --boards.
    #[arg(long, default_value = "atlys")]
    board: String,
    /// A folder of your own board definitions, searched first.
    #[arg(long, value_name = "DIR")]
    boards: Option<PathBuf>,
}

impl BoardArgs {
    fn source(&self) -> BoardSource<'_> {
        BoardSource {
            user_dir: self.boards.as_deref(),
        }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Write the chip's Verilog, the board's constraints and the vendor build files.
    Gen {
        #[arg(long)]
        config: Option<PathBuf>,
        #[command(flatten)]
        board: BoardArgs,
        #[arg(long, default_value = "verilog-out")]
        out: PathBuf,
        /// Vendor flow: `ise` (Spartan-6) or `vivado` (7-series); default: the board's.
        #[arg(long, value_enum)]
        flow: Option<Flow>,
    },
    /// Build the bitstream with the board's flow (`perch gen`'s files, then
    /// the tools) and summarize utilisation, Fmax per clock and the critical
    /// paths from the tools' reports (exit 1 when a clock misses its constraint).
    Build {
        #[arg(long)]
        config: Option<PathBuf>,
        #[command(flatten)]
        board: BoardArgs,
        #[command(flatten)]
        args: perch::build::BuildArgs,
    },
    /// Synthesize the emitted Verilog with yosys for the board's part and
    /// print the resources against its capacity.
    Report {
        #[arg(long)]
        config: Option<PathBuf>,
        #[command(flatten)]
        board: BoardArgs,
    },
    /// Prove safety properties of the emitted Verilog with yosys (PWM width
    /// and period, saturating Hough counters, the command only on a result,
    /// votes in their bank's cells); refute one with a trace from ABC.
    Prove {
        #[arg(long)]
        config: Option<PathBuf>,
        #[command(flatten)]
        args: perch::prove::ProveArgs,
    },
    /// Co-simulate the emitted Verilog on camera images against the golden
    /// model, stage by stage (exit 1 on any mismatch).
    Sim {
        #[arg(long)]
        config: Option<PathBuf>,
        #[command(flatten)]
        options: SimOptions,
        /// The frames, in order (the low-pass filter carries over).
        #[arg(required = true, value_name = "IMAGE")]
        images: Vec<PathBuf>,
    },
    /// Write a self-checking Verilog-2001 testbench for perch_top.v, with the
    /// images and the model's results as $readmemh files.
    Testbench {
        #[arg(long)]
        config: Option<PathBuf>,
        /// The frames, in order (`--image a.png b.png`, or the flag repeated).
        #[arg(long = "image", required = true, num_args = 1.., value_name = "FILE")]
        images: Vec<PathBuf>,
        #[command(flatten)]
        stream: cosim::StreamArgs,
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
    /// The closed loop: a simulated drone's yaw with the golden model as the
    /// chip (scenarios: align, gain-sweep, wind, swinging-bar, lost-bar).
    Fly {
        #[arg(long)]
        config: Option<PathBuf>,
        #[command(flatten)]
        options: golden::FlyOptions,
    },
    /// Decode a capture of the chip's `uart_tx` (a flight log) into JSON
    /// lines, the fields `perch detect --json --sequence` prints for the
    /// same frames plus `frame`, `mode` and `flags`; a corrupted line is
    /// reported on standard error and skipped.
    Telemetry {
        #[arg(long)]
        config: Option<PathBuf>,
        /// The capture (raw bytes as a terminal program logs them), or `-` for standard input.
        #[arg(value_name = "FILE")]
        input: PathBuf,
    },
    /// Write a synthesized scene as an 8-bit PNG (and print its ground truth).
    Scene {
        #[arg(long)]
        config: Option<PathBuf>,
        /// Scene kind: clean, noisy, clutter, two-bars, specular, trap,
        /// near-vertical, broken-inner, outside, clutter-only, cables, dusk,
        /// haze, lighting-change, strong-specular, empty-sky, dim-empty-sky,
        /// cloud-shadow, close-cables, crossing-bars.
        #[arg(long, default_value = "clean")]
        kind: String,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long)]
        out: PathBuf,
    },
}

/// Every image as a frame of the configuration's size; the first that is
/// not (unreadable, corrupt, the wrong size) is a bad-input error.
fn load_frames(params: &perch_hdl::Params, images: &[PathBuf]) -> Result<Vec<Frame>> {
    images
        .iter()
        .map(|i| Frame::load(i, params).map_err(|e| anyhow::anyhow!("{e}")))
        .collect()
}

/// `Ok(false)`: the command ran and the answer is no (exit 1).
fn run(cli: Cli) -> Result<bool> {
    match cli.command {
        Command::Gen {
            config,
            board,
            out,
            flow,
        } => generate::gen(
            &config::load(config.as_deref())?,
            &board.source(),
            &board.board,
            &out,
            flow,
        ),
        Command::Build {
            config,
            board,
            args,
        } => perch::build::build(
            &config::load(config.as_deref())?,
            &board.source(),
            &board.board,
            &args,
        ),
        Command::Report { config, board } => report::report(
            &config::load(config.as_deref())?,
            &board.source(),
            &board.board,
        ),
        Command::Prove { config, args } => {
            perch::prove::run(&load_params(config.as_deref())?, &args)
        }
        Command::Sim {
            config,
            options,
            images,
        } => {
            let params = load_params(config.as_deref())?;
            let frames = load_frames(&params, &images)?;
            cosim::sim(&params, &images, &frames, &options)
        }
        Command::Testbench {
            config,
            images,
            stream,
            out,
        } => {
            let params = load_params(config.as_deref())?;
            let frames = load_frames(&params, &images)?;
            cosim::write_testbench(&params, &frames, &stream, &out)?;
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
            golden::detect(&params, mode, overlay.as_deref(), json, sequence, &images)
        }
        Command::Accuracy { config, per_kind } => {
            let params = load_params(config.as_deref())?;
            print!("{}", golden::accuracy_table(&params, per_kind));
            Ok(true)
        }
        Command::Fly { config, options } => {
            golden::fly(&load_params(config.as_deref())?, &options)?;
            Ok(true)
        }
        Command::Telemetry { config, input } => {
            golden::telemetry(&load_params(config.as_deref())?, &input)
        }
        Command::Scene {
            config,
            kind,
            seed,
            out,
        } => {
            golden::scene(&load_params(config.as_deref())?, &kind, seed, &out)?;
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
