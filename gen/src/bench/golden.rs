//! The commands that run the golden model: `perch detect` (camera images),
//! `perch accuracy` (synthesized scenes with ground truth), `perch scene`,
//! `perch fly` (the closed loop).

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use perch_hdl::{Params, ThresholdMode};
use perch_sim::model::extract::Extraction;
use perch_sim::model::filter::FilterOutcome;
use perch_sim::model::overlay;
use perch_sim::model::{geometry, process_frame, Detector, FrameResult, Mode, Refusal, Step};
use perch_sim::scene::{synthesize, SceneKind};
use perch_sim::{accuracy, Frame};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

fn round2(v: f64) -> f64 {
    (v * 100.0).round() / 100.0
}

/// The filter's outcome as the JSON outputs name it.
fn filter_name(outcome: FilterOutcome) -> &'static str {
    match outcome {
        FilterOutcome::NoBar => "no_bar",
        FilterOutcome::Jump => "jump",
        FilterOutcome::Command(_) => "command",
    }
}

/// `a`'s fields followed by `b`'s (both JSON objects).
pub(crate) fn merged(mut a: serde_json::Value, b: serde_json::Value) -> serde_json::Value {
    if let (Some(a), serde_json::Value::Object(b)) = (a.as_object_mut(), b) {
        a.extend(b);
    }
    a
}

/// The fields `perch detect --json` and `perch telemetry` share: `e` is
/// the extraction as the chip reports it (none when the frame was refused).
pub(crate) fn result_json(
    params: &Params,
    e: &Extraction,
    refusal: Refusal,
    pulse_us: u32,
    filter: FilterOutcome,
) -> serde_json::Value {
    let g = geometry(params, e);
    json!({
        "found": e.found,
        "refused": refusal.name(),
        "theta_deg": g.map(|g| round2(g.theta_deg)),
        "rho_px": g.map(|g| round2(g.rho_px)),
        "diameter_px": g.map(|g| round2(g.diameter_px)),
        "pwm_us": pulse_us,
        "filter": filter_name(filter),
    })
}

/// A detection as its JSON line: `source` (the file, and a clip's frame)
/// first, then the result.
pub(crate) fn detection_json(
    params: &Params,
    source: serde_json::Value,
    step: &Step,
) -> serde_json::Value {
    let r = &step.frame;
    let e = &r.extraction;
    merged(
        merged(
            source,
            result_json(params, &r.reported(), r.refusal, step.pulse_us, step.filter),
        ),
        // What the extraction found, refused or not (for tuning).
        json!({
            "angle_index_q4": e.found.then_some(e.index_q),
            "rho_bins_q4": e.found.then_some(e.rho_q),
            "length_bins": e.found.then_some(e.length),
            "rows_averaged": e.rows,
            "max_vote": r.combined.max_vote,
            "hough_threshold": r.threshold,
            "y_threshold": r.y_threshold,
            "threshold_trusted": r.trusted,
            "next_y_threshold": r.next_threshold.value,
            "next_threshold_trusted": r.next_threshold.trusted,
            "inner_object_pixels": r.inner_objects,
            "bar_cover_limit": params.bar_cover_limit(),
            // The whole-shape check of the extracted band (sim/src/model/shape.rs).
            "bar_like": e.found.then_some(r.shape.bar_like),
            "band_fill": e.found.then(|| round2(r.shape.fill())),
            "band_bins": e.found.then(|| [r.shape.empty, r.shape.partial, r.shape.full]),
        }),
    )
}

/// Every image as a frame of the configuration's size; the first that is
/// not (unreadable, corrupt, the wrong size) is a bad-input error.
pub fn load_frames(params: &Params, images: &[std::path::PathBuf]) -> Result<Vec<Frame>> {
    images
        .iter()
        .map(|i| Frame::load(i, params).map_err(|e| anyhow::anyhow!("{e}")))
        .collect()
}

pub(crate) fn detection_line(params: &Params, file: &str, step: &Step) -> String {
    match geometry(params, &step.frame.reported()) {
        Some(g) => format!(
            "{file}: bar at theta {:.2} deg, rho {:.2} px, diameter {:.1} px; yaw pulse {} us; Y threshold {}",
            g.theta_deg, g.rho_px, g.diameter_px, step.pulse_us, step.frame.y_threshold
        ),
        None => format!(
            "{file}: no bar{}; yaw pulse {} us (no rotation); Y threshold {}",
            match (step.frame.refusal.name(), step.frame.bar_like) {
                (Some(why), _) => format!(" (refused: {why})"),
                (None, false) if step.frame.extraction.found => format!(
                    " (not bar-like: the band {:.2} filled)",
                    step.frame.shape.fill()
                ),
                _ => String::new(),
            },
            step.pulse_us,
            step.frame.y_threshold
        ),
    }
}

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
        Some(path) => Some(crate::bench::clips::OverlayClip::create(
            params,
            path,
            (30, 1),
        )?),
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

