//! The extraction FSM in rust-hdl simulation, fed from a combined Hough space
//! the way the front half's extraction port serves it (`EXT_LATENCY` clocks
//! from the address to the data).

use super::tick;
use crate::model::extract::Extraction;
use crate::model::hough::HoughSpace;
use perch_hdl::extract::Extractor;
use perch_hdl::front_half::EXT_LATENCY;
use perch_hdl::shape::ShapeCheck;
use perch_hdl::{Params, OUTER_BASE};
use rust_hdl::prelude::*;
use std::collections::VecDeque;

/// What the hardware extracted, and how long it took.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HwExtraction {
    pub extraction: Extraction,
    pub threshold: u32,
    pub cycles: u64,
}

/// Signed value of a 16-bit two's complement output.
fn signed16(v: u64) -> i32 {
    (v as u16) as i16 as i32
}

/// The extractor's result outputs as the model's `Extraction`.
pub fn read_extraction(uut: &Extractor) -> Extraction {
    if !uut.found.val() {
        return Extraction::default();
    }
    Extraction {
        found: true,
        index_q: uut.index_q.val().index() as u32,
        rho_q: signed16(uut.rho_q.val().index() as u64),
        length: uut.length.val().index() as u32,
        rows: uut.rows.val().index() as u32,
    }
}

/// What the front half's extraction port returns for (`slice`, `upper`,
/// `addr`): the cell of `space` when the address's area is the one `space`
/// is held in (`outer`: the combined votes; inner: the inner votes), else 0.
fn port_cell<T: Copy + Default>(
    space: &HoughSpace<T>,
    half: usize,
    (slice, upper, addr): (usize, bool, u64),
    outer: bool,
) -> T {
    let bank = slice + if upper { half } else { 0 };
    let bin = (addr & (OUTER_BASE - 1)) as usize;
    let in_area = (addr & OUTER_BASE != 0) == outer;
    if in_area && bank < space.angles && bin < space.bins {
        space.get(bank, bin)
    } else {
        T::default()
    }
}

pub fn run_extractor(params: &Params, combined: &HoughSpace<u32>, max_vote: u32) -> HwExtraction {
    let mut uut = Extractor::new(params);
    uut.connect_all();
    let half = params.half_angles();
    uut.max_vote.next = (max_vote as u64).to_bits();
    uut.start.next = true;
    tick(&mut uut, |u| &mut u.clock);
    uut.start.next = false;
    let mut cycles = 1;
    // The values on their way out of the port, oldest first.
    let mut in_flight: VecDeque<u32> = VecDeque::from(vec![0; EXT_LATENCY as usize - 1]);
    while !uut.done.val() {
        assert!(cycles < 10_000_000, "extraction never finished");
        let at = (
            uut.ext_slice.val().index(),
            uut.ext_upper.val(),
            uut.ext_addr.val().index() as u64,
        );
        in_flight.push_back(port_cell(combined, half, at, true));
        tick(&mut uut, |u| &mut u.clock);
        cycles += 1;
        let value = in_flight.pop_front().unwrap_or(0);
        uut.ext_data.next = (value as u64).to_bits();
        assert!(simulate(&mut uut, 1000), "logic did not settle");
    }
    HwExtraction {
        extraction: read_extraction(&uut),
        threshold: uut.threshold.val().index() as u32,
        cycles,
    }
}

/// What the whole-shape check decided on `extraction`'s band of `inner`
/// (served as the extraction port serves the inner area), and how long it took.
pub fn run_shape_check(
    params: &Params,
    inner: &HoughSpace<u16>,
    extraction: &Extraction,
) -> (bool, u64) {
    let mut uut = ShapeCheck::new(params);
    uut.connect_all();
    let half = params.half_angles();
    let e = extraction;
    uut.found.next = e.found;
    uut.index_q.next = (e.index_q as u64).to_bits();
    uut.rho_q.next = ((e.rho_q as u16) as u64).to_bits();
    uut.length.next = (e.length as u64).to_bits();
    uut.start.next = true;
    tick(&mut uut, |u| &mut u.clock);
    uut.start.next = false;
    let mut cycles = 1;
    let mut in_flight: VecDeque<u16> = VecDeque::from(vec![0; EXT_LATENCY as usize - 1]);
    while !uut.done.val() {
        assert!(cycles < 100_000, "shape check never finished");
        let at = (
            uut.ext_slice.val().index(),
            uut.ext_upper.val(),
            uut.ext_addr.val().index() as u64,
        );
        in_flight.push_back(port_cell(inner, half, at, false));
        tick(&mut uut, |u| &mut u.clock);
        cycles += 1;
        let value = in_flight.pop_front().unwrap_or(0);
        uut.ext_data.next = (value as u64).to_bits();
        assert!(simulate(&mut uut, 1000), "logic did not settle");
    }
    (uut.bar_like.val(), cycles)
}
