//! Nearest bar-like object extraction (Algorithm 1).
//!
//! Input: the combined Hough space and the Hough threshold. A cell is set when
//! its combined vote is at least the threshold. For each angle row n the scan
//! runs along ρ from the highest bin down: tip matching (see `tip_template`)
//! until a tip is found, then tail searching until the first blank cell (or
//! the end of the row); length = tip − tail + 1. With `extract.max_gap_bins`
//! = g the tail search steps over up to g blank bins: the run ends at the
//! first g + 1 blank bins in a row, its tail the last set bin before them
//! (a specular stripe along a bar leaves a gap in its row of votes). A run qualifies when its
//! length is within the bar diameter range and its centre (tip + tail)/2 is
//! within R_v. The local (per-row) winner is the longest run, ties going to the
//! run nearer the centre.
//!
//! Across rows (the global rules): a row whose local tip equals the global tip,
//! whose index follows the previous averaged row, and whose length is at least
//! P × the global length continues a blunt tip: its index and centre join the
//! average. (The paper prints "local length < P·global length", which makes
//! its own inner "if local length > global length" unreachable for P < 1; the
//! "at least" reading is the one that averages a blunt tip.) Otherwise a row
//! that is longer than the global (or as long and nearer the centre) starts a
//! new global object.
//!
//! The angle axis wraps: row −1 is row K−1 with ρ negated. Templates at rows 0
//! and K−1 see across the wrap, and the scan starts `WRAP_ROWS` rows early
//! (rows K−WRAP_ROWS..K−1, mirrored) so a blunt tip straddling 0°/180° is
//! averaged as one object; when those rows come round again unmirrored they
//! tie with themselves and change nothing.

use super::add_suppress::Combined;
use super::tip_template::is_tip;
use perch_hdl::{Params, IDX_FRAC, WRAP_ROWS};

/// The extraction result, in the fixed point the hardware produces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Extraction {
    pub found: bool,
    /// Averaged angle index, IDX_FRAC fraction bits, in 0..K·2^IDX_FRAC.
    pub index_q: u32,
    /// Averaged centre distance in ρ bins, IDX_FRAC fraction bits.
    pub rho_q: i32,
    /// The global length (apparent diameter) in bins.
    pub length: u32,
    /// How many rows were averaged.
    pub rows: u32,
}

/// A qualifying run of one row.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Run {
    pub tip: i32,
    pub tail: i32,
    /// tip + tail − 2·rho_max: twice the centre distance in bins.
    pub centre2: i32,
}

impl Run {
    pub fn length(&self) -> u32 {
        (self.tip - self.tail + 1) as u32
    }
}

/// The thresholded space seen through the wrap: row n of any integer index
/// (row n + K is row n with ρ negated, i.e. the bins reversed).
pub fn virtual_row(set: &[bool], angles: i64, bins: usize, n: i64) -> Vec<bool> {
    let m = n.rem_euclid(angles) as usize;
    let row = &set[m * bins..(m + 1) * bins];
    if n.div_euclid(angles) % 2 != 0 {
        row.iter().rev().copied().collect()
    } else {
        row.to_vec()
    }
}

/// Every 3x3 window (bit 3·row + column) that the tip templates accept.
pub fn tip_table() -> Vec<bool> {
    (0u32..512)
        .map(|bits| {
            is_tip(&std::array::from_fn(|r| {
                std::array::from_fn(|c| bits >> (3 * r + c) & 1 == 1)
            }))
        })
        .collect()
}

/// Round-half-up division, as the hardware divider does it.
pub fn div_round(num: i64, den: i64) -> i64 {
    (2 * num + den).div_euclid(2 * den)
}

/// The runs of row n in scan order, as (tip, tail) bins: tip matching,
/// then the tail search to the first `max_gap_bins` + 1 blank bins (or the
/// row end). `rows` are the virtual rows n−1, n, n+1.
pub fn row_runs(params: &Params, tips: &[bool], rows: [&[bool]; 3]) -> Vec<(i32, i32)> {
    let bins = rows[1].len();
    // Cell (r, b) of the window, blank outside the row.
    let cell = |r: usize, b: usize| rows[r].get(b).copied().unwrap_or(false);
    // Columns before (b+1), at (b) and after (b−1) the candidate.
    let window = |b: usize| {
        (0..9).fold(0usize, |w, i| {
            let (r, c) = (i / 3, i % 3);
            let set = (b + 1).checked_sub(c).is_some_and(|bb| cell(r, bb));
            w | (set as usize) << i
        })
    };
    // The run being searched: its tip, its lowest set bin so far, and the
    // blank bins since (a run ends at the first gap wider than max_gap).
    let max_gap = params.extract.max_gap_bins;
    let mut runs = Vec::new();
    let mut run: Option<(usize, usize, u32)> = None;
    for b in (0..bins).rev() {
        match run {
            Some((t, tail, gap)) if !rows[1][b] => {
                if gap + 1 > max_gap {
                    runs.push((t as i32, tail as i32));
                    run = None;
                } else {
                    run = Some((t, tail, gap + 1));
                }
            }
            Some((t, _, _)) => run = Some((t, b, 0)),
            None if tips[window(b)] => run = Some((b, b, 0)),
            None => {}
        }
    }
    if let Some((t, tail, _)) = run {
        runs.push((t as i32, tail as i32));
    }
    runs
}

