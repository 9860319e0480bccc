//! What drives the chip's pins in every simulation, declared once: the
//! camera's timing and its DVP stream, the receiver's pulses, the two
//! unrelated clocks, and how long a run goes on after the last frame. The
//! rust-hdl harnesses, the Verilog testbench (`perch testbench`) and the
//! tests all take their stimulus from here.

use crate::frame::Frame;
use perch_hdl::front_half::PhaseLengths;
use perch_hdl::{Params, ThresholdMode};

/// Camera timing on the pins: the PCLK period and the blanking around the
/// active video, in PCLK cycles (a pixel is two PCLK: Y and chroma).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CameraTiming {
    pub pclk_ps: u64,
    /// Idle PCLK cycles before the first VSYNC: `LEAD_CYCLES`, and the
    /// camera setup after power-up (the chip drops frames until it is done).
    pub lead_cycles: u64,
    pub vsync_cycles: u64,
    pub back_porch_cycles: u64,
    pub h_blank_cycles: u64,
    pub v_blank_cycles: u64,
}

impl CameraTiming {
    /// OV7670-style timing for the configuration: at 640x480, 784 pixel
    /// times per line and 510 lines (30 fps at a 24 MHz PCLK); smaller frames
    /// keep the proportions, with the vertical blanking stretched to cover
    /// the post-frame work with room to spare. PCLK is 24 MHz, or less when
    /// the system clock is slow: the front half takes a pixel every other
    /// system clock, and a pixel is two PCLK.
    pub fn for_params(p: &Params) -> CameraTiming {
        let sys_hz = p.clock.system_hz as u64;
        let pclk_hz = 24_000_000u64.min(sys_hz * 4 / 5);
        let w = p.frame.width as u64;
        let line_px = (w * 784).div_ceil(640).max(w + 16);
        let line_cycles = 2 * line_px;
        let blank_lines = (30 * p.frame.height as u64)
            .div_ceil(480)
            .max(post_frame_pclk(p, pclk_hz).div_ceil(line_cycles))
            .max(3);
        let h_blank = line_cycles - 2 * w;
        // Blanking: VSYNC 3 lines (or 1/10), back porch, front porch (after the last line).
        let vsync_lines = (blank_lines / 10).max(1);
        let back_lines = (blank_lines * 17 / 30).max(1);
        let front_lines = blank_lines - vsync_lines - back_lines;
        let pclk_ps = 1_000_000_000_000 / pclk_hz;
        CameraTiming {
            pclk_ps,
            lead_cycles: lead_cycles(p, pclk_ps),
            vsync_cycles: vsync_lines * line_cycles,
            back_porch_cycles: back_lines * line_cycles - h_blank,
            h_blank_cycles: h_blank,
            v_blank_cycles: front_lines * line_cycles,
        }
    }

    /// A camera as fast as the chip takes it: PCLK at 4/5 of the system
    /// clock (a pixel every 2.5 system clocks, where the front half takes one
    /// every 2), 16 pixel times of line blanking, one line each of VSYNC and
    /// back porch, and a front porch just covering the post-frame work.
    pub fn fast(p: &Params) -> CameraTiming {
        let pclk_hz = p.clock.system_hz as u64 * 4 / 5;
        let h_blank = 32;
        let line_cycles = 2 * p.frame.width as u64 + h_blank;
        let pclk_ps = 1_000_000_000_000 / pclk_hz;
        CameraTiming {
            pclk_ps,
            lead_cycles: lead_cycles(p, pclk_ps),
            vsync_cycles: line_cycles,
            back_porch_cycles: line_cycles,
            h_blank_cycles: h_blank,
            v_blank_cycles: post_frame_pclk(p, pclk_hz),
        }
    }

    /// Short blanking for block tests that do no post-frame work.
    pub fn short(pclk_ps: u64) -> CameraTiming {
        CameraTiming {
            pclk_ps,
            lead_cycles: LEAD_CYCLES as u64,
            vsync_cycles: 12,
            back_porch_cycles: 20,
            h_blank_cycles: 16,
            v_blank_cycles: 40,
        }
    }

    /// PCLK cycles from a frame's VSYNC to its last pixel.
    pub fn last_pixel_cycles(&self, p: &Params) -> u64 {
        let line = 2 * p.frame.width as u64 + self.h_blank_cycles;
        self.vsync_cycles + self.back_porch_cycles + p.frame.height as u64 * line
            - self.h_blank_cycles
    }

