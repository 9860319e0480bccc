//! `perch`: the command line (clap) and the dispatch to the library.

mod args;

use anyhow::Result;
use clap::{Parser, Subcommand};
use perch::base::config::{self, load_params};
use perch::bench::accuracy;
use perch::bench::record::load_frames;
use perch::boards::board::BoardSource;
use perch::commands;
use perch::commands::accuracy::Scenes;
use perch::flows::program::Target;
use perch::flows::Flow;
use perch::verify::sim_top;
use perch_sim::accuracy::JUDGING_SEEDS;
use perch_sim::scene::SceneKind;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "perch",
    version,
    about = "FPGA bar detector for aerial perching: golden model, Verilog generator, simulations"
)]
struct Cli {
    /// Configuration file (TOML); missing keys take the defaults.
    #[arg(long, global = true, value_name = "FILE")]
    config: Option<PathBuf>,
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

/// The board whose top a simulation runs, and where to look for it.
#[derive(clap::Args)]
struct SimBoardArgs {
    /// The board whose `perch_top` (as `perch gen --board` writes it: its
    /// clock primitive, its oscillator, the reset until lock) is simulated;
    /// `none`: the core at the configuration's own clock, with no board
    /// (for reduced configurations no board's oscillator gives).
    #[arg(long, default_value = "atlys")]
    board: String,
    /// A folder of your own board definitions, searched first.
    #[arg(long, value_name = "DIR")]
    boards: Option<PathBuf>,
}

impl SimBoardArgs {
    fn choice(&self, config: &config::Config) -> sim_top::TopChoice<'_> {
        sim_top::TopChoice {
            board: self.board.clone(),
            boards: BoardSource {
                user_dir: self.boards.as_deref(),
            },
            sets_system_hz: config.sets_system_hz,
        }
    }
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
        #[command(flatten)]
        board: BoardArgs,
        #[arg(long, default_value = "verilog-out")]
        out: PathBuf,
        /// The toolchain's flow whose files are written; default: the board's.
        #[arg(long, value_parser = args::choices(&Flow::ALL, Flow::name, Flow::about))]
        flow: Option<Flow>,
    },
    /// Build the bitstream with the board's flow (`perch gen`'s files, then
    /// the tools) and summarize utilisation, Fmax per clock and the critical
    /// paths from the tools' reports (exit 1 when a clock misses its constraint).
    Build {
        #[command(flatten)]
        board: BoardArgs,
        #[command(flatten)]
        args: args::BuildArgs,
    },
    /// Load a bitstream into the board with openFPGALoader (the board's
    /// cable and part from its board file): into the FPGA's SRAM, or with
    /// --flash into its configuration flash.
    Program {
        #[command(flatten)]
        board: BoardArgs,
        /// Write the board's configuration flash (kept over power-off).
        #[arg(long)]
        flash: bool,
        /// The bitstream; default build/BOARD/perch_top.bit (`perch build`'s).
        #[arg(value_name = "FILE")]
        bitstream: Option<PathBuf>,
    },
    /// Place and route each block whose paths have set the system clock
    /// alone with the open ECP5 flow, at the chip's clocks with 15 % margin,
    /// and print each one's Fmax and critical path (exit 1 when one is too
    /// slow); or one module of your own Verilog file.
    Timing {
        /// The ECP5 board whose part the blocks are placed on.
        #[arg(long, default_value = "ulx3s")]
        board: String,
        /// A folder of your own board definitions, searched first.
        #[arg(long, value_name = "DIR")]
        boards: Option<PathBuf>,
        /// Only this block (by its name in the table; repeat for more).
        #[arg(long = "block", value_name = "NAME")]
        blocks: Vec<String>,
        /// Where the tools' files and logs and `timing.txt` go.
        #[arg(long, value_name = "DIR", default_value = "build/timing")]
        out: PathBuf,
        /// Place each block with placer seeds 1..=N and keep the best (one
        /// placement's Fmax moves by several per cent with the names alone).
        #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u64).range(1..=16))]
        seeds: u64,
        /// Time module --module of this Verilog file instead of the chip's blocks.
        #[arg(
            long,
            value_name = "FILE",
            requires = "module",
            conflicts_with = "blocks"
        )]
        verilog: Option<PathBuf>,
        /// The module of --verilog to place.
        #[arg(long, value_name = "NAME", requires = "verilog")]
        module: Option<String>,
    },
    /// Synthesize the emitted Verilog with yosys for the board's part and
    /// print the resources against its capacity; with a `[lens]`, also
    /// the lens's share (the same configuration synthesized without it).
    Report {
        #[command(flatten)]
        board: BoardArgs,
    },
    /// Prove safety properties of the emitted Verilog with yosys (PWM width
    /// and period, saturating Hough counters, the command only on a result,
    /// votes in their bank's cells); refute one with a trace from ABC.
    Prove {
        #[command(flatten)]
        args: args::ProveArgs,
        #[command(flatten)]
        board: SimBoardArgs,
    },
    /// Co-simulate the emitted Verilog on camera images against the golden
    /// model, stage by stage (exit 1 on any mismatch).
    Sim {
        #[command(flatten)]
        options: args::SimArgs,
        #[command(flatten)]
        board: SimBoardArgs,
        #[command(flatten)]
        frames: args::FramesArgs,
    },
    /// Write a self-checking Verilog-2001 testbench for perch_top.v, with the
    /// images and the model's results as $readmemh files.
    Testbench {
        /// The frames, in order (`--image a.png b.png`, or the flag repeated).
        #[arg(long = "image", required = true, num_args = 1.., value_name = "FILE")]
        images: Vec<PathBuf>,
        #[command(flatten)]
        stream: args::StreamArgs,
        #[command(flatten)]
        board: SimBoardArgs,
        #[arg(long)]
        out: PathBuf,
        /// A cocotb testbench instead (Python, cocotb 2, Icarus through
        /// cocotb's Makefile: `make SIM=icarus`), judged by cocotbext's bus
        /// models: the SCCB writes, the telemetry bytes, the DVI pictures.
        #[arg(long)]
        cocotb: bool,
    },
    /// Print the configuration as TOML (the defaults, or FILE after validation).
    Config {
        /// The parameter reference instead: every key, its value, its
        /// meaning and its limits, as Markdown (docs/parameters.md).
        #[arg(long)]
        markdown: bool,
        /// A camera calibration as OpenCV's `cv2.FileStorage` writes it
        /// (YAML: `camera_matrix`, `distortion_coefficients`): the
        /// configuration is printed with its `[lens]` section from it.
        #[arg(long, value_name = "FILE", conflicts_with = "markdown")]
        import_opencv: Option<PathBuf>,
        /// The file is `cv2.fisheye.calibrate`'s (k1..k4), not
        /// `cv2.calibrateCamera`'s (the file does not say which).
        #[arg(long, requires = "import_opencv")]
        fisheye: bool,
    },
    /// Run the golden model on camera images (PNG, PGM, BMP, JPEG) or a
    /// YUV4MPEG2 clip.
    Detect {
        #[command(flatten)]
        args: args::DetectArgs,
    },
    /// Accuracy on synthesized scenes with ground truth, per scene kind; or
    /// on rendered scenes (--rendered DIR), in shards merged by --merge.
    Accuracy {
        /// Scenes of each kind (seeds 0..N).
        #[arg(long, default_value_t = 20)]
        per_kind: usize,
        /// The painted judging split instead: seeds 1000..1000+N, never used
        /// to choose a rule.
        #[arg(long, conflicts_with_all = ["rendered", "merge"])]
        judging: bool,
        /// A folder of rendered scenes (NAME.png, NAME.prev.png, NAME.json;
        /// scripts/render-scenes.sh): judged the chip's way, tuning and
        /// judging splits side by side.
        #[arg(long, conflicts_with = "merge")]
        rendered: Option<PathBuf>,
        /// With --rendered: only shard K of N (the seeds s with s mod N = K − 1,
        /// as the renderer's --shard K/N).
        #[arg(long, requires = "rendered", default_value = "1/1")]
        shard: accuracy::Shard,
        /// With --rendered: also write each scene's verdict as a JSON line.
        #[arg(long, requires = "rendered")]
        verdicts: Option<PathBuf>,
        /// Merge the verdict files of shards and print their table.
        #[arg(long, num_args = 1..)]
        merge: Vec<PathBuf>,
    },
    /// The closed loop: a simulated drone's yaw with the golden model as the
    /// chip (scenarios: align, gain-sweep, wind, swinging-bar, lost-bar).
    Fly {
        #[command(flatten)]
        options: args::FlyArgs,
        /// With --chip verilator.
        #[command(flatten)]
        board: SimBoardArgs,
    },
    /// Decode the chip's telemetry (a capture of `uart_tx`, or live from the
    /// serial port) into JSON lines, the fields `perch detect --json
    /// --sequence` prints for the same frames plus `frame`, `mode` and
    /// `flags`; a corrupted line is reported on standard error and skipped.
    Telemetry {
        #[command(flatten)]
        source: args::TelemetryArgs,
    },
    /// Fit the lens to frames of a chessboard (OpenCV's pinhole model, or its
    /// fisheye model with --fisheye) and print the `[lens]` section and the
    /// reprojection error; each frame must show the whole board.
    Calibrate {
        /// The frames (the configuration's size), at least 3, the board in a different pose in each.
        #[arg(required = true)]
        images: Vec<PathBuf>,
        /// The board's inner corners across and down, COLSxROWS (10 x 7 squares: 9x6).
        #[arg(long, default_value = "9x6")]
        board_size: String,
        /// The side of a square, mm (the fit's poses are in mm; the lens does not depend on it).
        #[arg(long, default_value_t = 25.0)]
        square_mm: f64,
        /// Fit `cv2.fisheye`'s equidistant model (k1..k4) instead of the pinhole one.
        #[arg(long)]
        fisheye: bool,
    },
    /// Write a synthesized scene as an 8-bit PNG (and print its ground truth).
    Scene {
        /// Scene kind.
        #[arg(long, default_value = "clean",
              value_parser = args::choices(&SceneKind::ALL, SceneKind::cli_name, SceneKind::name))]
        kind: SceneKind,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(long)]
        out: PathBuf,
    },
}

