//! A chessboard's inner corners in one frame: saddle points of the smoothed
//! image (the Hessian's determinant is most negative where four squares
//! meet), the strongest `cols x rows` of them ordered into the board's grid
//! by walking from the corners of their convex hull, then each refined to a
//! fraction of a pixel where the image's gradients around it point at it
//! (OpenCV's `cornerSubPix` criterion).

use anyhow::{bail, Result};

/// A grey image, row-major.
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub px: Vec<f64>,
}

impl Image {
    fn at(&self, x: usize, y: usize) -> f64 {
        self.px[y * self.width + x]
    }
}

/// The frame blurred by a Gaussian of `sigma` pixels (separable, edges clamped).
fn blur(img: &Image, sigma: f64) -> Image {
    let r = (3.0 * sigma).ceil() as i64;
    let kernel: Vec<f64> = (-r..=r)
        .map(|i| (-(i * i) as f64 / (2.0 * sigma * sigma)).exp())
        .collect();
    let norm: f64 = kernel.iter().sum();
    let (w, h) = (img.width as i64, img.height as i64);
    let pass = |src: &[f64], horizontal: bool| -> Vec<f64> {
        let mut out = vec![0.0; src.len()];
        for y in 0..h {
            for x in 0..w {
                let mut sum = 0.0;
                for (k, weight) in kernel.iter().enumerate() {
                    let d = k as i64 - r;
                    let (sx, sy) = if horizontal {
                        ((x + d).clamp(0, w - 1), y)
                    } else {
                        (x, (y + d).clamp(0, h - 1))
                    };
                    sum += weight * src[(sy * w + sx) as usize];
                }
                out[(y * w + x) as usize] = sum / norm;
            }
        }
        out
    };
    let across = pass(&img.px, true);
    Image {
        width: img.width,
        height: img.height,
        px: pass(&across, false),
    }
}

/// Saddle strength, −det(Hessian), of the smoothed image at every pixel
/// (zero at the border).
fn saddles(smooth: &Image) -> Vec<f64> {
    let (w, h) = (smooth.width, smooth.height);
    let mut out = vec![0.0; w * h];
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let c = smooth.at(x, y);
            let ixx = smooth.at(x + 1, y) - 2.0 * c + smooth.at(x - 1, y);
            let iyy = smooth.at(x, y + 1) - 2.0 * c + smooth.at(x, y - 1);
            let ixy = (smooth.at(x + 1, y + 1) - smooth.at(x - 1, y + 1) - smooth.at(x + 1, y - 1)
                + smooth.at(x - 1, y - 1))
                / 4.0;
            out[y * w + x] = (ixy * ixy - ixx * iyy).max(0.0);
        }
    }
    out
}

/// The local maxima of `s` (within `radius` pixels), strongest first.
fn peaks(s: &[f64], width: usize, height: usize, radius: usize) -> Vec<((f64, f64), f64)> {
    let mut out = Vec::new();
    for y in radius..height - radius {
        for x in radius..width - radius {
            let v = s[y * width + x];
            if v <= 0.0 {
                continue;
            }
            let mut best = true;
            'window: for yy in y - radius..=y + radius {
                for xx in x - radius..=x + radius {
                    let o = s[yy * width + xx];
                    if o > v || (o == v && (yy, xx) < (y, x)) {
                        best = false;
                        break 'window;
                    }
                }
            }
            if best {
                out.push(((x as f64, y as f64), v));
            }
        }
    }
    out.sort_by(|a, b| b.1.total_cmp(&a.1));
    out
}

type P = (f64, f64);

fn sub(a: P, b: P) -> P {
    (a.0 - b.0, a.1 - b.1)
}
fn dist(a: P, b: P) -> f64 {
    (a.0 - b.0).hypot(a.1 - b.1)
}

/// The image on a ring about `p` (radius 3 px, 16 samples): a chessboard's
/// crossing when opposite samples agree better than quarter-turned ones
/// (half as well, a skewed view narrows two of its four sectors),
/// by at least a tenth of the grey range between them.
fn is_crossing(img: &Image, p: P) -> bool {
    const N: usize = 16;
    let (w, h) = (img.width as f64, img.height as f64);
    let sample = |x: f64, y: f64| -> Option<f64> {
        if x < 0.0 || y < 0.0 || x >= w - 1.0 || y >= h - 1.0 {
            return None;
        }
        let (x0, y0) = (x.floor(), y.floor());
        let (a, b) = (x - x0, y - y0);
        let (i, j) = (x0 as usize, y0 as usize);
        Some(
            (img.at(i, j) * (1.0 - a) + img.at(i + 1, j) * a) * (1.0 - b)
                + (img.at(i, j + 1) * (1.0 - a) + img.at(i + 1, j + 1) * a) * b,
        )
    };
    let mut ring = [0.0; N];
    for (k, v) in ring.iter_mut().enumerate() {
        let t = k as f64 * std::f64::consts::TAU / N as f64;
        match sample(p.0 + 3.0 * t.cos(), p.1 + 3.0 * t.sin()) {
            Some(s) => *v = s,
            None => return false,
        }
    }
    let (mut same, mut turned) = (0.0, 0.0);
    for k in 0..N {
        same += (ring[k] - ring[(k + N / 2) % N]).abs();
        turned += (ring[k] - ring[(k + N / 4) % N]).abs();
    }
    let range = ring.iter().copied().fold(f64::MIN, f64::max)
        - ring.iter().copied().fold(f64::MAX, f64::min);
    turned > 1.5 * same && range > 0.1 * 1023.0
}

