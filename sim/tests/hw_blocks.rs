//! The front-half blocks one at a time against the model, on random and edge inputs.

use perch_hdl::binarize::Binarizer;
use perch_hdl::fiht2::Fiht2Unit;
use perch_hdl::hough_bank::HoughBank;
use perch_hdl::layout::{cell_address, SLICE_ADDR_BITS};
use perch_hdl::{Params, FIHT2_BITS};
use perch_sim::harness::tick;
use perch_sim::model::binarize::{classify, doubled_xy, PixelClass};
use perch_sim::model::fiht2::Fiht2;
use perch_sim::Frame;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rust_hdl::prelude::*;

fn to_hw(v: i32) -> Bits<FIHT2_BITS> {
    ((v as i64 as u64) & ((1 << FIHT2_BITS) - 1)).to_bits()
}

fn from_hw(b: Bits<FIHT2_BITS>) -> i32 {
    let v = b.index() as i64;
    (if v >= 1 << (FIHT2_BITS - 1) {
        v - (1 << FIHT2_BITS)
    } else {
        v
    }) as i32
}

#[test]
fn fiht2_unit_computes_eq1_on_random_and_extreme_values() {
    for shift in [3, 6, 8] {
        let mut p = Params::default();
        p.hough.shift = shift;
        let model = Fiht2::new(&p);
        let mut uut = Fiht2Unit::new(&p);
        uut.connect_all();
        let mut rng = ChaCha8Rng::seed_from_u64(shift as u64);
        let lim = (1 << (FIHT2_BITS - 2)) - 1; // |p|, |q| the frame can reach, with room for one step
        let edges = [0, 1, -1, 63, -64, lim, -lim, 1 << 8, -(1 << 8)];
        let mut cases: Vec<(i32, i32)> = edges
            .iter()
            .flat_map(|&a| edges.iter().map(move |&b| (a, b)))
            .collect();
        cases.extend((0..5000).map(|_| (rng.gen_range(-lim..=lim), rng.gen_range(-lim..=lim))));
        for (a, b) in cases {
            uut.p_in.next = to_hw(a);
            uut.q_in.next = to_hw(b);
            uut.valid_in.next = true;
            tick(&mut uut, |u| &mut u.clock);
            assert_eq!(from_hw(uut.p.val()), a);
            assert_eq!(from_hw(uut.q.val()), b);
            assert_eq!(
                (from_hw(uut.p_next.val()), from_hw(uut.q_next.val())),
                model.step(a, b),
                "shift {shift}: ({a}, {b})"
            );
            // Without a pixel the registers hold the last one (the bank reads q a clock later).
            uut.valid_in.next = false;
            uut.p_in.next = to_hw(b);
            tick(&mut uut, |u| &mut u.clock);
            assert!(!uut.valid.val());
            assert_eq!((from_hw(uut.p.val()), from_hw(uut.q.val())), (a, b));
        }
    }
}

#[test]
fn binarizer_classifies_and_places_every_pixel_like_the_model() {
    // Random luma around the threshold on a 160x120 frame, twice (resync at sof).
    let mut p = Params::default();
    p.frame.width = 160;
    p.frame.height = 120;
    p.region.valid_radius = 40;
    p.region.bar_diameter_max = 20;
    p.validate().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let frame = Frame::new(
        160,
        120,
        (0..160 * 120).map(|_| rng.gen_range(300..340)).collect(),
    );
    let classes = classify(&p, &frame);
    let f = Fiht2::new(&p);
    let mut uut = Binarizer::new(&p);
    uut.connect_all();
    for _ in 0..2 {
        for row in 0..120 {
            for col in 0..160 {
                uut.valid.next = true;
                uut.sof.next = row == 0 && col == 0;
                uut.sol.next = col == 0;
                uut.y10.next = (frame.at(col, row) as u64).to_bits();
                tick(&mut uut, |u| &mut u.clock);
                let class = classes[row * 160 + col];
                let (x2, y2) = doubled_xy(&p, col, row);
                assert!(uut.out_valid.val());
                assert_eq!(
                    uut.object.val(),
                    class != PixelClass::Background,
                    "({col}, {row})"
                );
                if class != PixelClass::Background {
                    assert_eq!(
                        uut.inner.val(),
                        class == PixelClass::Inner,
                        "({col}, {row})"
                    );
                }
                assert_eq!(
                    (from_hw(uut.p0.val()), from_hw(uut.q0.val())),
                    f.start(x2, y2),
                    "({col}, {row})"
                );
            }
        }
        // A gap without pixels changes nothing.
        uut.valid.next = false;
        tick(&mut uut, |u| &mut u.clock);
        assert!(!uut.out_valid.val() && !uut.object.val());
    }
}

