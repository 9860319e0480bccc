//! The extraction FSM in rust-hdl simulation, fed from a combined Hough space
//! the way the front half's extraction port serves it (`EXT_LATENCY` clocks
//! from the address to the data).

use super::tick;
use crate::model::extract::Extraction;
use crate::model::hough::HoughSpace;
use perch_hdl::extract::Extractor;
use perch_hdl::front_half::EXT_LATENCY;
use perch_hdl::Params;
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
        let bank = uut.ext_slice.val().index() + if uut.ext_upper.val() { half } else { 0 };
        let addr = uut.ext_addr.val().index();
        in_flight.push_back(if bank < combined.angles && addr < combined.bins {
            combined.get(bank, addr)
        } else {
            0
        });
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
