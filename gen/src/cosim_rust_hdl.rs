//! `perch sim --simulator rust-hdl`: the Rust description in rust-hdl's own
//! simulator, through the same pins and with the same camera timing as the
//! Verilog testbench, compared with the same expectations: the spaces the
//! scan reads and the combined space it writes, the maximum, the extraction,
//! the yaw control and its filter registers, and the PWM pulse on the pin
//! after each frame.

use anyhow::Result;
use perch_hdl::layout::cell_address;
use perch_hdl::Params;
use perch_sim::cosim::{
    expectations, rc_period_us, tail_us, CameraTiming, FrameExpect, BANK_WORDS, MANUAL_US,
    TRIGGER_US,
};
use perch_sim::harness::camera_capture::DvpTiming;
use perch_sim::harness::top::{run_chip, ChipRun, ChipStimulus, RcPulses};
use perch_sim::Frame;
use std::path::PathBuf;

pub fn sim(
    params: &Params,
    images: &[PathBuf],
    frames: &[Frame],
    limit_ms: Option<u64>,
) -> Result<bool> {
    let expect = expectations(params, frames);
    let t = CameraTiming::for_params(params);
    let stim = ChipStimulus {
        pclk_ns: (t.pclk_ps / 1000).max(2) & !1,
        timing: DvpTiming {
            vsync_cycles: t.vsync_cycles as usize,
            back_porch_cycles: t.back_porch_cycles as usize,
            h_blank_cycles: t.h_blank_cycles as usize,
            v_blank_cycles: t.v_blank_cycles as usize,
        },
        trigger: RcPulses {
            width_us: TRIGGER_US,
            period_us: rc_period_us(params),
        },
        manual: RcPulses {
            width_us: MANUAL_US,
            period_us: rc_period_us(params),
        },
        tail_us: tail_us(params),
        observe_spaces: true,
        stop_after: Some(frames.len()),
        max_ns: limit_ms.map(|ms| ms * 1_000_000),
    };
    eprintln!("perch sim: rust-hdl's simulator (slow: about a minute per full-size frame)...");
    let start = std::time::Instant::now();
    let run = run_chip(params, frames, &stim);
    let secs = start.elapsed().as_secs_f64();
    let mut matched = 0;
    for (i, e) in expect.iter().enumerate() {
        let file = images[i].display();
        match first_difference(params, &run, i, e) {
            None => {
                matched += 1;
                println!("frame {i} ({file}): match");
            }
            Some(d) => println!("frame {i} ({file}): MISMATCH {d}"),
        }
    }
    println!(
        "rust-hdl: {matched} of {} frames match; {} simulated cycles in {secs:.1} s ({:.0} cycles/s)",
        frames.len(),
        run.cycles,
        run.cycles as f64 / secs.max(1e-9)
    );
    Ok(matched == frames.len())
}

/// The first stage where frame `i` of the run differs from the model.
fn first_difference(p: &Params, run: &ChipRun, i: usize, e: &FrameExpect) -> Option<String> {
    let Some((spaces, combined)) = run.spaces.get(i) else {
        return Some("never reached the Hough result".into());
    };
    let (half, bins) = (p.half_angles(), p.rho_bins());
    for n in 0..p.angles() {
        let (slice, upper) = (n % half, n >= half);
        for b in 0..bins {
            let at = |outer| slice * BANK_WORDS + cell_address(upper, outer, b);
            let cell = n * bins + b;
            for (what, got, want) in [
                (
                    "Hough space",
                    spaces.inner.cells[cell] as u32,
                    e.raw[at(false)] as u32,
                ),
                (
                    "Hough space",
                    spaces.outer.cells[cell] as u32,
                    e.raw[at(true)] as u32,
                ),
                (
                    "combined space",
                    combined.space.cells[cell],
                    e.combined[at(false)] as u32,
                ),
            ] {
                if got != want {
                    return Some(format!(
                        "{what} angle {n} bin {b}: hardware {got}, model {want}"
                    ));
                }
            }
        }
    }
    if combined.max_vote != e.max_vote {
        return Some(format!(
            "maximum vote: hardware {}, model {}",
            combined.max_vote, e.max_vote
        ));
    }
    let Some((_, x)) = run.extractions.get(i) else {
        return Some("never reached the extraction's end".into());
    };
    if *x != e.extraction {
        return Some(format!(
            "extraction: hardware {x:?}, model {:?}",
            e.extraction
        ));
    }
    let (Some(&(updated, pulse)), Some(&(outcome, command)), Some(filter)) = (
        run.yaw_updates.get(i),
        run.yaw_outcomes.get(i),
        run.filter.get(i),
    ) else {
        return Some("never reached the yaw control".into());
    };
    if outcome != e.outcome || (outcome == 2 && command != e.command) || pulse != e.pulse_us {
        return Some(format!(
            "yaw control: hardware outcome {outcome} command {command} pulse {pulse} us, model {} {} {} us",
            e.outcome, e.command, e.pulse_us
        ));
    }
    if *filter != (e.filled, e.next_slot, e.window.clone()) {
        return Some(format!(
            "filter registers: hardware {filter:?}, model {:?}",
            (e.filled, e.next_slot, &e.window)
        ));
    }
    match run.pwm_pulses.iter().find(|(start, _)| *start > updated) {
        Some(&(_, w)) if w == e.pulse_us => None,
        Some(&(_, w)) => Some(format!(
            "pwm pulse after the update: hardware {w} us, model {} us",
            e.pulse_us
        )),
        None => Some("no PWM pulse after the update".into()),
    }
}