/// The convex hull (counter-clockwise in image coordinates' sense of
/// the cross product), Andrew's monotone chain.
fn hull(points: &[P]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..points.len()).collect();
    idx.sort_by(|&a, &b| points[a].partial_cmp(&points[b]).unwrap());
    let cross = |o: P, a: P, b: P| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
    let mut lower: Vec<usize> = Vec::new();
    for &i in &idx {
        while lower.len() >= 2
            && cross(
                points[lower[lower.len() - 2]],
                points[lower[lower.len() - 1]],
                points[i],
            ) <= 0.0
        {
            lower.pop();
        }
        lower.push(i);
    }
    let mut upper: Vec<usize> = Vec::new();
    for &i in idx.iter().rev() {
        while upper.len() >= 2
            && cross(
                points[upper[upper.len() - 2]],
                points[upper[upper.len() - 1]],
                points[i],
            ) <= 0.0
        {
            upper.pop();
        }
        upper.push(i);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// The nearest unused point to `at` within `reach`.
fn snap(points: &[P], used: &[bool], at: P, reach: f64) -> Option<usize> {
    (0..points.len())
        .filter(|&i| !used[i])
        .map(|i| (i, dist(points[i], at)))
        .filter(|&(_, d)| d <= reach)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

/// From point `from`, the points along one side of the grid towards the
/// hull corner `to`: the first step is the best aligned of the unused
/// points near `from` within 35° of the direction of `to`, then each next
/// point is predicted by the last step and snapped.
fn walk(points: &[P], used: &mut [bool], from: usize, to: P) -> Vec<usize> {
    let mut line = vec![from];
    used[from] = true;
    let a = points[from];
    let dir = sub(to, a);
    let len = dir.0.hypot(dir.1);
    let cosine = |i: usize| {
        let d = sub(points[i], a);
        (d.0 * dir.0 + d.1 * dir.1) / (d.0.hypot(d.1) * len)
    };
    let cone: Vec<usize> = (0..points.len())
        .filter(|&i| !used[i] && dist(points[i], a) > 0.0 && cosine(i) > 35f64.to_radians().cos())
        .collect();
    // Of the near ones the best aligned: a skewed view can bring the
    // diagonal neighbour nearer than the one along the side.
    let nearest = cone
        .iter()
        .map(|&i| dist(points[i], a))
        .fold(f64::INFINITY, f64::min);
    let first = cone
        .into_iter()
        .filter(|&i| dist(points[i], a) <= 1.6 * nearest)
        .max_by(|&i, &j| cosine(i).total_cmp(&cosine(j)));
    let Some(first) = first else {
        return line;
    };
    used[first] = true;
    line.push(first);
    loop {
        let (p, q) = (points[line[line.len() - 2]], points[line[line.len() - 1]]);
        let step = sub(q, p);
        let guess = (q.0 + step.0, q.1 + step.1);
        match snap(points, used, guess, 0.4 * step.0.hypot(step.1)) {
            Some(i) => {
                used[i] = true;
                line.push(i);
            }
            None => return line,
        }
    }
}

/// The points as a grid: `grid[j][i]`, i along one side from a hull
/// corner, j along the other; `None` when they are not a `cols x rows`
/// (or `rows x cols`) grid.
fn order(points: &[P], cols: usize, rows: usize) -> Option<Vec<Vec<P>>> {
    let h = hull(points);
    if h.len() < 4 {
        return None;
    }
    // The hull's four sharpest vertices are the grid's corners.
    let angle = |k: usize| {
        let (a, b, c) = (
            points[h[(k + h.len() - 1) % h.len()]],
            points[h[k]],
            points[h[(k + 1) % h.len()]],
        );
        let (u, v) = (sub(a, b), sub(c, b));
        ((u.0 * v.0 + u.1 * v.1) / (u.0.hypot(u.1) * v.0.hypot(v.1))).acos()
    };
    let mut by_angle: Vec<usize> = (0..h.len()).collect();
    by_angle.sort_by(|&a, &b| angle(a).total_cmp(&angle(b)));
    let mut corners: Vec<usize> = by_angle[..4].to_vec();
    corners.sort();
    // In hull order: corner 0's neighbours are corners 1 and 3.
    let (c0, c1, c3) = (h[corners[0]], h[corners[1]], h[corners[3]]);
    let mut used = vec![false; points.len()];
    let top = walk(points, &mut used, c0, points[c1]);
    let mut used_side = vec![false; points.len()];
    let side = walk(points, &mut used_side, c0, points[c3]);
    let (n_across, n_down) = (top.len(), side.len());
    if !((n_across, n_down) == (cols, rows) || (n_across, n_down) == (rows, cols)) {
        return None;
    }
    let mut used = vec![false; points.len()];
    let mut grid: Vec<Vec<usize>> = vec![top.clone()];
    for &i in top.iter().chain(&side[1..]) {
        used[i] = true;
    }
    for j in 1..n_down {
        let mut row = vec![side[j]];
        for i in 1..n_across {
            let (up, left, diag) = (
                points[grid[j - 1][i]],
                points[row[i - 1]],
                points[grid[j - 1][i - 1]],
            );
            let guess = (up.0 + left.0 - diag.0, up.1 + left.1 - diag.1);
            let reach = 0.4 * dist(up, diag).min(dist(left, diag));
            let k = snap(points, &used, guess, reach)?;
            used[k] = true;
            row.push(k);
        }
        grid.push(row);
    }
    Some(
        grid.iter()
            .map(|row| row.iter().map(|&k| points[k]).collect())
            .collect(),
    )
}

/// The corner refined where the gradients in a window about it are
/// orthogonal to the lines from it (OpenCV's `cornerSubPix`), Gaussian
/// weighted, iterated.
fn refine(img: &Image, start: P, half: usize) -> P {
    let (w, h) = (img.width as i64, img.height as i64);
    let mut q = start;
    let sigma = half as f64 / 2.0;
    for _ in 0..30 {
        let (cx, cy) = (q.0.round() as i64, q.1.round() as i64);
        let (mut a11, mut a12, mut a22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let r = half as i64;
        for y in cy - r..=cy + r {
            for x in cx - r..=cx + r {
                if x < 1 || y < 1 || x >= w - 1 || y >= h - 1 {
                    continue;
                }
                let (ux, uy) = (x as usize, y as usize);
                let gx = (img.at(ux + 1, uy) - img.at(ux - 1, uy)) / 2.0;
                let gy = (img.at(ux, uy + 1) - img.at(ux, uy - 1)) / 2.0;
                let (dx, dy) = (x as f64 - q.0, y as f64 - q.1);
                let weight = (-(dx * dx + dy * dy) / (2.0 * sigma * sigma)).exp();
                let (gxx, gxy, gyy) = (gx * gx * weight, gx * gy * weight, gy * gy * weight);
                a11 += gxx;
                a12 += gxy;
                a22 += gyy;
                b1 += gxx * x as f64 + gxy * y as f64;
                b2 += gxy * x as f64 + gyy * y as f64;
            }
        }
        let det = a11 * a22 - a12 * a12;
        if det.abs() < 1e-12 {
            return q;
        }
        let next = ((a22 * b1 - a12 * b2) / det, (a11 * b2 - a12 * b1) / det);
        if dist(next, start) > half as f64 {
            return q;
        }
        let moved = dist(next, q);
        q = next;
        if moved < 1e-4 {
            break;
        }
    }
    q
}

/// The board's `cols x rows` inner corners in `img`, row by row along its
/// grid (`grid[j][i]`), or why they were not found.
pub fn find(img: &Image, cols: usize, rows: usize) -> Result<Vec<Vec<(f64, f64)>>> {
    let wanted = cols * rows;
    let smooth = blur(img, 1.5);
    let strength = saddles(&smooth);
    let found = peaks(&strength, img.width, img.height, 3);
    // An inner corner is where four squares meet: the image about it looks
    // the same turned half a turn and opposite turned a quarter (the
    // board's outer corners and its margin's do not), and it is a strong
    // saddle.
    let crossings: Vec<P> = found
        .iter()
        .filter(|&&(p, _)| is_crossing(&smooth, p))
        .map(|&(p, _)| p)
        .collect();
    if crossings.len() < wanted {
        bail!(
            "found {} of the board's {wanted} inner corners ({cols}x{rows}): the whole board \
             must be in view, sharp and lit",
            crossings.len()
        );
    }
    let strong = crossings;
    let points = &strong[..wanted];
    let Some(grid) = order(points, cols, rows) else {
        bail!(
            "the {wanted} strongest corners do not form the board's {cols}x{rows} grid (another \
             board size, or the board cut by the frame's edge)"
        );
    };
    // The window: a third of the grid's smallest spacing, 3 to 8 pixels.
    let spacing = grid
        .iter()
        .flat_map(|row| row.windows(2).map(|p| dist(p[0], p[1])))
        .fold(f64::INFINITY, f64::min);
    let half = ((spacing / 3.0).floor() as usize).clamp(3, 8);
    let fine = blur(img, 0.7);
    Ok(grid
        .iter()
        .map(|row| row.iter().map(|&p| refine(&fine, p, half)).collect())
        .collect())
}
