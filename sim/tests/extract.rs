//! The extraction FSM against the model's Algorithm 1, on model-made spaces.

use perch_hdl::Params;
use perch_sim::harness::extract::run_extractor;
use perch_sim::model::add_suppress::{add_suppress, Combined};
use perch_sim::model::binarize::classify;
use perch_sim::model::extract::extract;
use perch_sim::model::hough::{vote, HoughSpace};
use perch_sim::model::hough_threshold::hough_threshold;
use perch_sim::scene::{synthesize, SceneKind};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use perch_sim::configs::small_160x120 as small;

/// Returns whether an object was found (so tests can show they cover both).
fn check(p: &Params, combined: &Combined, what: &str) -> bool {
    let thr = hough_threshold(p, combined.max_vote);
    let want = extract(p, combined, thr);
    let got = run_extractor(p, &combined.space, combined.max_vote);
    assert_eq!(got.threshold, thr, "{what}: threshold");
    assert_eq!(got.extraction, want, "{what}");
    want.found
}

#[test]
fn extraction_equals_the_model_on_scene_spaces() {
    // The paper's tail search (no gap) and the default highlight tolerance.
    for max_gap in [0, Params::default().extract.max_gap_bins] {
        let mut p = small();
        p.extract.max_gap_bins = max_gap;
        for kind in [
            SceneKind::Clean,
            SceneKind::TwoBars,
            SceneKind::NearVertical,
            SceneKind::Cables,
            SceneKind::Specular,
            SceneKind::StrongSpecular,
        ] {
            for seed in 0..3 {
                let scene = synthesize(&p, kind, seed);
                let classes = classify(&p, &scene.frame, p.binarize.y_threshold);
                let combined = add_suppress(&p, &vote(&p, &classes));
                check(
                    &p,
                    &combined,
                    &format!("gap {max_gap}: {kind:?} seed {seed}"),
                );
            }
        }
    }
}

#[test]
fn the_tail_search_bridges_gaps_up_to_max_gap_bins() {
    // One row with set cells at bins 40..=45 and 38..=33 around a gap of g blank
    // bins; the hardware and the model agree, and the run spans the gap exactly
    // when g <= max_gap_bins.
    let mut p = small();
    p.extract.max_gap_bins = 3;
    let bins = p.rho_bins();
    let n = 7;
    for g in 1..=5usize {
        let mut s = HoughSpace::<u32>::zeros(&p);
        let top = bins / 2 + 10;
        for b in (top - 5..=top).chain(top - 5 - g - 5..top - 5 - g) {
            s.cells[n * bins + b] = 300;
        }
        let combined = Combined {
            space: s,
            max_vote: 300,
        };
        check(&p, &combined, &format!("gap {g}"));
        let thr = hough_threshold(&p, 300);
        let e = extract(&p, &combined, thr);
        let want = if g <= 3 { 6 + g + 5 } else { 6 };
        assert_eq!(e.length as usize, want, "gap {g}");
    }
}

#[test]
fn extraction_equals_the_model_on_random_blobs_and_edge_cases() {
    let p = small();
    let (k, bins) = (p.angles(), p.rho_bins());
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut found = 0;
    let mut cases: Vec<(String, HoughSpace<u32>)> = vec![("empty".into(), HoughSpace::zeros(&p))];
    // Random diamond/hexagon blobs, some across the angle wrap, some blunt.
    for case in 0..40 {
        let mut s = HoughSpace::<u32>::zeros(&p);
        for _ in 0..rng.gen_range(1..4) {
            let (n0, b0) = (rng.gen_range(0..k) as i64, rng.gen_range(0..bins) as i64);
            let (half_h, half_w, flat): (i64, i64, i64) = (
                rng.gen_range(0..4),
                rng.gen_range(1..10),
                rng.gen_range(0..3),
            );
            let vote = rng.gen_range(150..400);
            for dn in -half_h - flat..=half_h + flat {
                let w = half_w - (dn.abs() - flat).max(0) * 2;
                for db in -w..=w {
                    let (n, b) = (n0 + dn, b0 + db);
                    // Wrap the angle axis: row n + K is row n with ρ mirrored.
                    let (n, b) = if n < 0 {
                        (n + k as i64, bins as i64 - 1 - b)
                    } else if n >= k as i64 {
                        (n - k as i64, bins as i64 - 1 - b)
                    } else {
                        (n, b)
                    };
                    if (0..bins as i64).contains(&b) {
                        s.cells[n as usize * bins + b as usize] = vote + rng.gen_range(0..20);
                    }
                }
            }
        }
        cases.push((format!("random {case}"), s));
    }
    // Two equal objects: the one nearer the centre wins.
    let mut s = HoughSpace::<u32>::zeros(&p);
    let c = p.rho_max() as usize;
    for (n, lo, hi) in [(10, c + 9, c + 17), (40, c - 6, c + 2)] {
        for b in lo..=hi {
            s.cells[n * bins + b] = 300;
        }
    }
    cases.push(("two equal".into(), s));
    for (what, space) in cases {
        let max_vote = space
            .cells
            .iter()
            .enumerate()
            .filter(|(i, _)| {
                ((i % bins) as i32 - p.rho_max()).abs() <= p.region.valid_radius as i32
            })
            .map(|(_, &v)| v)
            .max()
            .unwrap_or(0);
        found += check(&p, &Combined { space, max_vote }, &what) as usize;
    }
    assert!(found >= 20, "only {found} random cases had an object");
}
