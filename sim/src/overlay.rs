//! Pictures for people: the Fig. 3B output image and a Fig. 6/7 panel of the
//! Hough spaces. (The hardware draws the same overlay on its video output.)

use crate::frame::Frame;
use crate::model::binarize::{doubled_xy, PixelClass};
use crate::model::hough::HoughSpace;
use crate::model::{geometry, FrameResult};
use image::{Rgb, RgbImage};
use perch_hdl::Params;

const RED: Rgb<u8> = Rgb([255, 0, 0]);
const GREEN: Rgb<u8> = Rgb([0, 255, 0]);
const BLACK: Rgb<u8> = Rgb([0, 0, 0]);
const YELLOW: Rgb<u8> = Rgb([255, 255, 0]);
const WHITE: Rgb<u8> = Rgb([255, 255, 255]);

/// Grey image, object pixels red, the detected line green, the valid circle
/// black and the inner circle yellow (Fig. 3B).
pub fn output_image(params: &Params, frame: &Frame, result: &FrameResult) -> RgbImage {
    let (w, h) = (frame.width as u32, frame.height as u32);
    let line = geometry(params, &result.extraction).map(|g| {
        let t = g.theta_deg.to_radians();
        (t.cos(), t.sin(), g.rho_px)
    });
    let (r_v, r_i) = (
        params.region.valid_radius as f64,
        params.inner_radius() as f64,
    );
    RgbImage::from_fn(w, h, |col, row| {
        let i = (row * w + col) as usize;
        let (x2, y2) = doubled_xy(params, col as usize, row as usize);
        let (x, y) = (x2 as f64 / 2.0, y2 as f64 / 2.0);
        let r = (x * x + y * y).sqrt();
        if let Some((c, s, rho)) = line {
            if (x * c + y * s - rho).abs() < 0.75 {
                return GREEN;
            }
        }
        if (r - r_v).abs() < 0.75 {
            return BLACK;
        }
        if (r - r_i).abs() < 0.75 {
            return YELLOW;
        }
        if result.classes[i] != PixelClass::Background {
            return RED;
        }
        let g = (frame.y[i] >> 2) as u8;
        Rgb([g, g, g])
    })
}

fn panel<T: Copy + Default + Into<u32>>(
    img: &mut RgbImage,
    x0: u32,
    space: &HoughSpace<T>,
    mark: Option<u32>,
) {
    let max = space
        .cells
        .iter()
        .map(|&v| v.into())
        .max()
        .unwrap_or(0)
        .max(1);
    for n in 0..space.angles {
        for b in 0..space.bins {
            let v: u32 = space.get(n, b).into();
            let px = match mark {
                Some(t) if v >= t => Rgb([255, 255, 255]),
                _ => {
                    let g = (v * 255 / max) as u8;
                    Rgb([g, g / 2, 255 - g.max(128)])
                }
            };
            img.put_pixel(x0 + b as u32, n as u32, px);
        }
    }
}

/// Four Hough spaces side by side, rows = angle index, columns = ρ bin:
/// whole image (inner + outer), outer, inner, and after addition and
/// suppression with the cells at or above the Hough threshold in white.
/// Vertical white lines mark |ρ| = R_v; the extracted object is circled green.
pub fn hough_panel(params: &Params, result: &FrameResult) -> RgbImage {
    let (k, bins) = (params.angles() as u32, params.rho_bins() as u32);
    let gap = 6;
    let mut img = RgbImage::from_pixel(4 * bins + 3 * gap, k, BLACK);
    let whole = HoughSpace {
        angles: k as usize,
        bins: bins as usize,
        cells: result
            .spaces
            .inner
            .cells
            .iter()
            .zip(&result.spaces.outer.cells)
            .map(|(&a, &b)| a as u32 + b as u32)
            .collect(),
    };
    panel(&mut img, 0, &whole, None);
    panel(&mut img, bins + gap, &result.spaces.outer, None);
    panel(&mut img, 2 * (bins + gap), &result.spaces.inner, None);
    let x3 = 3 * (bins + gap);
    panel(&mut img, x3, &result.combined.space, Some(result.threshold));
    let rho_max = params.rho_max();
    for q in 0..4 {
        for sign in [-1, 1] {
            let b = (rho_max + sign * params.region.valid_radius as i32) as u32;
            for n in (0..k).step_by(2) {
                img.put_pixel(q * (bins + gap) + b, n, WHITE);
            }
        }
    }
    let e = &result.extraction;
    if e.found {
        let (cn, cb) = (
            e.index_q as f64 / 16.0,
            e.rho_q as f64 / 16.0 + rho_max as f64,
        );
        for a in 0..64 {
            let t = a as f64 / 64.0 * std::f64::consts::TAU;
            let (n, b) = (cn + 5.0 * t.sin(), cb + 5.0 * t.cos());
            if n >= 0.0 && n < k as f64 && b >= 0.0 && b < bins as f64 {
                img.put_pixel(x3 + b as u32, n as u32, GREEN);
            }
        }
    }
    img
}
