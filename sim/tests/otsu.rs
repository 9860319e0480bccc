//! Otsu's unit (rust-hdl) against the model's Otsu threshold, frame by frame:
//! the threshold each frame is binarized with and the one it leaves, aborted
//! frames, reset, and the pass within its clock bound.

use perch_hdl::otsu::pass_clocks;
use perch_hdl::{Params, ThresholdMode};
use perch_sim::configs::small_160x120 as small;
use perch_sim::harness::otsu::{run_otsu, OtsuInput};
use perch_sim::model::otsu::{next_threshold, Histogram, Threshold};
use perch_sim::scene::{synthesize, SceneKind};
use perch_sim::Frame;

fn otsu_params() -> Params {
    let mut p = small();
    p.binarize.mode = ThresholdMode::Otsu;
    p
}

fn frames(p: &Params) -> Vec<Frame> {
    let (w, h) = (p.frame.width as usize, p.frame.height as usize);
    let mut v: Vec<Frame> = [
        SceneKind::Dusk,
        SceneKind::Haze,
        SceneKind::Clean,
        SceneKind::EmptySky,
        SceneKind::Noisy,
        SceneKind::ClutterOnly,
    ]
    .iter()
    .enumerate()
    .map(|(i, &k)| synthesize(p, k, i as u64).frame)
    .collect();
    // Flat (no split at all), and two levels too close for the contrast.
    v.push(Frame::filled(w, h, 500));
    let mut close = Frame::filled(w, h, 600);
    close.y.iter_mut().step_by(3).for_each(|y| *y = 560);
    v.push(close);
    v
}

/// The model's thresholds through a sequence: (used, next) per frame.
fn model_chain(p: &Params, inputs: &[OtsuInput]) -> Vec<(Threshold, Threshold)> {
    let mut current = Threshold::configured(p);
    let mut out = vec![];
    for input in inputs {
        match input {
            OtsuInput::Reset => current = Threshold::configured(p),
            OtsuInput::Frame { y, whole } => {
                let f = Frame::new(p.frame.width as usize, p.frame.height as usize, y.clone());
                let used = current;
                if *whole {
                    current = next_threshold(p, &Histogram::of(&f));
                }
                out.push((used, current));
            }
        }
    }
    out
}

fn check(p: &Params, inputs: &[OtsuInput]) {
    let got = run_otsu(p, inputs);
    let want = model_chain(p, inputs);
    assert_eq!(got.len(), want.len());
    for (i, (g, w)) in got.iter().zip(&want).enumerate() {
        assert_eq!((g.used, g.next), *w, "frame {i}");
        assert!(g.cycles <= pass_clocks(p), "frame {i}: {} clocks", g.cycles);
    }
}

#[test]
fn thresholds_equal_the_model_frame_by_frame() {
    let p = otsu_params();
    let inputs: Vec<OtsuInput> = frames(&p)
        .into_iter()
        .map(|f| OtsuInput::Frame {
            y: f.y,
            whole: true,
        })
        .collect();
    let want = model_chain(&p, &inputs);
    // The sequence exercises Otsu's thresholds and both fallbacks (the
    // frame's mean less the contrast, untrusted), each a different value.
    let nexts: Vec<Threshold> = want.iter().map(|w| w.1).collect();
    assert!(nexts.iter().filter(|t| t.trusted).count() >= 4, "{nexts:?}");
    assert_eq!(
        nexts[6],
        Threshold {
            // Every pixel in bin 125: 4·125 − 128.
            value: 372,
            trusted: false
        },
        "flat frame"
    );
    assert_eq!(
        nexts[7],
        Threshold {
            // Bins 150 and 140, two to one: mean bin 146.7, up to 147.
            value: 4 * 147 - 128,
            trusted: false
        },
        "contrast below the minimum"
    );
    check(&p, &inputs);
}

#[test]
fn aborted_frames_and_reset_keep_to_the_model() {
    let p = otsu_params();
    let f = frames(&p);
    let frame = |i: usize, whole| OtsuInput::Frame {
        y: f[i].y.clone(),
        whole,
    };
    // An aborted frame's histogram is cleared and not taken; reset returns
    // the static threshold.
    check(
        &p,
        &[
            frame(0, true),
            frame(1, false),
            frame(2, true),
            OtsuInput::Reset,
            frame(1, true),
            frame(0, true),
        ],
    );
}

