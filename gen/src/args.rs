//! The command line's arguments for `perch sim` and `perch testbench`,
//! mapping onto the library's types (`perch::cosim::Stream`, `SimRun`,
//! `perch_sim`'s `Camera` and `RcScenario`): the values and their help
//! come from the library's own lists, not from copies.

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use perch::cosim::{SimRun, Simulator, Stream};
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

impl SimArgs {
    pub fn run(self) -> SimRun {
        SimRun {
            simulator: self.simulator,
            stream: self.stream.stream(),
            vcd: self.vcd,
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
}

impl TelemetryArgs {
    pub fn run(self, params: &perch_hdl::Params) -> anyhow::Result<bool> {
        match (self.port, self.input) {
            (Some(port), _) => perch::telemetry::live::run(
                params,
                &perch::telemetry::live::LiveOptions {
                    port,
                    baud: self.baud,
                    log: self.log,
                },
            ),
            (None, Some(input)) => perch::telemetry::decode_file(params, &input),
            (None, None) => unreachable!("clap requires FILE or --port"),
        }
    }
}
