//! The camera's lens (`[lens]`), in OpenCV's two camera models, so that a
//! calibration from `cv2.calibrateCamera` or `cv2.fisheye.calibrate` is used
//! as written: fx, fy, cx, cy in pixels of the full frame (the first pixel's
//! centre is 0,0) and the distortion coefficients in OpenCV's order.
//!
//! With a lens configured, perch detects in the view of a pinhole camera with
//! the same fx, fy, cx, cy: every pixel's position is undistorted before it
//! votes (`Params::lens_grid` holds the undistorted positions the model and
//! the chip interpolate). Here are the lens's maps themselves, in `f64`.

use serde::{Deserialize, Serialize};

/// OpenCV's camera models.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LensModel {
    /// No distortion: pixels are used where they are (the paper's camera).
    None,
    /// `cv2.calibrateCamera`'s model: radial k1, k2, k3 and tangential p1, p2.
    Pinhole,
    /// `cv2.fisheye`'s equidistant model: θ_d = θ (1 + k1 θ² + … + k4 θ⁸).
    Fisheye,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LensParams {
    /// `none` (the default), `pinhole` or `fisheye`.
    pub model: LensModel,
    /// The focal length across, pixels (OpenCV's camera matrix, K[0][0]).
    pub fx: f64,
    /// The focal length down, pixels (K[1][1]).
    pub fy: f64,
    /// The principal point's column, pixels: the first pixel's centre is 0 (K[0][2]).
    pub cx: f64,
    /// The principal point's row, pixels (K[1][2]).
    pub cy: f64,
    /// k1, k2, p1, p2[, k3] (pinhole) or k1, k2, k3, k4 (fisheye).
    pub dist: Vec<f64>,
    /// The undistorted positions are tabled every this many pixels across
    /// and down (a power of two) and interpolated between: a finer grid
    /// follows a strong lens closer and takes more block RAM.
    pub grid_px: u32,
}

impl Default for LensParams {
    fn default() -> Self {
        LensParams {
            model: LensModel::None,
            fx: 0.0,
            fy: 0.0,
            cx: 0.0,
            cy: 0.0,
            dist: Vec::new(),
            grid_px: 16,
        }
    }
}

/// The step of the fold search along a ray, in its parameter (normalized
/// radius for the pinhole model, radians for the fisheye).
const FOLD_STEP: f64 = 1e-4;

impl LensParams {
    pub fn is_none(&self) -> bool {
        self.model == LensModel::None
    }

    /// Coefficient `i` of `dist` (0 when the list is shorter: a pinhole
    /// calibration without k3).
    fn k(&self, i: usize) -> f64 {
        self.dist.get(i).copied().unwrap_or(0.0)
    }

    /// The radial coefficients: k1, k2, k3 (pinhole) or k1..k4 (fisheye).
    fn radial_terms(&self) -> [f64; 4] {
        match self.model {
            LensModel::Fisheye => [self.k(0), self.k(1), self.k(2), self.k(3)],
            _ => [self.k(0), self.k(1), self.k(4), 0.0],
        }
    }

    /// Along a ray from the axis, the distorted normalized radius at ray
    /// parameter `t` and its derivative: t is the undistorted normalized
    /// radius (pinhole) or the angle off the axis (fisheye).
    pub fn radial_profile(&self, t: f64) -> (f64, f64) {
        let [a, b, c, d] = self.radial_terms();
        let t2 = t * t;
        let poly = 1.0 + t2 * (a + t2 * (b + t2 * (c + t2 * d)));
        let slope = 1.0 + t2 * (3.0 * a + t2 * (5.0 * b + t2 * (7.0 * c + t2 * 9.0 * d)));
        (t * poly, slope)
    }

    /// The ray parameter of an undistorted normalized radius.
    fn ray_of_radius(&self, r: f64) -> f64 {
        match self.model {
            LensModel::Fisheye => r.atan(),
            _ => r,
        }
    }

