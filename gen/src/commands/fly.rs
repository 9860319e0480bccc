//! `perch fly`: the closed loop, a simulated drone's yaw with the golden
//! model or the emitted Verilog (Verilator) as the chip.

use crate::bench::clips::{OverlayClip, RecordingChip};
use crate::bench::plot::error_plot;
use crate::verify::fly_chip::VerilatorChip;
use crate::verify::sim_top::TopChoice;
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use perch_hdl::Params;
use perch_sim::model::Mode;
use std::path::PathBuf;

/// What `perch fly` runs.
#[derive(Clone, Debug)]
pub struct FlyOptions {
    /// align, gain-sweep, wind, swinging-bar or lost-bar.
    pub scenario: String,
    /// The chip in the loop: the golden model, or the emitted Verilog in Verilator.
    pub chip: Chip,
    pub seconds: f64,
    pub seed: u64,
    /// The plant (airframe, flight controller, camera lens, bar) as TOML;
    /// every key optional, the defaults in the README.
    pub plant: Option<PathBuf>,
    /// The operator releases the trigger (back to manual yaw) at this time, s.
    pub release_at: Option<f64>,
    /// One row per camera frame: t_s,error_deg,found,detected_deg,pulse_us,mode,yaw_rate_dps,gain.
    pub csv: Option<PathBuf>,
    /// The error against time as a PNG (one line per gain, the manual span shaded).
    pub plot: Option<PathBuf>,
    /// The camera's view of the flight with the Fig. 3B overlay, as the
    /// paper's grabber recorded it: a YUV4MPEG2 clip (4:4:4), a frame per camera frame.
    pub video: Option<PathBuf>,
}

/// The chip `perch fly` flies with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Chip {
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
pub fn fly(params: &Params, options: &FlyOptions, top: &TopChoice) -> Result<()> {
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
            Chip::Verilator => Some(top.top(&p)?),
            Chip::Model => None,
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
            Chip::Model => {
                model = ModelChip::new(&p, &timing, flight.schedule, flight.seconds);
                &mut model
            }
            Chip::Verilator => {
                bar.set_message(format!("gain {:.2}: building", p.pwm.max_speed_gain));
                let chip_top = chip_top.as_ref().expect("made for --chip verilator");
                verilator = VerilatorChip::start(chip_top, &timing, &flight)?;
                bar.set_message(format!("gain {:.2}: verilator", p.pwm.max_speed_gain));
                &mut verilator
            }
        };
        let run = match &options.video {
            None => fly::fly_with(&p, &plant, &flight, &timing, chip, &mut progress),
            Some(path) => {
                // Frames per second as a fraction: 10^6 over the frame in µs.
                let rate = (1_000_000, (timing.frame_ps / 1_000_000) as u32);
                let mut recording = RecordingChip {
                    chip,
                    params: p.clone(),
                    detector: perch_sim::model::Detector::new(&p, Mode::Split),
                    clip: OverlayClip::create(&p, path, rate)?,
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
        error_plot(&rows, &title, path)?;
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