#[test]
fn other_bounds_and_no_contrast_floor() {
    let mut p = otsu_params();
    p.binarize.otsu_min = 4;
    p.binarize.otsu_max = 1020;
    p.binarize.otsu_min_contrast = 0;
    p.validate().unwrap();
    let inputs: Vec<OtsuInput> = frames(&p)
        .into_iter()
        .take(5)
        .map(|f| OtsuInput::Frame {
            y: f.y,
            whole: true,
        })
        .collect();
    check(&p, &inputs);
}

#[test]
fn static_mode_never_runs_a_pass() {
    let p = small();
    assert_eq!(p.binarize.mode, ThresholdMode::Static);
    let f = frames(&p);
    let got = run_otsu(
        &p,
        &[OtsuInput::Frame {
            y: f[0].y.clone(),
            whole: true,
        }],
    );
    assert_eq!(got[0].next, Threshold::configured(&p));
    assert_eq!(got[0].cycles, 0, "{got:?}");
}

// ---- Otsu's child blocks, each against its part of the model ----

use perch_hdl::otsu::choice::{BestSplit, ThresholdChoice};
use perch_sim::harness::tick;
use perch_sim::model::otsu::{choose, fallback_of_mean, BestSplit as ModelBest};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rust_hdl::prelude::*;

fn bits_of<const N: usize>(v: u128) -> Bits<N> {
    let mut b = Bits::<N>::default();
    for i in 0..N {
        b = b.replace_bit(i, (v >> i) & 1 == 1);
    }
    b
}

fn value_of<const N: usize>(b: Bits<N>) -> u128 {
    (0..N).map(|i| (b.get_bit(i) as u128) << i).sum()
}

#[test]
fn the_best_split_is_the_models_over_a_passes_candidates() {
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let (mut beats, mut extends, mut zero_den) = (0, 0, 0);
    for _ in 0..40 {
        let mut hw = BestSplit::default();
        hw.connect_all();
        hw.clear.next = true;
        tick(&mut hw, |b| &mut b.clock);
        hw.clear.next = false;
        let mut model = ModelBest::default();
        let (mut d, mut den) = (rng.gen_range(1u128..1 << 20), rng.gen_range(1u128..1 << 30));
        for t in 10..70usize {
            // Repeat the last split now and then (an empty bin ties), or a new one.
            match rng.gen_range(0..10) {
                0..=2 => {}
                3 => den = 0,
                _ => {
                    d = rng.gen_range(0u128..1 << 40);
                    den = rng.gen_range(1u128..1 << 36);
                }
            }
            let before = model;
            let w0 = rng.gen_range(1u128..1 << 19);
            model.offer(t, d, den, w0);
            beats += (model.plateau != before.plateau && model.d != before.d) as usize;
            extends += (model.plateau != before.plateau && model.d == before.d) as usize;
            zero_den += (den == 0) as usize;
            hw.t.next = (t as u64).to_bits();
            hw.d_abs.next = bits_of(d);
            hw.square.next = bits_of(d * d);
            hw.d2.next = bits_of(d * d);
            hw.den.next = bits_of(den);
            hw.w0.next = bits_of(w0);
            hw.start.next = true;
            tick(&mut hw, |b| &mut b.clock);
            hw.start.next = false;
            hw.decide.next = true;
            let mut clocks = 0;
            while !hw.ready.val() {
                tick(&mut hw, |b| &mut b.clock);
                clocks += 1;
                assert!(clocks < 200);
            }
            tick(&mut hw, |b| &mut b.clock);
            hw.decide.next = false;
            let got = hw
                .found
                .val()
                .then(|| (hw.best_t.val().index(), hw.best_last.val().index()));
            assert_eq!(got, model.plateau, "bin {t}");
            if model.plateau.is_some() {
                assert_eq!(value_of(hw.best_d_abs.val()), model.d);
                assert_eq!(value_of(hw.best_den.val()), model.den);
                assert_eq!(value_of(hw.best_w0.val()), model.w0);
            }
        }
    }
    assert!(
        beats > 100 && extends > 50 && zero_den > 100,
        "{beats} beat, {extends} extend, {zero_den} den 0"
    );
}

