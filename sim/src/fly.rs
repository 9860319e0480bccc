//! The closed loop: a drone hovering under a bar, the chip turning its yaw
//! until the bar is perpendicular. Each camera frame is rendered from the
//! state and goes through the chip (`LoopChip`: the golden model here, the
//! emitted Verilog in `perch fly --chip verilator`); the flight controller
//! obeys the pulses on the chip's PWM pin, each taking effect when it ends.
//!
//! Timing (`FlyTiming`): the plant's clock is the chip's. PWM frame j begins
//! at reset + (j+1)·T_pwm and its pulse takes effect at that time plus its
//! width; only the widths and modes of the pulses come from the chip. The
//! camera runs at exactly 5 PWM frames per 3 camera frames (30 fps at 50 Hz),
//! its phase chosen so that each frame's result (somewhere in the post-frame
//! work after the last pixel) arrives at least a few milliseconds from every
//! PWM frame start: which PWM frame first carries a result then does not
//! depend on the post-frame work's exact length, and the model and the chip
//! give the same pulses.
//!
//! Conventions: the bar's image angle θ is the normal of its centre line
//! (as `perch detect` reports it); the drone is perpendicular to the bar at
//! θ = 90°, so the error is θ − 90° wrapped to (−90°, 90°]. A pulse above
//! T_stable commands a positive yaw rate, which turns the bar's image angle
//! up: with eq. (2), θ < 90° gives D > T_stable, so θ rises towards 90°.

use crate::expect::captured;
use crate::frame::Frame;
use crate::model::{geometry, Detector, Mode};
use crate::scene::{render_bar, Bar};
use crate::stimulus::{
    post_frame_clocks, reset_ps, system_clock_ps, CameraTiming, RcTrain, TriggerSchedule,
};
use perch_hdl::Params;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The airframe, the flight controller, the camera: the assumptions of the
/// simulation, each with the reason for its default (`perch fly --plant
/// FILE` reads them from TOML, every key optional).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Plant {
    /// Yaw rate at full stick (the pulse at `pwm.max_us`), °/s. 150 °/s is a
    /// usual yaw-rate-mode limit for a hexacopter's flight controller.
    pub max_rate_dps: f64,
    /// No rotation within this many µs of T_stable (the controller's dead band).
    pub dead_band_us: f64,
    /// First-order lag of the airframe's yaw rate behind the command, s.
    pub lag_s: f64,
    /// Horizontal field of view of the upward camera, degrees (a 60° lens).
    pub fov_deg: f64,
    /// The bar's diameter and its height above the camera, m (§4.3: 3 cm, 1.6 m).
    pub bar_diameter_m: f64,
    pub bar_height_m: f64,
    /// The hover position's offset across the bar, m, and its jitter per
    /// frame (uniform within ± this).
    pub offset_m: f64,
    pub jitter_m: f64,
    /// Integration step, s (1 kHz).
    pub dt_s: f64,
}

impl Default for Plant {
    fn default() -> Plant {
        Plant {
            max_rate_dps: 150.0,
            dead_band_us: 10.0,
            lag_s: 0.15,
            fov_deg: 60.0,
            bar_diameter_m: 0.03,
            bar_height_m: 1.6,
            offset_m: 0.05,
            jitter_m: 0.005,
            dt_s: 0.001,
        }
    }
}

impl Plant {
    /// A plant from TOML (missing keys take the defaults), range-checked.
    pub fn from_toml(text: &str) -> Result<Plant, String> {
        let plant: Plant = toml::from_str(text).map_err(|e| e.message().to_string())?;
        let checks = [
            ("max_rate_dps", plant.max_rate_dps, 1.0, 2000.0),
            ("dead_band_us", plant.dead_band_us, 0.0, 200.0),
            ("lag_s", plant.lag_s, 0.001, 5.0),
            ("fov_deg", plant.fov_deg, 5.0, 170.0),
            ("bar_diameter_m", plant.bar_diameter_m, 0.001, 1.0),
            ("bar_height_m", plant.bar_height_m, 0.05, 50.0),
            ("offset_m", plant.offset_m, -10.0, 10.0),
            ("jitter_m", plant.jitter_m, 0.0, 1.0),
            ("dt_s", plant.dt_s, 0.0001, 0.001),
        ];
        for (key, v, lo, hi) in checks {
            if !(lo..=hi).contains(&v) {
                return Err(format!(
                    "plant key `{key}`: must be in {lo}..={hi}, got {v}"
                ));
            }
        }
        Ok(plant)
    }

