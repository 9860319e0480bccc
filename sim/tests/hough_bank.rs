//! One Hough bank (both angles) against the model: back-to-back votes,
//! saturation, out-of-range ρ.

use perch_hdl::hough_bank::HoughBank;
use perch_hdl::layout::{cell_address, SLICE_ADDR_BITS};
use perch_hdl::pipeline_slice::READ_LATENCY;
use perch_hdl::Params;
use perch_sim::harness::fiht2_bits;
use perch_sim::harness::tick;
use perch_sim::model::fiht2::Fiht2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rust_hdl::prelude::*;

/// Drive one bank: a list of pixels (ρ of angle n, ρ of angle K/2 + n, inner)
/// one every other clock, then read back every cell through the scan port.
fn bank_after(p: &Params, votes: &[(i32, i32, bool)]) -> Vec<u64> {
    let mut uut = HoughBank::new(p);
    uut.connect_all();
    for &(rho_p, rho_q, inner) in votes {
        uut.vote_valid.next = true;
        uut.vote_inner.next = inner;
        uut.vote_p.next = fiht2_bits(rho_p);
        uut.vote_q.next = fiht2_bits(rho_q);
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
        // The address is sampled at the edge; the data is there
        // `READ_LATENCY` edges later (the address held meanwhile).
        uut.scan_addr.next = addr.to_bits();
        for _ in 0..READ_LATENCY {
            tick(&mut uut, |u| &mut u.clock);
        }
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
