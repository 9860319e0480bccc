//! The lens fitted to the corners: Zhang's start (a homography per frame,
//! the focal length from their orthogonality, the poses from the
//! homographies), then Levenberg–Marquardt on every parameter at once (the
//! intrinsics, OpenCV's distortion coefficients and each frame's pose),
//! minimizing the squared reprojection error as `cv2.calibrateCamera` and
//! `cv2.fisheye.calibrate` do. The projection is perch's own
//! (`LensParams::distort_normalized`), the one the chip's tables come from.

use perch_hdl::{LensModel, LensParams};
use perch_sim::chessboard::{to_camera, Pose};

/// One frame's corners: the board's points (mm, z = 0) and where they were seen.
pub struct View {
    pub board: Vec<[f64; 3]>,
    pub image: Vec<(f64, f64)>,
}

/// The fitted lens and how well it reprojects the corners.
pub struct Fit {
    pub lens: LensParams,
    pub rms_px: f64,
    pub max_px: f64,
    pub poses: Vec<Pose>,
}

/// Distortion coefficients each model fits: k1, k2, p1, p2, k3 or k1..k4.
fn dist_count(model: LensModel) -> usize {
    if model == LensModel::Fisheye {
        4
    } else {
        5
    }
}

/// The parameter vector: fx, fy, cx, cy, the coefficients, then each
/// view's Rodrigues vector and translation.
fn lens_of(model: LensModel, x: &[f64]) -> LensParams {
    let n = dist_count(model);
    LensParams {
        model,
        fx: x[0],
        fy: x[1],
        cx: x[2],
        cy: x[3],
        dist: x[4..4 + n].to_vec(),
        ..LensParams::default()
    }
}

fn pose_of(x: &[f64], at: usize) -> Pose {
    Pose {
        rotation: [x[at], x[at + 1], x[at + 2]],
        translation: [x[at + 3], x[at + 4], x[at + 5]],
    }
}

fn project(lens: &LensParams, pose: &Pose, p: [f64; 3]) -> (f64, f64) {
    let c = to_camera(pose, p);
    let z = c[2].max(1e-9);
    let (xd, yd) = lens.distort_normalized(c[0] / z, c[1] / z);
    (xd * lens.fx + lens.cx, yd * lens.fy + lens.cy)
}

/// The residuals of view `v` (x then y of each corner).
fn view_residuals(
    lens: &LensParams,
    x: &[f64],
    base: usize,
    v: usize,
    view: &View,
    out: &mut Vec<f64>,
) {
    let pose = pose_of(x, base + 6 * v);
    for (p, &(u, w)) in view.board.iter().zip(&view.image) {
        let (pu, pw) = project(lens, &pose, *p);
        out.push(pu - u);
        out.push(pw - w);
    }
}

fn residuals(model: LensModel, x: &[f64], views: &[View]) -> Vec<f64> {
    let lens = lens_of(model, x);
    let base = 4 + dist_count(model);
    let mut out = Vec::new();
    for (v, view) in views.iter().enumerate() {
        view_residuals(&lens, x, base, v, view, &mut out);
    }
    out
}

/// Solves `a x = b` (a symmetric positive definite, n x n) by Cholesky.
fn solve(a: &[f64], b: &[f64], n: usize) -> Option<Vec<f64>> {
    let mut l = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= l[i * n + k] * l[j * n + k];
            }
            if i == j {
                if s <= 0.0 {
                    return None;
                }
                l[i * n + i] = s.sqrt();
            } else {
                l[i * n + j] = s / l[j * n + j];
            }
        }
    }
    let mut y = vec![0.0; n];
    for i in 0..n {
        let s: f64 = (0..i).map(|k| l[i * n + k] * y[k]).sum();
        y[i] = (b[i] - s) / l[i * n + i];
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|k| l[k * n + i] * x[k]).sum();
        x[i] = (y[i] - s) / l[i * n + i];
    }
    Some(x)
}