    /// Pixels per metre at the bar's height (pinhole, horizontal FOV).
    fn px_per_m(&self, p: &Params) -> f64 {
        let f_px = p.frame.width as f64 / 2.0 / (self.fov_deg / 2.0).to_radians().tan();
        f_px / self.bar_height_m
    }

    /// The yaw rate a pulse commands, °/s.
    pub fn commanded_rate(&self, p: &Params, pulse_us: u32) -> f64 {
        let off = pulse_us as f64 - p.pwm.stable_us as f64;
        if off.abs() <= self.dead_band_us {
            return 0.0;
        }
        let full = (p.pwm.max_us - p.pwm.min_us) as f64 / 2.0;
        (off / full).clamp(-1.0, 1.0) * self.max_rate_dps
    }
}

/// The closed-loop scenarios.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scenario {
    /// Fig. 12: hovering under a bar at 45° relative yaw, trigger at 1 s.
    Align,
    /// Fig. 11: the align start for `pwm.max_speed_gain` 0.2 to 0.8.
    GainSweep,
    /// A side wind turning the airframe at 3 °/s, with gusts (`World::disturbance_dps`).
    Wind,
    /// The bar swings ±10° at 0.5 Hz.
    SwingingBar,
    /// The bar leaves the valid region from 3 s to 4.5 s and comes back.
    LostBar,
}

impl Scenario {
    pub const ALL: [Scenario; 5] = [
        Scenario::Align,
        Scenario::GainSweep,
        Scenario::Wind,
        Scenario::SwingingBar,
        Scenario::LostBar,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Scenario::Align => "align",
            Scenario::GainSweep => "gain-sweep",
            Scenario::Wind => "wind",
            Scenario::SwingingBar => "swinging-bar",
            Scenario::LostBar => "lost-bar",
        }
    }

    pub fn from_name(name: &str) -> Option<Scenario> {
        Scenario::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The gains the scenario runs (`None`: the configuration's).
    pub fn gains(self) -> Vec<Option<f64>> {
        match self {
            Scenario::GainSweep => (2..=8).map(|g| Some(g as f64 / 10.0)).collect(),
            _ => vec![None],
        }
    }
}

/// The scenario's world: where the bar is at `t`, and the disturbance.
struct World {
    scenario: Scenario,
    /// The bar's image angle at zero yaw, degrees.
    theta0_deg: f64,
}

impl World {
    fn new(scenario: Scenario) -> World {
        World {
            scenario,
            theta0_deg: 45.0,
        }
    }

    /// The bar's own rotation at `t` (a swinging bar), degrees.
    fn swing_deg(&self, t: f64) -> f64 {
        match self.scenario {
            Scenario::SwingingBar => 10.0 * (std::f64::consts::TAU * 0.5 * t).sin(),
            _ => 0.0,
        }
    }

    /// The disturbance's yaw rate, °/s: for `wind`, 3 °/s steady plus a
    /// (1 − cos) gust of 4 °/s peak lasting 0.5 s every 2 s from 2 s, the
    /// gusts alternating in sign.
    fn disturbance_dps(&self, t: f64) -> f64 {
        match self.scenario {
            Scenario::Wind => {
                let (every, length, peak) = (2.0, 0.5, 4.0);
                let n = (t / every).floor();
                let into = t - n * every;
                let gust = if n >= 1.0 && into < length {
                    let sign = if n as i64 % 2 == 1 { 1.0 } else { -1.0 };
                    sign * peak / 2.0 * (1.0 - (std::f64::consts::TAU * into / length).cos())
                } else {
                    0.0
                };
                3.0 + gust
            }
            _ => 0.0,
        }
    }

    /// Extra offset across the bar at `t`, m (the bar leaving the view).
    fn drift_m(&self, t: f64) -> f64 {
        match self.scenario {
            Scenario::LostBar if (3.0..4.5).contains(&t) => 0.4,
            _ => 0.0,
        }
    }
}

/// When things happen in a flight, in ps from the start of the simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct FlyTiming {
    /// The camera: the configuration's, its vertical blanking stretched to
    /// lock the frame to the PWM frames.
    pub camera: CameraTiming,
    /// Idle PCLK cycles after reset before the first VSYNC (the phase).
    pub lead_pclk: u64,
    pub reset_ps: u64,
    pub frame_ps: u64,
    pub pwm_ps: u64,
    /// From a frame's VSYNC to its first line: the pixels are wanted then.
    pub request_ps: u64,
    /// From a frame's VSYNC to its last pixel.
    last_pixel_ps: u64,
    /// The post-frame work's bound (`post_frame_clocks`).
    work_ps: u64,
}

