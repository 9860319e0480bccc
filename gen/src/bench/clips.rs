//! Video clips (`.y4m`, `perch_sim::video`) in and out of the commands:
//! `perch detect --video` and `--overlay-video`, `perch sim --video`,
//! `perch fly --video`.

use anyhow::{Context, Result};
use perch_hdl::Params;
use perch_sim::fly::{LoopChip, PinEvent};
use perch_sim::model::{overlay, Detector, Step};
use perch_sim::video::{header_for, read_clip, Chroma, ClipWriter};
use perch_sim::Frame;
use std::fs::File;
use std::io::BufWriter;
use std::ops::Range;
use std::path::{Path, PathBuf};

/// A clip of Fig. 3B overlays being written.
pub struct OverlayClip {
    path: PathBuf,
    writer: ClipWriter<BufWriter<File>>,
}

impl OverlayClip {
    /// A 4:4:4 clip at `path`, the configuration's frame size at `rate` frames a second.
    pub fn create(params: &Params, path: &Path, rate: (u32, u32)) -> Result<OverlayClip> {
        let file =
            File::create(path).with_context(|| format!("cannot write {}", path.display()))?;
        let writer = ClipWriter::new(BufWriter::new(file), header_for(params, rate, Chroma::C444))
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(OverlayClip {
            path: path.to_path_buf(),
            writer,
        })
    }

    /// The overlay of `frame` with its result.
    pub fn push(&mut self, params: &Params, frame: &Frame, step: &Step) -> Result<()> {
        self.writer
            .write_rgb(&overlay::output_image(params, frame, &step.frame))
            .with_context(|| format!("cannot write {}", self.path.display()))
    }

    pub fn finish(self) -> Result<()> {
        self.writer
            .finish()
            .with_context(|| format!("cannot write {}", self.path.display()))?;
        eprintln!("perch: wrote {}", self.path.display());
        Ok(())
    }
}

/// A clip's frames `range` for `perch sim`, each named `CLIP#k`.
pub fn clip_frames(
    params: &Params,
    clip: &Path,
    range: Option<Range<usize>>,
) -> Result<(Vec<PathBuf>, Vec<Frame>)> {
    let start = range.as_ref().map_or(0, |r| r.start);
    let frames = read_clip(clip, params, range.clone()).map_err(|e| anyhow::anyhow!("{e}"))?;
    if frames.is_empty() {
        anyhow::bail!(
            "{}: no frames{}",
            clip.display(),
            range.map_or(String::new(), |r| format!(" in {}..{}", r.start, r.end))
        );
    }
    let names = (start..start + frames.len())
        .map(|k| PathBuf::from(format!("{}#{k}", clip.display())))
        .collect();
    Ok((names, frames))
}

/// `A..B` (0-based, B excluded, A < B).
pub fn parse_range(s: &str) -> std::result::Result<Range<usize>, String> {
    let (a, b) = s
        .split_once("..")
        .ok_or_else(|| format!("`{s}` is not A..B (frames A to B, B excluded)"))?;
    let (a, b): (usize, usize) = (
        a.trim()
            .parse()
            .map_err(|_| format!("`{a}` is not a frame number"))?,
        b.trim()
            .parse()
            .map_err(|_| format!("`{b}` is not a frame number"))?,
    );
    if a >= b {
        return Err(format!("`{s}` holds no frame: A must be below B"));
    }
    Ok(a..b)
}

/// A chip in the loop whose camera view, with the model's overlay of each
/// frame (Fig. 3B, what the chip's video output shows), goes into a clip.
pub struct RecordingChip<'a> {
    pub chip: &'a mut dyn LoopChip,
    pub params: Params,
    pub detector: Detector,
    pub clip: OverlayClip,
}

impl LoopChip for RecordingChip<'_> {
    fn until_frame(&mut self, k: usize) -> std::result::Result<Vec<PinEvent>, String> {
        self.chip.until_frame(k)
    }

    fn frame(&mut self, frame: &Frame) -> std::result::Result<(), String> {
        let step = self.detector.step(frame);
        self.clip
            .push(&self.params, frame, &step)
            .map_err(|e| format!("{e:#}"))?;
        self.chip.frame(frame)
    }

    fn finish(&mut self) -> std::result::Result<Vec<PinEvent>, String> {
        self.chip.finish()
    }
}

#[cfg(test)]
mod tests {
    use super::parse_range;

    #[test]
    fn frame_ranges_are_a_to_b_excluded() {
        assert_eq!(parse_range("2..5"), Ok(2..5));
        assert!(parse_range("5..5").unwrap_err().contains("holds no frame"));
        assert!(parse_range("3").unwrap_err().contains("is not A..B"));
        assert!(parse_range("a..4")
            .unwrap_err()
            .contains("not a frame number"));
    }
}