/// `perch accuracy`: the configuration's detector judged the chip's way
/// (bold), the same on each image on its own, with the other threshold
/// mode, tip-only (no whole-shape check, raw votes: the paper's extraction)
/// and the whole-image comparison (static).
pub fn accuracy_table(params: &Params, seeds: std::ops::Range<u64>) -> String {
    let with = |mode: ThresholdMode| {
        let mut p = params.clone();
        p.binarize.mode = mode;
        p
    };
    let (name, other, other_name) = match params.binarize.mode {
        ThresholdMode::Otsu => (
            "Otsu (this configuration)",
            ThresholdMode::Static,
            "static threshold",
        ),
        ThresholdMode::Static => ("static (this configuration)", ThresholdMode::Otsu, "Otsu"),
    };
    let mut tip_only = params.clone();
    tip_only.extract.shape_check = false;
    tip_only.extract.chord_normalize = false;
    let kinds = &SceneKind::ALL;
    use accuracy::Judging::ChipWay;
    use accuracy::Judging::Own;
    let chip_way =
        |p: &Params, mode: Mode| accuracy::score_seeds(p, seeds.clone(), mode, kinds, ChipWay);
    let this = chip_way(params, Mode::Split);
    let own = accuracy::score_seeds(params, seeds.clone(), Mode::Split, kinds, Own);
    let alt = chip_way(&with(other), Mode::Split);
    let tip = chip_way(&tip_only, Mode::Split);
    let whole = chip_way(&with(ThresholdMode::Static), Mode::Whole);
    accuracy::table(&[
        (name, &this),
        ("the same, each image on its own", &own),
        (other_name, &alt),
        ("tip-only, raw votes", &tip),
        ("whole image, static", &whole),
    ])
}

/// `perch scene`: one synthesized scene as an 8-bit PNG; prints its ground truth.
pub fn scene(params: &Params, kind: SceneKind, seed: u64, out: &Path) -> Result<()> {
    let scene = synthesize(params, kind, seed);
    let f = &scene.frame;
    let bytes: Vec<u8> = f.y.iter().map(|&v| (v >> 2) as u8).collect();
    image::GrayImage::from_raw(f.width as u32, f.height as u32, bytes)
        .context("a scene has the configuration's size")?
        .save(out)
        .with_context(|| format!("cannot write {}", out.display()))?;
    match scene.truth {
        Some(b) => println!(
            "{}: {} seed {seed}: bar theta {:.2} deg, rho {:.2} px, diameter {:.1} px",
            out.display(),
            kind.name(),
            b.theta_deg,
            b.rho_px,
            b.diameter_px
        ),
        None => println!(
            "{}: {} seed {seed}: no bar to find",
            out.display(),
            kind.name()
        ),
    }
    Ok(())
}

/// What `perch fly` runs.
#[derive(Clone, Debug, clap::Args)]
pub struct FlyOptions {
    /// align, gain-sweep, wind, swinging-bar or lost-bar.
    #[arg(long, default_value = "align")]
    pub scenario: String,
    /// The chip in the loop: the golden model, or the emitted Verilog in Verilator.
    #[arg(long, value_enum, default_value = "model")]
    pub chip: ChipArg,
    #[arg(long, default_value_t = 8.0)]
    pub seconds: f64,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The plant (airframe, flight controller, camera lens, bar) as TOML;
    /// every key optional, the defaults in the README.
    #[arg(long, value_name = "FILE")]
    pub plant: Option<PathBuf>,
    /// The operator releases the trigger (back to manual yaw) at this time, s.
    #[arg(long, value_name = "S")]
    pub release_at: Option<f64>,
    /// One row per camera frame: t_s,error_deg,found,detected_deg,pulse_us,mode,yaw_rate_dps,gain.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// The error against time as a PNG (one line per gain, the manual span shaded).
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
    /// The camera's view of the flight with the Fig. 3B overlay, as the
    /// paper's grabber recorded it: a YUV4MPEG2 clip (4:4:4), a frame per camera frame.
    #[arg(long, value_name = "OUT.y4m")]
    pub video: Option<PathBuf>,
}

/// The chip `perch fly` flies with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum ChipArg {
    Model,
    Verilator,
}