/// Drive one bank: a list of pixels (ρ of angle n, ρ of angle K/2 + n, inner)
/// one every other clock, then read back every cell through the scan port.
fn bank_after(p: &Params, votes: &[(i32, i32, bool)]) -> Vec<u64> {
    let mut uut = HoughBank::new(p);
    uut.connect_all();
    for &(rho_p, rho_q, inner) in votes {
        uut.vote_valid.next = true;
        uut.vote_inner.next = inner;
        uut.vote_p.next = to_hw(rho_p);
        uut.vote_q.next = to_hw(rho_q);
        tick(&mut uut, |u| &mut u.clock);
        uut.vote_valid.next = false;
        tick(&mut uut, |u| &mut u.clock);
    }
    for _ in 0..4 {
        tick(&mut uut, |u| &mut u.clock);
    }
    uut.scan.next = true;
    let mut cells = vec![];
    for addr in 0..1u64 << SLICE_ADDR_BITS {
        // The address is sampled at the edge; the data is there right after it.
        uut.scan_addr.next = addr.to_bits();
        tick(&mut uut, |u| &mut u.clock);
        cells.push(uut.read_data.val().index() as u64);
    }
    cells
}

#[test]
fn hough_bank_counts_back_to_back_votes_saturates_and_drops_out_of_range() {
    let mut p = Params::default();
    p.hough.vote_bits = 4;
    p.extract.hough_floor = 16;
    p.validate().unwrap();
    let f = Fiht2::new(&p);
    let one = 1 << (p.hough.frac_bits + 1); // one pixel of ρ in FIHT2 fixed point
    let rho_max = p.rho_max();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    // Runs on one cell, alternating cells, both angles on one bin, the range
    // ends, beyond them.
    let mut votes: Vec<(i32, i32, bool)> = vec![];
    votes.extend(std::iter::repeat((-7 * one, 3 * one, false)).take(10)); // pixel after pixel
    votes.extend(std::iter::repeat((0, 0, true)).take(40)); // saturates at 15
    votes.extend((0..12).map(|i| {
        let r = if i % 2 == 0 { 5 * one } else { 6 * one };
        (r, -r, false)
    }));
    votes.extend([
        (rho_max * one, -rho_max * one, true),
        (-rho_max * one, rho_max * one, true),
        ((rho_max + 1) * one, -(rho_max + 1) * one, true),
        (-(rho_max + 1) * one, (rho_max + 1) * one, false),
    ]);
    votes.extend([
        (one / 2 - 1, one / 2, true),
        (one / 2, one / 2 - 1, true),
        (-one / 2, -one / 2 - 1, false),
        (-one / 2 - 1, -one / 2, false),
    ]);
    let mut random = || rng.gen_range(-200 * one..200 * one);
    let more: Vec<(i32, i32, bool)> = (0..3000)
        .map(|i| (random(), random(), i % 3 == 0))
        .collect();
    votes.extend(more);
    // Same-cell bursts from the random set, with saturation.
    let burst: Vec<(i32, i32, bool)> = votes[60..70]
        .iter()
        .flat_map(|&v| std::iter::repeat(v).take(20))
        .collect();
    votes.extend(burst);

    let mut expect = vec![0u64; 1 << SLICE_ADDR_BITS];
    for &(rho_p, rho_q, inner) in &votes {
        for (upper, rho) in [(false, rho_p), (true, rho_q)] {
            let b = f.rho_bin(rho) + rho_max;
            if (0..p.rho_bins() as i32).contains(&b) {
                let addr = cell_address(upper, !inner, b as usize);
                expect[addr] = (expect[addr] + 1).min(p.vote_max() as u64);
            }
        }
    }
    let cells = bank_after(&p, &votes);
    assert_eq!(cells, expect);
    assert_eq!(expect[cell_address(false, false, rho_max as usize)], 15);
    assert_eq!(expect[cell_address(true, false, rho_max as usize)], 15);
    assert!(cells[cell_address(false, true, (rho_max - 7) as usize)] >= 10);
    assert!(cells[cell_address(true, true, (rho_max + 3) as usize)] >= 10);
}