    /// Forward: undistorted normalized (x, y) to distorted normalized.
    pub fn distort_normalized(&self, x: f64, y: f64) -> (f64, f64) {
        let r = x.hypot(y);
        if r == 0.0 {
            return (x, y);
        }
        let (rd, _) = self.radial_profile(self.ray_of_radius(r));
        let (mut xd, mut yd) = (x * rd / r, y * rd / r);
        if self.model == LensModel::Pinhole {
            let (p1, p2) = (self.k(2), self.k(3));
            let r2 = r * r;
            xd += 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
            yd += p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
        }
        (xd, yd)
    }

    /// Forward, in pixels: where the lens puts what a pinhole camera with the
    /// same fx, fy, cx, cy sees at (u, v).
    pub fn distort_px(&self, u: f64, v: f64) -> (f64, f64) {
        if self.is_none() {
            return (u, v);
        }
        let (x, y) = ((u - self.cx) / self.fx, (v - self.cy) / self.fy);
        let (xd, yd) = self.distort_normalized(x, y);
        (xd * self.fx + self.cx, yd * self.fy + self.cy)
    }

    /// The ray parameter whose distorted radius is `rd`, searched in
    /// `0..=limit` where the profile rises (bisection, then Newton's steps).
    fn ray_of_distorted(&self, rd: f64, limit: f64) -> Option<f64> {
        if rd > self.radial_profile(limit).0 {
            return None;
        }
        let (mut lo, mut hi) = (0.0, limit);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if self.radial_profile(mid).0 < rd {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(0.5 * (lo + hi))
    }

    /// Inverse: distorted pixel (u, v) to the pinhole view's pixel; `None`
    /// where the lens cannot be undistorted (beyond its fold, or 90° or more
    /// off the axis for a fisheye). For many pixels, `undistortion` finds
    /// the fold once.
    pub fn undistort_px(&self, u: f64, v: f64) -> Option<(f64, f64)> {
        self.undistortion().px(u, v)
    }

    /// The inverse map, with the lens's fold found once.
    pub fn undistortion(&self) -> Undistortion<'_> {
        Undistortion {
            lens: self,
            fold: if self.is_none() { 0.0 } else { self.fold_ray() },
        }
    }

    /// The ray parameter where the radial profile stops rising (its fold),
    /// or the fisheye's 90°: beyond it no point can be undistorted.
    pub fn fold_ray(&self) -> f64 {
        let end = match self.model {
            LensModel::Fisheye => std::f64::consts::FRAC_PI_2 - 1e-9,
            _ => 100.0,
        };
        let mut t = 0.0;
        while t < end {
            if self.radial_profile(t).1 <= 0.0 {
                return t;
            }
            t += FOLD_STEP * (1.0 + t);
        }
        end
    }

    /// The largest distorted normalized radius in a `width` x `height`
    /// frame: at one of its corners (pixel edges).
    pub fn frame_radius(&self, width: u32, height: u32) -> f64 {
        let (w, h) = (width as f64 - 0.5, height as f64 - 0.5);
        [(-0.5, -0.5), (w, -0.5), (-0.5, h), (w, h)]
            .iter()
            .map(|&(u, v)| ((u - self.cx) / self.fx).hypot((v - self.cy) / self.fy))
            .fold(0.0, f64::max)
    }
}

/// The lens's inverse map (`LensParams::undistortion`).
pub struct Undistortion<'a> {
    lens: &'a LensParams,
    /// `LensParams::fold_ray`: no ray beyond it is searched.
    fold: f64,
}

