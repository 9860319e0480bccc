//! `perch telemetry`: the chip's telemetry decoded into JSON lines, from a
//! capture or live from the serial port; drawn, or replayed against the
//! model on the flight's recorded clip.

use crate::bench::plot::telemetry_plot;
use crate::bench::telemetry::{decode_file, live, replay};
use anyhow::Result;
use perch_hdl::Params;
use std::path::PathBuf;

/// Where the telemetry comes from.
#[derive(Clone, Debug)]
pub enum Source {
    /// A capture of `uart_tx` (raw bytes, or the JSON lines a live run
    /// logged), `-` for standard input.
    Capture(PathBuf),
    /// The board's serial port, read until Ctrl-C; each record's JSON line
    /// also written to `log`.
    Port {
        port: String,
        baud: u32,
        log: Option<PathBuf>,
    },
}

/// What `perch telemetry` was asked.
#[derive(Clone, Debug)]
pub struct TelemetryOptions {
    pub source: Source,
    /// Draw the log here (a capture only).
    pub plot: Option<PathBuf>,
    /// Replay the model on this clip beside the log (a capture only).
    pub replay: Option<PathBuf>,
}

/// `Ok(false)`: a line was corrupt, or the replay disagreed.
pub fn run(params: &Params, options: TelemetryOptions) -> Result<bool> {
    let input = match options.source {
        Source::Port { port, baud, log } => {
            return live::run(params, &live::LiveOptions { port, baud, log })
        }
        Source::Capture(input) => input,
    };
    if options.plot.is_none() && options.replay.is_none() {
        return decode_file(params, &input);
    }
    // The log read once, for the plot and the replay alike.
    let records = replay::load_log(params, &input)?;
    let mut ok = true;
    if let Some(out) = &options.plot {
        let title = format!("perch telemetry: {}", input.display());
        telemetry_plot(&records, &title, out)?;
        eprintln!("perch telemetry: wrote {}", out.display());
    }
    if let Some(clip) = &options.replay {
        ok = replay::run_replay(params, &records, clip)?;
    }
    Ok(ok)
}
