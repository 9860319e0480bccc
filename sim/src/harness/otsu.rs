//! Otsu's unit in rust-hdl simulation: frames of pixels in (one every other
//! clock, as the front half takes them), a pass after each, the threshold out.

use super::tick;
use crate::model::otsu::Threshold;
use perch_hdl::otsu::Otsu;
use perch_hdl::Params;
use rust_hdl::prelude::*;

/// What one frame through the unit gave.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OtsuPass {
    /// The threshold the frame was binarized with.
    pub used: Threshold,
    /// The threshold after the pass (the next frame's).
    pub next: Threshold,
    /// Clocks from `start` to `done`.
    pub cycles: u64,
}

/// A step of the unit's input: a frame's Y10 pixels then its end (whole or
/// aborted), or a reset pulse.
#[derive(Debug, Clone)]
pub enum OtsuInput {
    Frame { y: Vec<u16>, whole: bool },
    Reset,
}

/// Run the inputs through one unit; one `OtsuPass` per frame.
pub fn run_otsu(params: &Params, inputs: &[OtsuInput]) -> Vec<OtsuPass> {
    let mut uut = Otsu::new(params);
    uut.connect_all();
    let mut out = vec![];
    for input in inputs {
        match input {
            OtsuInput::Reset => {
                uut.reset.next = true;
                tick(&mut uut, |u| &mut u.clock);
                uut.reset.next = false;
            }
            OtsuInput::Frame { y, whole } => {
                let last = y.len() - 1;
                for (i, &v) in y.iter().enumerate() {
                    assert!(!uut.busy.val(), "pixel while the pass runs");
                    uut.pix_valid.next = true;
                    uut.y10.next = (v as u64).to_bits();
                    uut.start.next = i == last;
                    uut.commit.next = i == last && *whole;
                    tick(&mut uut, |u| &mut u.clock);
                    uut.pix_valid.next = false;
                    uut.start.next = false;
                    uut.commit.next = false;
                    tick(&mut uut, |u| &mut u.clock);
                }
                // No pass (static mode): nothing to wait for.
                let mut cycles = 0;
                while uut.busy.val() || (cycles > 0 && !uut.done.val()) {
                    assert!(cycles < 10_000_000, "the pass never finished");
                    tick(&mut uut, |u| &mut u.clock);
                    cycles += 1;
                }
                if cycles > 0 {
                    tick(&mut uut, |u| &mut u.clock);
                }
                out.push(OtsuPass {
                    used: Threshold {
                        value: uut.used.val().index() as u32,
                        trusted: uut.used_trusted.val(),
                    },
                    next: Threshold {
                        value: uut.threshold.val().index() as u32,
                        trusted: uut.trusted.val(),
                    },
                    cycles,
                });
            }
        }
    }
    out
}