impl FlyTiming {
    /// The timing of a flight of `seconds`, or why the model could not
    /// predict the chip's pulses for this configuration.
    pub fn new(p: &Params, seconds: f64) -> Result<FlyTiming, String> {
        let mut camera = CameraTiming::for_params(p);
        let pclk = camera.pclk_ps;
        let natural = camera.frame_cycles(p);
        let pwm_ps = p.pwm.period_us as u64 * 1_000_000;
        // The frame: a whole number of thirds of a PWM frame (5 at 30 fps,
        // 50 Hz), no faster than 30 fps (a small frame still comes at the
        // camera's rate).
        let thirds = (3 * natural * pclk)
            .div_ceil(pwm_ps)
            .max((100_000_000_000u64).div_ceil(pwm_ps));
        let cycles = ((thirds * pwm_ps) as f64 / 3.0 / pclk as f64).round() as u64;
        camera.v_blank_cycles += cycles.max(natural) - natural;
        let frame_ps = camera.frame_cycles(p) * pclk;
        let request_ps = (camera.vsync_cycles + camera.back_porch_cycles) * pclk;
        let last_pixel_ps = camera.last_pixel_cycles(p) * pclk;
        let work_ps = post_frame_clocks(p) * system_clock_ps(p);
        // The results fall on one phase of the PWM frame, or on three a third
        // apart; centre the post-frame work between them and the frame starts.
        let spacing = if thirds % 3 == 0 { pwm_ps } else { pwm_ps / 3 };
        let centre = last_pixel_ps + work_ps / 2;
        let mut lead_ps = (spacing / 2 + spacing - centre % spacing) % spacing;
        while lead_ps < camera.lead_cycles * pclk {
            lead_ps += spacing;
        }
        let timing = FlyTiming {
            camera,
            lead_pclk: lead_ps / pclk,
            reset_ps: reset_ps(p),
            frame_ps,
            pwm_ps,
            request_ps,
            last_pixel_ps,
            work_ps,
        };
        // What is left of the margin after the camera's drift over the flight.
        let frames = timing.frames_in(seconds) as u64;
        let drift_ps = (3 * frame_ps).abs_diff(thirds * pwm_ps) * frames.div_ceil(3) + 2 * pclk;
        let guard_ps = 50_000_000;
        if work_ps / 2 + drift_ps + guard_ps > spacing / 2 {
            return Err(format!(
                "with this configuration the post-frame work (up to {:.2} ms) leaves no margin \
                 within a third of the PWM frame ({:.2} ms): the model could not tell which PWM \
                 frame first carries each result",
                work_ps as f64 * 1e-9,
                pwm_ps as f64 * 1e-9
            ));
        }
        Ok(timing)
    }

    /// When frame `k`'s VSYNC begins.
    pub fn frame_start_ps(&self, k: usize) -> u64 {
        self.reset_ps + self.lead_pclk * self.camera.pclk_ps + k as u64 * self.frame_ps
    }

    /// When the model takes frame `k`'s result to reach the PWM unit: the
    /// middle of its post-frame work.
    pub fn result_ps(&self, k: usize) -> u64 {
        self.frame_start_ps(k) + self.last_pixel_ps + self.work_ps / 2
    }

    /// When PWM frame `j` (its pulse) begins.
    pub fn pwm_rise_ps(&self, j: u64) -> u64 {
        self.reset_ps + (j + 1) * self.pwm_ps
    }

    /// The frames that begin within `seconds`.
    pub fn frames_in(&self, seconds: f64) -> usize {
        let end = (seconds * 1e12) as u64;
        (0..).take_while(|&k| self.frame_start_ps(k) < end).count()
    }
}

/// What the chip's pins showed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PinEvent {
    /// A PWM pulse ended (the next PWM frame's, in order) and whether the
    /// chip was in automatic mode when it began.
    Pulse { width_us: u32, auto: bool },
    /// The next frame's result: the extraction's verdict and angle (the
    /// commanded pulse shows on the pin).
    Result { found: bool, index_q: u32 },
}

