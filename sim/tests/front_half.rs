//! The front-half hardware against the golden model, cell for cell.

use perch_hdl::front_half::PhaseLengths;
use perch_sim::configs::{reduced, small_160x120};
use perch_sim::harness::front_half::FrontHalfSim;
use perch_sim::model::{add_suppress, binarize, hough};
use perch_sim::scene::{synthesize, SceneKind};

#[test]
fn front_half_equals_the_model_on_scenes_frame_after_frame() {
    let p = small_160x120();
    let mut hw = FrontHalfSim::new(&p);
    let t = std::time::Instant::now();
    for (kind, seed) in [(SceneKind::Clutter, 1), (SceneKind::TwoBars, 2)] {
        let scene = synthesize(&p, kind, seed);
        let got = hw.run_frame(&scene.frame);
        let classes = binarize::classify(&p, &scene.frame, p.binarize.y_threshold);
        let spaces = hough::vote(&p, &classes);
        let combined = add_suppress::add_suppress(&p, &spaces);
        assert_eq!(got.spaces.inner, spaces.inner, "{kind:?}: inner space");
        assert_eq!(got.spaces.outer, spaces.outer, "{kind:?}: outer space");
        assert_eq!(
            got.combined, combined,
            "{kind:?}: after addition and suppression"
        );
        assert!(!got.frame_error);
        assert_eq!(got.pixel_cycles, 2 * 160 * 120);
        assert_eq!(got.post_frame_cycles, PhaseLengths::new(&p).to_result());
        assert_eq!(got.clear_cycles, PhaseLengths::new(&p).clear);
    }
    println!("{} cycles in {:?}", hw.cycles, t.elapsed());

    // A frame cut short by the capture is void, and leaves the banks clean:
    // the next frame still equals the model.
    let broken = synthesize(&p, SceneKind::Clean, 4);
    assert!(hw.run_aborted(&broken.frame, 50).frame_error);
    let scene = synthesize(&p, SceneKind::Specular, 5);
    let got = hw.run_frame_read_back(&scene.frame);
    let spaces = hough::vote(
        &p,
        &binarize::classify(&p, &scene.frame, p.binarize.y_threshold),
    );
    let combined = add_suppress::add_suppress(&p, &spaces);
    assert!(!got.frame_error);
    assert_eq!(got.spaces, spaces);
    assert_eq!(got.combined, combined);
    // What the extraction will read: the combined space, written back by the scan.
    assert_eq!(got.read_back.as_ref(), Some(&combined.space));
}

#[test]
fn front_half_at_the_default_angle_count_saturating_on_an_all_dark_frame() {
    // K = 202 (ε = 2^-6) on an 80x60 frame; 4-bit counters so they saturate.
    // The all-dark frame votes every pixel: frame corners, |ρ| up to rho_max,
    // the same cell on consecutive clocks everywhere.
    let mut p = reduced(80, 60, 12, 6);
    p.hough.vote_bits = 4;
    p.extract.hough_floor = 16;
    p.validate().unwrap();
    assert_eq!(p.angles(), 202);
    let mut hw = FrontHalfSim::new(&p);
    let frames = [
        perch_sim::Frame::filled(80, 60, 0),
        synthesize(&p, SceneKind::Noisy, 3).frame,
    ];
    for frame in &frames {
        let got = hw.run_frame(frame);
        let spaces = hough::vote(&p, &binarize::classify(&p, frame, p.binarize.y_threshold));
        assert_eq!(got.spaces, spaces);
        assert_eq!(got.combined, add_suppress::add_suppress(&p, &spaces));
    }
}

// ---- The front half's child blocks ----

use perch_hdl::front_half::sequencer::{InnerCover, PhaseSequencer};
use perch_hdl::front_half::{lower_slices, Phase, MUX_LATENCY};
use perch_hdl::pipeline_slice::READ_LATENCY;
use perch_sim::harness::tick;
use perch_sim::model::Refusal;
use rand::{Rng, SeedableRng};
use rust_hdl::prelude::*;

/// Clocks `s` until its phase is not `phase`, returning how many it stayed.
fn stay(s: &mut PhaseSequencer, phase: Phase, reads: &mut Vec<(usize, bool, usize, bool)>) -> u64 {
    let mut clocks = 0;
    while s.phase.val() == phase {
        // With no pixel taken the two next phases are one.
        assert_eq!(
            s.phase_next_no_eof.val(),
            s.phase_next.val(),
            "in {phase:?}"
        );
        tick(s, |s| &mut s.clock);
        clocks += 1;
        assert!(clocks < 1 << 20, "stuck in {phase:?}");
        if s.read_valid.val() {
            reads.push((
                s.slot.val().index(),
                s.read_upper.val(),
                s.read_bin.val().index(),
                s.read_outer.val(),
            ));
        }
    }
    clocks
}