#[test]
fn the_threshold_choice_is_the_models_split_or_fallback() {
    let p = otsu_params();
    let mut rng = ChaCha8Rng::seed_from_u64(32);
    let mut hw = ThresholdChoice::new(&p);
    hw.connect_all();
    let mut seen = [0usize; 2];
    let mut taken_plain = 0;
    for _ in 0..200 {
        let first = rng.gen_range(20..200usize);
        let last = first + rng.gen_range(0..20);
        let den = rng.gen_range(1u128..1 << 30);
        // |d| about the contrast guard's edge, 4·|d| ≥ contrast·den.
        let edge = p.binarize.otsu_min_contrast as u128 * den / 4;
        let d = (edge as f64 * rng.gen_range(0.8..1.2)) as u128;
        let found = rng.gen_bool(0.8);
        let mean = rng.gen_range(0..256usize);
        let model = ModelBest {
            plateau: found.then_some((first, last)),
            d,
            d2: d * d,
            den,
            w0: 0,
        };
        // The plain split: another, its object class about the plain limit.
        let pfirst = rng.gen_range(20..200usize);
        let plast = pfirst + rng.gen_range(0..20);
        let pden = rng.gen_range(1u128..1 << 30);
        let pedge = p.binarize.otsu_min_contrast as u128 * pden / 4;
        let pd = (pedge as f64 * rng.gen_range(0.8..1.2)) as u128;
        let limit = p.otsu_plain_limit() as f64;
        let plain = ModelBest {
            plateau: rng.gen_bool(0.8).then_some((pfirst, plast)),
            d: pd,
            d2: pd * pd,
            den: pden,
            w0: (limit * rng.gen_range(0.8..1.2)) as u128,
        };
        hw.found.next = found;
        hw.best_t.next = (first as u64).to_bits();
        hw.best_last.next = (last as u64).to_bits();
        hw.best_d_abs.next = bits_of(d);
        hw.best_den.next = bits_of(den);
        hw.plain_found.next = plain.plateau.is_some();
        hw.plain_t.next = (pfirst as u64).to_bits();
        hw.plain_last.next = (plast as u64).to_bits();
        hw.plain_d_abs.next = bits_of(pd);
        hw.plain_den.next = bits_of(pden);
        hw.plain_w0.next = bits_of(plain.w0);
        hw.mean_t.next = (mean as u64).to_bits();
        hw.guard_start.next = true;
        tick(&mut hw, |b| &mut b.clock);
        hw.guard_start.next = false;
        while hw.guard_busy.val() {
            tick(&mut hw, |b| &mut b.clock);
        }
        hw.take.next = true;
        tick(&mut hw, |b| &mut b.clock);
        hw.take.next = false;
        let chosen = choose(&p, &plain, &model);
        let want = match chosen {
            Some(v) => (v, true),
            None => (fallback_of_mean(&p, mean), false),
        };
        let got = (hw.threshold.val().index() as u32, hw.trusted.val());
        assert_eq!(got, want, "{plain:?} {model:?}, mean bin {mean}");
        seen[want.1 as usize] += 1;
        taken_plain += (chosen.is_some()
            && chosen == plain.threshold(&p)
            && chosen != model.threshold(&p)) as usize;
    }
    // Each way out is taken often: the fallback, a split, and the plain
    // split where the limited one would differ.
    assert!(taken_plain > 20, "plain taken {taken_plain}");
    assert!(
        seen[0] > 40 && seen[1] > 40,
        "fallback {}, split {}",
        seen[0],
        seen[1]
    );
}

// ---- The histogram and the pass's sums ----

use perch_hdl::otsu::histogram::Histogram as HistogramRam;
use perch_hdl::otsu::sums::PassSums;
use perch_hdl::OTSU_BINS;
use perch_sim::model::otsu::{candidates, mean_bin};

/// A frame's Y10 values bunched in two groups, so that bins are shared.
fn random_levels(rng: &mut ChaCha8Rng, pixels: usize) -> Vec<u16> {
    (0..pixels)
        .map(|_| {
            let centre = if rng.gen_bool(0.3) { 200 } else { 700 };
            (centre + rng.gen_range(-150i32..150)) as u16
        })
        .collect()
}

