//! The parallel Hough transform's vote accumulation: one inner and one outer
//! Hough space per angle, counters of `vote_bits` that saturate (never wrap).

use super::binarize::PixelClass;
use super::fiht2::Fiht2;
use super::lens::Positions;
use perch_hdl::Params;

/// K rows (angles) of `bins` cells (ρ = −rho_max..=rho_max), `cells[n * bins + b]`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HoughSpace<T> {
    pub angles: usize,
    pub bins: usize,
    pub cells: Vec<T>,
}

impl<T: Copy + Default> HoughSpace<T> {
    pub fn zeros(params: &Params) -> Self {
        let (angles, bins) = (params.angles(), params.rho_bins());
        HoughSpace {
            angles,
            bins,
            cells: vec![T::default(); angles * bins],
        }
    }
    pub fn get(&self, n: usize, b: usize) -> T {
        self.cells[n * self.bins + b]
    }
    pub fn row(&self, n: usize) -> &[T] {
        &self.cells[n * self.bins..(n + 1) * self.bins]
    }
}

/// The inner- and outer-area Hough spaces of one frame.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HoughSpaces {
    pub inner: HoughSpace<u16>,
    pub outer: HoughSpace<u16>,
}

/// Vote every object pixel into its area's space at every angle, from its
/// position in the pinhole view (`lens`).
pub fn vote(params: &Params, classes: &[PixelClass]) -> HoughSpaces {
    let mut inner = HoughSpace::<u16>::zeros(params);
    let mut outer = HoughSpace::<u16>::zeros(params);
    let f = Fiht2::new(params);
    let bins = inner.bins;
    let rho_max = params.rho_max();
    let sat = params.vote_max() as u16;
    let positions = Positions::of(params);
    let bump = |row: &mut [u16], p: i32| {
        // A bin outside −rho_max..=rho_max has no cell (negative wraps high).
        if let Some(cell) = row.get_mut((f.rho_bin(p) + rho_max) as usize) {
            if *cell < sat {
                *cell += 1;
            }
        }
    };
    for (i, class) in classes.iter().enumerate() {
        let cells = match class {
            PixelClass::Background => continue,
            PixelClass::Inner => &mut inner.cells,
            PixelClass::Outer => &mut outer.cells,
        };
        // Every object pixel has a position (`classify` makes the others background).
        let Some((mut p, mut q)) = positions.get(i) else {
            continue;
        };
        // Unit n votes p into row n and q into row K/2 + n.
        let (rows_p, rows_q) = cells.split_at_mut(f.half * bins);
        for (row_p, row_q) in rows_p
            .chunks_exact_mut(bins)
            .zip(rows_q.chunks_exact_mut(bins))
        {
            bump(row_p, p);
            bump(row_q, q);
            (p, q) = f.step(p, q);
        }
    }
    HoughSpaces { inner, outer }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::binarize::classify;
    use crate::scene::{synthesize, SceneKind};

    #[test]
    fn counters_saturate_at_their_width_and_never_wrap() {
        let mut narrow = Params::default();
        narrow.hough.vote_bits = 4;
        narrow.extract.hough_floor = 16;
        narrow.validate().unwrap();
        let wide = Params::default();
        let scene = synthesize(&wide, SceneKind::Clean, 2);
        let classes = classify(&wide, &scene.frame, wide.binarize.y_threshold);
        let (a, b) = (vote(&narrow, &classes), vote(&wide, &classes));
        let mut clipped = 0;
        for (x, y) in a
            .inner
            .cells
            .iter()
            .chain(&a.outer.cells)
            .zip(b.inner.cells.iter().chain(&b.outer.cells))
        {
            assert_eq!(*x, (*y).min(15));
            clipped += (*y > 15) as usize;
        }
        assert!(
            clipped > 1000,
            "the scene must overflow 4-bit counters: {clipped}"
        );
    }
}