#[test]
fn the_sequencer_runs_the_phases_for_their_lengths_and_reads_every_cell_once() {
    for p in [small_160x120(), reduced(80, 60, 12, 6)] {
        let len = PhaseLengths::new(&p);
        let mut s = PhaseSequencer::new(&p);
        s.connect_all();
        tick(&mut s, |s| &mut s.clock);
        // A frame: its first pixel, some more, its last.
        s.accept.next = true;
        s.pix_sof.next = true;
        tick(&mut s, |s| &mut s.clock);
        s.pix_sof.next = false;
        assert!(s.frame_open.val());
        tick(&mut s, |s| &mut s.clock);
        s.pix_eof.next = true;
        // The last pixel's clock: the next phase is Drain, and Vote had no
        // pixel been taken.
        assert!(simulate(&mut s, 100));
        assert_eq!(s.phase_next.val(), Phase::Drain);
        assert_eq!(s.phase_next_no_eof.val(), Phase::Vote);
        tick(&mut s, |s| &mut s.clock);
        s.accept.next = false;
        s.pix_eof.next = false;
        let mut reads = Vec::new();
        assert_eq!(stay(&mut s, Phase::Drain, &mut reads), len.drain);
        assert_eq!(stay(&mut s, Phase::Scan, &mut reads), len.scan);
        assert_eq!(stay(&mut s, Phase::Reduce, &mut reads), len.reduce);
        assert!(s.frame_done.val() && !s.aborted.val());
        for _ in 0..5 {
            tick(&mut s, |s| &mut s.clock);
        }
        assert_eq!(s.phase.val(), Phase::Hold, "held until released");
        s.release_banks.next = true;
        tick(&mut s, |s| &mut s.clock);
        s.release_banks.next = false;
        assert_eq!(stay(&mut s, Phase::Clear, &mut reads), len.clear);
        assert_eq!(s.phase.val(), Phase::Vote);
        // The vote leaves the counter at 0 (the vote's own branches do not
        // set it: the drain counts from here).
        assert_eq!(s.counter.val().index(), 0, "counter in the vote");
        // Every slot, angle n then K/2 + n, each bin's inner cell then outer.
        let bins = p.rho_bins();
        let want: Vec<_> = (0..lower_slices(&p))
            .flat_map(|slot| [false, true].map(move |u| (slot, u)))
            .flat_map(|(slot, u)| (0..2 * bins).map(move |r| (slot, u, r / 2, r % 2 == 1)))
            .collect();
        assert_eq!(reads.len(), lower_slices(&p) * 4 * bins);
        assert_eq!(reads, want);

        // An abort of an open frame voids its pass; a reset when idle does nothing.
        s.accept.next = true;
        s.pix_sof.next = true;
        tick(&mut s, |s| &mut s.clock);
        s.accept.next = false;
        s.pix_sof.next = false;
        s.abort.next = true;
        tick(&mut s, |s| &mut s.clock);
        s.abort.next = false;
        assert_eq!(s.phase.val(), Phase::Drain);
        for phase in [Phase::Drain, Phase::Scan, Phase::Reduce] {
            stay(&mut s, phase, &mut reads);
        }
        assert!(s.frame_done.val() && s.aborted.val());
        s.release_banks.next = true;
        tick(&mut s, |s| &mut s.clock);
        s.release_banks.next = false;
        stay(&mut s, Phase::Clear, &mut reads);
        s.reset.next = true;
        tick(&mut s, |s| &mut s.clock);
        s.reset.next = false;
        assert_eq!(s.phase.val(), Phase::Vote);
        assert_eq!(s.counter.val().index(), 0, "counter in the vote");
    }
}

