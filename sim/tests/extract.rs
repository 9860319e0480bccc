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

// ---- The extractor's child blocks, each against its part of the model ----

use perch_hdl::arith::SignedDivider;
use perch_hdl::extract::rules::GlobalRules;
use perch_hdl::extract::run::{RowWinner, RunDetector};
use perch_sim::harness::tick;
use perch_sim::model::extract::{div_round, row_runs, row_winner, tip_table, GlobalObject, Run};
use rust_hdl::prelude::*;

/// `block` with its inputs settled, before the next clock edge.
fn settle<B: Block>(block: &mut B) {
    assert!(simulate(block, 1000), "logic did not settle");
}

fn bits16(v: i64) -> Bits<16> {
    ((v as u64) & 0xFFFF).to_bits()
}

fn signed32(b: Bits<32>) -> i64 {
    b.index() as u32 as i32 as i64
}

/// A random row of cells with set stretches (density `fill` per stretch start).
fn random_row(rng: &mut ChaCha8Rng, bins: usize, fill: f64) -> Vec<bool> {
    let mut row = vec![false; bins];
    let mut b = 0;
    while b < bins {
        if rng.gen_bool(fill) {
            let len = rng.gen_range(1..12);
            row[b..(b + len).min(bins)].fill(true);
            b += len;
        }
        b += rng.gen_range(1..4);
    }
    row
}

/// The runs the run detector closes over one row, as (tip, tail).
fn detected_runs(p: &Params, rows: [&[bool]; 3]) -> Vec<(i32, i32)> {
    let mut b = RunDetector::new(p);
    b.connect_all();
    b.clear.next = true;
    tick(&mut b, |b| &mut b.clock);
    b.clear.next = false;
    let mut runs = Vec::new();
    let record = |b: &mut RunDetector, runs: &mut Vec<(i32, i32)>| {
        settle(b);
        if b.cand.val() {
            runs.push((
                b.cand_tip.val().index() as i32,
                b.cand_tail.val().index() as i32,
            ));
        }
        tick(b, |b| &mut b.clock);
    };
    b.shift.next = true;
    b.step.next = true;
    for bin in (0..rows[1].len()).rev() {
        b.bin.next = (bin as u64).to_bits();
        b.above.next = rows[0][bin];
        b.here.next = rows[1][bin];
        b.below.next = rows[2][bin];
        record(&mut b, &mut runs);
    }
    b.shift.next = false;
    b.step.next = false;
    b.close.next = true;
    record(&mut b, &mut runs);
    runs
}

#[test]
fn the_run_detector_closes_the_models_runs_of_a_row() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let tips = tip_table();
    let (mut rows_seen, mut runs_seen, mut gapped) = (0, 0, 0);
    for max_gap in [0, 1, 3] {
        let mut p = small();
        p.extract.max_gap_bins = max_gap;
        let bins = p.rho_bins();
        for _ in 0..50 {
            let rows: Vec<Vec<bool>> = (0..3).map(|_| random_row(&mut rng, bins, 0.4)).collect();
            let rows = [&rows[0][..], &rows[1][..], &rows[2][..]];
            let want = row_runs(&p, &tips, rows);
            assert_eq!(detected_runs(&p, rows), want, "max gap {max_gap}");
            rows_seen += 1;
            runs_seen += want.len();
            gapped += want
                .iter()
                .filter(|&&(t, l)| (l..=t).any(|b| !rows[1][b as usize]))
                .count();
        }
    }
    assert_eq!(rows_seen, 150);
    assert!(runs_seen > 200, "{runs_seen} runs");
    assert!(gapped > 20, "{gapped} runs bridge a gap");
}

