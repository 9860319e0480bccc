//! The whole-shape check (the paper's §5: whole-shape templates instead of
//! tip-only ones). Algorithm 1 finds a run of set cells with a tip; that is
//! all a blob, a cloud's edge or a pair of close cables need to pass. Here the
//! found bar's band is looked at whole, in the inner Hough space at the found
//! angle: each ρ bin of the band holds the object pixels on that line inside
//! the inner circle, to be set against the chord the circle allows there
//! (`Params::inner_chord`). A bar fills its band across the whole circle.
//!
//! Each bin of the band is empty (under a quarter of its chord), full (at
//! least three quarters) or partial. The band is bar-like when it is
//!   filled: its pixels are at least 3/4 of its area, and at most a quarter
//!            of its bins are partial (a specular stripe empties a few bins
//!            and keeps the rest full; a cloud's curved edge is a ramp of
//!            partial bins), or
//!   evenly half filled: no bin empty or full, its pixels at least 2/5 of
//!            its area (a bar whose far end is washed out or broken leaves
//!            every bin partly filled; a cable pair leaves the gap empty).

use super::extract::Extraction;
use super::hough::HoughSpace;
use perch_hdl::{Params, IDX_FRAC};

/// What the check measured on the found band.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Shape {
    /// Object pixels in the band (its inner votes) and its area (chords).
    pub pixels: u32,
    pub area: u32,
    /// Bins of the band: all, empty, partial, full.
    pub bins: u32,
    pub empty: u32,
    pub partial: u32,
    pub full: u32,
    pub bar_like: bool,
}

impl Shape {
    /// The band's object pixels over its area (0 for no band).
    pub fn fill(&self) -> f64 {
        self.pixels as f64 / self.area.max(1) as f64
    }
}

/// The found bar's band: the inner-space row nearest its averaged angle and
/// the bins lo..=hi of its length about its averaged centre. Index K is row
/// 0 with ρ negated.
pub fn band(params: &Params, e: &Extraction) -> (usize, i32, i32) {
    let half = 1i32 << (IDX_FRAC - 1);
    let mut row = ((e.index_q + half as u32) >> IDX_FRAC) as usize;
    let mut rho_q = e.rho_q;
    if row == params.angles() {
        row = 0;
        rho_q = -rho_q;
    }
    // The lowest bin: centre − (length − 1)/2, rounded half up.
    let lo_q = rho_q - (e.length as i32 - 1) * half;
    let lo = ((lo_q + half) >> IDX_FRAC) + params.rho_max();
    let hi = lo + e.length as i32 - 1;
    (row, lo.max(0), hi.min(params.rho_bins() as i32 - 1))
}

impl Shape {
    /// One bin of the band: its object pixels v beside its chord c.
    pub fn tally(&mut self, v: u32, c: u32) {
        self.pixels += v;
        self.area += c;
        self.bins += 1;
        if 4 * v < c {
            self.empty += 1;
        } else if 4 * v >= 3 * c {
            self.full += 1;
        } else {
            self.partial += 1;
        }
    }

    /// The verdict on the bins tallied: filled, or evenly half filled.
    pub fn judge(&mut self) {
        let filled = 4 * self.pixels >= 3 * self.area && 4 * self.partial <= self.bins;
        let even = self.empty == 0 && self.full == 0 && 5 * self.pixels >= 2 * self.area;
        self.bar_like = self.bins > 0 && (filled || even);
    }
}

/// Measure the band of extraction `e` in the inner space.
pub fn check(params: &Params, inner: &HoughSpace<u16>, e: &Extraction) -> Shape {
    let (row, lo, hi) = band(params, e);
    let mut s = Shape::default();
    for b in lo..=hi {
        let v = inner.get(row, b as usize) as u32;
        s.tally(v, params.inner_chord((b - params.rho_max()).unsigned_abs()));
    }
    s.judge();
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> Params {
        crate::configs::reduced(160, 120, 24, 5)
    }

    /// An inner space whose row `n` holds `fill(b)` of each bin's chord.
    fn space(p: &Params, n: usize, fill: impl Fn(i32) -> f64) -> HoughSpace<u16> {
        let mut s = HoughSpace::<u16>::zeros(p);
        for b in 0..s.bins {
            let r = b as i32 - p.rho_max();
            let c = p.inner_chord(r.unsigned_abs()) as f64;
            s.cells[n * s.bins + b] = (fill(r) * c).round() as u16;
        }
        s
    }

    fn found(index: u32, rho: i32, length: u32) -> Extraction {
        Extraction {
            found: true,
            index_q: index << IDX_FRAC,
            rho_q: rho << IDX_FRAC,
            length,
            rows: 1,
        }
    }

    #[test]
    fn the_band_is_the_length_about_the_centre() {
        let p = params();
        let c = p.rho_max();
        assert_eq!(band(&p, &found(7, 3, 7)), (7, c, c + 6));
        assert_eq!(band(&p, &found(7, 3, 8)), (7, c, c + 7));
        // Index K is row 0 with ρ negated.
        let k = p.angles() as u32;
        assert_eq!(band(&p, &found(k, 3, 7)), (0, c - 6, c));
    }

    #[test]
    fn a_filled_band_and_a_half_filled_one_are_bar_like() {
        let p = params();
        let e = found(5, 0, 9);
        assert!(check(&p, &space(&p, 5, |r| (r.abs() <= 4) as u8 as f64), &e).bar_like);
        // A broken far end: every bin half full.
        let half = check(&p, &space(&p, 5, |_| 0.5), &e);
        assert!(half.bar_like && half.partial == 9, "{half:?}");
        // A stripe: two empty bins in nine, the rest full.
        let stripe = space(&p, 5, |r| (r != 0 && r != 1) as u8 as f64);
        assert!(check(&p, &stripe, &e).bar_like);
    }

    #[test]
    fn a_hollow_band_a_ramp_and_a_thin_fill_are_not() {
        let p = params();
        let e = found(5, 0, 9);
        // Two cables: the outer two bins of each side, the middle empty.
        let cables = check(&p, &space(&p, 5, |r| (r.abs() >= 3) as u8 as f64), &e);
        assert!(!cables.bar_like && cables.empty == 5, "{cables:?}");
        // A curved edge: full on one side, falling across the band.
        let ramp = check(&p, &space(&p, 5, |r| 1.0 - (r + 4) as f64 / 16.0), &e);
        assert!(!ramp.bar_like, "{ramp:?}");
        // Evenly filled, but under 2/5.
        assert!(!check(&p, &space(&p, 5, |_| 0.3), &e).bar_like);
        // The wrong row holds nothing.
        assert!(!check(&p, &space(&p, 6, |_| 1.0), &e).bar_like);
    }
}
