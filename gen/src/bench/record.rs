//! The model's detection as perch prints it: the JSON record (`perch
//! detect --json`, the telemetry's decoded lines, a replay's comparison)
//! and the sentence; and the frames read from the user's images.

use anyhow::Result;
use perch_hdl::Params;
use perch_sim::model::extract::Extraction;
use perch_sim::model::filter::FilterOutcome;
use perch_sim::model::{geometry, Refusal, Step};
use perch_sim::Frame;
use serde_json::json;

fn round2(v: f64) -> f64 {
    (v * 100.0).round() / 100.0
}

/// The filter's outcome as the JSON outputs name it.
fn filter_name(outcome: FilterOutcome) -> &'static str {
    match outcome {
        FilterOutcome::NoBar => "no_bar",
        FilterOutcome::Jump => "jump",
        FilterOutcome::Command(_) => "command",
    }
}

/// `a`'s fields followed by `b`'s (both JSON objects).
pub fn merged(mut a: serde_json::Value, b: serde_json::Value) -> serde_json::Value {
    if let (Some(a), serde_json::Value::Object(b)) = (a.as_object_mut(), b) {
        a.extend(b);
    }
    a
}

/// The fields `perch detect --json` and `perch telemetry` share: `e` is
/// the extraction as the chip reports it (none when the frame was refused).
pub fn result_json(
    params: &Params,
    e: &Extraction,
    refusal: Refusal,
    pulse_us: u32,
    filter: FilterOutcome,
) -> serde_json::Value {
    let g = geometry(params, e);
    json!({
        "found": e.found,
        "refused": refusal.name(),
        "theta_deg": g.map(|g| round2(g.theta_deg)),
        "rho_px": g.map(|g| round2(g.rho_px)),
        "diameter_px": g.map(|g| round2(g.diameter_px)),
        "pwm_us": pulse_us,
        "filter": filter_name(filter),
    })
}

/// A detection as its JSON line: `source` (the file, and a clip's frame)
/// first, then the result.
pub fn detection_json(
    params: &Params,
    source: serde_json::Value,
    step: &Step,
) -> serde_json::Value {
    let r = &step.frame;
    let e = &r.extraction;
    merged(
        merged(
            source,
            result_json(params, &r.reported(), r.refusal, step.pulse_us, step.filter),
        ),
        // What the extraction found, refused or not (for tuning).
        json!({
            "angle_index_q4": e.found.then_some(e.index_q),
            "rho_bins_q4": e.found.then_some(e.rho_q),
            "length_bins": e.found.then_some(e.length),
            "rows_averaged": e.rows,
            "max_vote": r.combined.max_vote,
            "hough_threshold": r.threshold,
            "y_threshold": r.y_threshold,
            "threshold_trusted": r.trusted,
            "next_y_threshold": r.next_threshold.value,
            "next_threshold_trusted": r.next_threshold.trusted,
            "inner_object_pixels": r.inner_objects,
            "bar_cover_limit": params.bar_cover_limit(),
            // The whole-shape check of the extracted band (sim/src/model/shape.rs).
            "bar_like": e.found.then_some(r.shape.bar_like),
            "band_fill": e.found.then(|| round2(r.shape.fill())),
            "band_bins": e.found.then(|| [r.shape.empty, r.shape.partial, r.shape.full]),
        }),
    )
}

/// Every image as a frame of the configuration's size; the first that is
/// not (unreadable, corrupt, the wrong size) is a bad-input error.
pub fn load_frames(params: &Params, images: &[std::path::PathBuf]) -> Result<Vec<Frame>> {
    images
        .iter()
        .map(|i| Frame::load(i, params).map_err(|e| anyhow::anyhow!("{e}")))
        .collect()
}

pub fn detection_line(params: &Params, file: &str, step: &Step) -> String {
    match geometry(params, &step.frame.reported()) {
        Some(g) => format!(
            "{file}: bar at theta {:.2} deg, rho {:.2} px, diameter {:.1} px; yaw pulse {} us; Y threshold {}",
            g.theta_deg, g.rho_px, g.diameter_px, step.pulse_us, step.frame.y_threshold
        ),
        None => format!(
            "{file}: no bar{}; yaw pulse {} us (no rotation); Y threshold {}",
            match (step.frame.refusal.name(), step.frame.bar_like) {
                (Some(why), _) => format!(" (refused: {why})"),
                (None, false) if step.frame.extraction.found => format!(
                    " (not bar-like: the band {:.2} filled)",
                    step.frame.shape.fill()
                ),
                _ => String::new(),
            },
            step.pulse_us,
            step.frame.y_threshold
        ),
    }
}
