//! Scenes perch did not paint: the committed sample of Blender-rendered
//! frames (`sim/tests/data/rendered/`, two of each of the 16 kinds, all
//! from the judging split), judged the chip's way. The broken twins (the
//! plain two-class Otsu split, the paper's static threshold) fall well below
//! the default on the same frames.

use perch_hdl::{Params, ThresholdMode};
use perch_sim::rendered::{self, judge, split_total, table, tally, Split, Verdict};
use std::path::Path;

fn sample() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/rendered")
}

fn verdicts(p: &Params) -> Vec<Verdict> {
    let dir = sample();
    rendered::names(&dir)
        .unwrap()
        .iter()
        .map(|n| judge(p, &rendered::load(p, &dir, n).unwrap()))
        .collect()
}

#[test]
fn the_rendered_sample_is_judged_and_the_twins_fall_below() {
    let p = Params::default();
    let now = verdicts(&p);
    let mut plain = p.clone();
    plain.binarize.otsu_object_max = 1.0;
    let mut stat = p.clone();
    stat.binarize.mode = ThresholdMode::Static;
    let (plain, stat) = (verdicts(&plain), verdicts(&stat));
    for (name, v) in [
        ("default", &now),
        ("plain two-class", &plain),
        ("static", &stat),
    ] {
        println!("{name}\n{}", table(&tally(v)));
    }
    // The sample: 16 kinds, two scenes each, every one of the judging split.
    assert_eq!(now.len(), 32);
    let t = tally(&now);
    assert_eq!(t.len(), 16, "{t:?}");
    assert!(
        t.iter()
            .all(|((_, s), &(_, n))| *s == Split::Judging && n == 2),
        "{t:?}"
    );
    let correct = |v: &[Verdict]| split_total(&tally(v), Split::Judging).0;
    let (c, cp, cs) = (correct(&now), correct(&plain), correct(&stat));
    // What the default reaches on this sample today (docs/figures.md), and
    // the twins at least 5 scenes worse.
    assert!(c >= MEASURED, "default: {c} of 32");
    assert!(cp + 5 <= c, "plain two-class split: {cp} of 32 vs {c}");
    assert!(cs + 5 <= c, "static threshold: {cs} of 32 vs {c}");
    // No false bar on the sample's negatives.
    let false_bars = now
        .iter()
        .filter(|v| v.negative && v.found.is_some())
        .count();
    assert_eq!(false_bars, FALSE_BARS, "{now:?}");
}

/// The bars' contrast with the sky beside them, measured on the frames:
/// the sample's dark painted bars are well under the class boundary and its
/// bare metal pipes at it or above (they mirror the sky); what the default
/// finds of each class is asserted as measured. A bar as bright as the sky
/// is what no detector of darker-than-the-sky pixels sees: the table
/// `perch accuracy --rendered` prints beside the kinds says how many of a
/// set are such.
#[test]
fn bars_as_bright_as_the_sky_are_told_from_dark_ones() {
    let p = Params::default();
    let dir = sample();
    let scene = |n: &str| rendered::load(&p, &dir, n).unwrap();
    let c = |n: &str| {
        let s = scene(n);
        rendered::contrast(&p, &s, s.truth.unwrap())
    };
    for dark in ["steel-016", "steel-017", "overcast-016", "wood-016"] {
        assert!(c(dark) < 0.5, "{dark}: {}", c(dark));
    }
    for bright in ["metal-016", "metal-017"] {
        assert!(
            c(bright) >= rendered::DARK_BAR_CONTRAST,
            "{bright}: {}",
            c(bright)
        );
    }
    // A corrupted truth (the bar moved off itself by two diameters) is sky
    // against sky: about 1, not dark.
    let s = scene("steel-016");
    let mut off = s.truth.unwrap();
    off.rho_px += 2.0 * off.diameter_px + 30.0;
    let moved = rendered::contrast(&p, &s, off);
    assert!(moved > 0.8, "{moved}");

    let v = verdicts(&p);
    let class = |v: &&Verdict| v.contrast.map(|c| c < rendered::DARK_BAR_CONTRAST);
    let count = |dark: bool| {
        let of: Vec<&Verdict> = v.iter().filter(|x| class(x) == Some(dark)).collect();
        (of.iter().filter(|x| x.correct).count(), of.len())
    };
    println!("{}", rendered::contrast_table(&v));
    assert_eq!(count(true), DARK_BARS, "dark bars: correct, of");
    assert_eq!(count(false), BRIGHT_BARS, "bright bars: correct, of");
}

