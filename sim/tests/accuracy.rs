//! The detector on synthesized scenes with ground truth (the table in
//! docs/figures.md): the targets of Otsu's threshold and the highlight
//! tolerance, and the split's advantage over the whole image on the traps.

use perch_hdl::{Params, ThresholdMode};
use perch_sim::accuracy::{score, table, total, KindScore};
use perch_sim::model::{process_frame, Mode};
use perch_sim::scene::{synthesize, SceneKind};

const PER_KIND: usize = 20;

fn with(mode: ThresholdMode) -> Params {
    let mut p = Params::default();
    p.binarize.mode = mode;
    p
}

fn on(v: &[KindScore], k: SceneKind) -> usize {
    v.iter().find(|s| s.kind == k).unwrap().correct
}

#[test]
fn otsu_meets_the_targets_and_static_fails_only_the_light_it_cannot_handle() {
    let otsu = score(
        &with(ThresholdMode::Otsu),
        PER_KIND,
        Mode::Split,
        &SceneKind::ALL,
    );
    let stat = score(
        &with(ThresholdMode::Static),
        PER_KIND,
        Mode::Split,
        &SceneKind::ALL,
    );
    println!("{}", table(&[("otsu", &otsu), ("static", &stat)]));
    let (c, n) = total(&otsu);
    assert!(
        n >= 300 && c * 100 >= 99 * n,
        "otsu overall: {c}/{n}\n{otsu:?}"
    );
    let negatives: Vec<KindScore> = otsu
        .iter()
        .filter(|s| s.kind.is_negative())
        .cloned()
        .collect();
    let (c, n) = total(&negatives);
    assert!(c * 100 >= 99 * n, "otsu negatives: {c}/{n}\n{negatives:?}");
    for kind in [
        SceneKind::Specular,
        SceneKind::StrongSpecular,
        SceneKind::Dusk,
        SceneKind::Haze,
        SceneKind::LightingChange,
    ] {
        assert!(
            on(&otsu, kind) * 100 >= 95 * PER_KIND,
            "otsu on {kind:?}: {}/{PER_KIND}",
            on(&otsu, kind)
        );
    }
    // The static threshold: as good in daylight, lost at dusk and in haze.
    let daylight = |v: &[KindScore]| {
        total(
            &v.iter()
                .filter(|s| SceneKind::DAYLIGHT.contains(&s.kind))
                .cloned()
                .collect::<Vec<_>>(),
        )
    };
    let (c, n) = daylight(&stat);
    assert!(c * 100 >= 99 * n, "static in daylight: {c}/{n}");
    for kind in [SceneKind::Dusk, SceneKind::Haze, SceneKind::LightingChange] {
        assert!(
            on(&stat, kind) * 2 < PER_KIND,
            "static on {kind:?}: {}/{PER_KIND}",
            on(&stat, kind)
        );
    }
}

#[test]
fn split_beats_whole_image_on_the_traps() {
    let p = with(ThresholdMode::Static);
    let kinds = [SceneKind::WashedOutTrap, SceneKind::BrokenInner];
    let split = score(&p, PER_KIND, Mode::Split, &kinds);
    let whole = score(&p, PER_KIND, Mode::Whole, &kinds);
    for trap in kinds {
        assert!(
            on(&whole, trap) + PER_KIND / 4 <= on(&split, trap),
            "{trap:?}: whole-image {} vs split {}",
            on(&whole, trap),
            on(&split, trap)
        );
    }
}

#[test]
fn without_the_contrast_floor_sky_alone_is_split_and_the_crowding_guard_catches_only_some() {
    // With the floor, Otsu's split of a sky alone fails and the frame is
    // refused as untrusted; without it, the split is "trusted", marks a
    // part of the sky, and the extraction finds a bar in it: the inner
    // circle's object count (more than one bar covers) refuses some of
    // them, not all.
    let mut p = with(ThresholdMode::Otsu);
    let results = |p: &Params| -> Vec<perch_sim::model::FrameResult> {
        (0..PER_KIND as u64)
            .map(|seed| {
                let scene = synthesize(p, SceneKind::EmptySky, seed);
                process_frame(p, &scene.frame, Mode::Split)
            })
            .collect()
    };
    assert!(results(&p)
        .iter()
        .all(|r| r.refusal.untrusted && !r.found()));
    p.binarize.otsu_min_contrast = 0;
    let without = results(&p);
    let caught = without
        .iter()
        .filter(|r| r.extraction.found && r.refusal.crowded && !r.refusal.untrusted)
        .count();
    let false_bars = without.iter().filter(|r| r.found()).count();
    println!("without the floor: {caught} refused as crowded, {false_bars} false bars");
    assert!(
        caught >= 3,
        "{caught} of {PER_KIND} skies split, found and refused as crowded"
    );
    // The crowding guard alone is not enough: the floor is still needed.
    assert!(false_bars >= 1, "{false_bars} false bars without the floor");
}