/// The row's winner among its runs: the longest qualifying run (length in
/// the bar diameter range, centre within R_v), ties to the one nearer the
/// centre, the earlier on a full tie.
pub fn row_winner(params: &Params, runs: &[(i32, i32)]) -> Option<Run> {
    let rho_max = params.rho_max();
    let (d_min, d_max) = (
        params.region.bar_diameter_min,
        params.region.bar_diameter_max,
    );
    let r_v2 = 2 * params.region.valid_radius as i32;
    let mut best: Option<Run> = None;
    for &(tip, tail) in runs {
        let run = Run {
            tip,
            tail,
            centre2: tip + tail - 2 * rho_max,
        };
        let len = run.length();
        if len < d_min || len > d_max || run.centre2.abs() > r_v2 {
            continue;
        }
        let better = match best {
            None => true,
            Some(b) => {
                len > b.length() || (len == b.length() && run.centre2.abs() < b.centre2.abs())
            }
        };
        if better {
            best = Some(run);
        }
    }
    best
}

/// The global object of Algorithm 1 as the rows' winners arrive, and its
/// running sums.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GlobalObject {
    pub length: u32,
    pub tip: i32,
    pub centre2: i32,
    pub sum_n: i64,
    pub sum_c2: i64,
    pub count: u32,
    /// The last averaged row.
    pub prev: i64,
}

impl Default for GlobalObject {
    fn default() -> GlobalObject {
        GlobalObject {
            length: 0,
            tip: 0,
            centre2: 0,
            sum_n: 0,
            sum_c2: 0,
            count: 0,
            prev: -2,
        }
    }
}

impl GlobalObject {
    /// The blunt-tip test's length condition, length·256 ≥ P·global length.
    pub fn blunt_enough(&self, len: u32, p_q8: u32) -> bool {
        len * 256 >= p_q8 * self.length
    }

    /// Row n's winner through the global rules: a blunt tip's next row
    /// joins the average (`blunt_ok`: `blunt_enough`), a longer (or as long
    /// and nearer) row starts a new object, any other changes nothing.
    pub fn take_row(&mut self, n: i64, local: Run, blunt_ok: bool) {
        let len = local.length();
        if self.count > 0 && local.tip == self.tip && self.prev == n - 1 && blunt_ok {
            self.length = self.length.max(len);
            self.sum_n += n;
            self.sum_c2 += local.centre2 as i64;
            self.count += 1;
            self.prev = n;
        } else if len > self.length
            || (len == self.length && local.centre2.abs() < self.centre2.abs())
        {
            *self = GlobalObject {
                length: len,
                tip: local.tip,
                centre2: local.centre2,
                sum_n: n,
                sum_c2: local.centre2 as i64,
                count: 1,
                prev: n,
            };
        }
    }
}

/// Algorithm 1 on the combined space with the given Hough threshold.
pub fn extract(params: &Params, combined: &Combined, threshold: u32) -> Extraction {
    let set: Vec<bool> = combined
        .space
        .cells
        .iter()
        .map(|&v| v >= threshold)
        .collect();
    let k = params.angles() as i64;
    let bins = params.rho_bins();
    let row = |n: i64| virtual_row(&set, k, bins, n);
    let tips = tip_table();
    let p_q8 = params.blunt_gain_q8();
    let first = -(WRAP_ROWS as i64);
    let (mut above, mut here) = (row(first - 1), row(first));

    let mut global = GlobalObject::default();
    for n in first..k {
        let below = row(n + 1);
        let runs = row_runs(params, &tips, [&above, &here, &below]);
        (above, here) = (here, below);
        if let Some(local) = row_winner(params, &runs) {
            let blunt_ok = global.blunt_enough(local.length(), p_q8);
            global.take_row(n, local, blunt_ok);
        }
    }
    if global.count == 0 {
        return Extraction::default();
    }
    let (index_q, rho_q) = averaged(k, global.count as i64, global.sum_n, global.sum_c2);
    Extraction {
        found: true,
        index_q,
        rho_q,
        length: global.length,
        rows: global.count,
    }
}

