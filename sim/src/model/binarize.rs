//! Static threshold on Y (the target is darker than the sky) and the split of
//! object pixels into the inner area (inside the yellow circle) and the outer.

use super::fiht2::Fiht2;
use super::lens::Positions;
use crate::frame::Frame;
use perch_hdl::Params;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PixelClass {
    Background,
    /// Object pixel outside the inner circle.
    Outer,
    /// Object pixel inside the inner circle (x² + y² ≤ R_i²).
    Inner,
}

/// Pixel (col, row) in doubled coordinates: 2x = 2col + 1 − W, 2y = 2row + 1 − H,
/// so the half-pixel centre offsets stay integers (always odd).
pub fn doubled_xy(params: &Params, col: usize, row: usize) -> (i32, i32) {
    let w = params.frame.width as i32;
    let h = params.frame.height as i32;
    (2 * col as i32 + 1 - w, 2 * row as i32 + 1 - h)
}

/// Pixel (col, row) is inside the inner circle where it is in the frame
/// (no lens): x² + y² ≤ R_i².
pub fn is_inner(params: &Params, col: usize, row: usize) -> bool {
    let (x2, y2) = doubled_xy(params, col, row);
    is_inner_at(params, Fiht2::new(params).start(x2, y2))
}

/// Object: darker than the sky, Y10 < the frame's threshold.
pub fn is_object(y_threshold: u32, y10: u16) -> bool {
    (y10 as u32) < y_threshold
}

/// Inner at a position in the pinhole view (FIHT2 start values, `lens`):
/// x² + y² ≤ R_i² on the whole part of its doubled coordinates,
/// (2x)² + (2y)² ≤ 4 R_i².
pub fn is_inner_at(params: &Params, (p, q): (i32, i32)) -> bool {
    let frac = params.hough.frac_bits;
    let (x2, y2) = ((p >> frac) as i64, (q >> frac) as i64);
    let r = params.inner_radius() as i64;
    x2 * x2 + y2 * y2 <= 4 * r * r
}

/// Classify every pixel of the frame with the threshold `y_threshold`, at
/// its position in the pinhole view (a pixel the view does not hold is
/// background).
pub fn classify(params: &Params, frame: &Frame, y_threshold: u32) -> Vec<PixelClass> {
    let positions = Positions::of(params);
    let mut out = Vec::with_capacity(frame.y.len());
    for row in 0..frame.height {
        for col in 0..frame.width {
            let at = positions.get(row * frame.width + col);
            out.push(match at {
                Some(at) if is_object(y_threshold, frame.at(col, row)) => {
                    if is_inner_at(params, at) {
                        PixelClass::Inner
                    } else {
                        PixelClass::Outer
                    }
                }
                _ => PixelClass::Background,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inner_circle_is_symmetric_and_has_the_right_area() {
        let p = Params::default();
        let (w, h) = (p.frame.width as usize, p.frame.height as usize);
        let mut count = 0usize;
        for row in 0..h {
            for col in 0..w {
                let inner = is_inner(&p, col, row);
                assert_eq!(inner, is_inner(&p, w - 1 - col, row));
                assert_eq!(inner, is_inner(&p, col, h - 1 - row));
                count += inner as usize;
            }
        }
        let area = std::f64::consts::PI * 128.0 * 128.0;
        assert!(
            (count as f64 - area).abs() < 2.0 * std::f64::consts::PI * 128.0,
            "{count} vs {area}"
        );
        // The four pixels around the centre are inner; the frame corners are not.
        assert!(is_inner(&p, w / 2, h / 2) && is_inner(&p, w / 2 - 1, h / 2 - 1));
        assert!(!is_inner(&p, 0, 0));
    }

    #[test]
    fn threshold_is_strictly_below() {
        assert!(is_object(320, 319));
        assert!(!is_object(320, 320));
    }
}
