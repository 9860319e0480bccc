//! The parallel Hough transform's vote accumulation: one inner and one outer
//! Hough space per angle, counters of `vote_bits` that saturate (never wrap).

use super::binarize::{doubled_xy, PixelClass};
use super::fiht2::{fiht2, rho_bin};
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
        HoughSpace { angles, bins, cells: vec![T::default(); angles * bins] }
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

/// Vote every object pixel into its area's space at every angle.
pub fn vote(params: &Params, classes: &[PixelClass]) -> HoughSpaces {
    let mut inner = HoughSpace::<u16>::zeros(params);
    let mut outer = HoughSpace::<u16>::zeros(params);
    let k = params.angles();
    let bins = inner.bins;
    let rho_max = params.rho_max();
    let sat = params.vote_max() as u16;
    let width = params.frame.width as usize;
    let mut p = vec![0i32; k];
    for (i, class) in classes.iter().enumerate() {
        let space = match class {
            PixelClass::Background => continue,
            PixelClass::Inner => &mut inner,
            PixelClass::Outer => &mut outer,
        };
        let (x2, y2) = doubled_xy(params, i % width, i / width);
        fiht2(params, x2, y2, &mut p);
        for (n, row) in space.cells.chunks_exact_mut(bins).enumerate() {
            let b = rho_bin(params, p[n]) + rho_max;
            if let Some(cell) = row.get_mut(b as usize) {
                // b < 0 wraps to a huge usize and is skipped by get_mut.
                if *cell < sat {
                    *cell += 1;
                }
            }
        }
    }
    HoughSpaces { inner, outer }
}
