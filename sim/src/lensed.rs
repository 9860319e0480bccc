//! Scenes through a lens: a painted scene is what a pinhole camera with the
//! lens's fx, fy, cx, cy sees; the lens moves each of its points to where
//! `LensParams::distort_px` puts it. The distorted frame is made backwards,
//! each of its pixels sampled (bilinearly) from the pinhole frame at its
//! undistorted position. A wide lens sees beyond the pinhole frame, so the
//! scenes are painted half a frame further out on each side
//! (`synthesize_pair_wide`: more of the same sky); beyond that canvas its
//! edge pixels stand in (the fisheye's far corners). Pixels outside the
//! pinhole frame are not voted (`model::lens`), but Otsu's histogram counts
//! them. The truth stays the pinhole view's: what perch with the matching
//! `[lens]` must report.

use crate::frame::Frame;
use crate::scene::{synthesize_pair_wide, Scene, SceneKind};
use perch_hdl::{LensModel, LensParams, Params};

/// The two wide lenses perch is measured with, on the default parameters:
/// a strong barrel lens (pinhole model, k1 = −0.28 at fx = 400: a 77° view
/// across the frame) and a 120° fisheye (equidistant, f = 320 / (π/3)).
pub fn wide_lenses() -> [(&'static str, Params); 2] {
    let with = |lens: LensParams| {
        let mut p = Params::default();
        p.lens = lens;
        p.validate().expect("a wide lens");
        p
    };
    let f = 320.0 / std::f64::consts::FRAC_PI_3;
    [
        (
            "barrel",
            with(LensParams {
                model: LensModel::Pinhole,
                fx: 400.0,
                fy: 402.0,
                cx: 322.5,
                cy: 236.0,
                dist: vec![-0.28, 0.07, 0.0012, -0.0009, -0.006],
                grid_px: 16,
            }),
        ),
        (
            "fisheye",
            with(LensParams {
                model: LensModel::Fisheye,
                fx: f,
                fy: f,
                cx: 319.0,
                cy: 241.5,
                dist: vec![0.02, -0.004, 0.0008, -0.0001],
                grid_px: 16,
            }),
        ),
    ]
}

/// `params` with one of `wide_lenses` scaled to its frame (OpenCV's pixel
/// centres: u' = (u + ½)·s − ½; the coefficients act on normalized
/// coordinates and stay), on a grid every `grid_px` pixels.
pub fn with_wide_lens(params: &Params, name: &str, grid_px: u32) -> Params {
    let (_, wide) = wide_lenses()
        .into_iter()
        .find(|(n, _)| *n == name)
        .unwrap_or_else(|| panic!("no wide lens named {name}"));
    let scale = params.frame.width as f64 / wide.frame.width as f64;
    let at = |c: f64| (c + 0.5) * scale - 0.5;
    let mut p = params.clone();
    p.lens = LensParams {
        fx: wide.lens.fx * scale,
        fy: wide.lens.fy * scale,
        cx: at(wide.lens.cx),
        cy: at(wide.lens.cy),
        grid_px,
        ..wide.lens
    };
    p.validate().expect("a wide lens scaled");
    p
}

/// A lens's view of the pinhole frame: each distorted pixel's undistorted
/// position, found once (an undistortion a pixel is the slow part).
pub struct LensView {
    width: usize,
    height: usize,
    at: Vec<(f64, f64)>,
}

impl LensView {
    pub fn of(params: &Params) -> LensView {
        let (w, h) = (params.frame.width as usize, params.frame.height as usize);
        let undistortion = params.lens.undistortion();
        let mut at = Vec::with_capacity(w * h);
        for row in 0..h {
            for col in 0..w {
                at.push(
                    undistortion
                        .px(col as f64, row as f64)
                        .expect("a validated lens undistorts every pixel of its frame"),
                );
            }
        }
        LensView {
            width: w,
            height: h,
            at,
        }
    }

    /// `pinhole` as the lens sees it: the pinhole frame, or a wider canvas
    /// centred on it (`synthesize_pair_wide`).
    pub fn see(&self, pinhole: &Frame) -> Frame {
        let (w, h) = (pinhole.width, pinhole.height);
        assert!(
            w >= self.width && h >= self.height,
            "a canvas narrower than the frame"
        );
        let (mx, my) = (
            (w - self.width) as f64 / 2.0,
            (h - self.height) as f64 / 2.0,
        );
        let sample = |u: f64, v: f64| -> u16 {
            let u = (u + mx).clamp(0.0, (w - 1) as f64);
            let v = (v + my).clamp(0.0, (h - 1) as f64);
            let (c0, r0) = (u.floor() as usize, v.floor() as usize);
            let (c1, r1) = ((c0 + 1).min(w - 1), (r0 + 1).min(h - 1));
            let (a, b) = (u - c0 as f64, v - r0 as f64);
            let at = |c: usize, r: usize| pinhole.at(c, r) as f64;
            let top = at(c0, r0) * (1.0 - a) + at(c1, r0) * a;
            let bottom = at(c0, r1) * (1.0 - a) + at(c1, r1) * a;
            (top * (1.0 - b) + bottom * b).round() as u16
        };
        let pixels = self.at.iter().map(|&(u, v)| sample(u, v)).collect();
        Frame::new(self.width, self.height, pixels)
    }
}

/// `pinhole` as the lens of `params` sees it.
pub fn through_lens(params: &Params, pinhole: &Frame) -> Frame {
    LensView::of(params).see(pinhole)
}

/// Scene `seed` of `kind`, painted for the pinhole view and seen through
/// the lens of `params`.
pub fn synthesize_through_lens(params: &Params, kind: SceneKind, seed: u64) -> Scene {
    synthesize_pair_through_lens(params, kind, seed).1
}

/// How far out the scenes are painted for a lens to see: half the frame on
/// each side.
fn margin(params: &Params) -> (usize, usize) {
    (
        params.frame.width as usize / 2,
        params.frame.height as usize / 2,
    )
}

/// `synthesize_pair` through the lens: the frame before and the scene.
pub fn synthesize_pair_through_lens(params: &Params, kind: SceneKind, seed: u64) -> (Frame, Scene) {
    pair_through(&LensView::of(params), params, kind, seed)
}

fn pair_through(view: &LensView, params: &Params, kind: SceneKind, seed: u64) -> (Frame, Scene) {
    let (before, mut scene) = synthesize_pair_wide(params, kind, seed, margin(params));
    scene.frame = view.see(&scene.frame);
    (view.see(&before), scene)
}

/// Where a lens's distortion is corrected, to measure the choice against
/// the alternatives on the same frames.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Correction {
    /// Not at all: the frames as the lens gives them (the broken twin).
    None,
    /// Each pixel's position before it votes (perch's: `model::lens`).
    Positions,
    /// The extracted line afterwards: points along it inside the inner
    /// circle undistorted and a line fitted through them.
    LineAfterwards,
    /// The whole frame remapped to the pinhole view first (a frame buffer
    /// the chip does not have: the ideal).
    Remap,
}

