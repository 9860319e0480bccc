//! The front half (camera pixels → Hough banks → addition and suppression) in
//! rust-hdl simulation, frame after frame.

use super::tick;
use crate::frame::Frame;
use crate::model::add_suppress::Combined;
use crate::model::hough::{HoughSpace, HoughSpaces};
use perch_hdl::front_half::FrontHalf;
use perch_hdl::Params;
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
    /// The hardware marked the frame void (aborted).
    pub frame_error: bool,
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

    /// Stream one frame at one pixel per clock, then run the post-frame work.
    pub fn run_frame(&mut self, frame: &Frame) -> FrontHalfFrame {
        let start = self.cycles;
        self.stream_rows(frame, frame.height);
        self.finish(start)
    }

    /// Stream the first `rows` lines of a frame, then abort it (as the camera
    /// capture does on a bad line).
    pub fn run_aborted(&mut self, frame: &Frame, rows: usize) -> FrontHalfFrame {
        let start = self.cycles;
        self.stream_rows(frame, rows);
        self.uut.abort.next = true;
        self.tick();
        self.uut.abort.next = false;
        self.finish(start)
    }

    fn stream_rows(&mut self, frame: &Frame, rows: usize) {
        let (w, h) = (frame.width, frame.height);
        for row in 0..rows {
            for col in 0..w {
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
    fn finish(&mut self, start: u64) -> FrontHalfFrame {
        let last_pixel = self.cycles;
        let mut spaces = HoughSpaces {
            inner: HoughSpace::zeros(&self.params),
            outer: HoughSpace::zeros(&self.params),
        };
        let mut combined = HoughSpace::<u32>::zeros(&self.params);
        let half = self.params.half_angles();
        let bins = spaces.inner.bins;
        let limit = last_pixel + 100_000;
        while !self.uut.frame_done.val() {
            assert!(self.cycles < limit, "front half never finished the frame");
            self.tick();
            if self.uut.scan_outer_now.val() {
                let b = self.uut.scan_bin.val().index();
                for (i, s) in self.uut.slices.iter().enumerate() {
                    for (n, bank, lane) in
                        [(i, &s.bank_p, &s.lane_p), (half + i, &s.bank_q, &s.lane_q)]
                    {
                        spaces.inner.cells[n * bins + b] = lane.inner_vote.val().index() as u16;
                        spaces.outer.cells[n * bins + b] = bank.read_data.val().index() as u16;
                        combined.cells[n * bins + b] = lane.combined.val().index() as u32;
                    }
                }
            }
        }
        FrontHalfFrame {
            spaces,
            combined: Combined {
                space: combined,
                max_vote: self.uut.max_vote.val().index() as u32,
            },
            pixel_cycles: last_pixel - start,
            post_frame_cycles: self.cycles - last_pixel,
            frame_error: self.uut.frame_error.val(),
        }
    }
}
