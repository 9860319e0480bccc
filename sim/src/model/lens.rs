//! Each pixel's position in the pinhole view (`[lens]`): where it votes, and
//! whether it is inner. Without a lens a pixel is where it is; with one its
//! undistorted position is interpolated bilinearly between the four nodes of
//! `Params::lens_grid` around it, in integers, and a pixel the pinhole view's
//! frame does not hold (a wide lens sees more than that camera) is dropped.
//!
//! Why before voting: the Hough transform does not care where in the stream
//! a vote comes from, so correcting each pixel's coordinates costs no frame
//! buffer (a remap of the frame would) and the votes of a bowed bar fall into
//! one straight band again (correcting the extracted line afterwards cannot
//! gather votes the bow has spread).

use super::binarize::doubled_xy;
use super::fiht2::Fiht2;
use perch_hdl::{LensGrid, Params};

/// The FIHT2 start values (2x << F, 2y << F) of every pixel, row by row;
/// `None` for a pixel outside the pinhole view. Without a lens they are
/// computed where asked (the default's pixel loop keeps no table).
pub enum Positions {
    Plain { params: Params, fiht2: Fiht2 },
    Lens(Vec<Option<(i32, i32)>>),
}

impl Positions {
    pub fn of(params: &Params) -> Positions {
        let Some(grid) = params.lens_grid() else {
            return Positions::Plain {
                params: params.clone(),
                fiht2: Fiht2::new(params),
            };
        };
        let (w, h) = (params.frame.width as usize, params.frame.height as usize);
        let mut at = Vec::with_capacity(w * h);
        for row in 0..h {
            for col in 0..w {
                at.push(in_view(params, interpolate(&grid, col, row)));
            }
        }
        Positions::Lens(at)
    }

    /// Pixel `i` (row-major).
    pub fn get(&self, i: usize) -> Option<(i32, i32)> {
        match self {
            Positions::Plain { params, fiht2 } => {
                let width = params.frame.width as usize;
                let (x2, y2) = doubled_xy(params, i % width, i / width);
                Some(fiht2.start(x2, y2))
            }
            Positions::Lens(at) => at[i],
        }
    }
}

/// Bilinear interpolation between the four nodes around (col, row), with
/// the weights' product S² divided out once, rounded half up:
///   (N00 (S−a)(S−b) + N10 a(S−b) + N01 (S−a) b + N11 a b + S²/2) >> 2·log2 S.
pub fn interpolate(grid: &LensGrid, col: usize, row: usize) -> (i64, i64) {
    let k = grid.step_log2;
    let s = 1i64 << k;
    let (i, a) = (col >> k, (col as i64) & (s - 1));
    let (j, b) = (row >> k, (row as i64) & (s - 1));
    let weights = [
        ((i, j), (s - a) * (s - b)),
        ((i + 1, j), a * (s - b)),
        ((i, j + 1), (s - a) * b),
        ((i + 1, j + 1), a * b),
    ];
    let (mut x, mut y) = (0i64, 0i64);
    for ((ni, nj), weight) in weights {
        let (nx, ny) = grid.node(ni, nj);
        x += nx * weight;
        y += ny * weight;
    }
    let half = 1i64 << (2 * k - 1);
    ((x + half) >> (2 * k), (y + half) >> (2 * k))
}

/// The position if the pinhole view's frame holds it: −W ≤ 2x < W and
/// −H ≤ 2y < H (in units of 2^-F), its pixels' outer edges.
fn in_view(params: &Params, (x, y): (i64, i64)) -> Option<(i32, i32)> {
    let frac = params.hough.frac_bits;
    let (w, h) = (
        (params.frame.width as i64) << frac,
        (params.frame.height as i64) << frac,
    );
    ((-w..w).contains(&x) && (-h..h).contains(&y)).then_some((x as i32, y as i32))
}

#[cfg(test)]
mod tests {
    use super::*;
    use perch_hdl::LensModel;

    fn barrel() -> Params {
        let mut p = Params::default();
        p.lens.model = LensModel::Pinhole;
        (p.lens.fx, p.lens.fy, p.lens.cx, p.lens.cy) = (420.0, 421.0, 322.0, 236.5);
        p.lens.dist = vec![-0.32, 0.11, 0.0012, -0.0007, -0.015];
        p.validate().unwrap();
        p
    }

    #[test]
    fn without_a_lens_every_pixel_is_where_it_is() {
        let p = Params::default();
        let pos = Positions::of(&p);
        let w = p.frame.width as usize;
        for (i, (col, row)) in [(0, 0), (639, 0), (320, 240), (17, 401)]
            .into_iter()
            .enumerate()
        {
            let (x2, y2) = doubled_xy(&p, col, row);
            assert_eq!(pos.get(row * w + col), Some((x2 << 8, y2 << 8)), "{i}");
        }
    }

    #[test]
    fn interpolation_lands_on_the_nodes_and_near_the_lens_between() {
        let p = barrel();
        let g = p.lens_grid().unwrap();
        let s = 1usize << g.step_log2;
        assert_eq!(interpolate(&g, 3 * s, 2 * s), g.node(3, 2));
        // Between nodes, near the lens: within a tenth of a pixel of the
        // exact undistortion out to 160 px from the centre (the inner circle
        // and beyond), within half a pixel wherever the pinhole view holds
        // the pixel (the lens bends 16 px cells least at the centre).
        let scale = (1u64 << (p.hough.frac_bits + 1)) as f64;
        let (mut near, mut far) = (0f64, 0f64);
        let undistortion = p.lens.undistortion();
        for row in (0..480).step_by(3) {
            for col in (0..640).step_by(5) {
                let (u, v) = undistortion.px(col as f64, row as f64).unwrap();
                let (x, y) = interpolate(&g, col, row);
                let (iu, iv) = (x as f64 / scale + 319.5, y as f64 / scale + 239.5);
                let err = (iu - u).hypot(iv - v);
                if (u - 319.5).hypot(v - 239.5) <= 160.0 {
                    near = near.max(err);
                }
                if (-0.5..639.5).contains(&u) && (-0.5..479.5).contains(&v) {
                    far = far.max(err);
                }
            }
        }
        assert!(near < 0.1 && near > 0.0, "{near} px near the centre");
        assert!(far < 0.5, "{far} px over the view");
    }

    #[test]
    fn a_barrel_lens_drops_the_corners_the_pinhole_view_does_not_hold() {
        let p = barrel();
        let pos = Positions::of(&p);
        let w = p.frame.width as usize;
        assert_eq!(pos.get(0), None);
        assert!(pos.get(240 * w + 320).is_some());
    }
}