    /// PCLK cycles per frame, blanking included.
    pub fn frame_cycles(&self, p: &Params) -> u64 {
        let w = p.frame.width as u64;
        self.vsync_cycles
            + self.back_porch_cycles
            + p.frame.height as u64 * (2 * w + self.h_blank_cycles)
            + self.v_blank_cycles
    }
}

/// PCLK cycles before the first VSYNC: the chip's camera setup
/// (`camera_setup::setup_clocks`, from power-up) and `LEAD_CYCLES` more.
pub fn lead_cycles(p: &Params, pclk_ps: u64) -> u64 {
    let setup_ps = perch_hdl::camera_setup::setup_clocks(p) * system_clock_ps(p);
    LEAD_CYCLES as u64 + setup_ps.div_ceil(pclk_ps)
}

/// System clocks of the post-frame work, generously bounded: the front
/// half's drain, scan and clear, the extraction (K + 6 passes of the bins
/// and 16 clocks each: the port's latency, the candidate stages' drain and
/// the row's end take about 10) and the yaw control, or Otsu's pass (which
/// runs beside them) when it is longer.
pub fn post_frame_clocks(p: &Params) -> u64 {
    let bins = p.rho_bins() as u64;
    let k = p.angles() as u64;
    let lengths = PhaseLengths::new(p);
    let shape = perch_hdl::shape::max_clocks(p);
    let work = lengths.to_result() + (k + 6) * (bins + 16) + shape + lengths.clear + 200;
    match p.binarize.mode {
        ThresholdMode::Static => work,
        ThresholdMode::Otsu => work.max(perch_hdl::otsu::pass_clocks(p) + 200),
    }
}

/// PCLK cycles that cover the post-frame work with half again to spare.
fn post_frame_pclk(p: &Params, pclk_hz: u64) -> u64 {
    (post_frame_clocks(p) * 3 / 2) * pclk_hz / p.clock.system_hz as u64 + 1
}

/// The camera timings a co-simulation can run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Camera {
    /// The configuration's camera: VGA at 30 fps at the default size.
    Vga30,
    /// As fast as the chip takes pixels (`CameraTiming::fast`).
    Fast,
}

impl Camera {
    pub const ALL: [Camera; 2] = [Camera::Vga30, Camera::Fast];

    /// The name on the command line (`perch sim --camera`).
    pub fn cli_name(self) -> &'static str {
        match self {
            Camera::Vga30 => "vga30",
            Camera::Fast => "fast",
        }
    }

    /// What it is, in a line (the command line's help).
    pub fn about(self) -> &'static str {
        match self {
            Camera::Vga30 => "The configuration's camera (VGA at 30 fps at 640x480)",
            Camera::Fast => {
                "Pixels as fast as the chip takes them, blanking cut to the post-frame work"
            }
        }
    }

    pub fn timing(self, p: &Params) -> CameraTiming {
        match self {
            Camera::Vga30 => CameraTiming::for_params(p),
            Camera::Fast => CameraTiming::fast(p),
        }
    }
}

/// One PCLK cycle of the camera's output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DvpCycle {
    pub vsync: bool,
    pub href: bool,
    pub data: u16,
}

/// Idle PCLK cycles before the first VSYNC and after the last.
pub const LEAD_CYCLES: usize = 4;
pub const TRAIL_CYCLES: usize = 8;

/// The DVP cycles of frames given as lines of 10-bit words (a well-formed
/// line has 2·W words), each frame opened by a VSYNC pulse; a final VSYNC
/// closes the last frame.
pub fn dvp_stream(frames: &[Vec<Vec<u16>>], t: &CameraTiming) -> Vec<DvpCycle> {
    let idle = DvpCycle::default();
    let vsync = DvpCycle {
        vsync: true,
        ..idle
    };
    let n = |c: u64| c as usize;
    let mut out = vec![idle; n(t.lead_cycles)];
    for lines in frames {
        out.extend(std::iter::repeat(vsync).take(n(t.vsync_cycles)));
        out.extend(std::iter::repeat(idle).take(n(t.back_porch_cycles)));
        for line in lines {
            out.extend(line.iter().map(|&data| DvpCycle {
                href: true,
                data,
                vsync: false,
            }));
            out.extend(std::iter::repeat(idle).take(n(t.h_blank_cycles)));
        }
        out.extend(std::iter::repeat(idle).take(n(t.v_blank_cycles)));
    }
    out.extend(std::iter::repeat(vsync).take(n(t.vsync_cycles)));
    out.extend(std::iter::repeat(idle).take(TRAIL_CYCLES));
    out
}