/// A chip in the loop.
pub trait LoopChip {
    /// Run until the camera is about to send frame `k` (at
    /// `FlyTiming::frame_start_ps(k) + request_ps`); what the pins showed meanwhile.
    fn until_frame(&mut self, k: usize) -> Result<Vec<PinEvent>, String>;
    /// Frame `k`'s pixels.
    fn frame(&mut self, frame: &Frame) -> Result<(), String>;
    /// Run until the last frame's result; what the pins showed meanwhile.
    fn finish(&mut self) -> Result<Vec<PinEvent>, String>;
}

/// The golden model as the chip: the detector for the results, and the PWM
/// unit's choice per PWM frame (automatic while the trigger as captured,
/// `expect::captured`, is at least `rc.trigger_on_us`; then the last result
/// that arrived before the frame began, T_stable before the first; else the
/// neutral manual stick, T_stable).
pub struct ModelChip {
    params: Params,
    timing: FlyTiming,
    /// The trigger channel over the flight.
    trigger: RcTrain,
    detector: Detector,
    /// (when the PWM unit has it, its pulse) per frame so far.
    results: Vec<(u64, u32)>,
    next_pulse: u64,
    pending: Vec<PinEvent>,
}

impl ModelChip {
    /// The chip for a flight of `seconds` with the trigger as `schedule` says.
    pub fn new(
        p: &Params,
        timing: &FlyTiming,
        schedule: TriggerSchedule,
        seconds: f64,
    ) -> ModelChip {
        ModelChip {
            params: p.clone(),
            timing: timing.clone(),
            trigger: schedule.train((seconds * 1e12) as u64 + 2 * timing.frame_ps),
            detector: Detector::new(p, Mode::Split),
            results: vec![],
            next_pulse: 0,
            pending: vec![],
        }
    }

    /// PWM frame `j`'s pulse: its width and mode.
    fn pulse(&self, j: u64) -> (u32, bool) {
        let rise = self.timing.pwm_rise_ps(j);
        let stable = self.params.pwm.stable_us;
        let auto = captured(&self.params, &self.trigger, rise)
            .is_some_and(|w| w >= self.params.rc.trigger_on_us);
        if !auto {
            return (stable, false);
        }
        let width = self
            .results
            .iter()
            .rev()
            .find(|&&(at, _)| at < rise)
            .map_or(stable, |&(_, w)| w);
        (width, true)
    }
}

impl LoopChip for ModelChip {
    fn until_frame(&mut self, k: usize) -> Result<Vec<PinEvent>, String> {
        let asked = self.timing.frame_start_ps(k) + self.timing.request_ps;
        let mut events = std::mem::take(&mut self.pending);
        loop {
            let (width_us, auto) = self.pulse(self.next_pulse);
            if self.timing.pwm_rise_ps(self.next_pulse) + width_us as u64 * 1_000_000 >= asked {
                break;
            }
            events.push(PinEvent::Pulse { width_us, auto });
            self.next_pulse += 1;
        }
        Ok(events)
    }

    fn frame(&mut self, frame: &Frame) -> Result<(), String> {
        let step = self.detector.step(frame);
        let at = self.timing.result_ps(self.results.len());
        self.results.push((at, step.pulse_us));
        let x = &step.frame.reported();
        self.pending.push(PinEvent::Result {
            found: x.found,
            index_q: x.index_q,
        });
        Ok(())
    }

    fn finish(&mut self) -> Result<Vec<PinEvent>, String> {
        Ok(std::mem::take(&mut self.pending))
    }
}

/// One camera frame of the run.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// When the frame began (its VSYNC), s.
    pub t_s: f64,
    /// The bar's true image angle − 90°, wrapped to (−90°, 90°].
    pub error_deg: f64,
    /// The chip's result for this frame.
    pub found: bool,
    /// The chip's angle when it found the bar.
    pub detected_deg: Option<f64>,
    /// The pulse the flight controller obeys at this time, and whether the
    /// chip sent it in automatic mode.
    pub pulse_us: u32,
    pub auto: bool,
    pub yaw_rate_dps: f64,
    /// `pwm.max_speed_gain` of this run.
    pub gain: f64,
}

/// (−90°, 90°].
fn wrap_error(theta_deg: f64) -> f64 {
    let e = (theta_deg - 90.0).rem_euclid(180.0);
    if e > 90.0 {
        e - 180.0
    } else {
        e
    }
}