#[test]
fn the_row_winner_is_the_models_among_the_rows_runs() {
    let p = small();
    let bins = p.rho_bins() as i32;
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let (mut won, mut none) = (0, 0);
    for _ in 0..300 {
        // Runs in scan order (tips from the top down), some out of range.
        let mut runs = Vec::new();
        let mut at = bins - 1 - rng.gen_range(0..8);
        while at > 0 && runs.len() < 6 {
            let len = rng
                .gen_range(1..=p.region.bar_diameter_max as i32 + 4)
                .min(at + 1);
            runs.push((at, at - len + 1));
            at -= len + rng.gen_range(1..20);
        }
        let mut b = RowWinner::new(&p);
        b.connect_all();
        b.clear.next = true;
        tick(&mut b, |b| &mut b.clock);
        b.clear.next = false;
        for &(tip, tail) in &runs {
            b.cand.next = true;
            b.cand_tip.next = (tip as u64).to_bits();
            b.cand_tail.next = (tail as u64).to_bits();
            tick(&mut b, |b| &mut b.clock);
            b.cand.next = false;
            for _ in 0..rng.gen_range(0..3) {
                tick(&mut b, |b| &mut b.clock);
            }
        }
        for _ in 0..3 {
            tick(&mut b, |b| &mut b.clock);
        }
        let got = (b.length.val().index() > 0).then(|| Run {
            tip: b.tip.val().index() as i32,
            tail: b.tip.val().index() as i32 - b.length.val().index() as i32 + 1,
            centre2: b.centre2.val().index() as u16 as i16 as i32,
        });
        let want = row_winner(&p, &runs);
        assert_eq!(got, want, "{runs:?}");
        if let Some(w) = want {
            assert_eq!(b.centre2_abs.val().index() as i32, w.centre2.abs());
            won += 1;
        } else {
            none += 1;
        }
    }
    assert!(
        won > 100 && none > 20,
        "{won} rows with a winner, {none} without"
    );
}

#[test]
fn the_global_rules_are_the_models_over_a_frames_rows() {
    let p = small();
    let p_q8 = p.blunt_gain_q8();
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let (mut joined, mut replaced) = (0, 0);
    for _ in 0..60 {
        let mut b = GlobalRules::default();
        b.connect_all();
        b.clear.next = true;
        tick(&mut b, |b| &mut b.clock);
        b.clear.next = false;
        let mut model = GlobalObject::default();
        for n in -(perch_hdl::WRAP_ROWS as i64)..p.angles() as i64 {
            // Few tips and lengths, so blunt tips and ties happen.
            let Some(local) = rng.gen_bool(0.85).then(|| {
                let tip = 40 + rng.gen_range(0..2);
                let len = rng.gen_range(6..9);
                let tail = tip - len + 1;
                Run {
                    tip,
                    tail,
                    centre2: tip + tail - 2 * p.rho_max(),
                }
            }) else {
                continue;
            };
            let blunt_ok = model.blunt_enough(local.length(), p_q8);
            let before = model;
            model.take_row(n, local, blunt_ok);
            let joins = model.count > before.count && before.count > 0;
            let replaces = model.count == 1 && model != before;
            joined += joins as usize;
            replaced += replaces as usize;
            // The row's winner holds for a clock before `take`, as in the
            // extractor (the drain before RowEnd).
            b.row_n.next = bits16(n);
            b.loc_len.next = (local.length() as u64).to_bits();
            b.loc_tip.next = (local.tip as u64).to_bits();
            b.loc_c2.next = bits16(local.centre2 as i64);
            b.loc_abs.next = (local.centre2.unsigned_abs() as u64).to_bits();
            b.blunt_ok.next = blunt_ok;
            tick(&mut b, |b| &mut b.clock);
            b.take.next = true;
            settle(&mut b);
            // The blunt product is made again for a new object or a longer blunt tip.
            let grew = replaces || joins && model.length > before.length;
            assert_eq!(b.grew.val(), grew, "row {n}");
            tick(&mut b, |b| &mut b.clock);
            b.take.next = false;
            let got = (
                b.length.val().index() as u32,
                b.count.val().index() as u32,
                signed32(b.sum_n.val()),
                signed32(b.sum_c2.val()),
            );
            let want = (model.length, model.count, model.sum_n, model.sum_c2);
            assert_eq!(got, want, "row {n}");
        }
    }
    assert!(
        joined > 30 && replaced > 100,
        "{joined} rows joined, {replaced} replaced"
    );
}

#[test]
fn the_signed_divider_rounds_as_the_models_average() {
    let mut b = SignedDivider::default();
    b.connect_all();
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    let mut negative = 0;
    for _ in 0..400 {
        let (sum, count) = (
            rng.gen_range(-(1i64 << 20)..1 << 20),
            rng.gen_range(1i64..200),
        );
        negative += (sum < 0) as usize;
        // The extractor's operands: floor((2·sum + count) / (2·count)).
        b.num.next = (((2 * sum + count) as u64) & 0xFFFF_FFFF).to_bits();
        b.den.next = ((2 * count) as u64).to_bits();
        b.start.next = true;
        tick(&mut b, |b| &mut b.clock);
        b.start.next = false;
        let mut clocks = 0;
        while b.busy.val() {
            tick(&mut b, |b| &mut b.clock);
            clocks += 1;
        }
        assert_eq!(clocks, 32);
        assert_eq!(
            signed32(b.quotient.val()),
            div_round(sum, count),
            "{sum} / {count}"
        );
    }
    assert!(negative > 150, "{negative} negative sums");
}

