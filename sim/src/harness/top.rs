//! The whole chip (`PerchTop`) in rust-hdl simulation: the camera on PCLK,
//! the system clock, the receiver on the RC pins, the PWM pin measured, and
//! per frame the record the co-simulations compare (`crate::expect`).

use super::extract::read_extraction;
use super::front_half::record_scan;
use crate::expect::{FrameRecord, Pulse};
use crate::frame::Frame;
use crate::model::add_suppress::Combined;
use crate::model::hough::{HoughSpace, HoughSpaces};
use crate::stimulus::{
    camera_lines, dvp_stream, system_clock_ps, CameraTiming, DvpPlayer, Receiver, Toggle, TwoClocks,
};
use perch_hdl::top::PerchTop;
use perch_hdl::Params;
use rust_hdl::prelude::*;

/// What happened on the chip, in order.
#[derive(Debug, Clone, Default)]
pub struct ChipRun {
    /// One record per frame the yaw control finished (with the spaces when
    /// `ChipStimulus::observe_spaces`).
    pub records: Vec<FrameRecord>,
    /// The system-clock cycle each record's yaw control finished.
    pub updates: Vec<u64>,
    /// Every pulse on the PWM pin.
    pub pulses: Vec<Pulse>,
    /// The video output, one list of RGB pixels per frame (split at its
    /// VSYNC), at the pins' width (`video.color_bits`).
    pub video: Vec<Vec<[u8; 3]>>,
    pub cycles: u64,
}

pub struct ChipStimulus {
    pub timing: CameraTiming,
    pub receiver: Receiver,
    /// Run on this long after the last camera cycle (µs).
    pub tail_us: u64,
    /// Collect the Hough spaces from the scan (slower).
    pub observe_spaces: bool,
    /// Stop after this much simulated time (ns), whatever happened.
    pub max_ns: Option<u64>,
    /// Stop once this many frames are done and a PWM pulse begun after the
    /// last one has ended (instead of running the whole tail).
    pub stop_after: Option<usize>,
    /// Write rust-hdl's waveform of every signal here (large: every signal
    /// of the chip at every clock edge).
    pub vcd: Option<std::path::PathBuf>,
}