/// Plays a DVP stream: each PCLK falling edge, the camera presents the next
/// cycle's signals (idle once the stream is over).
#[derive(Debug, Clone)]
pub struct DvpPlayer<'a> {
    stream: &'a [DvpCycle],
    next: usize,
}

impl<'a> DvpPlayer<'a> {
    pub fn new(stream: &'a [DvpCycle]) -> DvpPlayer<'a> {
        DvpPlayer { stream, next: 0 }
    }

    /// The signals for the next PCLK cycle.
    pub fn next_cycle(&mut self) -> DvpCycle {
        let c = self.stream.get(self.next).copied().unwrap_or_default();
        self.next += 1;
        c
    }
}

/// Frames as the camera's 4:2:2 lines on its `frame.data_bits` pins, in
/// the configured order (an 8-bit camera has the top 8 of each Y10).
pub fn camera_lines(p: &Params, frames: &[Frame]) -> Vec<Vec<Vec<u16>>> {
    let drop = 10 - p.frame.data_bits;
    frames
        .iter()
        .map(|f| {
            f.to_yuv422(p.frame.yuv_order)
                .into_iter()
                .map(|w| w >> drop)
                .collect::<Vec<_>>()
                .chunks(2 * f.width)
                .map(|l| l.to_vec())
                .collect()
        })
        .collect()
}

/// A frame as the chip sees it through a `frame.data_bits` camera: an
/// 8-bit camera's Y8 enters as Y10 = Y8 << 2 (the two low bits zero).
pub fn delivered(p: &Params, frame: &Frame) -> Frame {
    let drop = 10 - p.frame.data_bits;
    Frame {
        y: frame.y.iter().map(|&y| (y >> drop) << drop).collect(),
        ..frame.clone()
    }
}

/// Where a receiver pulse starts within its period.
pub const RC_OFFSET_US: u32 = 100;

/// One receiver channel: high for `width_us`, `RC_OFFSET_US` into every
/// `period_us` (0: no signal).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RcPulses {
    pub width_us: u32,
    pub period_us: u32,
}

impl RcPulses {
    /// The channel's level at `t_ps`.
    pub fn level(&self, t_ps: u64) -> bool {
        let phase = (t_ps / 1_000_000) % self.period_us.max(1) as u64;
        self.period_us > 0
            && phase >= RC_OFFSET_US as u64
            && phase - (RC_OFFSET_US as u64) < self.width_us as u64
    }
}

/// One receiver channel as its pulses: (start ps, width µs), in time order,
/// not overlapping.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct RcTrain(pub Vec<(u64, u32)>);

impl RcTrain {
    /// `c` repeated until `end_ps`.
    pub fn periodic(c: &RcPulses, end_ps: u64) -> RcTrain {
        let period = c.period_us as u64 * 1_000_000;
        if period == 0 {
            return RcTrain::default();
        }
        let offset = RC_OFFSET_US as u64 * 1_000_000;
        RcTrain(
            (0..)
                .map(|n| n * period + offset)
                .take_while(|&t| t < end_ps)
                .map(|t| (t, c.width_us))
                .collect(),
        )
    }

    /// The channel's level at `t_ps`.
    pub fn level(&self, t_ps: u64) -> bool {
        let i = self.0.partition_point(|&(start, _)| start <= t_ps);
        i > 0 && {
            let (start, w) = self.0[i - 1];
            t_ps < start + w as u64 * 1_000_000
        }
    }

    /// When its last pulse ends.
    pub fn end_ps(&self) -> u64 {
        self.0.last().map_or(0, |&(s, w)| s + w as u64 * 1_000_000)
    }
}

/// The receiver's two channels over a run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Receiver {
    pub trigger: RcTrain,
    pub manual: RcTrain,
}

/// The trigger channel's pulse that selects automatic yaw, and the manual
/// yaw channel's pulse, in the automatic-mode runs.
pub const TRIGGER_AUTO_US: u32 = 1900;
pub const MANUAL_US: u32 = 1300;

