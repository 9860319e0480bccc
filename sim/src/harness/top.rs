//! The whole chip (`PerchTop`) in rust-hdl simulation: a camera on PCLK, the
//! system clock, receiver pulses on the RC pins, the PWM pin measured.

use super::camera_capture::{dvp_stream, DvpCycle, DvpTiming};
use super::extract::read_extraction;
use super::front_half::record_scan;
use crate::frame::Frame;
use crate::model::add_suppress::Combined;
use crate::model::extract::Extraction;
use crate::model::hough::{HoughSpace, HoughSpaces};
use perch_hdl::top::PerchTop;
use perch_hdl::Params;
use rust_hdl::prelude::*;

/// What happened on the chip, in order.
#[derive(Debug, Clone, Default)]
pub struct ChipRun {
    /// Every extraction result, with the system-clock cycle it was done.
    pub extractions: Vec<(u64, Extraction)>,
    /// Every yaw-control update: (cycle, commanded pulse width µs).
    pub yaw_updates: Vec<(u64, u32)>,
    /// Every PWM pulse on the output pin: (cycle of its rising edge, width µs).
    pub pwm_pulses: Vec<(u64, u32)>,
    /// Per frame, the spaces the scan read and the combined space it wrote
    /// (collected when `ChipStimulus::observe_spaces`).
    pub spaces: Vec<(HoughSpaces, Combined)>,
    /// Per yaw update, the low-pass filter's registers: (filled, next slot, window).
    pub filter: Vec<(bool, u32, Vec<u32>)>,
    /// Per yaw update, (outcome, command).
    pub yaw_outcomes: Vec<(u32, u32)>,
    /// The video output, one list of RGB pixels per frame (split at its VSYNC).
    pub video: Vec<Vec<[u8; 3]>>,
    pub cycles: u64,
}

/// Receiver pulses: `width_us` high every `period_us` (0 = no signal).
#[derive(Debug, Clone, Copy)]
pub struct RcPulses {
    pub width_us: u32,
    pub period_us: u32,
}

pub struct ChipStimulus {
    pub pclk_ns: u64,
    pub timing: DvpTiming,
    pub trigger: RcPulses,
    pub manual: RcPulses,
    /// Run on this long after the last camera cycle (µs).
    pub tail_us: u64,
    /// Collect the Hough spaces from the scan (slower).
    pub observe_spaces: bool,
    /// Stop after this much simulated time (ns), whatever happened.
    pub max_ns: Option<u64>,
    /// Stop once `frames` yaw updates have happened and a PWM pulse begun
    /// after the last one has ended (instead of running the whole tail).
    pub stop_after: Option<usize>,
}

/// Drive the chip with `frames` (as YUYV 4:2:2 lines) and record its outputs.
pub fn run_chip(params: &Params, frames: &[Frame], stim: &ChipStimulus) -> ChipRun {
    let order = params.frame.yuv_order;
    let lines: Vec<Vec<Vec<u16>>> = frames
        .iter()
        .map(|f| {
            let words = f.to_yuv422(order);
            words.chunks(2 * f.width).map(|l| l.to_vec()).collect()
        })
        .collect();
    let stream: Vec<DvpCycle> = dvp_stream(&lines, &stim.timing);

    let mut uut = PerchTop::new(params);
    uut.connect_all();
    let sys_ns = 1_000_000_000 / params.clock.system_hz as u64;
    let per_us = params.clock.system_hz as u64 / 1_000_000;
    let mut run = ChipRun::default();
    let (mut t_pclk, mut t_sys) = (0u64, 0u64);
    let (mut pclk, mut sys) = (false, false);
    let mut next = 0usize;
    let end_ns = (stream.len() as u64 * stim.pclk_ns + stim.tail_us * 1000)
        .min(stim.max_ns.unwrap_or(u64::MAX));
    let (mut cycle, mut pwm_high, mut pwm_start) = (0u64, 0u64, None::<u64>);
    uut.reset_n.next = true;
    // High for width_us, starting 100 µs into every period.
    let rc_level = |p: RcPulses, t_ns: u64| {
        let phase = (t_ns / 1000) % p.period_us.max(1) as u64;
        p.period_us > 0 && phase >= 100 && phase - 100 < p.width_us as u64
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
    let window = params.filter.window as usize;
    while t_pclk.min(t_sys) < end_ns {
        let mut rose = false;
        let mut pclk_rose = false;
        if t_pclk <= t_sys {
            pclk = !pclk;
            pclk_rose = pclk;
            if !pclk {
                let c = stream.get(next).copied().unwrap_or_default();
                next += 1;
                uut.cam_vsync.next = c.vsync;
                uut.cam_href.next = c.href;
                uut.cam_data.next = (c.data as u64).to_bits();
            }
            uut.cam_pclk.next = Clock::from(pclk);
            t_pclk += stim.pclk_ns / 2;
        } else {
            sys = !sys;
            rose = sys;
            if !sys {
                uut.rc_trigger.next = rc_level(stim.trigger, t_sys);
                uut.rc_yaw.next = rc_level(stim.manual, t_sys);
            }
            uut.clock.next = Clock::from(sys);
            t_sys += sys_ns / 2;
        }
        assert!(simulate(&mut uut, 2000), "logic did not settle");
        if pclk_rose {
            // The video: a frame starts at VSYNC; a pixel lasts two PCLK.
            if uut.vid_vsync.val() && !vid_vsync {
                run.video.push(vec![]);
            }
            vid_vsync = uut.vid_vsync.val();
            if uut.vid_href.val() {
                if vid_phase % 2 == 0 {
                    if let Some(frame) = run.video.last_mut() {
                        frame.push(
                            [uut.vid_r.val(), uut.vid_g.val(), uut.vid_b.val()]
                                .map(|v| v.index() as u8),
                        );
                    }
                }
                vid_phase += 1;
            } else {
                vid_phase = 0;
            }
        }
        // Observe right after each system rising edge.
        if rose {
            cycle += 1;
            if uut.extractor.done.val() {
                run.extractions
                    .push((cycle, read_extraction(&uut.extractor)));
            }
            if uut.yaw.done.val() {
                run.yaw_updates
                    .push((cycle, uut.yaw.pulse_us.val().index() as u32));
                let y = &uut.yaw;
                run.filter.push((
                    y.filled.q.val(),
                    y.next_slot.q.val().index() as u32,
                    y.window[..window]
                        .iter()
                        .map(|r| r.q.val().index() as u32)
                        .collect(),
                ));
                run.yaw_outcomes.push((
                    y.outcome.val().index() as u32,
                    y.command.val().index() as u32,
                ));
            }
            if stim.observe_spaces {
                let f = &uut.front;
                record_scan(f, &mut scanning.0, &mut scanning.1.space);
                if f.frame_done.val() {
                    let mut done = std::mem::replace(&mut scanning, new_spaces());
                    done.1.max_vote = f.max_vote.val().index() as u32;
                    run.spaces.push(done);
                }
            }
            if uut.pwm_yaw.val() {
                pwm_start.get_or_insert(cycle);
                pwm_high += 1;
            } else if let Some(start) = pwm_start.take() {
                run.pwm_pulses.push((start, (pwm_high / per_us) as u32));
                pwm_high = 0;
                if let (Some(n), Some(&(last, _))) = (stim.stop_after, run.yaw_updates.last()) {
                    if run.yaw_updates.len() >= n && start > last {
                        break;
                    }
                }
            }
        }
    }
    run.cycles = cycle;
    run
}
