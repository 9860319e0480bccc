//! The command line's arguments for `perch sim`, `perch testbench`,
//! `perch detect` and `perch telemetry`,
//! mapping onto the library's types (`perch::verify::cosim::Stream`, `SimRun`,
//! `perch_sim`'s `Camera` and `RcScenario`): the values and their help
//! come from the library's own lists, not from copies.

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use perch::bench::clips;
use perch::commands::build::BuildOptions;
use perch::commands::detect::{DetectOptions, DetectOutputs, Input};
use perch::commands::fly::{Chip, FlyOptions};
use perch::commands::prove::ProveOptions;
use perch::commands::sim::Frames;
use perch::commands::telemetry::{Source, TelemetryOptions};
use perch::flows::program::Target;
use perch::flows::trellis;
use perch::flows::trellis::run::RunOptions;
use perch::verify::cosim::{SimRun, Simulator, Stream};
use perch_sim::model::Mode;
use perch_sim::stimulus::{Camera, RcScenario};
use std::path::PathBuf;

/// A parser for one of `all`, by its command-line name, listing each with
/// its help.
pub fn choices<T: Copy + Send + Sync + 'static>(
    all: &'static [T],
    name: fn(T) -> &'static str,
    about: fn(T) -> &'static str,
) -> impl TypedValueParser<Value = T> {
    let values = all
        .iter()
        .map(move |&v| PossibleValue::new(name(v)).help(about(v)));
    PossibleValuesParser::new(values).map(move |s| {
        *all.iter()
            .find(|&&v| name(v) == s)
            .expect("clap accepts only the listed names")
    })
}

/// What `perch build` was asked.
#[derive(Debug, Clone, clap::Args)]
pub struct BuildArgs {
    /// Where the generated files, the tools' logs, the bitstream and the
    /// summary go (default: build/BOARD).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// nextpnr's placer seed (results vary with it and with nextpnr's version).
    #[arg(long, default_value_t = trellis::DEFAULT_SEED)]
    pub seed: u64,
    /// Judge the system clock at this frequency instead of the
    /// configuration's (MHz; the open ECP5 flow): nextpnr is given it as the
    /// constraint of the PLL's output, which still makes the configured
    /// clock, so the bitstream is unchanged. To find the margin, or to see
    /// a failing path named.
    #[arg(long, value_name = "MHZ")]
    pub target_mhz: Option<f64>,
    /// Worker threads for nextpnr.
    #[arg(long, default_value_t = 2)]
    pub threads: u32,
    /// Once the clocks are met, load the bitstream into the board with
    /// openFPGALoader (SRAM: until power-off).
    #[arg(long)]
    pub program: bool,
    /// With --program: write the board's configuration flash instead.
    #[arg(long, requires = "program")]
    pub flash: bool,
}

impl BuildArgs {
    pub fn options(&self) -> BuildOptions {
        BuildOptions {
            out: self.out.clone(),
            run: RunOptions {
                seed: self.seed,
                threads: self.threads,
            },
            target_mhz: self.target_mhz,
            program: self.program.then_some(if self.flash {
                Target::Flash
            } else {
                Target::Sram
            }),
        }
    }
}

/// What `perch fly` runs.
#[derive(Clone, Debug, clap::Args)]
pub struct FlyArgs {
    /// align, gain-sweep, wind, swinging-bar or lost-bar.
    #[arg(long, default_value = "align")]
    pub scenario: String,
    /// The chip in the loop: the golden model, or the emitted Verilog in Verilator.
    #[arg(long, value_enum, default_value = "model")]
    pub chip: ChipArg,
    #[arg(long, default_value_t = 8.0)]
    pub seconds: f64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The plant (airframe, flight controller, camera lens, bar) as TOML;
    /// every key optional, the defaults in the README.
    #[arg(long, value_name = "FILE")]
    pub plant: Option<PathBuf>,
    /// The operator releases the trigger (back to manual yaw) at this time, s.
    #[arg(long, value_name = "S")]
    pub release_at: Option<f64>,
    /// One row per camera frame: t_s,error_deg,found,detected_deg,pulse_us,mode,yaw_rate_dps,gain.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// The error against time as a PNG (one line per gain, the manual span shaded).
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
    /// The camera's view of the flight with the Fig. 3B overlay, as the
    /// paper's grabber recorded it: a YUV4MPEG2 clip (4:4:4), a frame per camera frame.
    #[arg(long, value_name = "OUT.y4m")]
    pub video: Option<PathBuf>,
}