/// The trigger pulse the receiver scenarios send for automatic yaw:
/// `TRIGGER_AUTO_US`, or the top of the valid range when the configuration
/// switches at more (`rc.trigger_on_us` above 1,900 µs: the fixed width
/// then left the chip in manual mode while the model expected automatic,
/// found by the configuration fuzzer).
pub fn trigger_auto_us(p: &Params) -> u32 {
    match TRIGGER_AUTO_US >= p.rc.trigger_on_us && TRIGGER_AUTO_US <= p.rc.valid_max_us {
        true => TRIGGER_AUTO_US,
        false => p.rc.valid_max_us,
    }
}

/// The trigger pulse for manual yaw: `TRIGGER_OFF_US`, or the bottom of the
/// valid range when that is not below `rc.trigger_on_us`.
pub fn trigger_off_us(p: &Params) -> u32 {
    match TRIGGER_OFF_US < p.rc.trigger_on_us && TRIGGER_OFF_US >= p.rc.valid_min_us {
        true => TRIGGER_OFF_US,
        false => p.rc.valid_min_us,
    }
}

/// The receiver's period: 50 Hz, or faster with a short PWM frame (reduced
/// configurations), so that automatic mode is on early.
pub fn rc_period_us(p: &Params) -> u32 {
    20_000u32.min((4 * p.pwm.period_us).max(5_000))
}

/// What the operator does with the receiver during a co-simulation (`perch sim --rc`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RcScenario {
    /// The trigger on (1900 µs) throughout, the manual stick off centre (1300 µs).
    Auto,
    /// The trigger off (1100 µs); the manual stick moving, its pulses
    /// jittered in width and phase: they must appear on the PWM pin.
    Manual,
    /// The manual stick moving; the trigger on, switched off with a pulse
    /// ending in the middle of a PWM frame, and on again with one ending
    /// during a frame's post-frame work.
    Switching,
    /// Automatic, then the receiver silent for longer than `rc.timeout_ms`,
    /// then malformed pulses (too short, too long), then automatic again.
    Lost,
}

impl RcScenario {
    pub const ALL: [RcScenario; 4] = [
        RcScenario::Auto,
        RcScenario::Manual,
        RcScenario::Switching,
        RcScenario::Lost,
    ];

    /// The name on the command line (`perch sim --rc`).
    pub fn cli_name(self) -> &'static str {
        match self {
            RcScenario::Auto => "auto",
            RcScenario::Manual => "manual",
            RcScenario::Switching => "switching",
            RcScenario::Lost => "lost",
        }
    }

    /// What the operator does, in a line (the command line's help).
    pub fn about(self) -> &'static str {
        match self {
            RcScenario::Auto => "The trigger on throughout (automatic yaw)",
            RcScenario::Manual => {
                "The trigger off; the manual stick moving, jittered: it must pass through"
            }
            RcScenario::Switching => {
                "The trigger switched off mid PWM frame and on during the post-frame work"
            }
            RcScenario::Lost => "Silent past the timeout, then malformed pulses, then good again",
        }
    }

    /// The chip's mode throughout the scenario, where it has one (the
    /// telemetry's mode digit is compared then).
    pub fn telemetry_mode(self) -> Option<bool> {
        match self {
            RcScenario::Auto => Some(true),
            RcScenario::Manual => Some(false),
            RcScenario::Switching | RcScenario::Lost => None,
        }
    }
}

impl Receiver {
    /// `RcScenario::Auto` until `end_ps`.
    pub fn automatic(p: &Params, end_ps: u64) -> Receiver {
        let period_us = rc_period_us(p);
        let channel = |width_us| {
            RcTrain::periodic(
                &RcPulses {
                    width_us,
                    period_us,
                },
                end_ps,
            )
        };
        Receiver {
            trigger: channel(trigger_auto_us(p)),
            manual: channel(MANUAL_US),
        }
    }