#[test]
fn the_inner_cover_counts_inner_object_pixels_and_refuses_as_the_model() {
    let mut p = small_160x120();
    p.region.bar_diameter_max = 6;
    let limit = p.bar_cover_limit();
    let mut b = InnerCover::new(&p);
    b.connect_all();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
    let mut seen = [0usize; 4];
    for _ in 0..80 {
        let (mut count, trusted) = (0u32, rng.gen_bool(0.5));
        // Around the limit: a frame's pixels, some counted, some object, some inner.
        let pixels = rng.gen_range(0..4 * limit as usize + 8);
        for _ in 0..pixels {
            let (c, o, i) = (rng.gen_bool(0.9), rng.gen_bool(0.7), rng.gen_bool(0.7));
            count += (c && o && i) as u32;
            b.counting.next = c;
            b.object.next = o;
            b.inner.next = i;
            tick(&mut b, |b| &mut b.clock);
        }
        // The latch comes after the drain: a clock at least after the last pixel.
        b.counting.next = false;
        tick(&mut b, |b| &mut b.clock);
        b.trusted.next = trusted;
        b.latch.next = true;
        tick(&mut b, |b| &mut b.clock);
        b.latch.next = false;
        let want = Refusal {
            untrusted: !trusted,
            crowded: count > limit,
        };
        assert_eq!(b.inner_objects.val().index() as u32, count);
        assert_eq!(b.refusal.val().index() as u32, want.bits());
        seen[want.bits() as usize] += 1;
    }
    assert!(seen.iter().all(|&n| n >= 8), "each refusal: {seen:?}");
}

// ---- The banks' addresses and the two lanes ----

use perch_hdl::cell_address;
use perch_hdl::front_half::addresses::BankAddresses;
use perch_hdl::front_half::lanes::ScanLanes;
use perch_hdl::OUTER_BASE;
use perch_sim::model::hough::{HoughSpace, HoughSpaces};
use rand_chacha::ChaCha8Rng;
use std::collections::{BTreeSet, VecDeque};

#[test]
fn bank_addresses_are_the_layouts_cells_for_the_scan_the_port_and_the_clear() {
    let p = small_160x120();
    let bins = p.rho_bins();
    let mut s = PhaseSequencer::new(&p);
    let mut a = BankAddresses::default();
    s.connect_all();
    a.connect_all();
    // One clock of both: the addresses register what the sequencer will
    // show after it (its next counter, half and phase), then the clear
    // address follows its counter.
    let follow = |s: &mut PhaseSequencer, a: &mut BankAddresses| {
        assert!(simulate(s, 100));
        a.counter_next.next = s.counter_next.val();
        a.upper_next.next = s.upper_next.val();
        a.hold_next.next = s.phase_next.val() == Phase::Hold;
        assert!(simulate(a, 100));
        tick(s, |s| &mut s.clock);
        tick(a, |a| &mut a.clock);
        a.counter.next = s.counter.val();
        assert!(simulate(a, 100));
    };
    // A one-pixel frame, then the scan: each read is its cell's address.
    s.accept.next = true;
    s.pix_sof.next = true;
    s.pix_eof.next = true;
    follow(&mut s, &mut a);
    s.accept.next = false;
    s.pix_sof.next = false;
    s.pix_eof.next = false;
    // The sequencer names each read a clock after it is issued.
    let mut scanned = 0;
    let mut issued = a.read_address.val().index();
    while s.phase.val() != Phase::Hold {
        if s.read_valid.val() {
            let want = cell_address(
                s.read_upper.val(),
                s.read_outer.val(),
                s.read_bin.val().index(),
            );
            assert_eq!(issued, want, "scan read {scanned}");
            scanned += 1;
        }
        issued = a.read_address.val().index();
        follow(&mut s, &mut a);
    }
    assert_eq!(scanned, lower_slices(&p) * 4 * bins);
    // Hold: the port's address, a clock later.
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    for _ in 0..50 {
        let (upper, outer, bin) = (rng.gen_bool(0.5), rng.gen_bool(0.5), rng.gen_range(0..bins));
        a.ext_addr.next = ((bin + if outer { OUTER_BASE as usize } else { 0 }) as u64).to_bits();
        a.ext_upper.next = upper;
        follow(&mut s, &mut a);
        assert_eq!(
            a.read_address.val().index(),
            cell_address(upper, outer, bin)
        );
    }
    // The clear pass zeroes every cell once.
    s.release_banks.next = true;
    follow(&mut s, &mut a);
    s.release_banks.next = false;
    let mut cleared = BTreeSet::new();
    while s.phase.val() == Phase::Clear {
        assert!(
            cleared.insert(a.clear_address.val().index()),
            "a cell cleared twice"
        );
        follow(&mut s, &mut a);
    }
    let every: BTreeSet<usize> = [false, true]
        .into_iter()
        .flat_map(|u| [false, true].map(move |o| (u, o)))
        .flat_map(|(u, o)| (0..bins).map(move |b| cell_address(u, o, b)))
        .collect();
    assert_eq!(cleared, every);
}