/// The chip `perch fly` flies with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ChipArg {
    Model,
    Verilator,
}

impl FlyArgs {
    pub fn options(self) -> FlyOptions {
        FlyOptions {
            scenario: self.scenario,
            chip: match self.chip {
                ChipArg::Model => Chip::Model,
                ChipArg::Verilator => Chip::Verilator,
            },
            seconds: self.seconds,
            seed: self.seed,
            plant: self.plant,
            release_at: self.release_at,
            csv: self.csv,
            plot: self.plot,
            video: self.video,
        }
    }
}

#[derive(Clone, Debug, clap::Args)]
pub struct ProveArgs {
    /// The deepest induction tried (clocks).
    #[arg(long, default_value_t = 6)]
    pub depth: usize,
    /// How far from power-up (clocks) bmc3 looks for a trace when the
    /// induction does not close.
    #[arg(long, default_value_t = 200)]
    pub search: usize,
    /// Where counterexample traces (AIGER witnesses, with their maps) are written.
    #[arg(long, default_value = "perch-prove")]
    pub out: PathBuf,
}

impl ProveArgs {
    pub fn options(&self) -> ProveOptions {
        ProveOptions {
            depth: self.depth,
            search: self.search,
            out: self.out.clone(),
        }
    }
}

/// `A..B`, milliseconds with A < B, both at least 0.
fn parse_view(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once("..")
        .ok_or_else(|| format!("`{s}`: want A..B in ms, e.g. 2.5..40"))?;
    let ms = |v: &str| {
        v.trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite() && *x >= 0.0)
            .ok_or_else(|| format!("`{v}` is not a time in ms (a number, at least 0)"))
    };
    let (a, b) = (ms(a)?, ms(b)?);
    if a >= b {
        return Err(format!("`{s}`: the view must end after it starts"));
    }
    Ok((a, b))
}

/// The stream `perch sim` and `perch testbench` drive: the camera, the
/// receiver, the faults.
#[derive(Clone, Debug, clap::Args)]
pub struct StreamArgs {
    /// The camera's timing on the pins.
    #[arg(long, default_value = "vga30",
          value_parser = choices(&Camera::ALL, Camera::cli_name, Camera::about))]
    pub camera: Camera,
    /// What the operator does with the receiver; every PWM pulse is compared.
    #[arg(long, default_value = "auto",
          value_parser = choices(&RcScenario::ALL, RcScenario::cli_name, RcScenario::about))]
    pub rc: RcScenario,
    /// Inject N camera faults into randomly chosen frames (never the first
    /// or the last, never two in a row: at least 2N + 1 images).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub faults: usize,
    /// The seed that chooses the faults' frames, kinds and places.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
}

impl StreamArgs {
    pub fn stream(&self) -> Stream {
        Stream {
            camera: self.camera,
            rc: self.rc,
            faults: self.faults,
            seed: self.seed,
        }
    }
}

/// How `perch sim` runs.
#[derive(Clone, Debug, clap::Args)]
pub struct SimArgs {
    /// The simulator.
    #[arg(long, default_value = "verilator",
          value_parser = choices(&Simulator::ALL, Simulator::name, Simulator::about))]
    pub simulator: Simulator,
    #[command(flatten)]
    pub stream: StreamArgs,
    /// Write a waveform (VCD) of the whole run here (large: about a
    /// gigabyte per full-size frame).
    #[arg(long, value_name = "FILE")]
    pub vcd: Option<PathBuf>,
    /// With --vcd: the span its GTKWave save file opens on, in ms of
    /// simulated time (`2.5..40`); the first frame by default.
    #[arg(long, value_name = "A..B", requires = "vcd", value_parser = parse_view)]
    pub view: Option<(f64, f64)>,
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

impl SimArgs {
    pub fn run(self) -> SimRun {
        SimRun {
            simulator: self.simulator,
            stream: self.stream.stream(),
            vcd: self.vcd,
            view_ms: self.view,
            stop_after_ms: self.stop_after_ms,
            netlist: self.netlist,
            telemetry: self.telemetry,
        }
    }
}