/// What a flight is: the scenario, its length, the seed of the jitter and
/// the renderer's noise, the operator's trigger.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flight {
    pub scenario: Scenario,
    pub seconds: f64,
    pub seed: u64,
    pub schedule: TriggerSchedule,
}

impl Flight {
    /// The trigger at 1 s, released at `release_s` if given.
    pub fn new(scenario: Scenario, seconds: f64, seed: u64, release_s: Option<f64>) -> Flight {
        Flight {
            scenario,
            seconds,
            seed,
            schedule: TriggerSchedule {
                auto_from_s: 1.0,
                auto_until_s: release_s,
            },
        }
    }
}

/// Fly one gain with `chip`; `progress` sees (frames done, frames).
pub fn fly_with(
    p: &Params,
    plant: &Plant,
    flight: &Flight,
    timing: &FlyTiming,
    chip: &mut dyn LoopChip,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Vec<Row>, String> {
    let world = World::new(flight.scenario);
    let mut rng = ChaCha8Rng::seed_from_u64(flight.seed);
    let px_per_m = plant.px_per_m(p);
    let frames = timing.frames_in(flight.seconds);
    let dt_ps = (plant.dt_s * 1e12).round() as u64;
    // Pulses in the order they ended: (takes effect at, width, automatic).
    let mut pulses: Vec<(u64, u32, bool)> = vec![];
    let mut results = vec![];
    let mut take = |events: Vec<PinEvent>, pulses: &mut Vec<(u64, u32, bool)>| {
        for e in events {
            match e {
                PinEvent::Pulse { width_us, auto } => {
                    let at = timing.pwm_rise_ps(pulses.len() as u64) + width_us as u64 * 1_000_000;
                    pulses.push((at, width_us, auto));
                }
                PinEvent::Result { .. } => results.push(e),
            }
        }
    };
    let (mut yaw_deg, mut rate_dps) = (0.0f64, 0.0f64);
    let (mut latched, mut auto, mut applied) = (p.pwm.stable_us, false, 0usize);
    let mut step = 0u64;
    let mut rows = vec![];
    for k in 0..frames {
        take(chip.until_frame(k)?, &mut pulses);
        let t_k = timing.frame_start_ps(k);
        let missing = timing.pwm_rise_ps(pulses.len() as u64) + p.pwm.max_us as u64 * 1_000_000;
        if missing < t_k {
            return Err(format!(
                "the PWM pin showed no pulse in PWM frame {} (before frame {k})",
                pulses.len()
            ));
        }
        // The plant up to the frame: each step obeys the pulses ended by its start.
        let mut obey = |t: u64, latched: &mut u32, auto: &mut bool| {
            while let Some(&(_, w, a)) = pulses.get(applied).filter(|q| q.0 <= t) {
                (*latched, *auto) = (w, a);
                applied += 1;
            }
        };
        while (step + 1) * dt_ps <= t_k {
            let t = step * dt_ps;
            obey(t, &mut latched, &mut auto);
            let cmd = plant.commanded_rate(p, latched);
            rate_dps += (cmd - rate_dps) * plant.dt_s / plant.lag_s;
            yaw_deg += (rate_dps + world.disturbance_dps(t as f64 * 1e-12)) * plant.dt_s;
            step += 1;
        }
        obey(t_k, &mut latched, &mut auto);
        let t = t_k as f64 * 1e-12;
        let theta = world.theta0_deg + world.swing_deg(t) + yaw_deg;
        let offset =
            plant.offset_m + world.drift_m(t) + plant.jitter_m * (rng.gen::<f64>() - 0.5) * 2.0;
        let bar = Bar {
            theta_deg: theta.rem_euclid(180.0),
            rho_px: offset * px_per_m,
            diameter_px: plant.bar_diameter_m * px_per_m,
        };
        // What the chip sees through the camera's data pins (8 or 10 bits).
        chip.frame(&crate::stimulus::delivered(
            p,
            &render_bar(p, bar, rng.gen()),
        ))?;
        rows.push(Row {
            t_s: t,
            error_deg: wrap_error(theta),
            found: false,
            detected_deg: None,
            pulse_us: latched,
            auto,
            yaw_rate_dps: rate_dps,
            gain: p.pwm.max_speed_gain,
        });
        progress(k + 1, frames);
    }
    take(chip.finish()?, &mut pulses);
    if results.len() < frames {
        return Err(format!(
            "the chip gave results for {} of {frames} frames",
            results.len()
        ));
    }
    for (row, r) in rows.iter_mut().zip(&results) {
        if let PinEvent::Result { found, index_q, .. } = *r {
            let x = crate::model::extract::Extraction {
                found,
                index_q,
                ..Default::default()
            };
            row.found = found;
            row.detected_deg = geometry(p, &x).map(|g| g.theta_deg);
        }
    }
    Ok(rows)
}

/// The configurations a flight runs: the configuration itself, or one per
/// gain of the sweep.
pub fn flight_params(p: &Params, scenario: Scenario) -> Vec<Params> {
    scenario
        .gains()
        .into_iter()
        .map(|gain| {
            let mut p = p.clone();
            if let Some(g) = gain {
                p.pwm.max_speed_gain = g;
            }
            p
        })
        .collect()
}

/// Fly every gain of the scenario with the golden model as the chip.
pub fn fly(p: &Params, plant: &Plant, flight: &Flight) -> Result<Vec<Row>, String> {
    let mut rows = vec![];
    for p in flight_params(p, flight.scenario) {
        let timing = FlyTiming::new(&p, flight.seconds)?;
        let mut chip = ModelChip::new(&p, &timing, flight.schedule, flight.seconds);
        rows.extend(fly_with(
            &p,
            plant,
            flight,
            &timing,
            &mut chip,
            &mut |_, _| {},
        )?);
    }
    Ok(rows)
}

/// The CSV of a run: a header, then one line per row.
pub fn csv(rows: &[Row]) -> String {
    let mut out =
        String::from("t_s,error_deg,found,detected_deg,pulse_us,mode,yaw_rate_dps,gain\n");
    for r in rows {
        out += &format!(
            "{:.4},{:.3},{},{},{},{},{:.3},{:.2}\n",
            r.t_s,
            r.error_deg,
            r.found,
            r.detected_deg
                .map(|d| format!("{d:.2}"))
                .unwrap_or_default(),
            r.pulse_us,
            if r.auto { "auto" } else { "manual" },
            r.yaw_rate_dps,
            r.gain
        );
    }
    out
}

/// What a run of one gain did after the trigger.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    pub gain: f64,
    /// First time after which |error| stays within 2°, s after the trigger.
    pub settle_s: Option<f64>,
    /// The largest error past zero on the far side of the start, degrees.
    pub overshoot_deg: f64,
    /// Mean error over the last second, degrees.
    pub final_error_deg: f64,
    /// RMS error from 2 s after the trigger, degrees (None: the run ends before).
    pub rms_deg: Option<f64>,
}