/// Levenberg–Marquardt from `x`: the Jacobian by forward differences, a
/// view's pose touching only its own residuals.
fn minimize(model: LensModel, mut x: Vec<f64>, views: &[View], iterations: usize) -> Vec<f64> {
    let n = x.len();
    let base = 4 + dist_count(model);
    let mut r = residuals(model, &x, views);
    let mut cost: f64 = r.iter().map(|e| e * e).sum();
    let mut lambda = 1e-3;
    let offsets: Vec<usize> = views
        .iter()
        .scan(0, |at, v| {
            let here = *at;
            *at += 2 * v.board.len();
            Some(here)
        })
        .collect();
    for _ in 0..iterations {
        // Jacobian columns: the intrinsics touch every residual.
        let m = r.len();
        let mut jac = vec![0.0; m * n];
        for i in 0..n {
            let h = 1e-6 * (1.0 + x[i].abs());
            let mut xp = x.clone();
            xp[i] += h;
            if i < base {
                let rp = residuals(model, &xp, views);
                for k in 0..m {
                    jac[k * n + i] = (rp[k] - r[k]) / h;
                }
            } else {
                let v = (i - base) / 6;
                let mut rp = Vec::new();
                view_residuals(&lens_of(model, &xp), &xp, base, v, &views[v], &mut rp);
                for (k, e) in rp.iter().enumerate() {
                    let row = offsets[v] + k;
                    jac[row * n + i] = (e - r[row]) / h;
                }
            }
        }
        let mut jtj = vec![0.0; n * n];
        let mut jtr = vec![0.0; n];
        for k in 0..m {
            let row = &jac[k * n..(k + 1) * n];
            for i in 0..n {
                if row[i] == 0.0 {
                    continue;
                }
                jtr[i] += row[i] * r[k];
                for j in 0..n {
                    jtj[i * n + j] += row[i] * row[j];
                }
            }
        }
        let mut improved = false;
        for _ in 0..10 {
            let mut a = jtj.clone();
            for i in 0..n {
                a[i * n + i] += lambda * jtj[i * n + i].max(1e-12);
            }
            let neg: Vec<f64> = jtr.iter().map(|g| -g).collect();
            if let Some(step) = solve(&a, &neg, n) {
                let trial: Vec<f64> = x.iter().zip(&step).map(|(a, b)| a + b).collect();
                let rt = residuals(model, &trial, views);
                let ct: f64 = rt.iter().map(|e| e * e).sum();
                if ct.is_finite() && ct < cost {
                    let gain = (cost - ct) / cost;
                    (x, r, cost) = (trial, rt, ct);
                    lambda = (lambda / 3.0).max(1e-12);
                    improved = true;
                    if gain < 1e-14 {
                        return x;
                    }
                    break;
                }
            }
            lambda *= 4.0;
        }
        if !improved {
            break;
        }
    }
    x
}

