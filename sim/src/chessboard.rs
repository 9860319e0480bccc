//! Chessboards seen through a lens, for calibration: a flat board of
//! (cols + 1) x (rows + 1) squares with a white margin, posed in front of
//! the camera, each pixel of the distorted frame averaged over 4 x 4
//! samples, each sample's ray the lens's undistortion of where it falls.
//! The truth is the lens itself (and each inner corner's pixel, by the
//! lens's forward map).

use crate::frame::Frame;
use perch_hdl::Params;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A chessboard: inner corners across and down, the square's side in mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Board {
    pub cols: usize,
    pub rows: usize,
    pub square_mm: f64,
}

impl Board {
    /// Inner corner (i, j) on the board, mm: (i·s, j·s, 0).
    pub fn corner(&self, i: usize, j: usize) -> [f64; 3] {
        [i as f64 * self.square_mm, j as f64 * self.square_mm, 0.0]
    }
}

/// Where the board is: a rotation (Rodrigues vector, radians) and the
/// translation of its corner (0, 0) in the camera's frame, mm (z forward).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub rotation: [f64; 3],
    pub translation: [f64; 3],
}

/// The rotation matrix of a Rodrigues vector (rows).
pub fn rotation_matrix(r: [f64; 3]) -> [[f64; 3]; 3] {
    let theta = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
    if theta < 1e-12 {
        return [[1.0, -r[2], r[1]], [r[2], 1.0, -r[0]], [-r[1], r[0], 1.0]];
    }
    let k = [r[0] / theta, r[1] / theta, r[2] / theta];
    let (s, c) = theta.sin_cos();
    let v = 1.0 - c;
    [
        [
            c + k[0] * k[0] * v,
            k[0] * k[1] * v - k[2] * s,
            k[0] * k[2] * v + k[1] * s,
        ],
        [
            k[1] * k[0] * v + k[2] * s,
            c + k[1] * k[1] * v,
            k[1] * k[2] * v - k[0] * s,
        ],
        [
            k[2] * k[0] * v - k[1] * s,
            k[2] * k[1] * v + k[0] * s,
            c + k[2] * k[2] * v,
        ],
    ]
}

/// A board point in the camera's frame.
pub fn to_camera(pose: &Pose, p: [f64; 3]) -> [f64; 3] {
    let m = rotation_matrix(pose.rotation);
    let t = pose.translation;
    [
        m[0][0] * p[0] + m[0][1] * p[1] + m[0][2] * p[2] + t[0],
        m[1][0] * p[0] + m[1][1] * p[1] + m[1][2] * p[2] + t[1],
        m[2][0] * p[0] + m[2][1] * p[1] + m[2][2] * p[2] + t[2],
    ]
}

/// Where the lens of `params` puts a point in the camera's frame (pixels),
/// if it is in front of the camera.
pub fn project(params: &Params, p: [f64; 3]) -> Option<(f64, f64)> {
    if p[2] <= 0.0 {
        return None;
    }
    let l = &params.lens;
    let (xd, yd) = l.distort_normalized(p[0] / p[2], p[1] / p[2]);
    Some((xd * l.fx + l.cx, yd * l.fy + l.cy))
}

/// Grey levels (8-bit): the board's dark and light squares, the background.
const DARK: f64 = 30.0;
const LIGHT: f64 = 215.0;
const BACKGROUND: f64 = 120.0;

/// The rays of a frame's pixel corners through the lens of `params`:
/// normalized pinhole coordinates of each corner of the pixel grid
/// ((W + 1) x (H + 1)), once for all poses.
pub struct Rays {
    width: usize,
    height: usize,
    at: Vec<Option<(f64, f64)>>,
}

impl Rays {
    pub fn of(params: &Params) -> Rays {
        let (w, h) = (params.frame.width as usize, params.frame.height as usize);
        let l = &params.lens;
        let undistortion = l.undistortion();
        let mut at = Vec::with_capacity((w + 1) * (h + 1));
        for row in 0..=h {
            for col in 0..=w {
                let (u, v) = (col as f64 - 0.5, row as f64 - 0.5);
                at.push(undistortion.normalized((u - l.cx) / l.fx, (v - l.cy) / l.fy));
            }
        }
        Rays {
            width: w,
            height: h,
            at,
        }
    }

    fn corner(&self, col: usize, row: usize) -> Option<(f64, f64)> {
        self.at[row * (self.width + 1) + col]
    }
}