// ---- The passes, the cells' neighbours and the averages ----

use perch_hdl::extract::average::Averages;
use perch_hdl::extract::pass::{CellNeighbours, PassAddress};
use perch_hdl::front_half::EXT_LATENCY;
use perch_hdl::{IDX_FRAC, OUTER_BASE, WRAP_ROWS};
use perch_sim::model::extract::{averaged, virtual_row};
use std::collections::VecDeque;

/// One pass as `PassAddress` issues it: (row m, mirrored) for each cell, in
/// issue order, with the pass's measuring, row n and last flags.
fn issued_pass(b: &mut PassAddress, p: &Params) -> (Vec<(usize, usize)>, bool, i64, bool) {
    let half = p.half_angles();
    let bins = p.rho_bins();
    let mut cells = vec![];
    settle(b);
    let (measuring, row_n, last) = (
        b.measuring.val(),
        b.row_n.val().index() as u16 as i16 as i64,
        b.last_pass.val(),
    );
    while b.issuing.val() {
        let m = b.ext_slice.val().index() + if b.ext_upper.val() { half } else { 0 };
        let addr = b.ext_addr.val().index() as u64;
        assert_ne!(addr & OUTER_BASE, 0, "the combined space is the outer area");
        let read = (addr & (OUTER_BASE - 1)) as usize;
        let bin = b.bin.val().index();
        assert!(read < bins && bin < bins);
        cells.push((m, read));
        // The read address is the bin, or the bin mirrored.
        assert!(read == bin || read == bins - 1 - bin);
        tick(b, |b| &mut b.clock);
        settle(b);
        assert!(cells.len() <= bins, "a pass issues each bin once");
    }
    (cells, measuring, row_n, last)
}

#[test]
fn the_pass_address_reads_the_models_virtual_rows() {
    for p in [small(), Params::default()] {
        let k = p.angles() as i64;
        let bins = p.rho_bins();
        let mut b = PassAddress::new(&p);
        b.connect_all();
        b.first_pass.next = true;
        tick(&mut b, |b| &mut b.clock);
        b.first_pass.next = false;
        let (mut passes, mut mirrored) = (0, 0);
        let mut v = -(WRAP_ROWS as i64) - 1;
        loop {
            let (cells, measuring, row_n, last) = issued_pass(&mut b, &p);
            // The model's virtual row v: bank v mod K, reversed on odd turns.
            let m = v.rem_euclid(k) as usize;
            let reversed = v.div_euclid(k) % 2 != 0;
            let want: Vec<(usize, usize)> = (0..bins)
                .rev()
                .map(|bin| (m, if reversed { bins - 1 - bin } else { bin }))
                .collect();
            assert_eq!(cells, want, "pass v = {v}");
            // The cells of row v as read equal the model's virtual row.
            let set: Vec<bool> = (0..k as usize * bins)
                .map(|i| i % 7 == i / bins % 5)
                .collect();
            let row = virtual_row(&set, k, bins, v);
            for (bin, &(m, read)) in (0..bins).rev().zip(&cells) {
                assert_eq!(set[m * bins + read], row[bin], "v {v} bin {bin}");
            }
            assert_eq!(measuring, v >= -(WRAP_ROWS as i64) + 1, "v {v}");
            assert_eq!(row_n, v - 1);
            assert_eq!(last, v == k);
            passes += 1;
            mirrored += reversed as usize;
            b.next_pass.next = true;
            tick(&mut b, |b| &mut b.clock);
            b.next_pass.next = false;
            if last {
                break;
            }
            v += 1;
        }
        settle(&mut b);
        assert!(!b.issuing.val(), "no pass after v = K");
        assert_eq!(passes, k + WRAP_ROWS as i64 + 2, "passes −5..=K");
        assert_eq!(mirrored, WRAP_ROWS + 2, "rows −5..−1 and K mirrored");
    }
}