/// A homography (3x3, row-major) from board points (x, y) to image points,
/// by the normalized direct linear transform (the null vector found by
/// inverse iteration on AᵀA).
fn homography(board: &[[f64; 3]], image: &[(f64, f64)]) -> [f64; 9] {
    let norm = |pts: &[(f64, f64)]| {
        let n = pts.len() as f64;
        let (mx, my) = pts
            .iter()
            .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
        let d = pts.iter().map(|p| (p.0 - mx).hypot(p.1 - my)).sum::<f64>() / n;
        let s = std::f64::consts::SQRT_2 / d.max(1e-12);
        (mx, my, s)
    };
    let src: Vec<(f64, f64)> = board.iter().map(|p| (p[0], p[1])).collect();
    let (ax, ay, as_) = norm(&src);
    let (bx, by, bs) = norm(image);
    let mut ata = [0.0; 81];
    for (p, q) in src.iter().zip(image) {
        let (x, y) = ((p.0 - ax) * as_, (p.1 - ay) * as_);
        let (u, v) = ((q.0 - bx) * bs, (q.1 - by) * bs);
        let rows = [
            [-x, -y, -1.0, 0.0, 0.0, 0.0, u * x, u * y, u],
            [0.0, 0.0, 0.0, -x, -y, -1.0, v * x, v * y, v],
        ];
        for row in rows {
            for i in 0..9 {
                for j in 0..9 {
                    ata[i * 9 + j] += row[i] * row[j];
                }
            }
        }
    }
    // Inverse iteration: the eigenvector of the smallest eigenvalue.
    let mut h = vec![1.0; 9];
    let mut shifted = ata.to_vec();
    let trace: f64 = (0..9).map(|i| ata[i * 10]).sum();
    for i in 0..9 {
        shifted[i * 10] += 1e-12 * trace;
    }
    for _ in 0..50 {
        let Some(next) = solve(&shifted, &h, 9) else {
            break;
        };
        let len = next.iter().map(|v| v * v).sum::<f64>().sqrt();
        h = next.iter().map(|v| v / len).collect();
    }
    // Undo the normalizations: H = Tb⁻¹ Hn Ta.
    let ta = [as_, 0.0, -as_ * ax, 0.0, as_, -as_ * ay, 0.0, 0.0, 1.0];
    let tb_inv = [1.0 / bs, 0.0, bx, 0.0, 1.0 / bs, by, 0.0, 0.0, 1.0];
    let mul = |a: &[f64], b: &[f64]| {
        let mut c = [0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                c[i * 3 + j] = (0..3).map(|k| a[i * 3 + k] * b[k * 3 + j]).sum();
            }
        }
        c
    };
    mul(&mul(&tb_inv, &h), &ta)
}

/// A Rodrigues vector of a rotation matrix (rows).
fn rodrigues(m: [[f64; 3]; 3]) -> [f64; 3] {
    let trace = m[0][0] + m[1][1] + m[2][2];
    let theta = ((trace - 1.0) / 2.0).clamp(-1.0, 1.0).acos();
    if theta < 1e-9 {
        return [0.0; 3];
    }
    let s = 2.0 * theta.sin();
    let axis = [
        (m[2][1] - m[1][2]) / s,
        (m[0][2] - m[2][0]) / s,
        (m[1][0] - m[0][1]) / s,
    ];
    [axis[0] * theta, axis[1] * theta, axis[2] * theta]
}

/// A frame's pose from its homography in normalized coordinates.
fn pose_from(h: &[f64; 9]) -> Pose {
    let col = |j: usize| [h[j], h[3 + j], h[6 + j]];
    let len = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let (h1, h2, h3) = (col(0), col(1), col(2));
    let mut scale = 2.0 / (len(h1) + len(h2));
    if h3[2] * scale < 0.0 {
        scale = -scale;
    }
    let r1: Vec<f64> = h1.iter().map(|v| v * scale).collect();
    let r2: Vec<f64> = h2.iter().map(|v| v * scale).collect();
    let n1 = (r1[0] * r1[0] + r1[1] * r1[1] + r1[2] * r1[2]).sqrt();
    let a = [r1[0] / n1, r1[1] / n1, r1[2] / n1];
    let d = a[0] * r2[0] + a[1] * r2[1] + a[2] * r2[2];
    let b0 = [r2[0] - d * a[0], r2[1] - d * a[1], r2[2] - d * a[2]];
    let nb = len(b0);
    let b = [b0[0] / nb, b0[1] / nb, b0[2] / nb];
    let c = [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ];
    let m = [[a[0], b[0], c[0]], [a[1], b[1], c[1]], [a[2], b[2], c[2]]];
    Pose {
        rotation: rodrigues(m),
        translation: [h3[0] * scale, h3[1] * scale, h3[2] * scale],
    }
}

