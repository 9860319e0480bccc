//! The detector on synthesized scenes with ground truth (the table in
//! docs/figures.md): the targets of Otsu's threshold and the highlight
//! tolerance, and the split's advantage over the whole image on the traps.

use perch_hdl::{Params, ThresholdMode};
use perch_sim::accuracy::{
    score, score_by, score_seeds, table, total, Judging, KindScore, JUDGING_SEEDS,
};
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
fn judged_the_chips_way_otsu_meets_the_targets_with_no_false_bar_in_any_sky() {
    // Each scene the second of a pair: binarized with Otsu's threshold of
    // the frame before (its own noise), untrusted when that split failed.
    let otsu = score_by(
        &with(ThresholdMode::Otsu),
        PER_KIND,
        Mode::Split,
        &SceneKind::ALL,
        Judging::ChipWay,
    );
    println!("{}", table(&[("otsu, the chip's way", &otsu)]));
    let (c, n) = total(&otsu);
    assert!(n >= 400 && c * 100 >= 99 * n, "overall: {c}/{n}\n{otsu:?}");
    for kind in [SceneKind::Dusk, SceneKind::Haze, SceneKind::LightingChange] {
        assert!(
            on(&otsu, kind) * 100 >= 98 * PER_KIND,
            "{kind:?}: {}/{PER_KIND}",
            on(&otsu, kind)
        );
    }
    for kind in [SceneKind::EmptySky, SceneKind::DimEmptySky] {
        assert_eq!(on(&otsu, kind), PER_KIND, "false bars in {kind:?}");
    }
}

/// Issue 24's scenes at 50 a kind, the chip's way: the whole-shape check
/// refuses cable pairs and cloud edges, the chord-normalised votes choose
/// the nearer of two crossing bars; tip-only with raw votes (the broken
/// twin: the paper's extraction) does not.
#[test]
fn the_whole_shape_and_normalised_votes_answer_cables_clouds_and_crossing_bars() {
    const N: usize = 50;
    let p = Params::default();
    let mut tip_only = p.clone();
    tip_only.extract.shape_check = false;
    tip_only.extract.chord_normalize = false;
    let mut shape_only = p.clone();
    shape_only.extract.chord_normalize = false;
    let kinds = [
        SceneKind::CloudShadow,
        SceneKind::CloseCables,
        SceneKind::CrossingBars,
    ];
    let chip_way = |p: &Params| score_by(p, N, Mode::Split, &kinds, Judging::ChipWay);
    let (now, tip, shaped) = (chip_way(&p), chip_way(&tip_only), chip_way(&shape_only));
    println!(
        "{}",
        table(&[
            ("this", &now),
            ("tip-only", &tip),
            ("shape, raw votes", &shaped)
        ])
    );
    assert_eq!(on(&now, SceneKind::CloseCables), N, "{now:?}");
    // 47 of 50 since Otsu's object class is limited (binarize.otsu_object_max):
    // the darkest tenth of the frame is part of a shadow, which the plain
    // split refused as crowded; three such bands pass as evenly half filled.
    assert!(on(&now, SceneKind::CloudShadow) * 100 >= 94 * N, "{now:?}");
    assert!(on(&now, SceneKind::CrossingBars) * 100 >= 95 * N, "{now:?}");
    // Without the check, cables and clouds are bars; without the
    // normalisation, the thinner crossing bar often wins.
    assert!(on(&tip, SceneKind::CloseCables) * 4 < N, "{tip:?}");
    assert!(on(&tip, SceneKind::CloudShadow) * 100 < 90 * N, "{tip:?}");
    assert!(
        on(&shaped, SceneKind::CrossingBars) * 100 < 80 * N,
        "{shaped:?}"
    );
}