    /// The scenario over frames `frames` of `timing` (a run of `end_ps`); a
    /// scenario may need longer (`Receiver::end_ps`).
    pub fn scenario(
        p: &Params,
        scenario: RcScenario,
        timing: &CameraTiming,
        end_ps: u64,
        seed: u64,
    ) -> Receiver {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let period_us = rc_period_us(p);
        let us = 1_000_000u64;
        let period = period_us as u64 * us;
        let auto = Receiver::automatic(p, end_ps);
        // The moving stick: a slow sine with jitter in width and in phase.
        let mut stick = |end: u64| {
            let (lo, hi) = (p.rc.valid_min_us + 50, p.rc.valid_max_us - 50);
            let mut pulses = vec![];
            for n in 0u64.. {
                let t = n * period + (RC_OFFSET_US as u64 + rng.gen_range(0..200)) * us;
                if t >= end {
                    break;
                }
                let w = p.pwm.stable_us as f64 + 300.0 * (0.7 * n as f64).sin();
                let w = (w.round() as i64 + rng.gen_range(-15..=15)) as u32;
                pulses.push((t, w.clamp(lo, hi)));
            }
            RcTrain(pulses)
        };
        match scenario {
            RcScenario::Auto => auto,
            RcScenario::Manual => Receiver {
                trigger: RcTrain::periodic(
                    &RcPulses {
                        width_us: trigger_off_us(p),
                        period_us,
                    },
                    end_ps,
                ),
                manual: stick(end_ps),
            },
            RcScenario::Switching => {
                // Off with the pulse that ends mid PWM frame near a quarter
                // of the run; on again with the one ending a third into the
                // post-frame work of the frame nearest to 60 % of it.
                let pwm = p.pwm.period_us as u64 * us;
                let off_end = (end_ps / 4 / pwm) * pwm + pwm / 2;
                let frame_ps = timing.frame_cycles(p) * timing.pclk_ps;
                let k = (end_ps * 6 / 10) / frame_ps.max(1);
                let work = post_frame_clocks(p) * system_clock_ps(p);
                let on_end =
                    (timing.lead_cycles + k * timing.frame_cycles(p) + timing.last_pixel_cycles(p))
                        * timing.pclk_ps
                        + work / 3;
                let mut pulses: Vec<(u64, u32)> = vec![];
                for &(start, _) in &auto.trigger.0 {
                    let (off_us, on_us) = (trigger_off_us(p), trigger_auto_us(p));
                    let (w_off, w_on) = (off_us as u64 * us, on_us as u64 * us);
                    let pulse = if start + period > off_end && start <= off_end - w_off {
                        (off_end - w_off, off_us)
                    } else if start + period > on_end && start <= on_end.saturating_sub(w_on) {
                        (on_end - w_on, on_us)
                    } else if start > off_end && start < on_end {
                        (start, off_us)
                    } else {
                        (start, on_us)
                    };
                    // A moved pulse may leave no room for the next: drop that one.
                    let clear = pulses
                        .last()
                        .is_none_or(|&(s, w)| s + w as u64 * us + 100 * us < pulse.0);
                    if clear {
                        pulses.push(pulse);
                    }
                }
                Receiver {
                    trigger: RcTrain(pulses),
                    manual: stick(end_ps),
                }
            }
            RcScenario::Lost => {
                // Silent from a fifth of the run for the timeout and two
                // periods more, then three periods of malformed pulses, then
                // three good periods (the run goes on for them if need be).
                let from = (end_ps / 5 / period) * period;
                let silent_to = from + (p.rc.timeout_ms as u64 * 1000 + 2 * period_us as u64) * us;
                let bad_to = silent_to + 3 * period;
                let end = end_ps.max(bad_to + 3 * period);
                let bad = [p.rc.valid_min_us / 2, p.rc.valid_max_us + 300];
                let channel = |good: u32| {
                    RcTrain(
                        RcTrain::periodic(
                            &RcPulses {
                                width_us: good,
                                period_us,
                            },
                            end,
                        )
                        .0
                        .into_iter()
                        .enumerate()
                        .filter(|&(_, (t, _))| !(from..silent_to).contains(&t))
                        .map(|(n, (t, w))| {
                            if (silent_to..bad_to).contains(&t) {
                                (t, bad[n % 2])
                            } else {
                                (t, w)
                            }
                        })
                        .collect(),
                    )
                };
                Receiver {
                    trigger: channel(trigger_auto_us(p)),
                    manual: channel(MANUAL_US),
                }
            }
        }
    }

    /// When its last pulse ends.
    pub fn end_ps(&self) -> u64 {
        self.trigger.end_ps().max(self.manual.end_ps())
    }

