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

/// The default's correct scenes of the 32, as measured when the sample was
/// committed: a floor the next change may raise, never lower.
const MEASURED: usize = 22;
/// False bars on the sample's 10 negatives, as measured.
const FALSE_BARS: usize = 0;
