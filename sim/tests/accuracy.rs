//! The detector on synthesized scenes with ground truth (the table in docs/figures.md).

use perch_hdl::Params;
use perch_sim::accuracy::{score, table};
use perch_sim::model::Mode;
use perch_sim::scene::SceneKind;

const PER_KIND: usize = 20;

#[test]
fn split_detector_is_correct_on_at_least_97_percent_and_beats_whole_image_on_traps() {
    let p = Params::default();
    let split = score(&p, PER_KIND, Mode::Split, &SceneKind::ALL);
    let whole = score(&p, PER_KIND, Mode::Whole, &SceneKind::ALL);
    println!("{}", table(&split, &whole));
    let scenes: usize = split.iter().map(|s| s.scenes).sum();
    let correct: usize = split.iter().map(|s| s.correct).sum();
    assert!(scenes >= 200);
    assert!(
        correct * 100 >= 97 * scenes,
        "split mode: {correct}/{scenes}\n{split:?}"
    );

    let on = |v: &[perch_sim::accuracy::KindScore], k: SceneKind| {
        v.iter().find(|s| s.kind == k).unwrap().correct
    };
    for trap in [SceneKind::WashedOutTrap, SceneKind::BrokenInner] {
        assert!(
            on(&whole, trap) + PER_KIND / 4 <= on(&split, trap),
            "{trap:?}: whole-image {} vs split {}",
            on(&whole, trap),
            on(&split, trap)
        );
    }
}