#[test]
fn cell_neighbours_are_each_cell_in_rows_n_minus_1_n_and_n_plus_1() {
    let p = small();
    let bins = p.rho_bins();
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let threshold = 40u64;
    let rows: Vec<Vec<u64>> = (0..12)
        .map(|_| (0..bins).map(|_| rng.gen_range(0..80)).collect())
        .collect();
    let mut b = CellNeighbours::default();
    b.connect_all();
    b.threshold.next = threshold.to_bits();
    let set = |r: usize, bin: usize| rows[r][bin] >= threshold;
    let (mut checked, mut set_cells) = (0, [0; 3]);
    for (r, row) in rows.iter().enumerate() {
        // Each bin from the highest down, as a pass issues them, the port's
        // count arriving `EXT_LATENCY` clocks after its address.
        let mut in_flight: VecDeque<Option<usize>> =
            VecDeque::from(vec![None; EXT_LATENCY as usize]);
        let issue: Vec<Option<usize>> = (0..bins).rev().map(Some).chain([None; 8]).collect();
        for cell in issue {
            b.issuing.next = cell.is_some();
            b.bin.next = (cell.unwrap_or(0) as u64).to_bits();
            in_flight.push_back(cell);
            let arriving = in_flight.pop_front().unwrap();
            b.ext_data.next = arriving.map_or(0, |c| row[c]).to_bits();
            settle(&mut b);
            if b.valid.val() {
                let bin = b.at_bin.val().index();
                assert_eq!(
                    Some(bin),
                    arriving,
                    "the data stage's cell is the arriving one"
                );
                let got = [b.above.val(), b.here.val(), b.below.val()];
                let want = [
                    r >= 2 && set(r - 2, bin),
                    r >= 1 && set(r - 1, bin),
                    set(r, bin),
                ];
                assert_eq!(got, want, "row {r} bin {bin}");
                for (n, &s) in set_cells.iter_mut().zip(&got) {
                    *n += s as usize;
                }
                checked += 1;
            }
            tick(&mut b, |b| &mut b.clock);
        }
    }
    assert_eq!(checked, rows.len() * bins, "every cell of every pass");
    assert!(
        set_cells.iter().all(|&n| n > bins),
        "set cells seen: {set_cells:?}"
    );
}

#[test]
fn the_averages_are_the_models_with_the_angle_wrap() {
    let p = Params::default();
    let k = p.angles() as i64;
    let mut b = Averages::new(&p);
    b.connect_all();
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let (mut wrapped, mut none) = (0, 0);
    for trial in 0..200 {
        let count: i64 = if trial % 10 == 0 {
            0
        } else {
            rng.gen_range(1..60)
        };
        // Rows n near the wrap (−4..3, so that about half average below 0),
        // centres (2·centre) within ±2·bins.
        let sum_n: i64 = (0..count).map(|_| rng.gen_range(-4..4)).sum();
        let sum_c2: i64 = (0..count).map(|_| rng.gen_range(-200..200)).sum();
        b.count.next = (count as u64).to_bits();
        b.sum_n.next = ((sum_n as u64) & 0xFFFF_FFFF).to_bits();
        b.sum_c2.next = ((sum_c2 as u64) & 0xFFFF_FFFF).to_bits();
        b.start.next = true;
        tick(&mut b, |b| &mut b.clock);
        b.start.next = false;
        let mut clocks = 0;
        loop {
            settle(&mut b);
            let done = b.done.val();
            tick(&mut b, |b| &mut b.clock);
            clocks += 1;
            assert!(clocks < 200, "the averages never finished");
            if done {
                break;
            }
        }
        settle(&mut b);
        if count == 0 {
            assert!(!b.found.val(), "no rows, nothing found");
            none += 1;
            continue;
        }
        let (index_q, rho_q) = averaged(k, count, sum_n, sum_c2);
        assert!(b.found.val());
        assert_eq!(b.index_q.val().index() as u32, index_q, "{sum_n} / {count}");
        assert_eq!(
            b.rho_q.val().index() as u16 as i16 as i32,
            rho_q,
            "{sum_c2} / {count}"
        );
        wrapped += (sum_n < 0 && div_round(sum_n << IDX_FRAC, count) < 0) as usize;
    }
    assert_eq!(none, 20);
    assert!(wrapped > 10, "{wrapped} indices below 0 wrapped");
}
