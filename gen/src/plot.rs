//! `perch fly --plot`: the error against time, Fig. 11 style: one line per
//! gain, the manual span before the trigger shaded. Drawn with plotters into
//! a pixel buffer and saved with `image`; the font is compiled in
//! (DejaVu Sans Mono, `gen/assets/`), so no system fonts are needed.

use anyhow::{Context, Result};
use perch_sim::fly::Row;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

const FONT: &[u8] = include_bytes!("../assets/DejaVuSansMono.ttf");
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