pub fn summarize(rows: &[Row]) -> Vec<Summary> {
    let mut gains: Vec<f64> = rows.iter().map(|r| r.gain).collect();
    gains.dedup();
    gains
        .into_iter()
        .map(|gain| {
            let run: Vec<&Row> = rows.iter().filter(|r| r.gain == gain).collect();
            let trigger = run.iter().find(|r| r.auto).map_or(f64::INFINITY, |r| r.t_s);
            let end = run.last().map_or(0.0, |r| r.t_s);
            let after: Vec<&&Row> = run.iter().filter(|r| r.auto).collect();
            // After the last row outside 2° (or from the trigger, if none is).
            let settle_s = match after.iter().rposition(|r| r.error_deg.abs() > 2.0) {
                None => after.first().map(|r| r.t_s - trigger),
                Some(i) => after.get(i + 1).map(|r| r.t_s - trigger),
            };
            let start_sign = run.first().map_or(0.0, |r| r.error_deg.signum());
            let overshoot_deg = after
                .iter()
                .map(|r| -start_sign * r.error_deg)
                .fold(0.0f64, f64::max);
            let tail: Vec<f64> = run
                .iter()
                .filter(|r| r.t_s > end - 1.0)
                .map(|r| r.error_deg)
                .collect();
            let final_error_deg = tail.iter().sum::<f64>() / tail.len().max(1) as f64;
            let steady: Vec<f64> = run
                .iter()
                .filter(|r| r.t_s >= trigger + 2.0)
                .map(|r| r.error_deg)
                .collect();
            let rms_deg = (!steady.is_empty())
                .then(|| (steady.iter().map(|e| e * e).sum::<f64>() / steady.len() as f64).sqrt());
            Summary {
                gain,
                settle_s,
                overshoot_deg,
                final_error_deg,
                rms_deg,
            }
        })
        .collect()
}