impl Undistortion<'_> {
    /// Distorted pixel (u, v) to the pinhole view's pixel (`undistort_px`).
    pub fn px(&self, u: f64, v: f64) -> Option<(f64, f64)> {
        let l = self.lens;
        if l.is_none() {
            return Some((u, v));
        }
        let (xd, yd) = ((u - l.cx) / l.fx, (v - l.cy) / l.fy);
        let (x, y) = self.normalized(xd, yd)?;
        Some((x * l.fx + l.cx, y * l.fy + l.cy))
    }

    /// Inverse, in normalized coordinates: the radial part solved along the
    /// ray, then (pinhole) Newton's method on the whole map with tangential
    /// terms, from there.
    pub fn normalized(&self, xd: f64, yd: f64) -> Option<(f64, f64)> {
        let rd = xd.hypot(yd);
        if rd == 0.0 {
            return Some((xd, yd));
        }
        let lens = self.lens;
        let t = lens.ray_of_distorted(rd, self.fold)?;
        let r = match lens.model {
            LensModel::Fisheye => t.tan(),
            _ => t,
        };
        let (mut x, mut y) = (xd * r / rd, yd * r / rd);
        if lens.model == LensModel::Pinhole {
            for _ in 0..20 {
                let (fx, fy) = lens.distort_normalized(x, y);
                let (ex, ey) = (fx - xd, fy - yd);
                if ex.hypot(ey) < 1e-15 {
                    break;
                }
                // The Jacobian by central differences (the map is smooth).
                let h = 1e-7;
                let (ax, ay) = lens.distort_normalized(x + h, y);
                let (bx, by) = lens.distort_normalized(x - h, y);
                let (cx, cy) = lens.distort_normalized(x, y + h);
                let (dx, dy) = lens.distort_normalized(x, y - h);
                let (j11, j21) = ((ax - bx) / (2.0 * h), (ay - by) / (2.0 * h));
                let (j12, j22) = ((cx - dx) / (2.0 * h), (cy - dy) / (2.0 * h));
                let det = j11 * j22 - j12 * j21;
                if det <= 0.0 {
                    return None;
                }
                x -= (j22 * ex - j12 * ey) / det;
                y -= (j11 * ey - j21 * ex) / det;
            }
        }
        Some((x, y))
    }
}

/// The undistorted positions of a grid of pixels every `2^step_log2` pixels
/// across and down the frame (one node beyond its last column and row), as
/// the FIHT2 start values: doubled coordinates about the frame's centre with
/// `hough.frac_bits` fraction bits, rounded. Between nodes the model and the
/// chip interpolate bilinearly in integers; a position outside the pinhole
/// view's frame does not vote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LensGrid {
    pub step_log2: u32,
    /// Nodes across (the frame's columns / step, plus two).
    pub cols: usize,
    /// Nodes down.
    pub rows: usize,
    /// `nodes[row * cols + col]`: (2x << F, 2y << F) of the pinhole view.
    pub nodes: Vec<(i64, i64)>,
}

impl LensGrid {
    pub fn node(&self, col: usize, row: usize) -> (i64, i64) {
        self.nodes[row * self.cols + col]
    }
}

impl super::Params {
    /// The grid's node counts across and down for this frame.
    pub fn lens_grid_size(&self) -> (usize, usize) {
        let step_log2 = self.lens.grid_px.trailing_zeros();
        let nodes = |n: u32| (((n - 1) >> step_log2) + 2) as usize;
        (nodes(self.frame.width), nodes(self.frame.height))
    }

    /// The largest distorted normalized radius the grid's nodes reach (its
    /// last node lies beyond the frame's last pixel).
    pub fn lens_grid_radius(&self) -> f64 {
        let (cols, rows) = self.lens_grid_size();
        let s = self.lens.grid_px;
        self.lens
            .frame_radius((cols as u32 - 1) * s + 1, (rows as u32 - 1) * s + 1)
    }

    /// The pinhole view's position of every grid node, row by row, or the
    /// first node that cannot be undistorted (its distorted position): a
    /// tangential term strong enough to fold the map, a solver that did not
    /// land back on the node.
    pub fn lens_node_positions(&self) -> Result<Vec<(f64, f64)>, (f64, f64)> {
        let (cols, rows) = self.lens_grid_size();
        let step = self.lens.grid_px as f64;
        let undistortion = self.lens.undistortion();
        let mut out = Vec::with_capacity(cols * rows);
        for j in 0..rows {
            for i in 0..cols {
                let (u, v) = (i as f64 * step, j as f64 * step);
                let back = undistortion.px(u, v).filter(|&(x, y)| {
                    let (du, dv) = self.lens.distort_px(x, y);
                    (du - u).hypot(dv - v) < 1e-6
                });
                out.push(back.ok_or((u, v))?);
            }
        }
        Ok(out)
    }

