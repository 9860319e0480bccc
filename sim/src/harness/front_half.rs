//! The front half (camera pixels → Hough banks → addition and suppression) in
//! rust-hdl simulation, frame after frame.

use super::tick;
use crate::frame::Frame;
use crate::model::add_suppress::Combined;
use crate::model::hough::{HoughSpace, HoughSpaces};
use perch_hdl::front_half::FrontHalf;
use perch_hdl::front_half::EXT_LATENCY;
use perch_hdl::{Params, BIN_BITS, OUTER_BASE, UPPER_BIT};
use rust_hdl::prelude::*;

/// What the hardware holds after one frame.
#[derive(Debug, Clone)]
pub struct FrontHalfFrame {
    /// Every bank's inner and outer cells, as the scan read them.
    pub spaces: HoughSpaces,
    /// The combined cells the scan wrote, and the maximum it found.
    pub combined: Combined,
    /// Clocks from the first pixel to the last.
    pub pixel_cycles: u64,
    /// Clocks from the last pixel to `frame_done`.
    pub post_frame_cycles: u64,
    /// Clocks from `release_banks` until the front half takes pixels again.
    pub clear_cycles: u64,
    /// The hardware marked the frame void (aborted).
    pub frame_error: bool,
    /// The combined space read back through the extraction port in the hold
    /// phase (when asked for).
    pub read_back: Option<HoughSpace<u32>>,
}

/// When the scan shows a bin's outer cell this clock, copy what the two lanes
/// hold (inner vote, outer vote, one angle each) into the model-shaped
/// spaces; when a lane writes a combined value, copy it too.
pub fn record_scan(uut: &FrontHalf, spaces: &mut HoughSpaces, combined: &mut HoughSpace<u32>) {
    let (half, bins) = (uut.slices.len(), spaces.inner.bins);
    let slot = uut.scan_slot.val().index();
    let lanes = [
        (slot, &uut.lanes.lane_lo),
        (slot + uut.lower_slices(), &uut.lanes.lane_hi),
    ];
    for (slice, lane) in lanes.into_iter().filter(|(s, _)| *s < half) {
        if uut.scan_outer_now.val() {
            let upper = if uut.scan_upper.val() { half } else { 0 };
            let at = (slice + upper) * bins + uut.scan_bin.val().index();
            spaces.inner.cells[at] = lane.inner_vote.val().index() as u16;
            spaces.outer.cells[at] = lane.read_data.val().index() as u16;
        }
        if lane.write_en.val() {
            let addr = lane.write_addr.val().index();
            let upper = if (addr >> UPPER_BIT) & 1 == 1 {
                half
            } else {
                0
            };
            let at = (slice + upper) * bins + (addr & ((1 << BIN_BITS) - 1));
            combined.cells[at] = lane.write_data.val().index() as u32;
        }
    }
}

pub struct FrontHalfSim {
    pub uut: FrontHalf,
    params: Params,
    pub cycles: u64,
}

impl FrontHalfSim {
    pub fn new(params: &Params) -> FrontHalfSim {
        let mut uut = FrontHalf::new(params);
        uut.connect_all();
        FrontHalfSim {
            uut,
            params: params.clone(),
            cycles: 0,
        }
    }

    fn tick(&mut self) {
        tick(&mut self.uut, |u| &mut u.clock);
        self.cycles += 1;
    }

    /// Stream one frame at one pixel every other clock, then run the post-frame work.
    pub fn run_frame(&mut self, frame: &Frame) -> FrontHalfFrame {
        let start = self.cycles;
        self.stream_rows(frame, frame.height);
        self.finish(start, false)
    }

    /// As `run_frame`, and read every combined cell back through the
    /// extraction port before releasing the banks.
    pub fn run_frame_read_back(&mut self, frame: &Frame) -> FrontHalfFrame {
        let start = self.cycles;
        self.stream_rows(frame, frame.height);
        self.finish(start, true)
    }

    /// Stream the first `rows` lines of a frame, then abort it (as the camera
    /// capture does on a bad line).
    pub fn run_aborted(&mut self, frame: &Frame, rows: usize) -> FrontHalfFrame {
        let start = self.cycles;
        self.stream_rows(frame, rows);
        self.uut.abort.next = true;
        self.tick();
        self.uut.abort.next = false;
        self.finish(start, false)
    }

    fn stream_rows(&mut self, frame: &Frame, rows: usize) {
        let (w, h) = (frame.width, frame.height);
        for row in 0..rows {
            for col in 0..w {
                // One clock without a pixel before each: the front half takes
                // at most one every other clock.
                self.uut.pix_valid.next = false;
                self.tick();
                assert!(self.uut.ready.val(), "front half not ready for a pixel");
                let u = &mut self.uut;
                u.pix_valid.next = true;
                u.pix_sof.next = row == 0 && col == 0;
                u.pix_sol.next = col == 0;
                u.pix_eof.next = row == h - 1 && col == w - 1;
                u.pix_y.next = (frame.at(col, row) as u64).to_bits();
                self.tick();
            }
        }
        self.uut.pix_valid.next = false;
        self.uut.pix_eof.next = false;
    }

    /// Run the post-frame work to `frame_done`, collecting what the scan reads and writes.
    fn finish(&mut self, start: u64, read_back: bool) -> FrontHalfFrame {
        let last_pixel = self.cycles;
        let mut spaces = HoughSpaces {
            inner: HoughSpace::zeros(&self.params),
            outer: HoughSpace::zeros(&self.params),
        };
        let mut combined = HoughSpace::<u32>::zeros(&self.params);
        let limit = last_pixel + 100_000;
        while !self.uut.frame_done.val() {
            assert!(self.cycles < limit, "front half never finished the frame");
            self.tick();
            record_scan(&self.uut, &mut spaces, &mut combined);
        }
        let post_frame_cycles = self.cycles - last_pixel;
        let read_back = read_back.then(|| self.read_combined());
        // No extraction here: release_banks the banks at once and let them clear.
        self.uut.release_banks.next = true;
        self.tick();
        self.uut.release_banks.next = false;
        let released = self.cycles;
        while self.uut.busy.val() {
            assert!(self.cycles < limit, "front half never cleared");
            self.tick();
        }
        FrontHalfFrame {
            clear_cycles: self.cycles - released,
            spaces,
            combined: Combined {
                space: combined,
                max_vote: self.uut.max_vote.val().index() as u32,
            },
            pixel_cycles: last_pixel - start,
            post_frame_cycles,
            frame_error: self.uut.frame_error.val(),
            read_back,
        }
    }

    /// Every bank's combined cells (the outer area's) through the `ext_*`
    /// port (hold phase).
    fn read_combined(&mut self) -> HoughSpace<u32> {
        let mut space = HoughSpace::<u32>::zeros(&self.params);
        let (half, bins) = (self.params.half_angles(), space.bins);
        for n in 0..space.angles {
            self.uut.ext_slice.next = ((n % half) as u64).to_bits();
            self.uut.ext_upper.next = n >= half;
            for b in 0..bins {
                // The address is sampled at the edge; the data is there
                // `EXT_LATENCY` edges later (the address held meanwhile).
                self.uut.ext_addr.next = (b as u64 | OUTER_BASE).to_bits();
                for _ in 0..EXT_LATENCY {
                    self.tick();
                }
                space.cells[n * bins + b] = self.uut.ext_data.val().index() as u32;
            }
        }
        space
    }
}
