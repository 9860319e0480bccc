//! `perch telemetry`: the chip's telemetry lines as JSON, from a capture
//! file (or standard input) or live from the board's serial port (`live`).
//! Both go through the one decoder, `perch_sim::telemetry::LineDecoder`.

pub mod live;
pub mod replay;

use crate::bench::record::{merged, result_json};
use anyhow::{Context, Result};
use perch_hdl::telemetry::{FLAG_CAMERA_ERROR, FLAG_CROWDED, FLAG_DROPPED, FLAG_UNTRUSTED};
use perch_hdl::Params;
use perch_sim::expect::{OUTCOME_JUMP, OUTCOME_NO_BAR};
use perch_sim::model::extract::Extraction;
use perch_sim::model::filter::FilterOutcome;
use perch_sim::model::Refusal;
use perch_sim::telemetry::{decode_stream, Piece, Record};
use serde_json::json;
use std::path::Path;

/// A record as its JSON line: the fields `perch detect --json --sequence`
/// prints for the frame, plus `frame`, `mode` and the flags.
pub fn record_json(params: &Params, r: &Record) -> serde_json::Value {
    let e = Extraction {
        found: r.found,
        index_q: r.index_q,
        rho_q: r.rho_q,
        length: r.length,
        rows: 0,
    };
    let filter = match r.filter {
        OUTCOME_NO_BAR => FilterOutcome::NoBar,
        OUTCOME_JUMP => FilterOutcome::Jump,
        // The command's angle is not on the line; the name is what counts.
        _ => FilterOutcome::Command(0),
    };
    let refusal = Refusal {
        untrusted: r.flags as u64 & FLAG_UNTRUSTED != 0,
        crowded: r.flags as u64 & FLAG_CROWDED != 0,
    };
    merged(
        merged(
            json!({ "frame": r.frame }),
            result_json(params, &e, refusal, r.pulse_us, filter),
        ),
        json!({
            "mode": if r.auto_mode { "auto" } else { "manual" },
            "camera_error": r.flags as u64 & FLAG_CAMERA_ERROR != 0,
            "dropped_before": r.flags as u64 & FLAG_DROPPED != 0,
        }),
    )
}

/// The message for a piece that is not a record.
pub fn skipped(piece: &Piece, why: &str) -> String {
    format!(
        "perch telemetry: byte {}: skipped ({why}): {:?}",
        piece.at, piece.text
    )
}

/// A capture of `uart_tx` as JSON lines; `Ok(false)` (exit 1) when no
/// line in it decodes.
pub fn decode_file(params: &Params, input: &Path) -> Result<bool> {
    use std::io::Read as _;
    let mut bytes = vec![];
    if input == Path::new("-") {
        std::io::stdin()
            .read_to_end(&mut bytes)
            .context("reading standard input")?;
    } else {
        bytes = std::fs::read(input).with_context(|| format!("cannot read {}", input.display()))?;
    }
    let (mut good, mut bad) = (0, 0);
    for piece in decode_stream(&bytes) {
        match &piece.record {
            Ok(r) => {
                good += 1;
                println!("{}", record_json(params, r));
            }
            Err(why) => {
                bad += 1;
                eprintln!("{}", skipped(&piece, why));
            }
        }
    }
    eprintln!("perch telemetry: {good} records, {bad} lines skipped");
    Ok(good > 0)
}
