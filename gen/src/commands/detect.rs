//! `perch detect`: the golden model on the user's camera images or a clip,
//! one line (or JSON record) per frame, the Fig. 3B overlays beside.

use crate::bench::clips::OverlayClip;
use crate::bench::record::{detection_json, detection_line};
use anyhow::{Context, Result};
use perch_hdl::{Params, ThresholdMode};
use perch_sim::model::{overlay, process_frame, Detector, FrameResult, Mode, Step};
use perch_sim::video::ClipReader;
use perch_sim::Frame;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

fn write_overlays(
    params: &Params,
    dir: &Path,
    image: &Path,
    frame: &Frame,
    step: &Step,
) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let stem = image
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "image".into());
    let out = dir.join(format!("{stem}.overlay.png"));
    overlay::output_image(params, frame, &step.frame)
        .save(&out)
        .with_context(|| format!("cannot write {}", out.display()))?;
    let out = dir.join(format!("{stem}.hough.png"));
    overlay::hough_panel(params, &step.frame)
        .save(&out)
        .with_context(|| format!("cannot write {}", out.display()))?;
    Ok(())
}

/// One image read and processed (on a worker thread): the frame and its
/// result, or the message naming the problem.
type Processed = Result<(Frame, Option<FrameResult>), String>;

/// `process` on every image, on all cores, in input order. Images are taken
/// in batches so that memory stays bounded for long sequences.
fn process_all(
    images: &[PathBuf],
    threads: usize,
    process: impl Fn(&Path) -> Processed + Sync,
    mut consume: impl FnMut(usize, Processed) -> Result<()>,
) -> Result<()> {
    let batch = 4 * threads;
    for (b, chunk) in images.chunks(batch).enumerate() {
        let next = AtomicUsize::new(0);
        let slots: Vec<Mutex<Option<Processed>>> = chunk.iter().map(|_| Mutex::new(None)).collect();
        std::thread::scope(|s| {
            for _ in 0..threads.min(chunk.len()) {
                s.spawn(|| loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(image) = chunk.get(i) else { break };
                    let done = process(image);
                    *slots[i].lock().expect("no worker panics holding it") = Some(done);
                });
            }
        });
        for (i, slot) in slots.into_iter().enumerate() {
            let done = slot
                .into_inner()
                .expect("no worker panicked")
                .expect("every image processed");
            consume(b * batch + i, done)?;
        }
    }
    Ok(())
}

/// What `perch detect` reads.
#[derive(Debug, Clone)]
pub enum Input {
    /// Images; with `sequence` consecutive frames (the low-pass filter
    /// carries over), else each a first frame.
    Images {
        images: Vec<PathBuf>,
        sequence: bool,
    },
    /// A YUV4MPEG2 clip's frames, in order.
    Clip(PathBuf),
}

/// What `perch detect` was asked.
#[derive(Debug, Clone)]
pub struct DetectOptions {
    pub mode: Mode,
    pub out: DetectOutputs,
    pub input: Input,
}

/// `perch detect`: whether every frame was processed.
pub fn run(params: &Params, options: &DetectOptions) -> Result<bool> {
    match &options.input {
        Input::Clip(clip) => detect_video(params, options.mode, &options.out, clip),
        Input::Images { images, sequence } => {
            detect(params, options.mode, &options.out, *sequence, images)
        }
    }
}

/// What `perch detect` writes besides its lines.
#[derive(Debug, Clone, Default)]
pub struct DetectOutputs {
    /// The Fig. 3B image and the Hough panel per image, in this folder.
    pub overlay_dir: Option<PathBuf>,
    /// The Fig. 3B image of every frame, as a clip.
    pub overlay_video: Option<PathBuf>,
    /// JSON lines instead of sentences.
    pub json: bool,
}

/// `perch detect`: every image through the model, frames processed on all
/// cores, results printed in input order. With `sequence` the low-pass
/// filter takes the frames in order, and in Otsu mode each frame is
/// binarized with the threshold of the frame before (the static one first),
/// as the chip does; otherwise each is a first frame and, in Otsu mode,
/// binarized with its own Otsu threshold. Returns whether every image was
/// processed.
pub fn detect(
    params: &Params,
    mode: Mode,
    out: &DetectOutputs,
    sequence: bool,
    images: &[PathBuf],
) -> Result<bool> {
    let mut video = match &out.overlay_video {
        Some(path) => Some(OverlayClip::create(params, path, (30, 1))?),
        None => None,
    };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut detector = Detector::new(params, mode);
    let mut all_ok = true;
    // A frame's threshold in a sequence depends on the frame before: such
    // frames are processed in order, below, not on the workers.
    let in_order = sequence && params.binarize.mode == ThresholdMode::Otsu;
    let process = |image: &Path| -> Processed {
        let frame = Frame::load(image, params).map_err(|e| e.to_string())?;
        let result = (!in_order).then(|| process_frame(params, &frame, mode));
        Ok((frame, result))
    };
    process_all(images, threads, process, |i, done| {
        let image = &images[i];
        let file = image.display().to_string();
        let (frame, result) = match done {
            Ok(d) => d,
            Err(e) => {
                eprintln!("perch: error: {e}");
                all_ok = false;
                return Ok(());
            }
        };
        if !sequence {
            detector = Detector::new(params, mode);
        }
        let step = match result {
            Some(result) => detector.finish(result),
            None => detector.step(&frame),
        };
        if out.json {
            println!("{}", detection_json(params, json!({ "file": file }), &step));
        } else {
            println!("{}", detection_line(params, &file, &step));
        }
        if let Some(v) = video.as_mut() {
            v.push(params, &frame, &step)?;
        }
        if let Some(dir) = &out.overlay_dir {
            if let Err(e) = write_overlays(params, dir, image, &frame, &step) {
                eprintln!("perch: error: {file}: {e:#}");
                all_ok = false;
            }
        }
        Ok(())
    })?;
    if let Some(v) = video {
        v.finish()?;
    }
    Ok(all_ok)
}

/// `perch detect --video`: the clip's frames in order (as `--sequence`), a
/// line each with its frame number. A clip cut short gives its whole
/// frames' lines, then the error (`Ok(false)`, exit 1).
pub fn detect_video(params: &Params, mode: Mode, out: &DetectOutputs, clip: &Path) -> Result<bool> {
    if out.overlay_dir.is_some() {
        anyhow::bail!("--overlay DIR writes one image per file: with --video use --overlay-video");
    }
    let mut reader = ClipReader::open(clip, params).map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut video = match &out.overlay_video {
        Some(path) => Some(OverlayClip::create(params, path, reader.header.rate)?),
        None => None,
    };
    let file = clip.display().to_string();
    let mut detector = Detector::new(params, mode);
    let mut whole = true;
    while let Some(frame) = reader.next_frame() {
        let frame = match frame {
            Ok(f) => f,
            Err(e) => {
                eprintln!("perch: error: {e}");
                whole = false;
                break;
            }
        };
        let k = reader.frames - 1;
        let step = detector.step(&frame);
        if out.json {
            let source = json!({ "file": file, "frame": k });
            println!("{}", detection_json(params, source, &step));
        } else {
            println!(
                "{}",
                detection_line(params, &format!("{file} frame {k}"), &step)
            );
        }
        if let Some(v) = video.as_mut() {
            v.push(params, &frame, &step)?;
        }
    }
    if let Some(v) = video {
        v.finish()?;
    }
    Ok(whole)
}
