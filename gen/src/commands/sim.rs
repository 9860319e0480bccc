//! `perch sim`: the emitted Verilog co-simulated on the user's frames (images
//! or a clip's) against the golden model (`verify::cosim`).

use crate::bench::clips::clip_frames;
use crate::bench::record::load_frames;
use crate::verify::cosim::{sim, SimRun};
use crate::verify::sim_top::SimTop;
use anyhow::Result;
use std::ops::Range;
use std::path::PathBuf;

/// The frames `perch sim` takes.
#[derive(Clone, Debug)]
pub enum Frames {
    /// Images, in order.
    Images(Vec<PathBuf>),
    /// A YUV4MPEG2 clip's frames (all, or the range).
    Clip(PathBuf, Option<Range<usize>>),
}

/// `Ok(false)`: the chip and the model disagreed.
pub fn run(top: &SimTop, frames: &Frames, run: &SimRun) -> Result<bool> {
    let (names, frames) = match frames {
        Frames::Clip(clip, range) => clip_frames(&top.params, clip, range.clone())?,
        Frames::Images(images) => (images.clone(), load_frames(&top.params, images)?),
    };
    sim(top, &names, &frames, run)
}
