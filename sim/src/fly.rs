//! The closed loop (issue 12, first part): a drone hovering under a bar,
//! the chip turning its yaw until the bar is perpendicular. Each 30 fps
//! frame is rendered from the state, goes through the chip (the golden
//! model here), and the pulse the chip commands reaches the flight
//! controller the way pulses on a pin do: latched per 50 Hz PWM frame.
//!
//! Conventions: the bar's image angle θ is the normal of its centre line
//! (as `perch detect` reports it); the drone is perpendicular to the bar at
//! θ = 90°, so the error is θ − 90° wrapped to (−90°, 90°]. A pulse above
//! T_stable commands a positive yaw rate, which turns the bar's image angle
//! up: with eq. (2), θ < 90° gives D > T_stable, so θ rises towards 90°.

use crate::model::{geometry, Detector, Mode};
use crate::scene::{render_bar, Bar};
use crate::stimulus::post_frame_clocks;
use perch_hdl::Params;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The airframe, the flight controller, the camera: the assumptions of the
/// simulation, each with the reason for its default.
#[derive(Debug, Clone, PartialEq)]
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
    /// A constant side wind turning the airframe at 3 °/s.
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
    trigger_s: f64,
}

impl World {
    fn new(scenario: Scenario) -> World {
        World {
            scenario,
            theta0_deg: 45.0,
            trigger_s: 1.0,
        }
    }

    /// The bar's own rotation at `t` (a swinging bar), degrees.
    fn swing_deg(&self, t: f64) -> f64 {
        match self.scenario {
            Scenario::SwingingBar => 10.0 * (std::f64::consts::TAU * 0.5 * t).sin(),
            _ => 0.0,
        }
    }

    /// The disturbance's yaw rate (a constant side wind), °/s.
    fn disturbance_dps(&self) -> f64 {
        match self.scenario {
            Scenario::Wind => 3.0,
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

/// One camera frame of the run.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub t_s: f64,
    /// The bar's true image angle − 90°, wrapped to (−90°, 90°].
    pub error_deg: f64,
    pub found: bool,
    /// The chip's angle when it found the bar.
    pub detected_deg: Option<f64>,
    /// The pulse the flight controller obeys at this time.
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

/// Run `scenario` for `seconds` with the golden model as the chip. Rows of
/// every gain the scenario runs, one per camera frame.
pub fn fly(p: &Params, plant: &Plant, scenario: Scenario, seconds: f64, seed: u64) -> Vec<Row> {
    let mut rows = vec![];
    for gain in scenario.gains() {
        let mut p = p.clone();
        if let Some(g) = gain {
            p.pwm.max_speed_gain = g;
        }
        rows.extend(fly_one(&p, plant, scenario, seconds, seed));
    }
    rows
}

fn fly_one(p: &Params, plant: &Plant, scenario: Scenario, seconds: f64, seed: u64) -> Vec<Row> {
    let world = World::new(scenario);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut detector = Detector::new(p, Mode::Split);
    let frame_s = 1.0 / 30.0;
    let pwm_s = p.pwm.period_us as f64 * 1e-6;
    let latency_s = post_frame_clocks(p) as f64 / p.clock.system_hz as f64;
    let px_per_m = plant.px_per_m(p);
    let (mut yaw_deg, mut rate_dps) = (0.0f64, 0.0f64);
    // The chip's command (what its PWM unit would put out next) and the
    // pulse latched for the current PWM frame.
    let (mut chip_pulse, mut latched) = (p.pwm.stable_us, p.pwm.stable_us);
    // Results on their way: (when the PWM unit has it, pulse).
    let mut pending: std::collections::VecDeque<(f64, u32)> = Default::default();
    let (mut next_frame, mut next_pwm) = (0.0f64, 0.0f64);
    let mut rows = vec![];
    let steps = (seconds / plant.dt_s).round() as u64;
    for step in 0..=steps {
        let t = step as f64 * plant.dt_s;
        let auto = t >= world.trigger_s;
        while pending.front().is_some_and(|&(at, _)| t >= at) {
            chip_pulse = pending.pop_front().expect("a front").1;
        }
        if t >= next_pwm {
            // Manual neutral before the trigger; the chip's command after.
            latched = if auto { chip_pulse } else { p.pwm.stable_us };
            next_pwm += pwm_s;
        }
        let theta = world.theta0_deg + world.swing_deg(t) + yaw_deg;
        if t >= next_frame {
            let offset =
                plant.offset_m + world.drift_m(t) + plant.jitter_m * (rng.gen::<f64>() - 0.5) * 2.0;
            let bar = Bar {
                theta_deg: theta.rem_euclid(180.0),
                rho_px: offset * px_per_m,
                diameter_px: plant.bar_diameter_m * px_per_m,
            };
            let step = detector.step(&render_bar(p, bar, rng.gen()));
            // The result reaches the PWM unit after the frame and its post-frame work.
            pending.push_back((t + frame_s + latency_s, step.pulse_us));
            rows.push(Row {
                t_s: t,
                error_deg: wrap_error(theta),
                found: step.frame.extraction.found,
                detected_deg: geometry(p, &step.frame.extraction).map(|g| g.theta_deg),
                pulse_us: latched,
                auto,
                yaw_rate_dps: rate_dps,
                gain: p.pwm.max_speed_gain,
            });
            next_frame += frame_s;
        }
        let cmd = plant.commanded_rate(p, latched);
        rate_dps += (cmd - rate_dps) * plant.dt_s / plant.lag_s;
        yaw_deg += (rate_dps + world.disturbance_dps()) * plant.dt_s;
    }
    rows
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
    /// RMS error from 2 s after the trigger, degrees.
    pub rms_deg: f64,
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
            let rms_deg =
                (steady.iter().map(|e| e * e).sum::<f64>() / steady.len().max(1) as f64).sqrt();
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