#[test]
fn the_histogram_counts_the_models_bins_and_is_empty_behind_the_pass() {
    let p = otsu_params();
    let mut rng = ChaCha8Rng::seed_from_u64(19);
    let mut b = HistogramRam::new(&p);
    b.connect_all();
    for frame in 0..2 {
        let levels = random_levels(&mut rng, 3000);
        // A pixel at most every other clock, as the front half gives them.
        for &y in &levels {
            b.y10.next = (y as u64).to_bits();
            b.count_pixel.next = true;
            tick(&mut b, |b| &mut b.clock);
            b.count_pixel.next = false;
            tick(&mut b, |b| &mut b.clock);
        }
        let model = Histogram::of(&Frame {
            width: levels.len(),
            height: 1,
            y: levels.clone(),
        });
        let (n, s) = model.totals();
        assert_eq!(value_of(b.count.val()), n, "frame {frame}: N");
        assert_eq!(value_of(b.total.val()), s, "frame {frame}: S");
        b.restart.next = true;
        tick(&mut b, |b| &mut b.clock);
        b.restart.next = false;
        assert_eq!(value_of(b.count.val()), 0);
        // The pass: read, take, h(t) on the next clock.
        let mut occupied = 0;
        for t in 0..OTSU_BINS {
            b.t.next = (t as u64).to_bits();
            b.read.next = true;
            tick(&mut b, |b| &mut b.clock);
            b.read.next = false;
            b.take.next = true;
            tick(&mut b, |b| &mut b.clock);
            b.take.next = false;
            assert!(simulate(&mut b, 100));
            assert_eq!(
                value_of(b.h.val()) as u32,
                model.bins[t],
                "frame {frame}, bin {t}"
            );
            occupied += (model.bins[t] > 0) as usize;
        }
        assert!(occupied > 100, "{occupied} bins with pixels");
    }
}

#[test]
fn the_pass_sums_are_the_models_d_den_and_mean_bin_by_bin() {
    let p = otsu_params();
    let range = candidates(&p);
    let mut rng = ChaCha8Rng::seed_from_u64(20);
    for trial in 0..3 {
        let levels = random_levels(&mut rng, 20_000 + 50_000 * trial);
        let model = Histogram::of(&Frame {
            width: levels.len(),
            height: 1,
            y: levels,
        });
        let (n, s) = model.totals();
        let mut b = PassSums::default();
        b.connect_all();
        b.count.next = (n as u64).to_bits();
        b.total.next = (s as u64).to_bits();
        b.start_pass.next = true;
        tick(&mut b, |b| &mut b.clock);
        b.start_pass.next = false;
        let (mut w0, mut s0) = (0u128, 0u128);
        let mut compared = 0;
        for (t, &h) in model.bins.iter().enumerate() {
            b.t.next = (t as u64).to_bits();
            b.h.next = (h as u64).to_bits();
            b.add_bin.next = true;
            tick(&mut b, |b| &mut b.clock);
            b.add_bin.next = false;
            (w0, s0) = (w0 + h as u128, s0 + t as u128 * h as u128);
            if t <= *range.end() {
                let wait = |b: &mut PassSums, busy: fn(&PassSums) -> bool| loop {
                    assert!(simulate(b, 100));
                    if !busy(b) {
                        break;
                    }
                    tick(b, |b| &mut b.clock);
                };
                b.products.next = true;
                tick(&mut b, |b| &mut b.clock);
                b.products.next = false;
                wait(&mut b, |b| b.products_busy.val());
                b.accumulate.next = true;
                tick(&mut b, |b| &mut b.clock);
                b.accumulate.next = false;
                b.square.next = true;
                tick(&mut b, |b| &mut b.clock);
                b.square.next = false;
                wait(&mut b, |b| b.square_busy.val());
                b.keep_square.next = true;
                tick(&mut b, |b| &mut b.clock);
                b.keep_square.next = false;
                assert!(simulate(&mut b, 100));
                let d = (n * s0).abs_diff(s * w0);
                assert_eq!(value_of(b.d_abs.val()), d, "trial {trial}, bin {t}: |d|");
                assert_eq!(value_of(b.d2.val()), d * d, "bin {t}: d²");
                assert_eq!(value_of(b.den.val()), w0 * (n - w0), "bin {t}: den");
                compared += 1;
            }
            b.next_bin.next = true;
            tick(&mut b, |b| &mut b.clock);
            b.next_bin.next = false;
        }
        assert_eq!(compared, range.end() + 1);
        assert!(simulate(&mut b, 100));
        assert_eq!(
            b.mean_t.val().index(),
            mean_bin(&model),
            "trial {trial}: the mean bin"
        );
    }
}

/// A cloudy sky's three brightness classes: a dark bar (4 % of the frame),
/// blue sky (60 %) and white cloud (36 %), each with a little spread.
fn three_classes(p: &Params) -> Frame {
    let (w, h) = (p.frame.width as usize, p.frame.height as usize);
    let y = (0..w * h)
        .map(|i| {
            let (col, row) = (i % w, i / w);
            let spread = ((col * 7 + row * 13) % 9) as u16 * 4;
            if col < w / 25 {
                100 + spread
            } else if row < h * 36 / 100 {
                800 + spread
            } else {
                480 + spread
            }
        })
        .collect();
    Frame::new(w, h, y)
}