    /// When a run of `end_ps` must go on to for this receiver: `None` when
    /// its pulses end with the run; for a scenario whose pulses go on longer
    /// (more than a receiver period past `end_ps`), a PWM frame after its
    /// last pulse, so that the pulse is selected and its frame on the pin.
    pub fn overrun_ps(&self, p: &Params, end_ps: u64) -> Option<u64> {
        let us = 1_000_000;
        (self.end_ps() > end_ps + rc_period_us(p) as u64 * us)
            .then(|| self.end_ps() + p.pwm.period_us as u64 * us)
    }
}

/// The trigger channel's pulse in manual mode (the switch off).
pub const TRIGGER_OFF_US: u32 = 1100;

/// The receiver of a closed-loop flight: the trigger switch off, on from
/// `auto_from_s` (automatic yaw), off again from `auto_until_s` if given;
/// the manual yaw stick at neutral (T_stable) throughout. Both channels at
/// 50 Hz, each pulse `RC_OFFSET_US` into its period; a pulse's width is the
/// switch's position when it begins.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriggerSchedule {
    pub auto_from_s: f64,
    pub auto_until_s: Option<f64>,
}

impl TriggerSchedule {
    pub const PERIOD_US: u32 = 20_000;

    /// The trigger pulse that begins at `start_ps`.
    pub fn width_at(&self, start_ps: u64) -> u32 {
        self.spans_ps()
            .iter()
            .rev()
            .find(|&&(from, _)| from <= start_ps)
            .map_or(TRIGGER_OFF_US, |&(_, w)| w)
    }

    /// Start time (ps) of the trigger pulse in receiver period `n`.
    pub fn pulse_start_ps(n: u64) -> u64 {
        (n * Self::PERIOD_US as u64 + RC_OFFSET_US as u64) * 1_000_000
    }

    /// The trigger channel's pulses until `end_ps`.
    pub fn train(&self, end_ps: u64) -> RcTrain {
        let mut t = RcTrain::periodic(
            &RcPulses {
                width_us: TRIGGER_OFF_US,
                period_us: Self::PERIOD_US,
            },
            end_ps,
        );
        for pulse in &mut t.0 {
            pulse.1 = self.width_at(pulse.0);
        }
        t
    }

    /// The switch's changes as (from ps, pulse width) spans.
    fn spans_ps(&self) -> Vec<(u64, u32)> {
        let ps = |s: f64| (s * 1e12).round() as u64;
        let mut spans = vec![(0, TRIGGER_OFF_US), (ps(self.auto_from_s), TRIGGER_AUTO_US)];
        if let Some(u) = self.auto_until_s {
            spans.push((ps(u), TRIGGER_OFF_US));
        }
        spans
    }
}

/// How long a run goes on after the camera's stream: 4 ms for the post-frame
/// work, then up to a PWM frame until the last result's command is latched
/// and the longest pulse it can be on the pin.
pub fn tail_us(p: &Params) -> u64 {
    let longest = p.c_plus_us().max(p.rc.valid_max_us).max(p.pwm.stable_us);
    POST_FRAME_US + p.pwm.period_us as u64 + longest as u64
}

/// The time allowed for the post-frame work after a stream's last frame.
pub const POST_FRAME_US: u64 = 4_000;

/// The PCLK cycles of `dvp_stream` for `frames` well-formed frames of `t`.
pub fn stream_cycles(p: &Params, t: &CameraTiming, frames: usize) -> u64 {
    t.lead_cycles + frames as u64 * t.frame_cycles(p) + t.vsync_cycles + TRAIL_CYCLES as u64
}

/// When a co-simulation of `frames` frames ends: reset, the camera's
/// stream, and the tail.
pub fn run_end_ps(p: &Params, timing: &CameraTiming, frames: usize) -> u64 {
    reset_ps(p) + stream_cycles(p, timing, frames) * timing.pclk_ps + tail_us(p) * 1_000_000
}

/// How long the testbenches hold the chip in reset: 20 system clocks.
pub fn reset_ps(p: &Params) -> u64 {
    20 * system_clock_ps(p)
}

/// The system clock's period in ps.
pub fn system_clock_ps(p: &Params) -> u64 {
    1_000_000_000_000 / p.clock.system_hz as u64
}

/// Which clock toggled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Toggle {
    /// The camera's PCLK, now at this level.
    Pclk(bool),
    /// The system clock, now at this level.
    System(bool),
}

/// Two free-running, unrelated clocks, both starting low: each call to
/// `next` toggles the one whose edge comes first (PCLK on a tie).
#[derive(Debug, Clone)]
pub struct TwoClocks {
    half_pclk_ps: u64,
    half_sys_ps: u64,
    t_pclk: u64,
    t_sys: u64,
    pclk: bool,
    sys: bool,
}