/// The flight the options describe, checked.
pub fn flight(options: &FlyOptions) -> Result<perch_sim::fly::Flight> {
    use perch_sim::fly::{Flight, Scenario};
    let (name, seconds) = (options.scenario.as_str(), options.seconds);
    let names: Vec<&str> = Scenario::ALL.iter().map(|s| s.name()).collect();
    let scenario = Scenario::from_name(name).with_context(|| {
        format!(
            "unknown scenario `{name}` (scenarios: {})",
            names.join(", ")
        )
    })?;
    if !(seconds > 1.0 && seconds <= 600.0) {
        anyhow::bail!(
            "--seconds must be more than 1 (the trigger is at 1 s) and at most 600, got {seconds}"
        );
    }
    if let Some(r) = options.release_at {
        if !(r > 1.0 && r < seconds) {
            anyhow::bail!(
                "--release-at must be after the trigger (1 s) and before the end ({seconds} s), got {r}"
            );
        }
    }
    Ok(Flight::new(
        scenario,
        seconds,
        options.seed,
        options.release_at,
    ))
}

/// `perch fly`: the closed loop; one summary line per gain, the CSV to
/// `--csv` and the plot to `--plot` when given.
pub fn fly(
    params: &Params,
    options: &FlyOptions,
    top: &crate::verify::sim_top::TopChoice,
) -> Result<()> {
    use perch_sim::fly::{self, FlyTiming, ModelChip, Plant};
    let flight = flight(options)?;
    let plant = match &options.plant {
        None => Plant::default(),
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read {}", path.display()))?;
            Plant::from_toml(&text).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?
        }
    };
    let mut rows = vec![];
    let flights = fly::flight_params(params, flight.scenario);
    if options.video.is_some() && flights.len() > 1 {
        anyhow::bail!(
            "--video records one flight; {} flies {} (one per gain): pick one with --config",
            flight.scenario.name(),
            flights.len()
        );
    }
    for p in flights {
        // The Verilator chip is the board's top, the flight at the
        // configuration the board adapts (its colour depth, its clock).
        let chip_top = match options.chip {
            ChipArg::Verilator => Some(top.top(&p)?),
            ChipArg::Model => None,
        };
        let p = chip_top.as_ref().map_or(p, |t| t.params.clone());
        let timing = FlyTiming::new(&p, flight.seconds).map_err(|e| anyhow::anyhow!(e))?;
        let bar = ProgressBar::new(timing.frames_in(flight.seconds) as u64);
        bar.set_style(
            ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} frames, {elapsed}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        bar.set_message(format!("gain {:.2}", p.pwm.max_speed_gain));
        let mut progress = |k: usize, _: usize| bar.set_position(k as u64);
        let mut model;
        let mut verilator;
        let chip: &mut dyn fly::LoopChip = match options.chip {
            ChipArg::Model => {
                model = ModelChip::new(&p, &timing, flight.schedule, flight.seconds);
                &mut model
            }
            ChipArg::Verilator => {
                bar.set_message(format!("gain {:.2}: building", p.pwm.max_speed_gain));
                let chip_top = chip_top.as_ref().expect("made for --chip verilator");
                verilator =
                    crate::verify::fly_chip::VerilatorChip::start(chip_top, &timing, &flight)?;
                bar.set_message(format!("gain {:.2}: verilator", p.pwm.max_speed_gain));
                &mut verilator
            }
        };
        let run = match &options.video {
            None => fly::fly_with(&p, &plant, &flight, &timing, chip, &mut progress),
            Some(path) => {
                // Frames per second as a fraction: 10^6 over the frame in µs.
                let rate = (1_000_000, (timing.frame_ps / 1_000_000) as u32);
                let mut recording = crate::bench::clips::RecordingChip {
                    chip,
                    params: p.clone(),
                    detector: perch_sim::model::Detector::new(&p, Mode::Split),
                    clip: crate::bench::clips::OverlayClip::create(&p, path, rate)?,
                };
                let run =
                    fly::fly_with(&p, &plant, &flight, &timing, &mut recording, &mut progress);
                recording.clip.finish()?;
                run
            }
        };
        bar.finish_and_clear();
        rows.extend(run.map_err(|e| anyhow::anyhow!("perch fly: {e}"))?);
    }
    if let Some(path) = &options.csv {
        std::fs::write(path, fly::csv(&rows))
            .with_context(|| format!("cannot write {}", path.display()))?;
        eprintln!("perch fly: wrote {}", path.display());
    }
    let name = flight.scenario.name();
    if let Some(path) = &options.plot {
        let title = format!("perch fly: {name} (seed {})", flight.seed);
        crate::bench::plot::error_plot(&rows, &title, path)?;
        eprintln!("perch fly: wrote {}", path.display());
    }
    for s in fly::summarize(&rows) {
        println!(
            "{name} gain {:.2}: {}, overshoot {:.2} deg, final error {:.2} deg, RMS error {} (from 2 s after the trigger)",
            s.gain,
            match s.settle_s {
                Some(t) => format!("within 2 deg {t:.2} s after the trigger"),
                None => "never within 2 deg to the end".into(),
            },
            s.overshoot_deg,
            s.final_error_deg,
            s.rms_deg
                .map_or("n/a".into(), |r| format!("{r:.2} deg"))
        );
    }
    Ok(())
}
