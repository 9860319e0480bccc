//! Addition and suppression (§3.3): keep inner + outer where the inner vote
//! shows the line really crosses the inner circle, zero elsewhere, and find the
//! maximum inside the valid distance range in the same pass.

use super::hough::{HoughSpace, HoughSpaces};
use perch_hdl::{Params, CHORD_WEIGHT_FRAC, COUNT_BITS};

/// The space the extraction works on, with its maximum vote within |ρ| ≤ R_v.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Combined {
    pub space: HoughSpace<u32>,
    pub max_vote: u32,
}

/// combined = inner + outer where inner > T_in, else 0; with
/// `extract.chord_normalize` weighted by chord(0)/chord(ρ) (`CHORD_WEIGHT_FRAC`
/// fraction bits, truncated) and held at the RAM word's top value, so a line
/// off the centre that is as full of object as one through it votes as much.
pub fn add_suppress(params: &Params, spaces: &HoughSpaces) -> Combined {
    let t_in = params.t_in();
    let top = (1 << COUNT_BITS) - 1;
    combine(params, spaces, |rho, inner, outer| {
        if inner <= t_in {
            return 0;
        }
        let weight = params.chord_weight(rho.unsigned_abs());
        (((inner + outer) * weight) >> CHORD_WEIGHT_FRAC).min(top)
    })
}

/// The paper's comparison without the split: every cell is inner + outer.
pub fn whole_image(params: &Params, spaces: &HoughSpaces) -> Combined {
    combine(params, spaces, |_, inner, outer| inner + outer)
}

/// `cell(ρ, inner, outer)` for every cell.
fn combine(params: &Params, spaces: &HoughSpaces, cell: impl Fn(i32, u32, u32) -> u32) -> Combined {
    let mut space = HoughSpace::<u32>::zeros(params);
    let bins = space.bins;
    let rho_max = params.rho_max();
    let r_v = params.region.valid_radius as i32;
    let mut max_vote = 0;
    for (i, out) in space.cells.iter_mut().enumerate() {
        let rho = (i % bins) as i32 - rho_max;
        *out = cell(
            rho,
            spaces.inner.cells[i] as u32,
            spaces.outer.cells[i] as u32,
        );
        if rho.abs() <= r_v {
            max_vote = max_vote.max(*out);
        }
    }
    Combined { space, max_vote }
}
