//! The rust-hdl backend: the Rust description in rust-hdl's own simulator,
//! through the same pins with the same stimulus, judged by the same
//! comparator as the testbench (`perch_sim::expect`).

use super::verilog_sim::run_receiver;
use super::{Stimulus, Verdicts};
use crate::verify::testbench::{TbReport, Verdict};
use anyhow::{Context, Result};
use perch_sim::expect::{
    expectations, first_difference, pulse_differences, pwm_frames, video_difference,
    video_expectations,
};
use perch_sim::harness::top::{run_chip, ChipStimulus};
use perch_sim::stimulus::{delivered, run_end_ps, tail_us, RcScenario};
use perch_sim::Frame;
use std::path::Path;

/// A run of `stim` (no faults: the camera here is the model's stream).
pub(super) fn run(stim: &Stimulus) -> Result<Verdicts> {
    let params = stim.params;
    let frames: &[Frame] = &stim
        .frames
        .iter()
        .map(|f| delivered(params, f))
        .collect::<Vec<_>>();
    let expect = expectations(params, frames);
    let timing = stim.camera.timing(params);
    let receiver = run_receiver(params, &timing, &stim.plan, stim.rc);
    // On until a receiver that goes on longer is through.
    let end_ps = run_end_ps(params, &timing, frames.len());
    let rc_tail_us = receiver
        .overrun_ps(params, end_ps)
        .map_or(0, |t| t.saturating_sub(end_ps) / 1_000_000);
    let chip_stimulus = ChipStimulus {
        timing,
        receiver: receiver.clone(),
        tail_us: tail_us(params) + rc_tail_us,
        observe_spaces: true,
        stop_after: (stim.rc == RcScenario::Auto).then_some(frames.len()),
        max_ns: stim.limit_ms.map(|ms| ms * 1_000_000),
        vcd: stim.vcd.map(Path::to_path_buf),
    };
    eprintln!("perch sim: rust-hdl's simulator (slow: about a minute per full-size frame)...");
    let start = std::time::Instant::now();
    let run = run_chip(params, frames, &chip_stimulus).context("writing the waveform")?;
    let elapsed = start.elapsed();
    let pwm = pwm_frames(params, &receiver, 0, run.pulses.len());
    let pulses = pulse_differences(params, &expect, &run.updates, &run.pulses, &pwm);
    let video = video_expectations(params, frames, &expect);
    let verdicts: Vec<Verdict> = expect
        .iter()
        .enumerate()
        .map(|(i, want)| {
            let Some(got) = run.records.get(i) else {
                return Verdict::Missing;
            };
            let difference = first_difference(params, want, got)
                .or_else(|| {
                    pulses
                        .iter()
                        .find(|(f, _)| *f == Some(i))
                        .map(|(_, d)| d.clone())
                })
                .or_else(|| match run.video.get(i) {
                    None => Some("no video output".into()),
                    Some(v) => video_difference(params, &video[i], v),
                });
            difference.map_or(Verdict::Match, Verdict::Mismatch)
        })
        .collect();
    let other: Vec<String> = pulses
        .iter()
        .filter(|(f, _)| f.is_none())
        .map(|(_, d)| format!("PWM MISMATCH before the first frame: {d}"))
        .collect();
    let compared = run.pulses.len() as u64;
    Ok(Verdicts {
        report: TbReport {
            pass: verdicts.iter().all(|v| *v == Verdict::Match) && other.is_empty() && compared > 0,
            frames: verdicts,
            other,
            pulses: compared,
            cycles: run.cycles,
        },
        elapsed,
        build: None,
    })
}