/// Undistorted normalized coordinates of the corners for a start focal
/// length `f` about the frame's centre (the fisheye as equidistant).
fn start_normalized(
    model: LensModel,
    f: f64,
    centre: (f64, f64),
    image: &[(f64, f64)],
) -> Vec<(f64, f64)> {
    image
        .iter()
        .map(|&(u, v)| {
            let (x, y) = ((u - centre.0) / f, (v - centre.1) / f);
            if model == LensModel::Fisheye {
                let r = x.hypot(y);
                let k = if r > 1e-12 { r.min(1.5).tan() / r } else { 1.0 };
                (x * k, y * k)
            } else {
                (x, y)
            }
        })
        .collect()
}

/// The focal length the homographies' orthogonality gives (K = diag(f, f, 1)
/// about the centre): h1ᵀωh2 = 0 and h1ᵀωh1 = h2ᵀωh2, ω = diag(1/f², 1/f², 1).
fn focal_from(homographies: &[[f64; 9]]) -> Option<f64> {
    let (mut num, mut den) = (0.0, 0.0);
    for h in homographies {
        let (a1, b1, c1) = (h[0], h[3], h[6]);
        let (a2, b2, c2) = (h[1], h[4], h[7]);
        for (a, b) in [
            (a1 * a2 + b1 * b2, c1 * c2),
            (a1 * a1 + b1 * b1 - a2 * a2 - b2 * b2, c1 * c1 - c2 * c2),
        ] {
            num -= a * b;
            den += a * a;
        }
    }
    let inv_f2 = num / den;
    (inv_f2 > 0.0).then(|| 1.0 / inv_f2.sqrt())
}

/// Fits `model` to the views of a frame `width` x `height`.
pub fn fit(model: LensModel, views: &[View], width: usize, height: usize) -> Fit {
    let centre = ((width as f64 - 1.0) / 2.0, (height as f64 - 1.0) / 2.0);
    let guess = match model {
        LensModel::Fisheye => width as f64 / std::f64::consts::PI,
        _ => {
            let hs: Vec<[f64; 9]> = views
                .iter()
                .map(|v| {
                    let centred: Vec<(f64, f64)> = v
                        .image
                        .iter()
                        .map(|&(u, w)| (u - centre.0, w - centre.1))
                        .collect();
                    homography(&v.board, &centred)
                })
                .collect();
            focal_from(&hs).unwrap_or(width as f64 / 2.0)
        }
    };
    // From a few start focal lengths about the guess, the best after a
    // short descent is descended to the end.
    let start = |f: f64| -> Vec<f64> {
        let mut x = vec![f, f, centre.0, centre.1];
        x.extend(std::iter::repeat_n(0.0, dist_count(model)));
        for v in views {
            let normalized = start_normalized(model, f, centre, &v.image);
            let pose = pose_from(&homography(&v.board, &normalized));
            x.extend(pose.rotation);
            x.extend(pose.translation);
        }
        x
    };
    let cost = |x: &[f64]| {
        residuals(model, x, views)
            .iter()
            .map(|e| e * e)
            .sum::<f64>()
    };
    let best = [0.7, 0.85, 1.0, 1.2, 1.45, 1.75]
        .iter()
        .map(|s| minimize(model, start(guess * s), views, 15))
        .min_by(|a, b| cost(a).total_cmp(&cost(b)))
        .expect("six starts");
    let x = minimize(model, best, views, 300);
    let r = residuals(model, &x, views);
    let errors: Vec<f64> = r.chunks(2).map(|e| e[0].hypot(e[1])).collect();
    let rms_px = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
    let max_px = errors.iter().copied().fold(0.0, f64::max);
    let base = 4 + dist_count(model);
    Fit {
        lens: lens_of(model, &x),
        rms_px,
        max_px,
        poses: (0..views.len())
            .map(|v| pose_of(&x, base + 6 * v))
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use perch_sim::chessboard::rotation_matrix;

    #[test]
    fn a_rotation_comes_back_from_its_matrix() {
        let r = [0.3, -0.2, 0.1];
        let back = rodrigues(rotation_matrix(r));
        for i in 0..3 {
            assert!((back[i] - r[i]).abs() < 1e-12, "{back:?}");
        }
    }
}