/// The object's averaged angle index and centre distance (IDX_FRAC
/// fraction bits) from its rows' Σn and Σ(2·centre); an index below 0 is
/// the same line at index + K with ρ negated. `count` > 0.
pub fn averaged(angles: i64, count: i64, sum_n: i64, sum_c2: i64) -> (u32, i32) {
    let one = 1i64 << IDX_FRAC;
    let mut index_q = div_round(sum_n * one, count);
    // centre = centre2 / 2, so centre·2^IDX_FRAC = centre2·2^(IDX_FRAC−1).
    let mut rho_q = div_round(sum_c2 * (one / 2), count);
    if index_q < 0 {
        index_q += angles * one;
        rho_q = -rho_q;
    }
    (index_q as u32, rho_q as i32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::hough::HoughSpace;

    fn small() -> Params {
        crate::configs::reduced(160, 120, 24, 5)
    }

    /// A combined space with the given (row, first bin, last bin) runs set to 100.
    fn space(p: &Params, runs: &[(usize, usize, usize)]) -> Combined {
        let mut s = HoughSpace::<u32>::zeros(p);
        for &(n, lo, hi) in runs {
            for b in lo..=hi {
                s.cells[n * s.bins + b] = 100;
            }
        }
        Combined {
            space: s,
            max_vote: 100,
        }
    }

    #[test]
    fn empty_space_finds_nothing() {
        let p = small();
        assert!(!extract(&p, &space(&p, &[]), 50).found);
    }

    #[test]
    fn diamond_gives_its_widest_row() {
        let p = small();
        let c = p.rho_max() as usize; // bin of rho 0
        let s = space(
            &p,
            &[(9, c - 1, c + 1), (10, c - 3, c + 3), (11, c - 2, c + 2)],
        );
        let e = extract(&p, &s, 50);
        assert!(e.found);
        assert_eq!(
            (e.index_q, e.rho_q, e.length, e.rows),
            (10 << IDX_FRAC, 0, 7, 1)
        );
    }

    #[test]
    fn a_one_angle_blob_is_an_object() {
        // A long thin bar can threshold to a single angle row.
        let p = small();
        let c = p.rho_max() as usize;
        let e = extract(&p, &space(&p, &[(10, c - 3, c + 3)]), 50);
        assert_eq!((e.found, e.index_q, e.length), (true, 10 << IDX_FRAC, 7));
    }

    #[test]
    fn flank_rows_are_not_measured() {
        // Row 11 is longer than row 10 but its leading edge is inside row 10's:
        // the vertex (tip) is row 10, so row 10's length is the object's.
        let p = small();
        let c = p.rho_max() as usize;
        let e = extract(
            &p,
            &space(&p, &[(10, c - 2, c + 6), (11, c - 8, c + 5)]),
            50,
        );
        assert_eq!((e.index_q, e.length), (10 << IDX_FRAC, 9));
    }

    #[test]
    fn blunt_tip_is_averaged() {
        let p = small();
        let c = p.rho_max() as usize;
        // Rows 10 and 11 have the same tip and length: average index 10.5, centre +1.
        let s = space(
            &p,
            &[
                (9, c, c + 2),
                (10, c - 2, c + 4),
                (11, c - 2, c + 4),
                (12, c, c + 2),
            ],
        );
        let e = extract(&p, &s, 50);
        assert_eq!(
            (e.index_q, e.rho_q, e.length, e.rows),
            (21 << (IDX_FRAC - 1), 1 << IDX_FRAC, 7, 2)
        );
    }

    #[test]
    fn equal_lengths_go_to_the_one_nearer_the_centre() {
        let p = small();
        let c = p.rho_max() as usize;
        let s = space(
            &p,
            &[
                (4, c + 8, c + 12),
                (5, c + 6, c + 14),
                (20, c - 7, c + 1),
                (21, c - 5, c - 1),
            ],
        );
        let e = extract(&p, &s, 50);
        assert_eq!(e.index_q, 20 << IDX_FRAC);
        assert_eq!(e.rho_q, -3 << IDX_FRAC);
    }

    #[test]
    fn too_thin_too_thick_and_off_centre_runs_are_rejected() {
        let p = small();
        let c = p.rho_max() as usize;
        for (lo, hi) in [(c, c + 1), (c - 9, c + 9), (c + 22, c + 28)] {
            let s = space(&p, &[(9, lo, hi), (10, lo, hi)]);
            assert!(!extract(&p, &s, 50).found, "{lo}..{hi}");
        }
    }

    #[test]
    fn a_blob_across_the_angle_wrap_is_one_object() {
        let p = small();
        let k = p.angles();
        let c = p.rho_max() as usize;
        // Row K−1 at ρ ∈ [2, 8] and row 0 at ρ ∈ [−8, −2]: the same bar at 180°.
        let s = space(&p, &[(k - 1, c + 2, c + 8), (0, c - 8, c - 2)]);
        let e = extract(&p, &s, 50);
        assert!(e.found);
        // Averaged at index K−0.5 (179.x°) with centre +5, not two half-objects.
        assert_eq!(e.rows, 2);
        assert_eq!(e.index_q as i64, (2 * k as i64 - 1) << (IDX_FRAC - 1));
        assert_eq!(e.rho_q, 5 << IDX_FRAC);
    }
}