    /// The lens's grid, `None` without a lens.
    pub fn lens_grid(&self) -> Option<LensGrid> {
        if self.lens.is_none() {
            return None;
        }
        let (cols, rows) = self.lens_grid_size();
        let scale = (1u64 << (self.hough.frac_bits + 1)) as f64;
        let (cu, cv) = (
            (self.frame.width as f64 - 1.0) / 2.0,
            (self.frame.height as f64 - 1.0) / 2.0,
        );
        let nodes = self
            .lens_node_positions()
            .expect("validation undistorts every node")
            .into_iter()
            .map(|(u, v)| {
                (
                    ((u - cu) * scale).round() as i64,
                    ((v - cv) * scale).round() as i64,
                )
            })
            .collect();
        Some(LensGrid {
            step_log2: self.lens.grid_px.trailing_zeros(),
            cols,
            rows,
            nodes,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::Params;
    use super::*;

    fn lens(model: LensModel, dist: &[f64]) -> Params {
        let mut p = Params::default();
        p.lens = LensParams {
            model,
            fx: 300.0,
            fy: 300.0,
            cx: 319.5,
            cy: 239.5,
            dist: dist.to_vec(),
            grid_px: 16,
        };
        p
    }

    #[test]
    fn undistortion_inverts_the_lens_over_the_frame() {
        for p in [
            lens(LensModel::Pinhole, &[-0.25, 0.06, 0.001, -0.002, 0.0]),
            lens(LensModel::Fisheye, &[0.05, -0.01, 0.002, -0.0005]),
        ] {
            p.validate().unwrap();
            for (u, v) in [(0.0, 0.0), (639.0, 479.0), (320.0, 10.0), (319.5, 239.5)] {
                let (x, y) = p.lens.undistort_px(u, v).unwrap();
                let (du, dv) = p.lens.distort_px(x, y);
                assert!((du - u).hypot(dv - v) < 1e-9, "{:?} {u},{v}", p.lens.model);
            }
        }
        // An equidistant fisheye (all k zero) puts 60° off the axis at f·π/3.
        let p = lens(LensModel::Fisheye, &[0.0; 4]);
        let (x, _) = p
            .lens
            .undistort_px(319.5 + 300.0 * std::f64::consts::FRAC_PI_3, 239.5)
            .unwrap();
        assert!((x - 319.5 - 300.0 * 3f64.sqrt()).abs() < 1e-9, "{x}");
    }

    #[test]
    fn a_lens_that_folds_inside_the_frame_is_refused_naming_the_radius() {
        // r (1 − 0.6 r²) turns at r = 1/√1.8 = 0.745: 149 px from the axis.
        let e = lens(LensModel::Pinhole, &[-0.6, 0.0, 0.0, 0.0, 0.0])
            .validate()
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("config key `lens.dist`: the undistortion folds at 149 px"),
            "{e}"
        );
        assert!(
            e.contains("(the frame's farthest corner is 400 px out)"),
            "{e}"
        );
        let e = lens(LensModel::Fisheye, &[0.0; 4]);
        let mut wide = e.clone();
        wide.lens.fx = 200.0;
        wide.lens.fy = 200.0;
        let m = wide.validate().unwrap_err().to_string();
        assert!(m.contains("reaches 90° off the axis at 314 px"), "{m}");
        e.validate().unwrap();
    }

    #[test]
    fn coefficient_lists_are_refused_by_model_and_count() {
        let m = lens(LensModel::Fisheye, &[0.1, 0.0, 0.0])
            .validate()
            .unwrap_err()
            .to_string();
        assert!(
            m.contains("the fisheye model takes k1, k2, k3, k4, got 3"),
            "{m}"
        );
        let mut rational = vec![-0.3, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        lens(LensModel::Pinhole, &rational).validate().unwrap();
        rational[5] = 0.2;
        let m = lens(LensModel::Pinhole, &rational)
            .validate()
            .unwrap_err()
            .to_string();
        assert!(m.contains("coefficient 6 is 0.2"), "{m}");
        let mut p = lens(LensModel::Pinhole, &[0.0; 5]);
        p.lens.grid_px = 12;
        let m = p.validate().unwrap_err().to_string();
        assert!(
            m.starts_with("config key `lens.grid_px`: must be a power of two"),
            "{m}"
        );
    }
}
