//! Pictures for people: the Fig. 3B output image and a Fig. 6/7 panel of the
//! Hough spaces. (The hardware draws the same overlay on its video output.)

use crate::frame::Frame;
use crate::model::binarize::{doubled_xy, is_inner_at, is_object};
use crate::model::extract::Extraction;
use crate::model::hough::HoughSpace;
use crate::model::lens::Positions;
use crate::model::FrameResult;
use image::{Rgb, RgbImage};
use perch_hdl::{Params, IDX_FRAC, LINE_FRAC, LINE_HALF_WIDTH};

const GREEN: Rgb<u8> = Rgb([0, 255, 0]);
const BLACK: Rgb<u8> = Rgb([0, 0, 0]);
const WHITE: Rgb<u8> = Rgb([255, 255, 255]);

/// The overlay pixels exactly as the hardware's video output draws them
/// (`color_bits` per channel, placed at the top of 8 bits): grey image,
/// object pixels red, the detected line green, the valid circle black, the
/// inner circle yellow, in that order of priority (Fig. 3B); object pixels
/// are those below the frame's binarizer threshold `y_threshold`.
///
/// Rings are (2R − 1)² ≤ (2x)² + (2y)² ≤ (2R + 1)²; the line is
/// |x2·C + y2·S − ρ_q·2^(LINE_FRAC+1−IDX_FRAC)| < LINE_HALF_WIDTH at the rounded
/// angle index (`Params::overlay_line`; index K is index 0 with ρ negated).
/// Through a lens (`[lens]`) they are drawn where the pinhole view has
/// them instead (`through_lens`).
pub fn video_pixels(
    params: &Params,
    frame: &Frame,
    y_threshold: u32,
    detection: &Extraction,
) -> Vec<[u8; 3]> {
    let bits = params.video.color_bits;
    let full = (((1u32 << bits) - 1) << (8 - bits)) as u8;
    let ring = |r: u32| {
        let d = 2 * r as i64;
        ((d - 1) * (d - 1), (d + 1) * (d + 1))
    };
    let (valid, inner) = (
        ring(params.region.valid_radius),
        ring(params.inner_radius()),
    );
    let line = detection.found.then(|| {
        let mut n = ((detection.index_q + (1 << (IDX_FRAC - 1))) >> IDX_FRAC) as usize;
        let mut rho = detection.rho_q as i64;
        if n == params.angles() {
            n = 0;
            rho = -rho;
        }
        let (c, s, _) = params.overlay_line(n);
        (c, s, rho << (LINE_FRAC + 1 - IDX_FRAC))
    });
    let lensed = (!params.lens.is_none()).then(|| through_lens(params, line));
    let mut out = Vec::with_capacity(frame.y.len());
    for row in 0..frame.height {
        for col in 0..frame.width {
            let (x2, y2) = doubled_xy(params, col, row);
            let (x2, y2) = (x2 as i64, y2 as i64);
            let r2 = x2 * x2 + y2 * y2;
            let y10 = frame.at(col, row);
            let [on_line, on_valid, on_inner] = match &lensed {
                Some(marks) => marks[row * frame.width + col],
                None => [
                    line.is_some_and(|(c, s, rho)| (x2 * c + y2 * s - rho).abs() < LINE_HALF_WIDTH),
                    (valid.0..=valid.1).contains(&r2),
                    (inner.0..=inner.1).contains(&r2),
                ],
            };
            out.push(if on_line {
                [0, full, 0]
            } else if on_valid {
                [0, 0, 0]
            } else if on_inner {
                [full, full, 0]
            } else if is_object(y_threshold, y10) {
                [full, 0, 0]
            } else {
                let g = (((y10 >> (10 - bits)) as u32) << (8 - bits)) as u8;
                [g, g, g]
            });
        }
    }
    out
}

