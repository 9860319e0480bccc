//! An ideal floating-point Hough transform (cos/sin) of the same spaces, used
//! only to measure how far FIHT2's integer ρ strays from the exact one.

use super::binarize::{doubled_xy, PixelClass};
use super::fiht2::Fiht2;
use super::hough::{HoughSpace, HoughSpaces};
use perch_hdl::Params;

/// Exact ρ = x cos θ_n + y sin θ_n of pixel (col, row) for every angle n.
pub fn exact_rhos(params: &Params, col: usize, row: usize) -> Vec<f64> {
    let (x2, y2) = doubled_xy(params, col, row);
    let (x, y) = (x2 as f64 / 2.0, y2 as f64 / 2.0);
    (0..params.angles())
        .map(|n| {
            let t = params.angle_deg(n).to_radians();
            x * t.cos() + y * t.sin()
        })
        .collect()
}

/// The inner and outer spaces voted with exact trigonometry. With `scaled`,
/// ρ is multiplied by FIHT2's gain g_n first, so the bins line up with FIHT2's.
pub fn reference_spaces(params: &Params, classes: &[PixelClass], scaled: bool) -> HoughSpaces {
    let mut inner = HoughSpace::<u16>::zeros(params);
    let mut outer = HoughSpace::<u16>::zeros(params);
    let width = params.frame.width as usize;
    let rho_max = params.rho_max() as f64;
    let sat = params.vote_max() as u16;
    let gains: Vec<f64> = (0..params.angles())
        .map(|n| if scaled { params.fiht2_gain(n) } else { 1.0 })
        .collect();
    for (i, class) in classes.iter().enumerate() {
        let space = match class {
            PixelClass::Background => continue,
            PixelClass::Inner => &mut inner,
            PixelClass::Outer => &mut outer,
        };
        for (n, rho) in exact_rhos(params, i % width, i / width)
            .into_iter()
            .enumerate()
        {
            let b = (rho * gains[n] + 0.5).floor() + rho_max;
            if b >= 0.0 && b < space.bins as f64 {
                let cell = &mut space.cells[n * space.bins + b as usize];
                *cell = (*cell + 1).min(sat);
            }
        }
    }
    HoughSpaces { inner, outer }
}

/// FIHT2's ρ error against the exact ρ over every pixel of the frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RhoError {
    /// Largest |FIHT2 ρ − exact ρ| in pixels, over the whole frame.
    pub max_raw: f64,
    /// The same, only where |exact ρ| ≤ R_i (what the Hough spaces store).
    pub max_raw_stored: f64,
    /// Largest |FIHT2 ρ / g_n − exact ρ|: what is left once the known gain is divided out.
    pub max_after_gain: f64,
}

pub fn rho_error(params: &Params) -> RhoError {
    let k = params.angles();
    let gains: Vec<f64> = (0..k).map(|n| params.fiht2_gain(n)).collect();
    let r_i = params.inner_radius() as f64;
    let mut err = RhoError {
        max_raw: 0.0,
        max_raw_stored: 0.0,
        max_after_gain: 0.0,
    };
    let f = Fiht2::new(params);
    let mut p = vec![0i32; k];
    for row in 0..params.frame.height as usize {
        for col in 0..params.frame.width as usize {
            let (x2, y2) = doubled_xy(params, col, row);
            f.values(x2, y2, &mut p);
            for (n, exact) in exact_rhos(params, col, row).into_iter().enumerate() {
                let px = f.to_px(p[n]);
                let raw = (px - exact).abs();
                err.max_raw = err.max_raw.max(raw);
                if exact.abs() <= r_i {
                    err.max_raw_stored = err.max_raw_stored.max(raw);
                }
                err.max_after_gain = err.max_after_gain.max((px / gains[n] - exact).abs());
            }
        }
    }
    err
}