/// Where `perch telemetry` reads: a capture file, or the serial port.
#[derive(Clone, Debug, clap::Args)]
pub struct TelemetryArgs {
    /// The capture (raw bytes as a terminal program logs them), or `-` for standard input.
    #[arg(
        value_name = "FILE",
        required_unless_present = "port",
        conflicts_with = "port"
    )]
    pub input: Option<PathBuf>,
    /// Read live from this serial port (the board's USB-UART, e.g.
    /// /dev/ttyUSB0) until Ctrl-C, showing what the chip decides now.
    #[arg(long, value_name = "PATH")]
    pub port: Option<String>,
    /// The port's baud rate (the chip's `telemetry.baud`; 8N1).
    #[arg(long, default_value_t = 115_200, requires = "port")]
    pub baud: u32,
    /// With --port: write each record's JSON line here as it arrives.
    #[arg(long, value_name = "FILE", requires = "port")]
    pub log: Option<PathBuf>,
    /// Draw the log (a capture, or the JSON lines --log wrote): the detected
    /// angle, found or not, and the pulse against the frame, manual mode shaded.
    #[arg(long, value_name = "OUT.png", conflicts_with = "port")]
    pub plot: Option<PathBuf>,
    /// Run the model on the flight's recorded clip beside the log, frame
    /// for frame (the first record is the clip's frame 0); name the first
    /// disagreement.
    #[arg(long, value_name = "CLIP.y4m", conflicts_with = "port")]
    pub replay: Option<PathBuf>,
}

impl TelemetryArgs {
    pub fn options(self) -> TelemetryOptions {
        let source = match (self.port, self.input) {
            (Some(port), _) => Source::Port {
                port,
                baud: self.baud,
                log: self.log,
            },
            (None, Some(input)) => Source::Capture(input),
            (None, None) => unreachable!("clap requires FILE or --port"),
        };
        TelemetryOptions {
            source,
            plot: self.plot,
            replay: self.replay,
        }
    }
}

/// The frames `perch sim` takes: images, or a clip's.
#[derive(Clone, Debug, clap::Args)]
pub struct FramesArgs {
    /// The frames, in order (the low-pass filter carries over).
    #[arg(
        value_name = "IMAGE",
        required_unless_present = "video",
        conflicts_with = "video"
    )]
    pub images: Vec<PathBuf>,
    /// A YUV4MPEG2 clip's frames instead (its Y plane, 8-bit, progressive).
    #[arg(long, value_name = "CLIP.y4m")]
    pub video: Option<PathBuf>,
    /// With --video: only frames A..B (numbered from 0, B excluded).
    #[arg(long, value_name = "A..B", requires = "video", value_parser = clips::parse_range)]
    pub frames: Option<std::ops::Range<usize>>,
}

impl FramesArgs {
    pub fn source(&self) -> Frames {
        match &self.video {
            Some(clip) => Frames::Clip(clip.clone(), self.frames.clone()),
            None => Frames::Images(self.images.clone()),
        }
    }
}

/// `perch detect`'s arguments.
#[derive(Clone, Debug, clap::Args)]
pub struct DetectArgs {
    /// Whole-image Hough transform, without the inner/outer split (Fig. 9/10).
    #[arg(long)]
    pub no_split: bool,
    /// Write the Fig. 3B output image and the Hough-space panel per image here.
    #[arg(long, value_name = "DIR")]
    pub overlay: Option<PathBuf>,
    /// Write the Fig. 3B output of every frame as a YUV4MPEG2 clip (4:4:4).
    #[arg(long, value_name = "OUT.y4m")]
    pub overlay_video: Option<PathBuf>,
    /// One JSON object per image on stdout, in input order.
    #[arg(long)]
    pub json: bool,
    /// Treat the images as consecutive frames (the low-pass filter carries
    /// over); by default every image is a first frame.
    #[arg(long)]
    pub sequence: bool,
    /// A YUV4MPEG2 clip's frames, in order (as --sequence), instead of images.
    #[arg(long, value_name = "CLIP.y4m", conflicts_with_all = ["images", "sequence"])]
    pub video: Option<PathBuf>,
    #[arg(required_unless_present = "video", value_name = "IMAGE")]
    pub images: Vec<PathBuf>,
}

impl DetectArgs {
    pub fn options(self) -> DetectOptions {
        DetectOptions {
            mode: if self.no_split {
                Mode::Whole
            } else {
                Mode::Split
            },
            out: DetectOutputs {
                overlay_dir: self.overlay,
                overlay_video: self.overlay_video,
                json: self.json,
            },
            input: match self.video {
                Some(clip) => Input::Clip(clip),
                None => Input::Images {
                    images: self.images,
                    sequence: self.sequence,
                },
            },
        }
    }
}