impl Correction {
    pub const ALL: [Correction; 4] = [
        Correction::None,
        Correction::Positions,
        Correction::LineAfterwards,
        Correction::Remap,
    ];
    pub fn name(self) -> &'static str {
        match self {
            Correction::None => "none",
            Correction::Positions => "pixel positions",
            Correction::LineAfterwards => "the line afterwards",
            Correction::Remap => "a remapped frame",
        }
    }
}

/// The pinhole view of a distorted frame: each pinhole pixel sampled where
/// the lens put it.
pub fn remap(params: &Params, distorted: &Frame) -> Frame {
    let (w, h) = (distorted.width, distorted.height);
    let mut out = Frame::filled(w, h, 0);
    for row in 0..h {
        for col in 0..w {
            let (u, v) = params.lens.distort_px(col as f64, row as f64);
            let (c, r) = (
                u.round().clamp(0.0, (w - 1) as f64) as usize,
                v.round().clamp(0.0, (h - 1) as f64) as usize,
            );
            out.y[row * w + col] = distorted.at(c, r);
        }
    }
    out
}

/// The line (θ°, ρ px) through points (x, y about the frame's centre) by
/// total least squares, in the detector's convention ρ = x cos θ + y sin θ,
/// 0 ≤ θ < 180.
fn fit_line(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), &(x, y)| (a + x / n, b + y / n));
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for &(x, y) in points {
        let (dx, dy) = (x - mx, y - my);
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    // The normal is the direction of least spread.
    let along = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    let mut theta = along + std::f64::consts::FRAC_PI_2;
    let mut rho = mx * theta.cos() + my * theta.sin();
    if theta >= std::f64::consts::PI {
        theta -= std::f64::consts::PI;
        rho = -rho;
    }
    if theta < 0.0 {
        theta += std::f64::consts::PI;
        rho = -rho;
    }
    (theta.to_degrees(), rho)
}