/// Of the sample's 22 bars, the dark ones (correct, of) and the bright ones,
/// as measured.
const DARK_BARS: (usize, usize) = (12, 17);
const BRIGHT_BARS: (usize, usize) = (0, 5);

/// The default's correct scenes of the 32, as measured when the sample was
/// committed: a floor the next change may raise, never lower.
const MEASURED: usize = 22;
/// False bars on the sample's 10 negatives, as measured.
const FALSE_BARS: usize = 0;

/// Rendered scenes through the two wide lenses (`sim/tests/data/rendered-barrel/`,
/// `rendered-fisheye/`: seed 16 of every kind, rendered by
/// `scripts/render_scenes.py --lens`), judged the chip's way with the lens
/// they were rendered through as `[lens]` (that lens is perch's measured one,
/// `wide_lenses`) and without it (the twin). The truth is the pinhole view's:
/// with the lens at least as many are right as measured, without it no more,
/// and the bars both find are placed closer to the truth with it (the mean
/// |ρ error| at most half the one without).
#[test]
fn rendered_scenes_through_a_wide_lens_are_judged_with_the_lens_and_worse_without() {
    use perch_sim::lensed::wide_lenses;
    for (name, lensed) in wide_lenses() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/data/rendered-{name}"));
        let names = rendered::names(&dir).unwrap();
        let none = Params::default();
        let scenes: Vec<_> = names
            .iter()
            .map(|n| rendered::load(&none, &dir, n).unwrap())
            .collect();
        assert_eq!(scenes.len(), 16, "{name}");
        // Every scene was rendered through perch's measured lens.
        for s in &scenes {
            let lens = s
                .lens
                .as_ref()
                .unwrap_or_else(|| panic!("{}: no lens", s.name));
            assert_eq!(*lens, lensed.lens, "{}", s.name);
        }
        let judged = |p: &Params| -> Vec<Verdict> { scenes.iter().map(|s| judge(p, s)).collect() };
        let (with, without) = (judged(&lensed), judged(&none));
        println!("{name}, with [lens]\n{}", table(&tally(&with)));
        println!("{name}, without\n{}", table(&tally(&without)));
        let correct = |v: &[Verdict]| v.iter().filter(|v| v.correct).count();
        let (c, cw) = (correct(&with), correct(&without));
        let &(_, at_least, fewer) = LENS_MEASURED.iter().find(|(n, _, _)| *n == name).unwrap();
        assert!(c >= at_least, "{name} with [lens]: {c} of 16");
        assert!(cw + fewer <= c, "{name} without [lens]: {cw} of 16 vs {c}");
        // How far from the truth's ρ, on the bars both found right.
        let rho_error = |v: &Verdict, s: &rendered::RenderedScene| {
            let (t, (theta, rho)) = (s.truth.unwrap(), v.found.unwrap());
            let flipped = (theta - t.theta_deg).abs() > 90.0;
            ((if flipped { -rho } else { rho }) - t.rho_px).abs()
        };
        let both: Vec<(f64, f64)> = scenes
            .iter()
            .zip(with.iter().zip(&without))
            .filter(|(s, (a, b))| s.truth.is_some() && a.correct && b.correct)
            .map(|(s, (a, b))| (rho_error(a, s), rho_error(b, s)))
            .collect();
        let mean = |f: fn(&(f64, f64)) -> f64| both.iter().map(f).sum::<f64>() / both.len() as f64;
        let (e, ew) = (mean(|p| p.0), mean(|p| p.1));
        println!(
            "{name}: {} bars both found, mean |ρ error| {e:.2} px with, {ew:.2} px without",
            both.len()
        );
        assert!(both.len() >= 3, "{name}: {} bars both found", both.len());
        assert!(
            2.0 * e <= ew,
            "{name}: mean |ρ error| {e:.2} px with, {ew:.2} px without"
        );
    }
}

/// Through each wide lens: (lens, correct with `[lens]` at least, fewer
/// without at least), as measured when the scenes were committed.
const LENS_MEASURED: [(&str, usize, usize); 2] = [("barrel", 9, 0), ("fisheye", 9, 1)];
