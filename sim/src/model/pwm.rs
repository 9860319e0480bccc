//! Yaw PWM (eq. 2) from the filtered angle.
//!
//! Eq. (2) as printed gives K = (C+ − C−)/2, which is continuous at 45° and
//! 135° only when K multiplies (90° − angle)/45°. perch uses that reading:
//!   D = T_stable + (C+ − C−)/2 · (90° − angle)/45°, clamped to C−..C+,
//! so D = C+ at 45° and below, C− at 135° and above, and T_stable at 90°
//! (a horizontal bar, already perpendicular). `reverse` mirrors it about
//! T_stable for a camera mounted the other way round.

use super::filter::FilterOutcome;
use perch_hdl::{Params, DEG_FRAC, IDX_FRAC};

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

/// Pulse width in µs for the filter's outcome.
pub fn pulse_us(params: &Params, outcome: FilterOutcome) -> u32 {
    let stable = params.pwm.stable_us as i64;
    let FilterOutcome::Command(theta) = outcome else {
        return stable as u32;
    };
    let off = (((90i64 << DEG_FRAC) - theta as i64) * params.pwm_gain_q() + (1 << 15)) >> 16;
    let off = if params.pwm.reverse { -off } else { off };
    (stable + off).clamp(params.c_minus_us() as i64, params.c_plus_us() as i64) as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(p: &Params, deg: i32) -> u32 {
        pulse_us(p, FilterOutcome::Command(deg << DEG_FRAC))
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