impl TwoClocks {
    /// `sys_delay_ps`: when the system clock's first edge comes.
    pub fn new(pclk_ps: u64, sys_ps: u64, sys_delay_ps: u64) -> TwoClocks {
        TwoClocks {
            half_pclk_ps: (pclk_ps / 2).max(1),
            half_sys_ps: (sys_ps / 2).max(1),
            t_pclk: 0,
            t_sys: sys_delay_ps,
            pclk: false,
            sys: false,
        }
    }

    /// The time of the edge `next` will make.
    pub fn now_ps(&self) -> u64 {
        self.t_pclk.min(self.t_sys)
    }

    pub fn next(&mut self) -> Toggle {
        if self.t_pclk <= self.t_sys {
            self.pclk = !self.pclk;
            self.t_pclk += self.half_pclk_ps;
            Toggle::Pclk(self.pclk)
        } else {
            self.sys = !self.sys;
            self.t_sys += self.half_sys_ps;
            Toggle::System(self.sys)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stream_cycles_is_the_length_of_the_stream() {
        for p in [Params::default(), crate::configs::chip_64x48()] {
            let frames: Vec<Frame> = (0..3)
                .map(|_| Frame {
                    width: p.frame.width as usize,
                    height: p.frame.height as usize,
                    y: vec![512; (p.frame.width * p.frame.height) as usize],
                })
                .collect();
            for t in [CameraTiming::for_params(&p), CameraTiming::fast(&p)] {
                let stream = dvp_stream(&camera_lines(&p, &frames), &t);
                assert_eq!(stream_cycles(&p, &t, 3), stream.len() as u64);
            }
        }
    }

    #[test]
    fn the_default_camera_is_vga_at_30_fps() {
        let p = Params::default();
        let t = CameraTiming::for_params(&p);
        let frame_s = t.frame_cycles(&p) as f64 * t.pclk_ps as f64 * 1e-12;
        assert!((frame_s - 1.0 / 30.0).abs() < 0.001, "{frame_s}");
        assert_eq!(2 * 640 + t.h_blank_cycles, 2 * 784);
    }

    #[test]
    fn the_fast_camera_keeps_under_the_front_halfs_pixel_rate() {
        let p = Params::default();
        let fast = CameraTiming::fast(&p);
        let sys_ps = system_clock_ps(&p);
        // A pixel is two PCLK; the front half takes one every two system clocks.
        let pixel_ps = 2 * fast.pclk_ps;
        assert!(pixel_ps * 4 >= 2 * sys_ps * 5, "{pixel_ps} ps per pixel");
        let vga = CameraTiming::for_params(&p);
        let (f, v) = (
            fast.frame_cycles(&p) * fast.pclk_ps,
            vga.frame_cycles(&p) * vga.pclk_ps,
        );
        assert!(f * 3 < v, "fast {f} ps, vga {v} ps per frame");
        // About 0.95 M system cycles per 640x480 frame (the README's figure).
        let sys_cycles = f / sys_ps;
        assert!((900_000..1_000_000).contains(&sys_cycles), "{sys_cycles}");
        // The blanking still covers the post-frame work.
        assert!(fast.v_blank_cycles >= post_frame_pclk(&p, 80_000_000) - 1);
    }

    #[test]
    fn receiver_pulses_start_100_us_into_the_period() {
        let r = Receiver::automatic(&Params::default(), 1_000_000_000_000);
        let us = |t: u64| t * 1_000_000;
        assert!(!r.trigger.level(us(99)));
        assert!(r.trigger.level(us(100)) && r.trigger.level(us(1999)));
        assert!(!r.trigger.level(us(2000)));
        assert!(r.manual.level(us(20_100 + 1299)) && !r.manual.level(us(20_100 + 1300)));
    }

    #[test]
    fn two_clocks_interleave_by_time() {
        let mut c = TwoClocks::new(4, 10, 1);
        let seq: Vec<Toggle> = (0..6).map(|_| c.next()).collect();
        use Toggle::*;
        assert_eq!(
            seq,
            [
                Pclk(true),
                System(true),
                Pclk(false),
                Pclk(true),
                Pclk(false),
                System(false)
            ]
        );
    }
}
