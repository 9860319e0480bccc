//! The whole-shape check in rust-hdl against the model's `shape::check`, on
//! the extractions of scene frames (the chip's way: each the second of a
//! pair) and on hand-made bands at the edges of its rules.

use perch_hdl::IDX_FRAC;
use perch_sim::harness::extract::run_shape_check;
use perch_sim::model::extract::Extraction;
use perch_sim::model::hough::HoughSpace;
use perch_sim::model::shape::check;
use perch_sim::model::{Detector, Mode};
use perch_sim::scene::{synthesize_pair, SceneKind};

#[test]
fn the_shape_check_equals_the_model_on_scene_extractions() {
    let p = perch_sim::configs::small_160x120();
    let (mut bar_like, mut not) = (0, 0);
    for kind in [
        SceneKind::Clean,
        SceneKind::StrongSpecular,
        SceneKind::WashedOutTrap,
        SceneKind::CloseCables,
        SceneKind::CloudShadow,
        SceneKind::CrossingBars,
        SceneKind::NearVertical,
    ] {
        for seed in 0..4 {
            let (before, scene) = synthesize_pair(&p, kind, seed);
            let mut d = Detector::new(&p, Mode::Split);
            d.step(&before);
            let r = d.step(&scene.frame).frame;
            let want = check(&p, &r.spaces.inner, &r.extraction);
            let (got, cycles) = run_shape_check(&p, &r.spaces.inner, &r.extraction);
            assert_eq!(got, want.bar_like, "{kind:?} seed {seed}: {want:?}");
            assert!(
                cycles < 80 + p.region.bar_diameter_max as u64,
                "{cycles} clocks"
            );
            if r.extraction.found {
                if want.bar_like {
                    bar_like += 1;
                } else {
                    not += 1;
                }
            }
        }
    }
    // Both verdicts occur (counted, not only the ones that happen to).
    assert!(bar_like >= 10 && not >= 3, "{bar_like} bar-like, {not} not");
}

#[test]
fn the_shape_check_equals_the_model_at_the_edges_of_its_rules() {
    let p = perch_sim::configs::small_160x120();
    let c = p.rho_max();
    let k = p.angles() as u32;
    // Row 7's band around ρ = 3, bins filled to `fill(r)` of their chord.
    let space = |row: usize, fill: &dyn Fn(i32) -> f64| {
        let mut s = HoughSpace::<u16>::zeros(&p);
        for b in 0..s.bins {
            let r = b as i32 - c;
            let chord = p.inner_chord(r.unsigned_abs()) as f64;
            s.cells[row * s.bins + b] = (fill(r) * chord).round() as u16;
        }
        s
    };
    let found = |index_q: u32, rho_q: i32, length: u32| Extraction {
        found: true,
        index_q,
        rho_q,
        length,
        rows: 1,
    };
    let cases: Vec<(HoughSpace<u16>, Extraction)> = vec![
        (
            space(7, &|r| ((r - 3).abs() <= 4) as u8 as f64),
            found(7 << IDX_FRAC, 3 << IDX_FRAC, 9),
        ),
        (space(7, &|_| 0.5), found(7 << IDX_FRAC, 3 << IDX_FRAC, 9)),
        (space(7, &|_| 0.38), found(7 << IDX_FRAC, 3 << IDX_FRAC, 9)),
        (
            space(7, &|_| 0.76),
            found((7 << IDX_FRAC) + 7, 3 << IDX_FRAC, 8),
        ),
        (
            space(7, &|r| 1.0 - (r + 1) as f64 / 12.0),
            found(7 << IDX_FRAC, 3 << IDX_FRAC, 9),
        ),
        (
            space(7, &|r| ((r - 3).abs() >= 3) as u8 as f64),
            found(7 << IDX_FRAC, 3 << IDX_FRAC, 9),
        ),
        // Index K rounds to row 0 with ρ negated; the band near the row's end is clamped.
        (
            space(0, &|r| (r <= -1) as u8 as f64),
            found((k << IDX_FRAC) - 2, 5 << IDX_FRAC, 9),
        ),
        (
            space(3, &|_| 1.0),
            found(3 << IDX_FRAC, (c - 2) << IDX_FRAC, 9),
        ),
        (
            space(3, &|_| 1.0),
            found(3 << IDX_FRAC, -(c - 2) << IDX_FRAC, 9),
        ),
        // Nothing found: no band, not bar-like.
        (space(7, &|_| 1.0), Extraction::default()),
    ];
    let mut verdicts = vec![];
    for (i, (s, e)) in cases.iter().enumerate() {
        let want = check(&p, s, e);
        let (got, _) = run_shape_check(&p, s, e);
        assert_eq!(got, want.bar_like, "case {i}: {want:?}");
        verdicts.push(want.bar_like);
    }
    let yes = verdicts.iter().filter(|&&v| v).count();
    assert!(yes >= 3 && verdicts.len() - yes >= 3, "{verdicts:?}");
}

// ---- The band's tally, against the model's ----

use perch_hdl::shape::BandTally;
use perch_sim::harness::tick;
use perch_sim::model::shape::Shape;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rust_hdl::prelude::*;

#[test]
fn the_band_tally_is_the_models_bin_classes_and_verdict() {
    let mut b = BandTally::default();
    b.connect_all();
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let mut verdicts = [0; 2];
    let mut classes = [0; 3];
    for band in 0..300 {
        b.clear.next = true;
        tick(&mut b, |b| &mut b.clock);
        b.clear.next = false;
        let mut model = Shape::default();
        // Bands of every kind: filled, half filled, ramps, none at all.
        let bins = if band % 50 == 0 {
            0
        } else {
            rng.gen_range(1..40)
        };
        let level = rng.gen_range(0.0..1.0f64);
        for _ in 0..bins {
            let c: u32 = rng.gen_range(1..200);
            let fill = (level + rng.gen_range(-0.3..0.3f64)).clamp(0.0, 1.0);
            let v = (fill * c as f64) as u32;
            b.valid.next = true;
            b.vote.next = (v as u64).to_bits();
            b.chord.next = (c as u64).to_bits();
            tick(&mut b, |b| &mut b.clock);
            model.tally(v, c);
        }
        b.valid.next = false;
        // The last bin's registers drain into the tallies, and the tallies
        // into the verdict's tests.
        tick(&mut b, |b| &mut b.clock);
        tick(&mut b, |b| &mut b.clock);
        tick(&mut b, |b| &mut b.clock);
        b.judge.next = true;
        tick(&mut b, |b| &mut b.clock);
        b.judge.next = false;
        model.judge();
        let got = Shape {
            pixels: b.pixels.q.val().index() as u32,
            area: b.area.q.val().index() as u32,
            bins: b.bins.q.val().index() as u32,
            empty: b.empty.q.val().index() as u32,
            partial: b.partial.q.val().index() as u32,
            full: b.full.q.val().index() as u32,
            bar_like: b.bar_like.val(),
        };
        assert_eq!(got, model, "band {band}");
        verdicts[model.bar_like as usize] += 1;
        for (n, k) in classes
            .iter_mut()
            .zip([model.empty, model.partial, model.full])
        {
            *n += k;
        }
    }
    assert!(
        verdicts.iter().all(|&n| n > 30),
        "bar-like and not: {verdicts:?}"
    );
    assert!(
        classes.iter().all(|&n| n > 200),
        "empty, partial, full bins: {classes:?}"
    );
}
