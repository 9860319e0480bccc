//! `perch fly --plot`: the error against time, Fig. 11 style: one line per
//! gain, the manual span before the trigger shaded. Drawn with plotters into
//! a pixel buffer and saved with `image`; the font is compiled in
//! (DejaVu Sans Mono, `gen/assets/`), so no system fonts are needed.

use crate::bench::telemetry::replay;
use anyhow::{Context, Result};
use perch_sim::fly::Row;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

const FONT: &[u8] = include_bytes!("../../assets/DejaVuSansMono.ttf");
const SIZE: (u32, u32) = (1000, 600);

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font (checked by the plot test).
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Draw `rows` (one or several gains) to `path` as a PNG.
pub fn error_plot(rows: &[Row], title: &str, path: &Path) -> Result<()> {
    register_font();
    let mut buffer = vec![255u8; (SIZE.0 * SIZE.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, SIZE).into_drawing_area();
        let t_end = rows.iter().map(|r| r.t_s).fold(1.0, f64::max);
        let lo = rows
            .iter()
            .map(|r| r.error_deg)
            .fold(-5.0, f64::min)
            .floor();
        let hi = rows.iter().map(|r| r.error_deg).fold(5.0, f64::max).ceil();
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 24))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t_end, lo..hi)
            .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
        chart
            .configure_mesh()
            .x_desc("time (s)")
            .y_desc("error (deg)")
            .label_style(("sans-serif", 16))
            .draw()
            .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
        // The manual span: before the first automatic frame.
        if let Some(trigger) = rows.iter().find(|r| r.auto).map(|r| r.t_s) {
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(0.0, lo), (trigger, hi)],
                    RGBColor(225, 225, 225).filled(),
                )))
                .map_err(|e| anyhow::anyhow!("plot: {e}"))?
                .label("manual")
                .legend(|(x, y)| {
                    Rectangle::new(
                        [(x, y - 6), (x + 20, y + 6)],
                        RGBColor(225, 225, 225).filled(),
                    )
                });
        }
        let mut gains: Vec<f64> = rows.iter().map(|r| r.gain).collect();
        gains.dedup();
        for (i, &gain) in gains.iter().enumerate() {
            let colour = Palette99::pick(i).to_rgba();
            chart
                .draw_series(LineSeries::new(
                    rows.iter()
                        .filter(|r| r.gain == gain)
                        .map(|r| (r.t_s, r.error_deg)),
                    colour.stroke_width(2),
                ))
                .map_err(|e| anyhow::anyhow!("plot: {e}"))?
                .label(format!("gain {gain:.2}"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .label_font(("sans-serif", 16))
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
        root.present().map_err(|e| anyhow::anyhow!("plot: {e}"))?;
    }
    image::RgbImage::from_raw(SIZE.0, SIZE.1, buffer)
        .context("plot buffer")?
        .save(path)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// `perch telemetry LOG --plot`: the detected angle (found frames as dots,
/// frames without a bar as crosses at the bottom) above the pulse width,
/// against the frame from the log's first, the manual-mode spans shaded.
/// At most this many frame labels on the telemetry plot's axis.
const FRAME_LABELS: usize = 12;

pub fn telemetry_plot(records: &[serde_json::Value], title: &str, path: &Path) -> Result<()> {
    register_font();
    let frames = replay::frames_from_first(records);
    // Whole frames on the axis: an integer coordinate, so every label is a
    // frame and no frame is labelled twice.
    let end = frames.last().copied().unwrap_or(0) as i64 + 1;
    let pulses: Vec<f64> = records
        .iter()
        .filter_map(|r| r["pwm_us"].as_f64())
        .collect();
    let (p_lo, p_hi) = (
        pulses.iter().copied().fold(1000.0, f64::min) - 20.0,
        pulses.iter().copied().fold(2000.0, f64::max) + 20.0,
    );
    // Maximal runs of manual frames.
    let mut manual: Vec<(i64, i64)> = vec![];
    for (r, &f) in records.iter().zip(&frames) {
        let f = f as i64;
        if r["mode"] == "manual" {
            match manual.last_mut() {
                Some(span) if span.1 == f => span.1 = f + 1,
                _ => manual.push((f, f + 1)),
            }
        }
    }
    let err = |e: plotters::drawing::DrawingAreaErrorKind<_>| anyhow::anyhow!("plot: {e}");
    let mut buffer = vec![255u8; (SIZE.0 * SIZE.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, SIZE).into_drawing_area();
        let (top, bottom) = root.split_vertically(SIZE.1 * 11 / 20);
        let shade = RGBColor(225, 225, 225).filled();
        let mut angle = ChartBuilder::on(&top)
            .caption(title, ("sans-serif", 24))
            .margin(15)
            .x_label_area_size(20)
            .y_label_area_size(60)
            .build_cartesian_2d(0..end, -10.0..180.0)
            .map_err(err)?;
        angle
            .configure_mesh()
            .x_labels(FRAME_LABELS)
            .y_label_formatter(&|v| format!("{v:.0}"))
            .y_desc("detected angle (deg)")
            .label_style(("sans-serif", 16))
            .draw()
            .map_err(err)?;
        angle
            .draw_series(
                manual
                    .iter()
                    .map(|&(a, b)| Rectangle::new([(a, -10.0), (b, 180.0)], shade)),
            )
            .map_err(err)?
            .label("manual")
            .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 20, y + 6)], shade));
        let found = records.iter().zip(&frames).filter_map(|(r, &f)| {
            r["theta_deg"]
                .as_f64()
                .map(|t| Circle::new((f as i64, t), 2, BLUE.filled()))
        });
        angle
            .draw_series(found)
            .map_err(err)?
            .label("bar found")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, BLUE.filled()));
        let missing = records
            .iter()
            .zip(&frames)
            .filter(|(r, _)| r["found"] != true)
            .map(|(_, &f)| Cross::new((f as i64, -5.0), 3, RED));
        angle
            .draw_series(missing)
            .map_err(err)?
            .label("no bar")
            .legend(|(x, y)| Cross::new((x + 10, y), 3, RED));
        angle
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .label_font(("sans-serif", 16))
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
        let mut pulse = ChartBuilder::on(&bottom)
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(0..end, p_lo..p_hi)
            .map_err(err)?;
        pulse
            .configure_mesh()
            .x_labels(FRAME_LABELS)
            .y_label_formatter(&|v| format!("{v:.0}"))
            .x_desc("frame (from the log's first)")
            .y_desc("yaw pulse (us)")
            .label_style(("sans-serif", 16))
            .draw()
            .map_err(err)?;
        pulse
            .draw_series(
                manual
                    .iter()
                    .map(|&(a, b)| Rectangle::new([(a, p_lo), (b, p_hi)], shade)),
            )
            .map_err(err)?;
        pulse
            .draw_series(LineSeries::new(
                records
                    .iter()
                    .zip(&frames)
                    .filter_map(|(r, &f)| Some((f as i64, r["pwm_us"].as_f64()?))),
                BLACK.stroke_width(2),
            ))
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    image::RgbImage::from_raw(SIZE.0, SIZE.1, buffer)
        .context("plot buffer")?
        .save(path)
        .with_context(|| format!("cannot write {}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::coord::ranged1d::{BoldPoints, Ranged};
    use plotters::coord::types::RangedCoordi64;

    /// The frame axis's labels, as plotters places them, are whole frames,
    /// each once, for short logs and long ones.
    #[test]
    fn every_frame_label_is_a_whole_frame_once() {
        for end in 1..=400i64 {
            let axis: RangedCoordi64 = (0..end).into();
            let keys = axis.key_points(BoldPoints(FRAME_LABELS));
            assert!(
                !keys.is_empty() && keys.len() <= FRAME_LABELS + 1,
                "{end}: {keys:?}"
            );
            assert!(keys.windows(2).all(|w| w[0] < w[1]), "{end}: {keys:?}");
            assert!(
                keys.iter().all(|k| (0..=end).contains(k)),
                "{end}: {keys:?}"
            );
        }
        // A short log of 4 frames (0 to 3; the axis ends where frame 3 does).
        let axis: RangedCoordi64 = (0..4).into();
        assert_eq!(axis.key_points(BoldPoints(FRAME_LABELS)), [0, 1, 2, 3, 4]);
    }
}