#[test]
fn split_beats_whole_image_on_the_traps() {
    // The paper's comparison (Fig. 9/10): its tip-only extraction on raw
    // votes (the whole-shape check refuses the broken bar either way).
    let mut p = with(ThresholdMode::Static);
    p.extract.shape_check = false;
    p.extract.chord_normalize = false;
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
fn without_the_contrast_floor_sky_alone_is_split_and_the_guards_catch_it() {
    // With the floor, Otsu's split of a sky alone fails and the frame is
    // refused as untrusted; without it, the split is "trusted", marks a
    // part of the sky, and the extraction finds a bar in it: the inner
    // circle's object count (more than one bar covers) refuses some of
    // them, not all.
    // The plain two-class split: with Otsu's object class limited to a tenth
    // of the frame (the default), no sky is crowded (see the next test).
    let mut p = with(ThresholdMode::Otsu);
    p.binarize.otsu_object_max = 1.0;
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
    // The crowding guard alone is not enough; the whole-shape check refuses
    // the rest, but without the floor or the check a sky gives a bar.
    assert_eq!(false_bars, 0, "{false_bars} false bars without the floor");
    p.extract.shape_check = false;
    p.extract.chord_normalize = false;
    let tip_only = results(&p).iter().filter(|r| r.found()).count();
    assert!(
        tip_only >= 1,
        "{tip_only} false bars without the floor and the check"
    );
    // With the object class limited, a sky split without the floor marks at
    // most a tenth of the frame: none is crowded, and none gives a bar.
    let mut limited = with(ThresholdMode::Otsu);
    limited.binarize.otsu_min_contrast = 0;
    let r = results(&limited);
    assert_eq!(r.iter().filter(|r| r.refusal.crowded).count(), 0);
    assert_eq!(r.iter().filter(|r| r.found()).count(), 0);
}

#[test]
fn the_fallback_marks_what_is_darker_than_the_frame_not_a_dim_sky_whole() {
    // Dim skies whose Otsu split fails: the fallback (the contrast below the
    // frame's mean) marks almost nothing inside the inner circle, where the
    // configured static threshold (320) marks most of it.
    use perch_sim::model::binarize::{classify, PixelClass};
    use perch_sim::model::otsu::{next_threshold, Histogram};
    let p = with(ThresholdMode::Otsu);
    let inner = |t: u32, f: &perch_sim::Frame| {
        classify(&p, f, t)
            .iter()
            .filter(|&&c| c == PixelClass::Inner)
            .count()
    };
    let limit = p.bar_cover_limit() as usize;
    let mut failed = 0;
    for seed in 0..PER_KIND as u64 {
        let f = synthesize(&p, SceneKind::DimEmptySky, seed).frame;
        let t = next_threshold(&p, &Histogram::of(&f));
        if t.trusted {
            continue;
        }
        failed += 1;
        let (fallback, fixed) = (inner(t.value, &f), inner(p.binarize.y_threshold, &f));
        println!(
            "seed {seed}: fallback {} marks {fallback}, 320 marks {fixed}",
            t.value
        );
        assert!(fallback * 100 < limit, "seed {seed}: {fallback} pixels");
        assert!(fixed > 2 * limit, "seed {seed}: {fixed} pixels");
    }
    assert!(
        failed >= PER_KIND / 4,
        "{failed} dim skies failed Otsu's split"
    );
}

#[test]
fn two_bars_stay_under_the_crowding_count_and_a_dim_sky_does_not() {
    let p = with(ThresholdMode::Otsu);
    let inner = |kind, seed| process_frame(&p, &synthesize(&p, kind, seed).frame, Mode::Split);
    let most = (0..PER_KIND as u64)
        .map(|seed| inner(SceneKind::TwoBars, seed).inner_objects)
        .max()
        .unwrap();
    assert_eq!(p.bar_cover_limit(), 16_216);
    // Two bars take the plain split (their object class is within
    // otsu_plain_max): 13,681 with the limited split alone.
    assert_eq!(most, 15_694, "the most inner object pixels of two bars");
    // A dim sky under the configured threshold (the chip's first frame).
    let f = synthesize(&p, SceneKind::DimEmptySky, 0).frame;
    let r = perch_sim::model::process_frame_at(
        &p,
        &f,
        Mode::Split,
        perch_sim::model::otsu::Threshold::configured(&p),
    );
    assert_eq!(r.inner_objects, 51_468, "the whole inner circle");
    assert!(r.refusal.crowded && !r.refusal.untrusted && !r.found());
}

/// The painted judging split: seeds never used to choose a rule, the
/// chip's way. Below issue 35's targets (99 %, two bars 97 %): the floor is
/// what was measured when the split was made (393 of 400; 394 since the
/// hybrid threshold).
#[test]
fn the_painted_judging_split_holds_its_measured_floor() {
    let p = Params::default();
    let seeds = JUDGING_SEEDS..JUDGING_SEEDS + PER_KIND as u64;
    let v = score_seeds(&p, seeds, Mode::Split, &SceneKind::ALL, Judging::ChipWay);
    println!("{}", table(&[("judging split", &v)]));
    let (c, n) = total(&v);
    assert_eq!(n, 400);
    assert!(c * 100 >= 98 * n, "judging split: {c}/{n}\n{v:?}");
    for kind in [SceneKind::EmptySky, SceneKind::DimEmptySky] {
        assert_eq!(on(&v, kind), PER_KIND, "false bars in {kind:?}");
    }
}