#[test]
fn the_object_limit_keeps_the_split_below_the_sky_in_model_and_unit() {
    let limited = otsu_params();
    let mut plain = otsu_params();
    plain.binarize.otsu_object_max = 1.0;
    let f = three_classes(&limited);
    let of = |p: &Params| next_threshold(p, &Histogram::of(&f));
    // Plain Otsu splits sky from cloud (the whole sky object); limited to a
    // tenth of the frame, the split lies between the bar and the sky.
    let (a, b) = (of(&plain), of(&limited));
    assert!(a.trusted && b.trusted, "{a:?} {b:?}");
    assert!((516..=800).contains(&a.value), "plain {a:?}");
    assert!((136..=480).contains(&b.value), "limited {b:?}");
    // The unit follows the model under each setting, so a unit that ignored
    // the limit (or applied it where it is off) would fail one of them.
    for p in [&limited, &plain] {
        let inputs = vec![
            OtsuInput::Frame {
                y: f.y.clone(),
                whole: true,
            },
            OtsuInput::Frame {
                y: f.y.clone(),
                whole: true,
            },
        ];
        check(p, &inputs);
    }
}

/// Two thick bars together (15 % of the frame) under a clear sky: more than
/// the object limit covers, far less than a sky.
fn thick_bars(p: &Params) -> Frame {
    let (w, h) = (p.frame.width as usize, p.frame.height as usize);
    let y = (0..w * h)
        .map(|i| {
            let (col, row) = (i % w, i / w);
            let spread = ((col * 7 + row * 13) % 9) as u16 * 4;
            if col < w * 15 / 100 {
                100 + spread
            } else {
                600 + spread
            }
        })
        .collect();
    Frame::new(w, h, y)
}

#[test]
fn the_plain_split_is_taken_when_its_object_class_is_a_bars_not_a_skys() {
    let hybrid = otsu_params();
    assert_eq!(hybrid.binarize.otsu_plain_max, 0.20);
    let mut limited = otsu_params();
    limited.binarize.otsu_plain_max = 0.0;
    let bars = thick_bars(&hybrid);
    let of = |p: &Params, f: &Frame| next_threshold(p, &Histogram::of(f));
    // Two thick bars: the plain split (15 % object) lies between bars and
    // sky; limited to a tenth it falls inside the bars' own spread.
    let (a, b) = (of(&hybrid, &bars), of(&limited, &bars));
    assert!(a.trusted && b.trusted, "{a:?} {b:?}");
    assert!((136..=600).contains(&a.value), "hybrid {a:?}");
    assert!(b.value <= 136, "limited {b:?}");
    // Under clouds the plain split's class is the whole sky (64 %): the
    // limited split is taken with the hybrid on as with it off.
    let clouds = three_classes(&hybrid);
    assert_eq!(of(&hybrid, &clouds), of(&limited, &clouds));
    assert!((136..=480).contains(&of(&hybrid, &clouds).value));
    // The unit follows the model with the hybrid on and off.
    for p in [&hybrid, &limited] {
        let inputs: Vec<OtsuInput> = [&bars, &clouds, &bars]
            .iter()
            .map(|f| OtsuInput::Frame {
                y: f.y.clone(),
                whole: true,
            })
            .collect();
        check(p, &inputs);
    }
}

/// Rendered frames of the committed sample (`sim/tests/data/rendered`),
/// averaged down to the unit's frame size: a steel bar, a bright plastic
/// one and two bars under clouds, overcast, dusk and an empty cloudy sky.
#[test]
fn rendered_skies_give_the_models_thresholds_in_the_unit() {
    let p = otsu_params();
    let sample = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/rendered");
    let names = [
        "steel-016",
        "plastic-016",
        "two-bars-016",
        "overcast-016",
        "dusk-017",
        "empty-sky-016",
    ];
    let inputs: Vec<OtsuInput> = names
        .iter()
        .map(|n| {
            let full = Frame::load(&sample.join(format!("{n}.png")), &Params::default()).unwrap();
            let f = full
                .block_average(p.frame.width as usize, p.frame.height as usize)
                .unwrap();
            OtsuInput::Frame {
                y: f.y,
                whole: true,
            }
        })
        .collect();
    // Skies with different thresholds, so a unit stuck on one would fail.
    let nexts: std::collections::BTreeSet<u32> =
        model_chain(&p, &inputs).iter().map(|w| w.1.value).collect();
    assert!(nexts.len() >= 5, "{nexts:?}");
    check(&p, &inputs);
}