/// Drive the chip with `frames` and record what it did.
pub fn run_chip(
    params: &Params,
    frames: &[Frame],
    stim: &ChipStimulus,
) -> std::io::Result<ChipRun> {
    let stream = dvp_stream(&camera_lines(params, frames), &stim.timing);
    let mut uut = PerchTop::new(params);
    uut.connect_all();
    let per_us = params.clock.system_hz as u64 / 1_000_000;
    let mut run = ChipRun::default();
    let mut clocks = TwoClocks::new(stim.timing.pclk_ps, system_clock_ps(params), 0);
    let mut camera = DvpPlayer::new(&stream);
    let end_ps = (stream.len() as u64 * stim.timing.pclk_ps + stim.tail_us * 1_000_000)
        .min(stim.max_ns.map_or(u64::MAX, |ns| ns * 1000));
    let (mut cycle, mut pwm_high, mut pwm_start) = (0u64, 0u64, None::<(u64, bool)>);
    uut.reset_n.next = true;
    // XCLK's clock primitive is in the board wrapper, not in the core.
    uut.xclk_locked.next = true;
    let mut waves = match &stim.vcd {
        Some(path) => {
            let file = std::io::BufWriter::new(std::fs::File::create(path)?);
            Some(write_vcd_header(file, &uut))
        }
        None => None,
    };
    let (mut vid_phase, mut vid_vsync) = (0usize, false);
    let new_spaces = || {
        (
            HoughSpaces {
                inner: HoughSpace::zeros(params),
                outer: HoughSpace::zeros(params),
            },
            Combined {
                space: HoughSpace::zeros(params),
                max_vote: 0,
            },
        )
    };
    let mut scanning = new_spaces();
    let mut frame_spaces: Vec<(HoughSpaces, Combined)> = vec![];
    let (mut extractions, mut max_votes, mut thresholds) = (vec![], vec![], vec![]);
    let mut verdicts = vec![];
    let mut refusals: Vec<(u32, u32)> = vec![];
    let window = params.filter.window as usize;
    while clocks.now_ps() < end_ps {
        let t_ps = clocks.now_ps();
        let toggle = clocks.next();
        match toggle {
            Toggle::Pclk(level) => {
                if !level {
                    // Falling edge: the camera presents the next cycle's signals.
                    let c = camera.next_cycle();
                    uut.cam_vsync.next = c.vsync;
                    uut.cam_href.next = c.href;
                    // The pins' bits enter the core at the top (an 8-bit camera).
                    let shift = 10 - params.frame.data_bits;
                    uut.cam_data.next = ((c.data as u64) << shift).to_bits();
                }
                uut.cam_pclk.next = Clock::from(level);
            }
            Toggle::System(level) => {
                if !level {
                    uut.rc_trigger.next = stim.receiver.trigger.level(t_ps);
                    uut.rc_yaw.next = stim.receiver.manual.level(t_ps);
                }
                uut.clock.next = Clock::from(level);
            }
        }
        assert!(simulate(&mut uut, 2000), "logic did not settle");
        if let Some(mut w) = waves.take() {
            w.timestamp(t_ps)?;
            waves = Some(write_vcd_change(w, &uut));
        }
        if toggle == Toggle::Pclk(true) {
            // The video: a frame starts at VSYNC; a pixel lasts two PCLK.
            // VSYNC at its configured polarity.
            let vsync = uut.vid_vsync.val() ^ params.video.vsync_active_low;
            if vsync && !vid_vsync {
                run.video.push(vec![]);
            }
            vid_vsync = vsync;
            if uut.vid_de.val() {
                if vid_phase % 2 == 0 {
                    if let Some(frame) = run.video.last_mut() {
                        frame.push(
                            [uut.vid_r.val(), uut.vid_g.val(), uut.vid_b.val()]
                                .map(|v| (v.index() >> (8 - params.video.color_bits)) as u8),
                        );
                    }
                }
                vid_phase += 1;
            } else {
                vid_phase = 0;
            }
        }
        if toggle != Toggle::System(true) {
            continue;
        }
        // Observe right after each system rising edge.
        cycle += 1;
        let f = &uut.front;
        if stim.observe_spaces {
            record_scan(f, &mut scanning.0, &mut scanning.1.space);
        }
        if f.frame_done.val() {
            let max_vote = f.max_vote.val().index() as u32;
            max_votes.push(max_vote);
            thresholds.push(f.otsu.used.val().index() as u32);
            refusals.push((
                f.inner_objects.val().index() as u32,
                f.refusal.val().index() as u32,
            ));
            if stim.observe_spaces {
                let mut done = std::mem::replace(&mut scanning, new_spaces());
                done.1.max_vote = max_vote;
                frame_spaces.push(done);
            }
        }
        if uut.extractor.done.val() {
            extractions.push(read_extraction(&uut.extractor));
        }
        if uut.shape.done.val() {
            verdicts.push(uut.shape.bar_like.val());
        }
        if uut.yaw.done.val() {
            let y = &uut.yaw;
            let i = run.records.len();
            let extraction = extractions.get(i).copied().unwrap_or_default();
            let max_vote = max_votes.get(i).copied().unwrap_or_default();
            run.records.push(FrameRecord {
                spaces: frame_spaces.get(i).cloned(),
                y_threshold: thresholds.get(i).copied().unwrap_or_default(),
                inner_objects: refusals.get(i).map_or(0, |r| r.0),
                refusal: refusals.get(i).map_or(0, |r| r.1),
                max_vote,
                extraction,
                bar_like: verdicts.get(i).copied().unwrap_or_default(),
                outcome: y.outcome.val().index() as u32,
                command: y.command.val().index() as u32,
                pulse_us: y.pulse_us.val().index() as u32,
                filled: y.filter.window.filled_r.q.val(),
                next_slot: y.filter.window.next_slot.q.val().index() as u32,
                window: y.filter.window.slots[..window]
                    .iter()
                    .map(|r| r.q.val().index() as u32)
                    .collect(),
                prev_error: y.history.prev_error.q.val().index() as u32,
                prev_valid: y.history.prev_valid.q.val(),
                integral: y.history.integral.q.val().index() as u32,
                led_found: uut.led_found.val(),
                led_error: uut.led_error.val(),
            });
            run.updates.push(cycle);
        }
        if uut.pwm_yaw.val() {
            pwm_start.get_or_insert((cycle, uut.led_auto.val()));
            pwm_high += 1;
        } else if let Some((start, auto)) = pwm_start.take() {
            run.pulses.push(Pulse {
                start,
                width_us: (pwm_high / per_us) as u32,
                auto,
            });
            pwm_high = 0;
            if let (Some(n), Some(&last)) = (stim.stop_after, run.updates.last()) {
                if run.updates.len() >= n && start > last {
                    break;
                }
            }
        }
    }
    run.cycles = cycle;
    Ok(run)
}