/// Where a pixel lies in the pinhole view through a lens: on which side of
/// the line (x2·C + y2·S < ρ), inside the valid circle (x² + y² ≤ R_v²),
/// inside the inner circle (as it votes), on its whole doubled coordinates;
/// `None` where that view does not hold the pixel.
#[derive(Clone, Copy)]
struct Place {
    below: bool,
    valid: bool,
    inner: bool,
}

/// The line and the rings through a lens, [on_line, on_valid, on_inner] for
/// every pixel: each pixel is placed where it votes (`Positions`) and marked
/// where its place differs from its left or upper neighbour's (the line:
/// the side, both in view; a ring: inside or not). So they are one pixel
/// wide in the distorted picture, without gaps where the lens squeezes the
/// view, and bend with the bar.
fn through_lens(params: &Params, line: Option<(i64, i64, i64)>) -> Vec<[bool; 3]> {
    let (w, h) = (params.frame.width as usize, params.frame.height as usize);
    let frac = params.hough.frac_bits;
    let rv = params.region.valid_radius as i64;
    let positions = Positions::of(params);
    let places: Vec<Option<Place>> = (0..w * h)
        .map(|i| {
            positions.get(i).map(|(p, q)| {
                let (x2, y2) = ((p >> frac) as i64, (q >> frac) as i64);
                Place {
                    below: line.is_some_and(|(c, s, rho)| x2 * c + y2 * s - rho < 0),
                    valid: x2 * x2 + y2 * y2 <= 4 * rv * rv,
                    inner: is_inner_at(params, (p, q)),
                }
            })
        })
        .collect();
    let ring = |a: Option<Place>, b: Option<Place>, pick: fn(Place) -> bool| {
        a.is_some_and(pick) != b.is_some_and(pick)
    };
    let mut marks = Vec::with_capacity(w * h);
    for row in 0..h {
        for col in 0..w {
            let here = places[row * w + col];
            let neighbours = [
                (col > 0).then(|| places[row * w + col - 1]),
                (row > 0).then(|| places[(row - 1) * w + col]),
            ];
            let mut mark = [false; 3];
            for there in neighbours.into_iter().flatten() {
                mark[0] |= line.is_some()
                    && matches!((here, there), (Some(a), Some(b)) if a.below != b.below);
                mark[1] |= ring(here, there, |p| p.valid);
                mark[2] |= ring(here, there, |p| p.inner);
            }
            marks.push(mark);
        }
    }
    marks
}

/// The DVI output's picture (`video.dvi`, from the chip's frame buffer): the
/// overlay of `video_pixels` drawn at 8 bits per colour on the binarized
/// frame at half resolution (each 2x2 block its top-left pixel's class),
/// object pixels red and the others white, the line and the circles as
/// there without a lens, at full resolution.
pub fn dvi_pixels(
    params: &Params,
    frame: &Frame,
    y_threshold: u32,
    detection: &Extraction,
) -> Vec<[u8; 3]> {
    let mut full_colour = params.clone();
    full_colour.video.color_bits = 8;
    // Its painter draws a pixel every clock, which the lens unit cannot
    // place (one every other clock): the DVI picture keeps the pinhole
    // view's geometry, drawn on the frame as it is.
    full_colour.lens = Default::default();
    let mut y = Vec::with_capacity(frame.y.len());
    for row in 0..frame.height {
        for col in 0..frame.width {
            let block = frame.at(col & !1, row & !1);
            y.push(if is_object(y_threshold, block) {
                0
            } else {
                1023
            });
        }
    }
    let binarized = Frame { y, ..frame.clone() };
    video_pixels(&full_colour, &binarized, 1, detection)
}

/// The Fig. 3B picture of a frame: the hardware's video output, as a PNG.
pub fn output_image(params: &Params, frame: &Frame, result: &FrameResult) -> RgbImage {
    let pixels = video_pixels(params, frame, result.y_threshold, &result.reported());
    RgbImage::from_fn(frame.width as u32, frame.height as u32, |col, row| {
        Rgb(pixels[row as usize * frame.width + col as usize])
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
