//! After a flight: the telemetry log looked at (`perch telemetry LOG
//! --plot`) and set beside the model run on the flight's recorded clip
//! (`--replay CLIP.y4m`), frame for frame, the first disagreement named.

use super::{record_json, skipped};
use crate::bench::record::detection_json;
use anyhow::{Context, Result};
use perch_hdl::Params;
use perch_sim::model::{Detector, Mode};
use perch_sim::telemetry::decode_stream;
use perch_sim::video::ClipReader;
use serde_json::{json, Value};
use std::path::Path;

/// The fields a telemetry record and `perch detect --json` share.
pub const COMPARED: [&str; 7] = [
    "found",
    "refused",
    "theta_deg",
    "rho_px",
    "diameter_px",
    "pwm_us",
    "filter",
];

/// A log's records as JSON: a capture of `uart_tx` (decoded), or the JSON
/// lines `--port --log` wrote. Lines that do not decode are named on
/// standard error and skipped; the rest are kept.
pub fn load_log(params: &Params, path: &Path) -> Result<Vec<Value>> {
    let bytes = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    let json_lines = bytes.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'{');
    let mut records = vec![];
    if json_lines {
        for (n, line) in String::from_utf8_lossy(&bytes).lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            match serde_json::from_str::<Value>(line) {
                Ok(v) if v.get("frame").and_then(Value::as_u64).is_some() => records.push(v),
                _ => eprintln!(
                    "perch telemetry: {} line {}: skipped (not a telemetry record): {line:?}",
                    path.display(),
                    n + 1
                ),
            }
        }
    } else {
        for piece in decode_stream(&bytes) {
            match &piece.record {
                Ok(r) => records.push(record_json(params, r)),
                Err(why) => eprintln!("{}", skipped(&piece, why)),
            }
        }
    }
    if records.is_empty() {
        anyhow::bail!("{}: no telemetry record in it", path.display());
    }
    Ok(records)
}

/// Each record's frame counted from the first record's (the chip's 16-bit
/// counter unwrapped).
pub fn frames_from_first(records: &[Value]) -> Vec<u64> {
    let mut out = Vec::with_capacity(records.len());
    let mut prev = None;
    let mut at = 0u64;
    for r in records {
        let f = r["frame"].as_u64().unwrap_or(0) & 0xFFFF;
        if let Some(p) = prev {
            at += (f + 0x10000 - p) & 0xFFFF;
        }
        prev = Some(f);
        out.push(at);
    }
    out
}

/// The first field of `COMPARED` on which `chip` and `model` differ.
fn disagreement(chip: &Value, model: &Value) -> Option<(&'static str, Value, Value)> {
    COMPARED
        .iter()
        .find(|&&k| chip[k] != model[k])
        .map(|&k| (k, chip[k].clone(), model[k].clone()))
}

/// What the replay found.
#[derive(Debug, Default, PartialEq)]
pub struct Replay {
    pub compared: usize,
    pub agreed: usize,
    /// Records of frames the chip marked as a camera error (not compared).
    pub camera_errors: usize,
    /// Records past the clip's end.
    pub beyond_clip: usize,
    /// The first disagreement: clip frame, telemetry frame, field, chip's, model's.
    pub first: Option<(u64, u64, &'static str, Value, Value)>,
}

/// The model over the clip's frames in order, each beside the record of
/// the same frame (the first record is the clip's frame 0).
pub fn replay(params: &Params, records: &[Value], clip: &Path) -> Result<Replay> {
    let mut reader = ClipReader::open(clip, params).map_err(|e| anyhow::anyhow!("{e}"))?;
    let frames = frames_from_first(records);
    let mut detector = Detector::new(params, Mode::Split);
    let mut result = Replay::default();
    let mut next = 0;
    let mut k = 0u64;
    while next < records.len() {
        let Some(frame) = reader.next_frame() else {
            break;
        };
        let frame = frame.map_err(|e| anyhow::anyhow!("{e}"))?;
        let step = detector.step(&frame);
        while next < records.len() && frames[next] < k {
            next += 1;
        }
        if next < records.len() && frames[next] == k {
            let chip = &records[next];
            next += 1;
            if chip["camera_error"] == json!(true) {
                result.camera_errors += 1;
            } else {
                let model = detection_json(params, json!({}), &step);
                result.compared += 1;
                match disagreement(chip, &model) {
                    None => result.agreed += 1,
                    Some((field, c, m)) => {
                        if result.first.is_none() {
                            let t = chip["frame"].as_u64().unwrap_or(0);
                            result.first = Some((k, t, field, c, m));
                        }
                    }
                }
            }
        }
        k += 1;
    }
    result.beyond_clip = records.len() - next;
    Ok(result)
}

/// `perch telemetry LOG --replay CLIP` on the log's records: prints the verdict; `Ok(false)`
/// (exit 1) on a disagreement.
pub fn run_replay(params: &Params, records: &[Value], clip: &Path) -> Result<bool> {
    let r = replay(params, records, clip)?;
    if let Some((k, t, field, chip, model)) = &r.first {
        println!(
            "first disagreement: clip frame {k} (telemetry frame {t}): {field}: chip {chip}, model {model}"
        );
    }
    println!(
        "perch telemetry: {} of {} frames agree with the model on {}{}{}",
        r.agreed,
        r.compared,
        clip.display(),
        match r.camera_errors {
            0 => String::new(),
            n => format!("; {n} with a camera error not compared"),
        },
        match r.beyond_clip {
            0 => String::new(),
            n => format!("; {n} records past the clip's end"),
        }
    );
    Ok(r.first.is_none() && r.compared > 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_counters_unwrap_from_the_first() {
        let rec = |f: u64| json!({ "frame": f });
        let records: Vec<Value> = [65534, 65535, 0, 2].map(rec).to_vec();
        assert_eq!(frames_from_first(&records), [0, 1, 2, 4]);
    }

    #[test]
    fn the_first_differing_field_is_named() {
        let chip = json!({"found": true, "refused": null, "theta_deg": 45.0, "pwm_us": 1500});
        let mut model = chip.clone();
        assert_eq!(disagreement(&chip, &model), None);
        model["pwm_us"] = json!(1510);
        model["theta_deg"] = json!(44.5);
        let (field, c, m) = disagreement(&chip, &model).unwrap();
        assert_eq!((field, c, m), ("theta_deg", json!(45.0), json!(44.5)));
    }
}