/// The board at `pose` through the lens, with a little sensor noise
/// (seeded: ±2 grey levels).
pub fn render(rays: &Rays, board: &Board, pose: &Pose, seed: u64) -> Frame {
    let m = rotation_matrix(pose.rotation);
    let t = pose.translation;
    let normal = [m[0][2], m[1][2], m[2][2]];
    let axis_x = [m[0][0], m[1][0], m[2][0]];
    let axis_y = [m[0][1], m[1][1], m[2][1]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let plane = dot(normal, t);
    let s = board.square_mm;
    let (lo_x, hi_x) = (-2.0 * s, (board.cols as f64 + 1.0) * s);
    let (lo_y, hi_y) = (-2.0 * s, (board.rows as f64 + 1.0) * s);
    let shade = |x: f64, y: f64| -> f64 {
        let d = [x, y, 1.0];
        let along = dot(normal, d);
        if along.abs() < 1e-12 {
            return BACKGROUND;
        }
        let lambda = plane / along;
        if lambda <= 0.0 {
            return BACKGROUND;
        }
        let q = [lambda * x - t[0], lambda * y - t[1], lambda - t[2]];
        let (bx, by) = (dot(axis_x, q), dot(axis_y, q));
        if !(lo_x..hi_x).contains(&bx) || !(lo_y..hi_y).contains(&by) {
            return BACKGROUND;
        }
        // The squares span −s .. cols·s (the margin a square beyond).
        if bx < -s || bx >= board.cols as f64 * s || by < -s || by >= board.rows as f64 * s {
            return LIGHT;
        }
        let (i, j) = ((bx / s).floor() as i64, (by / s).floor() as i64);
        if (i + j).rem_euclid(2) == 0 {
            DARK
        } else {
            LIGHT
        }
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (w, h) = (rays.width, rays.height);
    let mut y = Vec::with_capacity(w * h);
    const N: usize = 4;
    for row in 0..h {
        for col in 0..w {
            let corners = [
                rays.corner(col, row),
                rays.corner(col + 1, row),
                rays.corner(col, row + 1),
                rays.corner(col + 1, row + 1),
            ];
            let value = match corners {
                [Some(a), Some(b), Some(c), Some(d)] => {
                    let mut sum = 0.0;
                    for sj in 0..N {
                        for si in 0..N {
                            let (fa, fb) =
                                ((si as f64 + 0.5) / N as f64, (sj as f64 + 0.5) / N as f64);
                            let lerp = |p: f64, q: f64, r: f64, z: f64| {
                                (p * (1.0 - fa) + q * fa) * (1.0 - fb)
                                    + (r * (1.0 - fa) + z * fa) * fb
                            };
                            sum += shade(lerp(a.0, b.0, c.0, d.0), lerp(a.1, b.1, c.1, d.1));
                        }
                    }
                    sum / (N * N) as f64
                }
                _ => BACKGROUND,
            };
            let noisy = value + rng.gen_range(-2.0..=2.0);
            y.push((noisy.round().clamp(0.0, 255.0) as u16) << 2);
        }
    }
    Frame::new(w, h, y)
}

/// `count` poses of `board` wholly in view of the lens of `params` (every
/// inner corner, and the board's outer squares, at least `margin_px` inside
/// the frame), tilted up to 40° and spread over the frame, seeded.
pub fn poses_in_view(params: &Params, board: &Board, count: usize, seed: u64) -> Vec<Pose> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (w, h) = (params.frame.width as f64, params.frame.height as f64);
    let margin_px = 12.0;
    let s = board.square_mm;
    let outline = [
        [-s, -s, 0.0],
        [(board.cols as f64) * s, -s, 0.0],
        [-s, (board.rows as f64) * s, 0.0],
        [(board.cols as f64) * s, (board.rows as f64) * s, 0.0],
    ];
    let centre = [
        (board.cols as f64 - 1.0) * s / 2.0,
        (board.rows as f64 - 1.0) * s / 2.0,
        0.0,
    ];
    let undistortion = params.lens.undistortion();
    let mut out = Vec::new();
    let mut tries = 0;
    while out.len() < count {
        tries += 1;
        assert!(tries < 100_000, "no pose of the board fits the view");
        let tilt = 40f64.to_radians();
        let rotation = [
            rng.gen_range(-tilt..tilt),
            rng.gen_range(-tilt..tilt),
            rng.gen_range(-0.4..0.4),
        ];
        // The board's centre at a distance that makes it 30 to 60 % of the
        // frame across, every other pose aimed at a corner of the frame (a
        // lens is fitted only where corners were seen).
        let m = rotation_matrix(rotation);
        let z = params.lens.fx * (board.cols as f64 + 1.0) * s / (w * rng.gen_range(0.3..0.6));
        let (ux, uy) = if out.len() % 2 == 1 {
            let corner = out.len() / 2 % 4;
            let sx = if corner % 2 == 0 { -1.0 } else { 1.0 };
            let sy = if corner < 2 { -1.0 } else { 1.0 };
            (sx * rng.gen_range(0.6..1.1), sy * rng.gen_range(0.6..1.1))
        } else {
            (rng.gen_range(-0.9..0.9), rng.gen_range(-0.9..0.9))
        };
        let aim = [
            ux * w / 2.0 / params.lens.fx * z,
            uy * h / 2.0 / params.lens.fy * z,
            z,
        ];
        let rotated = [
            m[0][0] * centre[0] + m[0][1] * centre[1],
            m[1][0] * centre[0] + m[1][1] * centre[1],
            m[2][0] * centre[0] + m[2][1] * centre[1],
        ];
        let pose = Pose {
            rotation,
            translation: [
                aim[0] - rotated[0],
                aim[1] - rotated[1],
                aim[2] - rotated[2],
            ],
        };
        // In the frame, and where the lens's map is one to one (the
        // undistortion gives the point back: inside the lens's fold).
        let inside = |p: [f64; 3]| {
            let c = to_camera(&pose, p);
            project(params, c).is_some_and(|(u, v)| {
                let back = undistortion.px(u, v);
                let at = (
                    c[0] / c[2] * params.lens.fx + params.lens.cx,
                    c[1] / c[2] * params.lens.fy + params.lens.cy,
                );
                (margin_px..w - margin_px).contains(&u)
                    && (margin_px..h - margin_px).contains(&v)
                    && back.is_some_and(|(x, y)| {
                        (x - at.0).hypot(y - at.1) < 1e-3 * (1.0 + at.0.abs())
                    })
            })
        };
        // Seen at most 60° off the board's normal (a board edge-on shows no corners).
        let middle = to_camera(&pose, centre);
        let facing = (m[0][2] * middle[0] + m[1][2] * middle[1] + m[2][2] * middle[2]).abs()
            / (middle[0] * middle[0] + middle[1] * middle[1] + middle[2] * middle[2]).sqrt();
        if facing > 0.5
            && outline.iter().all(|&p| inside(p))
            && (0..board.rows).all(|j| (0..board.cols).all(|i| inside(board.corner(i, j))))
        {
            out.push(pose);
        }
    }
    out
}