#[test]
fn scan_lanes_write_the_models_combined_cells_and_keep_the_larger_maximum() {
    let p = small_160x120();
    let bins = p.rho_bins();
    let lower = lower_slices(&p);
    let mut rng = ChaCha8Rng::seed_from_u64(18);
    let mut bigger_hi = 0;
    for trial in 0..6 {
        // Angle 0 for the lower lane, angle `lower` for the upper; votes
        // around T_in so that both sides of the suppression occur.
        let mut spaces = HoughSpaces {
            inner: HoughSpace::<u16>::zeros(&p),
            outer: HoughSpace::<u16>::zeros(&p),
        };
        let t_in = p.t_in() as u16;
        for n in [0, lower] {
            for b in 0..bins {
                spaces.inner.cells[n * bins + b] = rng.gen_range(0..2 * t_in + 4);
                spaces.outer.cells[n * bins + b] = rng.gen_range(0..400);
            }
        }
        let want = add_suppress::add_suppress(&p, &spaces);
        let mut l = ScanLanes::new(&p);
        l.connect_all();
        l.start_maxima.next = true;
        tick(&mut l, |l| &mut l.clock);
        l.start_maxima.next = false;
        // The sequencer's reads (each bin's inner cell, then its outer), the
        // banks' data (the read, then the multiplexers' registers) after each.
        let reads: Vec<Option<(usize, bool)>> = (0..2 * bins)
            .map(|r| Some((r / 2, r % 2 == 1)))
            .chain([None; 7])
            .collect();
        let mut earlier: VecDeque<Option<(usize, bool)>> =
            VecDeque::from(vec![None; (READ_LATENCY + MUX_LATENCY) as usize - 1]);
        let mut writes = [vec![], vec![]];
        for read in reads {
            l.read_valid.next = read.is_some();
            let (bin, outer) = read.unwrap_or((0, false));
            l.read_bin.next = (bin as u64).to_bits();
            l.read_outer.next = outer;
            let last = earlier.pop_front().unwrap();
            let data = |n: usize| match last {
                Some((b, false)) => spaces.inner.get(n, b) as u64,
                Some((b, true)) => spaces.outer.get(n, b) as u64,
                None => 0,
            };
            l.data_lo.next = data(0).to_bits();
            l.data_hi.next = data(lower).to_bits();
            earlier.push_back(read);
            assert!(simulate(&mut l, 100));
            for (lane, (en, addr, d)) in [
                (l.w_lo_en.val(), l.w_lo_addr.val(), l.w_lo_data.val()),
                (l.w_hi_en.val(), l.w_hi_addr.val(), l.w_hi_data.val()),
            ]
            .into_iter()
            .enumerate()
            {
                if en {
                    writes[lane].push((addr.index(), d.index() as u32));
                }
            }
            tick(&mut l, |l| &mut l.clock);
        }
        for (lane, n) in [(0, 0), (1, lower)] {
            let expect: Vec<(usize, u32)> = (0..bins)
                .map(|b| (cell_address(false, true, b), want.space.get(n, b)))
                .collect();
            assert_eq!(writes[lane], expect, "trial {trial}, lane {lane}");
        }
        l.reduce.next = true;
        tick(&mut l, |l| &mut l.clock);
        l.reduce.next = false;
        assert!(simulate(&mut l, 100));
        assert_eq!(
            l.max_vote.val().index() as u32,
            want.max_vote,
            "trial {trial}"
        );
        // The clear pass overrides both buses with zeros.
        l.clearing.next = true;
        l.clear_address.next = 77u64.to_bits();
        assert!(simulate(&mut l, 100));
        assert!(l.w_lo_en.val() && l.w_hi_en.val());
        assert_eq!(
            (l.w_lo_addr.val().index(), l.w_lo_data.val().index()),
            (77, 0)
        );
        assert_eq!(
            (l.w_hi_addr.val().index(), l.w_hi_data.val().index()),
            (77, 0)
        );
        let max_of = |n: usize| {
            let (rho_max, r_v) = (p.rho_max() as usize, p.region.valid_radius as usize);
            (rho_max.saturating_sub(r_v)..=(rho_max + r_v).min(2 * rho_max))
                .map(|b| want.space.get(n, b))
                .max()
                .unwrap_or(0)
        };
        bigger_hi += (max_of(lower) > max_of(0)) as usize;
    }
    assert!(
        (1..6).contains(&bigger_hi),
        "either lane's maximum wins: {bigger_hi} of 6"
    );
}
