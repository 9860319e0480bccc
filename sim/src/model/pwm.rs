//! Yaw PWM (eq. 2) from the filtered angle.
//!
//! Eq. (2) as printed gives K = (C+ − C−)/2, which is continuous at 45° and
//! 135° only when K multiplies (90° − angle)/45°. perch uses that reading:
//!   D = T_stable + (C+ − C−)/2 · (90° − angle)/45°, clamped to C−..C+,
//! so D = C+ at 45° and below, C− at 135° and above, and T_stable at 90°
//! (a horizontal bar, already perpendicular). `reverse` mirrors it about
//! T_stable for a camera mounted the other way round.

use super::filter::{wrap_diff, FilterOutcome};
use perch_hdl::{Controller, Params, DEG_FRAC, IDX_FRAC};

/// Angle of a Q4 angle index in Q8 degrees, [0°, 180°), as the hardware maps it:
/// piecewise linear, n·δ below K/2 and 90° + (n − K/2)·δ above.
pub fn index_to_theta_q(params: &Params, index_q: u32) -> i32 {
    let dq = params.deg_per_index_q();
    let half_q = (params.half_angles() as i64) << IDX_FRAC;
    let u = index_q as i64;
    let theta = if u < half_q {
        (u * dq + (1 << 15)) >> 16
    } else {
        (90i64 << DEG_FRAC) + (((u - half_q) * dq + (1 << 15)) >> 16)
    };
    (theta % (180i64 << DEG_FRAC)) as i32
}

/// The controller's memory between frames (the hardware holds the same registers).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct YawLaw {
    /// e of the last frame that commanded a rotation, if the last frame did.
    pub prev_error: Option<i32>,
    /// Σe, Q8 degree-frames (PID only; else 0).
    pub integral: i64,
}

/// sign(x)·((|x|·g + round) >> shift): a term of the sum, rounded half away from zero.
pub fn term(x: i64, g: i64, shift: u32) -> i64 {
    let round = if shift == 0 { 0 } else { 1i64 << (shift - 1) };
    x.signum() * ((x.abs() * g + round) >> shift)
}

/// The pulse for eq. (2)'s Q16 sum: T_stable ± (sum + 2^15) >> 16, clamped
/// to C−..C+.
pub fn pulse_from_sum(params: &Params, sum: i64) -> u32 {
    let off = (sum + (1 << 15)) >> 16;
    let off = if params.pwm.reverse { -off } else { off };
    let stable = params.pwm.stable_us as i64;
    (stable + off).clamp(params.c_minus_us() as i64, params.c_plus_us() as i64) as u32
}

/// The controller's operands for a commanded angle θ.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Operands {
    /// e = 90° − θ.
    pub error: i32,
    /// e − e_prev on the 180° circle (0 without a previous e).
    pub delta: i32,
    /// Σe + e, clamped to ±limit (what PID keeps).
    pub integral: i64,
}

impl YawLaw {
    /// The operands of eq. (2)'s terms for θ, from the law's memory.
    pub fn operands(&self, params: &Params, theta: i32) -> Operands {
        let error = (90i32 << DEG_FRAC) - theta;
        let limit = params.yaw_integral_limit_q();
        Operands {
            error,
            delta: self.prev_error.map_or(0, |prev| wrap_diff(error, prev)),
            integral: (self.integral + error as i64).clamp(-limit, limit),
        }
    }

    /// The pulse width in µs for the filter's outcome of a frame.
    pub fn step(&mut self, params: &Params, outcome: FilterOutcome) -> u32 {
        let FilterOutcome::Command(theta) = outcome else {
            *self = YawLaw::default();
            return params.pwm.stable_us;
        };
        let op = self.operands(params, theta);
        if params.yaw.controller == Controller::Pid {
            self.integral = op.integral;
        }
        self.prev_error = Some(op.error);
        let sum = op.error as i64 * params.pwm_gain_q()
            + term(op.delta as i64, params.yaw_d_gain_q(), 0)
            + term(
                self.integral,
                params.yaw_i_gain_q(),
                Params::YAW_I_EXTRA_FRAC,
            );
        pulse_from_sum(params, sum)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(p: &Params, deg: i32) -> u32 {
        pulse_us(p, FilterOutcome::Command(deg << DEG_FRAC))
    }

    fn pulse_us(p: &Params, outcome: FilterOutcome) -> u32 {
        YawLaw::default().step(p, outcome)
    }

    #[test]
    fn eq2_is_continuous_and_clamped() {
        let p = Params::default();
        assert_eq!(at(&p, 90), 1500);
        assert_eq!(at(&p, 45), 1725);
        assert_eq!(at(&p, 44), 1725);
        assert_eq!(at(&p, 0), 1725);
        assert_eq!(at(&p, 135), 1275);
        assert_eq!(at(&p, 179), 1275);
        assert_eq!(at(&p, 80), 1550);
        assert_eq!(pulse_us(&p, FilterOutcome::NoBar), 1500);
        assert_eq!(pulse_us(&p, FilterOutcome::Jump), 1500);
        let mut r = p.clone();
        r.pwm.reverse = true;
        assert_eq!(at(&r, 80), 1450);
    }

    #[test]
    fn pd_adds_the_change_and_pid_the_sum_with_its_limit() {
        let d = |deg: i32| FilterOutcome::Command(deg << DEG_FRAC);
        let mut p = Params::default();
        p.yaw.controller = Controller::Pd;
        p.yaw.derivative_frames = 2.0;
        // G = 5 us per degree at the default gain 0.45.
        let mut law = YawLaw::default();
        assert_eq!(law.step(&p, d(80)), 1550); // no history: P only
        assert_eq!(law.step(&p, d(84)), 1530 - 2 * 20); // e 6°, Δe −4°
        assert_eq!(law.step(&p, FilterOutcome::NoBar), 1500);
        assert_eq!(law, YawLaw::default());
        assert_eq!(law.step(&p, d(84)), 1530); // history cleared
        p.yaw.controller = Controller::Pid;
        p.yaw.integral_frames = 4.0;
        p.yaw.integral_limit_deg = 5.0;
        let mut law = YawLaw::default();
        // Σe 10°: I = 10/4 = 2.5° → 12.5 us.
        assert_eq!(law.step(&p, d(80)), 1550 + 13);
        // Σe 20° clamped to 5° · 4 = 20°: I = 25 us; Δe 0.
        assert_eq!(law.step(&p, d(80)), 1550 + 25);
        assert_eq!(law.step(&p, d(80)), 1550 + 25);
        assert_eq!(law.integral, 20 << DEG_FRAC);
        // Δe wraps on the 180° circle: 179° after 1° is a 2° change, not 178°.
        let mut law = YawLaw::default();
        p.yaw.controller = Controller::Pd;
        law.step(&p, d(1));
        assert_eq!(law.prev_error, Some(89 << DEG_FRAC));
        law.step(&p, d(179));
        assert_eq!(law.prev_error, Some(-89 << DEG_FRAC));
    }

    #[test]
    fn index_mapping_matches_the_angle_table() {
        let p = Params::default();
        for n in 0..p.angles() {
            let q = index_to_theta_q(&p, (n as u32) << IDX_FRAC) as f64 / 256.0;
            assert!(
                (q - p.angle_deg(n)).abs() < 0.01,
                "index {n}: {q} vs {}",
                p.angle_deg(n)
            );
        }
    }
}
