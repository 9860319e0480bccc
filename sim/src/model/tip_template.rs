//! Tip templates (Fig. 8 is not in the text; these are perch's design).
//!
//! Picture the Hough space with ρ down the page and one column per angle: a
//! bar is a diamond, ellipse or hexagon, widest in ρ at the bar's angle. The
//! extraction scans each angle along ρ from the highest bin down; the tip is
//! where the blob begins *and reaches further than at the neighbouring angles*:
//! the diamond's vertex, where the blob is widest. Rows whose leading edge lies
//! inside a neighbour's are flanks of the blob and are not measured. A
//! hexagon's flat top spans several angles with the same tip ρ: a blunt tip,
//! which Algorithm 1 averages across those angles.
//!
//! A template is a 3x3 window: rows are angles n−1, n, n+1; columns are the
//! bins before (b+1, already scanned), at (b) and after (b−1) the candidate.
//! `1` must be set, `0` must be blank, `X` is irrelevant. The candidate is a
//! tip when any template matches:
//!
//! ```text
//!   sharp      blunt, flat    blunt, flat    blunt, middle
//!   (vertex)   towards n−1    towards n+1    of a flat top
//!    0 0 X       0 1 X          0 0 X          0 1 X
//!    0 1 X       0 1 X          0 1 X          0 1 X
//!    0 0 X       0 0 X          0 1 X          0 1 X
//! ```
//!
//! Together: the cell is set and nothing before it is set in this or either
//! neighbouring angle. A blob one angle wide (a long thin bar, whose diamond
//! can be narrower than one angle step after thresholding) matches "sharp".
//! The angle axis wraps (row −1 is row K−1 with ρ negated), so a bar near
//! vertical has one vertex, not two half-vertices.

/// One template cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum T {
    One,
    Zero,
    X,
}
use T::{One as I, Zero as O, X};

/// The four tip templates, `[row][column]` as drawn above.
pub const TIP_TEMPLATES: [[[T; 3]; 3]; 4] = [
    [[O, O, X], [O, I, X], [O, O, X]],
    [[O, I, X], [O, I, X], [O, O, X]],
    [[O, O, X], [O, I, X], [O, I, X]],
    [[O, I, X], [O, I, X], [O, I, X]],
];

fn matches(template: &[[T; 3]; 3], window: &[[bool; 3]; 3]) -> bool {
    template
        .iter()
        .flatten()
        .zip(window.iter().flatten())
        .all(|(t, &cell)| match t {
            T::One => cell,
            T::Zero => !cell,
            T::X => true,
        })
}

/// Is the centre of this window (rows n−1, n, n+1; columns before, at, after) a tip?
pub fn is_tip(window: &[[bool; 3]; 3]) -> bool {
    TIP_TEMPLATES.iter().any(|t| matches(t, window))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn w(rows: [&str; 3]) -> [[bool; 3]; 3] {
        rows.map(|r| {
            let c: Vec<bool> = r.chars().map(|c| c == '1').collect();
            [c[0], c[1], c[2]]
        })
    }

    #[test]
    fn the_vertex_row_of_a_blob_is_a_tip() {
        assert!(is_tip(&w(["001", "011", "000"])), "neighbour starts later");
        assert!(is_tip(&w(["000", "010", "000"])), "one-angle blob");
        assert!(is_tip(&w(["011", "011", "000"])), "blunt");
    }

    #[test]
    fn a_flank_or_a_run_interior_is_not() {
        assert!(
            !is_tip(&w(["100", "011", "000"])),
            "neighbour reaches further"
        );
        assert!(!is_tip(&w(["111", "111", "111"])), "inside a run");
        assert!(!is_tip(&w(["011", "001", "011"])), "blank centre");
    }

    #[test]
    fn the_templates_are_exactly_centre_set_and_nothing_before() {
        for bits in 0u32..512 {
            let win: [[bool; 3]; 3] =
                std::array::from_fn(|r| std::array::from_fn(|c| bits >> (3 * r + c) & 1 == 1));
            let expect = win[1][1] && !win[0][0] && !win[1][0] && !win[2][0];
            assert_eq!(is_tip(&win), expect, "{win:?}");
        }
    }
}
