//! FIHT2's ρ against exact trigonometry, over every pixel of the default frame.

use perch_hdl::Params;
use perch_sim::model::binarize::classify;
use perch_sim::model::hough::vote;
use perch_sim::model::reference::{reference_spaces, rho_error};
use perch_sim::scene::{synthesize, SceneKind};

#[test]
fn fiht2_rho_error_is_bounded_over_the_whole_frame() {
    let p = Params::default();
    let e = rho_error(&p);
    println!(
        "FIHT2 rho error, 640x480, K = {}: max {:.3} px over the frame, {:.3} px where |rho| <= R_i, {:.3} px after dividing out the gain",
        p.angles(),
        e.max_raw,
        e.max_raw_stored,
        e.max_after_gain
    );
    // The gain (1 + 2^-12)^(n/2) reaches 1.23 % at n = 100: 4.9 px at the
    // frame corner (|rho| = 400), 1.6 px at |rho| = R_i; truncation adds little.
    assert!(e.max_raw < 5.5, "{e:?}");
    assert!(e.max_raw_stored < 2.0, "{e:?}");
    assert!(e.max_after_gain < 0.25, "{e:?}");
}

#[test]
fn fiht2_hough_spaces_agree_with_the_gain_scaled_exact_transform() {
    let p = Params::default();
    let scene = synthesize(&p, SceneKind::Clutter, 5);
    let classes = classify(&p, &scene.frame, p.binarize.y_threshold);
    let fiht2 = vote(&p, &classes);
    let exact = reference_spaces(&p, &classes, true);
    // Votes land in the same bin except where rounding tips a value the other way.
    let total: u64 = exact
        .inner
        .cells
        .iter()
        .chain(&exact.outer.cells)
        .map(|&v| v as u64)
        .sum();
    let moved: u64 = fiht2
        .inner
        .cells
        .iter()
        .chain(&fiht2.outer.cells)
        .zip(exact.inner.cells.iter().chain(&exact.outer.cells))
        .map(|(&a, &b)| (a as i64 - b as i64).unsigned_abs())
        .sum();
    println!(
        "{total} votes, {moved} cell-count differences ({:.2} %)",
        100.0 * moved as f64 / total as f64
    );
    assert!(total > 100_000);
    assert!(moved * 100 < total * 5, "{moved} of {total}");
}