/// `Ok(false)`: the command ran and the answer is no (exit 1).
fn run(cli: Cli) -> Result<bool> {
    let cfg = cli.config.as_deref();
    match cli.command {
        Command::Gen { board, out, flow } => commands::gen::run(
            &config::load(cfg)?,
            &board.source(),
            &board.board,
            &out,
            flow,
        ),
        Command::Build { board, args } => commands::build::build(
            &config::load(cfg)?,
            &board.source(),
            &board.board,
            &args.options(),
        ),
        Command::Program {
            board,
            flash,
            bitstream,
        } => {
            let target = if flash { Target::Flash } else { Target::Sram };
            commands::program::run(&board.source(), &board.board, bitstream.as_deref(), target)?;
            Ok(true)
        }
        Command::Timing {
            board,
            boards,
            blocks,
            out,
            seeds,
            verilog,
            module,
        } => {
            let source = BoardSource {
                user_dir: boards.as_deref(),
            };
            let board = source.load(&board)?;
            let request = commands::timing::Request {
                board: &board,
                out: &out,
                only: &blocks,
                seeds,
                module: verilog.as_deref().zip(module.as_deref()),
            };
            commands::timing::run(&load_params(cfg)?, &request)
        }
        Command::Report { board } => {
            commands::report::report(&config::load(cfg)?, &board.source(), &board.board)
        }
        Command::Prove { args, board } => {
            let config = config::load(cfg)?;
            commands::prove::run(&board.choice(&config).top(&config.params)?, &args.options())
        }
        Command::Sim {
            options,
            board,
            frames,
        } => {
            let config = config::load(cfg)?;
            let top = board.choice(&config).top(&config.params)?;
            commands::sim::run(&top, &frames.source(), &options.run())
        }
        Command::Testbench {
            images,
            stream,
            board,
            out,
            cocotb,
        } => {
            let config = config::load(cfg)?;
            let top = board.choice(&config).top(&config.params)?;
            let frames = load_frames(&top.params, &images)?;
            if cocotb {
                commands::testbench::write_cocotb(&top, &frames, &stream.stream(), &out)?;
            } else {
                commands::testbench::write_testbench(&top, &frames, &stream.stream(), &out)?;
            }
            Ok(true)
        }
        Command::Config {
            markdown,
            import_opencv,
            fisheye,
        } => {
            let mut params = load_params(cfg)?;
            if let Some(file) = import_opencv {
                params = commands::config::with_opencv_lens(params, &file, fisheye)?;
            }
            print!("{}", commands::config::text(&params, markdown));
            Ok(true)
        }
        Command::Detect { args } => commands::detect::run(&load_params(cfg)?, &args.options()),
        Command::Accuracy {
            per_kind,
            judging,
            rendered,
            shard,
            verdicts,
            merge,
        } => {
            let scenes = if !merge.is_empty() {
                Scenes::Merged(merge)
            } else if let Some(dir) = rendered {
                Scenes::Rendered {
                    dir,
                    shard,
                    verdicts,
                }
            } else {
                let first = if judging { JUDGING_SEEDS } else { 0 };
                Scenes::Painted(first..first + per_kind as u64)
            };
            commands::accuracy::run(&load_params(cfg)?, &scenes)?;
            Ok(true)
        }
        Command::Fly { options, board } => {
            let config = config::load(cfg)?;
            commands::fly::fly(&config.params, &options.options(), &board.choice(&config))?;
            Ok(true)
        }
        Command::Telemetry { source } => {
            commands::telemetry::run(&load_params(cfg)?, source.options())
        }
        Command::Calibrate {
            images,
            board_size,
            square_mm,
            fisheye,
        } => {
            commands::calibrate::calibrate(
                &load_params(cfg)?,
                &images,
                &board_size,
                square_mm,
                fisheye,
            )?;
            Ok(true)
        }
        Command::Scene { kind, seed, out } => {
            commands::scene::scene(&load_params(cfg)?, kind, seed, &out)?;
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