/// The distorted line (θ°, ρ px) as the pinhole view has it: its points
/// inside the inner circle undistorted, and a line fitted through them.
pub fn undistort_line(params: &Params, theta_deg: f64, rho_px: f64) -> (f64, f64) {
    let (cu, cv) = (
        (params.frame.width as f64 - 1.0) / 2.0,
        (params.frame.height as f64 - 1.0) / 2.0,
    );
    let (s, c) = theta_deg.to_radians().sin_cos();
    let reach = (params.inner_radius() as f64).powi(2) - rho_px * rho_px;
    let half = reach.max(0.0).sqrt();
    let undistortion = params.lens.undistortion();
    let points: Vec<(f64, f64)> = (0..=64)
        .filter_map(|i| {
            let t = -half + 2.0 * half * i as f64 / 64.0;
            let (x, y) = (rho_px * c - t * s, rho_px * s + t * c);
            let (u, v) = undistortion.px(x + cu, y + cv)?;
            Some((u - cu, v - cv))
        })
        .collect();
    fit_line(&points)
}

/// Is the chip's answer (the pair's second frame, binarized with the
/// first's threshold) on scene `seed` of `kind` through the lens of
/// `params` right, with the distortion corrected by `correction`?
pub fn judge_through_lens(
    params: &Params,
    kind: SceneKind,
    seed: u64,
    correction: Correction,
) -> bool {
    judge_in_view(&LensView::of(params), params, kind, seed, correction)
}

/// Scenes of `seeds` of each of `kinds` through the lens of `params`,
/// judged the chip's way with `correction`, per kind.
pub fn score_through_lens(
    params: &Params,
    seeds: std::ops::Range<u64>,
    kinds: &[SceneKind],
    correction: Correction,
) -> Vec<crate::accuracy::KindScore> {
    let view = LensView::of(params);
    kinds
        .iter()
        .map(|&kind| {
            let wrong_seeds: Vec<u64> = seeds
                .clone()
                .filter(|&seed| !judge_in_view(&view, params, kind, seed, correction))
                .collect();
            crate::accuracy::KindScore {
                kind,
                scenes: seeds.clone().count(),
                correct: seeds.clone().count() - wrong_seeds.len(),
                wrong_seeds,
            }
        })
        .collect()
}

fn judge_in_view(
    view: &LensView,
    params: &Params,
    kind: SceneKind,
    seed: u64,
    correction: Correction,
) -> bool {
    use crate::accuracy::{RHO_TOL_PX, THETA_TOL_DEG};
    use crate::model::{geometry, Detector, Mode};
    let (before, scene) = pair_through(view, params, kind, seed);
    let mut plain = params.clone();
    plain.lens = Default::default();
    let (detect_with, frames) = match correction {
        Correction::Positions => (params.clone(), [before, scene.frame.clone()]),
        Correction::Remap => (plain, [remap(params, &before), remap(params, &scene.frame)]),
        _ => (plain, [before, scene.frame.clone()]),
    };
    let mut detector = Detector::new(&detect_with, Mode::Split);
    detector.step(&frames[0]);
    let found = geometry(&detect_with, &detector.step(&frames[1]).frame.reported());
    let found = found.map(|g| match correction {
        Correction::LineAfterwards => undistort_line(params, g.theta_deg, g.rho_px),
        _ => (g.theta_deg, g.rho_px),
    });
    match (scene.truth, found) {
        (None, None) => true,
        (Some(bar), Some((theta, rho))) => bar.matches(theta, rho, THETA_TOL_DEG, RHO_TOL_PX),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::synthesize;

    #[test]
    fn a_scene_through_the_lens_and_remapped_back_is_the_scene_near_the_centre() {
        for (name, p) in wide_lenses() {
            let scene = synthesize(&p, SceneKind::Clean, 3);
            let distorted = through_lens(&p, &scene.frame);
            let back = remap(&p, &distorted);
            // Inside the inner circle, where the bar is judged: the two
            // resamplings blur an edge by at most a level or so on average.
            let (mut diff, mut n) = (0f64, 0f64);
            for row in 0..480 {
                for col in 0..640 {
                    let (x, y) = (col as f64 - 319.5, row as f64 - 239.5);
                    if x.hypot(y) <= p.inner_radius() as f64 {
                        diff += (back.at(col, row) as f64 - scene.frame.at(col, row) as f64).abs();
                        n += 1.0;
                    }
                }
            }
            assert!(diff / n < 8.0, "{name}: {} levels on average", diff / n);
            // The lens moved the picture: far from the centre it differs.
            assert_ne!(distorted.y, scene.frame.y, "{name}");
        }
    }

    #[test]
    fn a_line_through_the_centre_is_undistorted_onto_itself() {
        for (name, p) in wide_lenses() {
            // Radial lenses keep lines through the principal point straight;
            // the barrel's centre is 3 px off the frame's and its p1, p2
            // small, so the fit moves such a line by a fraction of a degree.
            let (theta, rho) = undistort_line(&p, 30.0, 0.0);
            assert!((theta - 30.0).abs() < 0.5, "{name}: {theta}");
            assert!(rho.abs() < 3.0, "{name}: {rho}");
        }
    }
}
