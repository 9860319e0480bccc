//! The TMDS encoder block against its model (`model::tmds`), clock by
//! clock: random pixels in runs of active picture and blanking with every
//! control pair, the symbol one clock after its inputs; and its Verilog
//! emitted without error. A mutated model (disparity forgotten) differs.

use perch_hdl::tmds::TmdsEncoder;
use perch_sim::harness::tick;
use perch_sim::model::tmds::TmdsEncoder as Model;
use rust_hdl::prelude::*;

/// (de, c1, c0, data) per clock: active runs of 1..=40 pixels, blanking
/// runs of 1..=6 clocks, from a fixed seed.
fn stimulus(n: usize) -> Vec<(bool, bool, bool, u8)> {
    let mut x: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    let mut out = vec![];
    while out.len() < n {
        let active = 1 + next() % 40;
        for _ in 0..active {
            out.push((true, false, false, next() as u8));
        }
        let blank = 1 + next() % 6;
        let c = next();
        for _ in 0..blank {
            out.push((false, c & 2 != 0, c & 1 != 0, 0));
        }
    }
    out.truncate(n);
    out
}

fn run_chip(stim: &[(bool, bool, bool, u8)]) -> Vec<u16> {
    let mut uut = TmdsEncoder::default();
    uut.connect_all();
    let mut out = vec![];
    for &(de, c1, c0, d) in stim {
        uut.de.next = de;
        uut.c1.next = c1;
        uut.c0.next = c0;
        uut.data.next = (d as u64).to_bits();
        assert!(simulate(&mut uut, 100), "logic did not settle");
        tick(&mut uut, |u| &mut u.clock);
        out.push(uut.symbol.val().index() as u16);
    }
    out
}

#[test]
fn the_encoder_equals_its_model_clock_by_clock() {
    let stim = stimulus(20_000);
    let chip = run_chip(&stim);
    let mut model = Model::default();
    let expected: Vec<u16> = stim
        .iter()
        .map(|&(de, c1, c0, d)| model.encode(de, (c1, c0), d))
        .collect();
    let first = chip.iter().zip(&expected).position(|(a, b)| a != b);
    assert_eq!(first, None, "first difference at clock {first:?}");
    // Every branch of the encoder taken: all four controls, both chainings.
    for c in perch_sim::model::tmds::CONTROL {
        assert!(chip.contains(&c), "control symbol {c:#05x} never sent");
    }
    let data: Vec<u16> = chip
        .iter()
        .zip(&stim)
        .filter(|(_, s)| s.0)
        .map(|(&c, _)| c)
        .collect();
    assert!(data.iter().any(|s| s >> 8 & 1 == 1) && data.iter().any(|s| s >> 8 & 1 == 0));
    assert!(data.iter().any(|s| s >> 9 & 1 == 1) && data.iter().any(|s| s >> 9 & 1 == 0));
    // The twin: a model that forgets its disparity differs from the chip.
    let forgetful: Vec<u16> = stim
        .iter()
        .map(|&(de, c1, c0, d)| Model::default().encode(de, (c1, c0), d))
        .collect();
    assert_ne!(chip, forgetful);
}

#[test]
fn the_encoder_emits_verilog() {
    let mut uut = TmdsEncoder::default();
    uut.connect_all();
    let v = generate_verilog(&uut);
    assert!(v.contains("module top"), "{v}");
    // No Rust name left in it (a constant pasted as a bare word).
    assert!(!v.contains("DISPARITY_BITS"), "{v}");
}
