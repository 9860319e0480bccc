//! Values derived from the parameter set: the model and the hardware both
//! compute with these.

use super::{Controller, Params};
use crate::layout::*;

/// A ratio as Q8 fixed point, `round(ratio * 256)`.
fn q8(ratio: f64) -> u32 {
    (ratio * 256.0).round() as u32
}

impl Params {
    /// R_i: radius of the inner circle (yellow in Fig. 3B).
    pub fn inner_radius(&self) -> u32 {
        self.region.valid_radius + self.region.bar_diameter_max.div_ceil(2)
    }

    /// The FIHT2 rotation per unit, δ = atan(2^-shift), in degrees.
    pub fn delta_deg(&self) -> f64 {
        (2f64.powi(-(self.hough.shift as i32))).atan().to_degrees()
    }

    /// K/2: the number of FIHT2 units, the fewest whose angles n·δ cover 0..90°
    /// with no gap wider than δ.
    pub fn half_angles(&self) -> usize {
        (90.0 / self.delta_deg()).ceil() as usize
    }

    /// K: the number of angles over [0°, 180°).
    pub fn angles(&self) -> usize {
        2 * self.half_angles()
    }

    /// The angle of index n: n·δ for n < K/2, 90° + (n − K/2)·δ above.
    pub fn angle_deg(&self, n: usize) -> f64 {
        let h = self.half_angles();
        if n < h {
            n as f64 * self.delta_deg()
        } else {
            90.0 + (n - h) as f64 * self.delta_deg()
        }
    }

    /// The FIHT2 magnitude gain of angle n: each step multiplies by sqrt(1 + ε²).
    pub fn fiht2_gain(&self, n: usize) -> f64 {
        let m = (n % self.half_angles()) as f64;
        let e2 = 2f64.powi(-2 * self.hough.shift as i32);
        (1.0 + e2).powf(m / 2.0)
    }

    /// The chord the inner circle allows at distance `r` bins from its
    /// centre, in pixels: 2·⌊√(R_i² − r²)⌋ (0 beyond R_i). A line of that
    /// many object pixels fills its ρ bin (FIHT2's gain is within 1.3 % of
    /// 1 at the default shift): the whole-shape check's measure of a band.
    pub fn inner_chord(&self, r: u32) -> u32 {
        let ri = self.inner_radius() as u64;
        let r = r as u64;
        if r > ri {
            return 0;
        }
        2 * (ri * ri - r * r).isqrt() as u32
    }

    /// The weight of a combined vote at distance `r` bins from the centre,
    /// `CHORD_WEIGHT_FRAC` fraction bits: chord(0)/chord(r) rounded (1 at
    /// every r when `extract.chord_normalize` is off).
    pub fn chord_weight(&self, r: u32) -> u32 {
        let one = 1 << CHORD_WEIGHT_FRAC;
        if !self.extract.chord_normalize {
            return one;
        }
        let (c0, c) = (self.inner_chord(0), self.inner_chord(r).max(1));
        (2 * c0 * one + c) / (2 * c)
    }

    /// The most pixels Otsu's object class may hold (`otsu_object_max` of
    /// the frame, rounded down).
    pub fn otsu_object_limit(&self) -> u32 {
        let pixels = (self.frame.width * self.frame.height) as f64;
        (self.binarize.otsu_object_max * pixels).floor() as u32
    }

    /// The most pixels the plain split's object class may hold and still be
    /// taken (`otsu_plain_max` of the frame, rounded down).
    pub fn otsu_plain_limit(&self) -> u32 {
        let pixels = (self.frame.width * self.frame.height) as f64;
        (self.binarize.otsu_plain_max * pixels).floor() as u32
    }

    /// The most object pixels inside the inner circle a frame may have and
    /// still be a bar: the inner pixels a bar of `bar_diameter_max` through
    /// the centre covers (horizontal: |2y| ≤ d_max in doubled coordinates,
    /// on this frame's pixel grid). More than this is no bar the detector
    /// was asked to find (a dim sky under its threshold, a blob): the frame
    /// is refused.
    pub fn bar_cover_limit(&self) -> u32 {
        let (w, h) = (self.frame.width as i64, self.frame.height as i64);
        let r2 = 4 * (self.inner_radius() as i64).pow(2);
        let d = self.region.bar_diameter_max as i64;
        let mut n = 0;
        for row in 0..h {
            let y2 = 2 * row + 1 - h;
            if y2.abs() > d {
                continue;
            }
            n += (0..w)
                .map(|col| 2 * col + 1 - w)
                .filter(|x2| x2 * x2 + y2 * y2 <= r2)
                .count() as u32;
        }
        n
    }

    /// Largest |ρ| bin stored: R_i − 1 (a line at |ρ| ≥ R_i has no inner chord).
    pub fn rho_max(&self) -> i32 {
        self.inner_radius() as i32 - 1
    }

    /// ρ bins per angle and area: −rho_max..=rho_max.
    pub fn rho_bins(&self) -> usize {
        2 * self.rho_max() as usize + 1
    }

    /// Saturation value of a vote counter.
    pub fn vote_max(&self) -> u32 {
        (1u32 << self.hough.vote_bits) - 1
    }

    /// T_in: the inner vote a cell must exceed to survive suppression.
    pub fn t_in(&self) -> u32 {
        (2 * self.inner_radius() * q8(self.hough.inner_vote_ratio)) >> 8
    }

    pub fn inner_vote_ratio_q8(&self) -> u32 {
        q8(self.hough.inner_vote_ratio)
    }
    pub fn hough_ratio_q8(&self) -> u32 {
        q8(self.extract.hough_ratio)
    }
    pub fn blunt_gain_q8(&self) -> u32 {
        q8(self.extract.blunt_gain)
    }

    /// Bits of a signed FIHT2 register: the frame's half-diagonal in half-pixel
    /// units, grown by the FIHT2 gain, plus the fraction bits and a sign.
    pub fn fiht2_width(&self) -> u32 {
        let w = self.frame.width as f64;
        let h = self.frame.height as f64;
        let max_half_px = (w * w + h * h).sqrt() * 1.05; // gain < 1.02 for shift >= 3 at K/2 steps
        let int_bits = (max_half_px.log2().floor() as u32) + 1;
        int_bits + self.hough.frac_bits + 1
    }

    /// The maximum jump of the low-pass filter in Q8 degrees.
    pub fn max_jump_q8(&self) -> i32 {
        (self.filter.max_jump_deg * (1 << DEG_FRAC) as f64).round() as i32
    }

    /// Half the PWM span the gain allows: C± = T_stable ± this.
    pub fn pwm_swing_us(&self) -> u32 {
        let p = &self.pwm;
        (p.max_speed_gain * (p.max_us - p.min_us) as f64 / 2.0).round() as u32
    }
    pub fn c_plus_us(&self) -> u32 {
        self.pwm.stable_us + self.pwm_swing_us()
    }
    pub fn c_minus_us(&self) -> u32 {
        self.pwm.stable_us.saturating_sub(self.pwm_swing_us())
    }

    /// Index-to-degree factor: θ_q8 = (u · DQ + 2^15) >> 16 for a Q4 index u
    /// inside one half, i.e. DQ = round(δ · 2^(DEG_FRAC + 16 − IDX_FRAC)).
    pub fn deg_per_index_q(&self) -> i64 {
        (self.delta_deg() * 2f64.powi((DEG_FRAC + 16 - IDX_FRAC) as i32)).round() as i64
    }

    /// PWM gain: D − T_stable = ((90° − θ)_q8 · GQ + 2^15) >> 16, where
    /// GQ = round(2·swing/90 µs per degree · 2^(16 − DEG_FRAC)).
    pub fn pwm_gain_q(&self) -> i64 {
        let us_per_deg = 2.0 * self.pwm_swing_us() as f64 / 90.0;
        (us_per_deg * 2f64.powi((16 - DEG_FRAC) as i32)).round() as i64
    }

    /// The yaw controller's derivative gain, in `pwm_gain_q`'s units: the D
    /// term adds Δe_q8 · GD to the Q16 sum (0 with the P controller).
    pub fn yaw_d_gain_q(&self) -> i64 {
        match self.yaw.controller {
            Controller::P => 0,
            _ => (self.pwm_gain_q() as f64 * self.yaw.derivative_frames).round() as i64,
        }
    }

    /// Fraction bits the integral gain has beyond `pwm_gain_q`'s (T_i of
    /// hundreds of frames would leave too few bits otherwise).
    pub const YAW_I_EXTRA_FRAC: u32 = 8;

    /// The integral gain: the I term adds (|Σe_q8| · GI + 2^7) >> 8, with the
    /// sign of Σe, to the Q16 sum (0 unless the controller is PID).
    pub fn yaw_i_gain_q(&self) -> i64 {
        let us_per_deg = 2.0 * self.pwm_swing_us() as f64 / 90.0;
        match self.yaw.controller {
            Controller::Pid => (us_per_deg
                * 2f64.powi((16 - DEG_FRAC + Self::YAW_I_EXTRA_FRAC) as i32)
                / self.yaw.integral_frames)
                .round() as i64,
            _ => 0,
        }
    }

    /// The bound of Σe (Q8 degree-frames): |Σe / T_i| ≤ the integral limit.
    pub fn yaw_integral_limit_q(&self) -> i64 {
        (self.yaw.integral_limit_deg * (1 << DEG_FRAC) as f64 * self.yaw.integral_frames).round()
            as i64
    }

    /// The overlay's line through the detected cell of angle n, in doubled
    /// pixel coordinates and 2^LINE_FRAC fixed point: a pixel is on the line when
    /// |x2·C + y2·S − ρ_q·2^(LINE_FRAC + 1 − IDX_FRAC)| < LINE_HALF_WIDTH, with
    /// (C, S) = round(g_n (cos θ_n, sin θ_n) · 2^LINE_FRAC) (FIHT2's own scale,
    /// so ρ_q needs no conversion) and E = (1 − W)·C + (1 − H)·S, the value at
    /// the frame's first pixel.
    pub fn overlay_line(&self, n: usize) -> (i64, i64, i64) {
        let t = self.angle_deg(n).to_radians();
        let g = self.fiht2_gain(n) * (1u64 << LINE_FRAC) as f64;
        let (c, s) = ((g * t.cos()).round() as i64, (g * t.sin()).round() as i64);
        let (w, h) = (self.frame.width as i64, self.frame.height as i64);
        (c, s, (1 - w) * c + (1 - h) * s)
    }

    /// Short stable hash of the parameters (stamped into generated files).
    pub fn hash_hex(&self) -> String {
        // FNV-1a over the canonical TOML: stable across runs and platforms.
        let text = toml::to_string(self).expect("Params always serializes");
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in text.bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        format!("{h:016x}")
    }

    /// System clocks per quarter of an SCCB bit (SIOC never faster than `camera.sccb_hz`).
    pub fn sccb_quarter_clocks(&self) -> u32 {
        self.clock.system_hz.div_ceil(4 * self.camera.sccb_hz)
    }

    /// System clocks per telemetry UART bit (the nearest to `telemetry.baud`).
    pub fn uart_clocks_per_bit(&self) -> u32 {
        let (sys, baud) = (
            self.clock.system_hz as u64,
            self.telemetry.baud.max(1) as u64,
        );
        ((sys + baud / 2) / baud).max(1) as u32
    }

    /// How far the UART's bit rate is off `telemetry.baud` (a fraction).
    pub fn uart_baud_error(&self) -> f64 {
        let actual = self.clock.system_hz as f64 / self.uart_clocks_per_bit() as f64;
        (actual / self.telemetry.baud as f64 - 1.0).abs()
    }
}

/// The first exact XCLK = system x M / D with M 2..=32, D 1..=32 (a
/// Spartan-6 DCM_SP's ranges; the 7-series MMCM's are wider): every XCLK
/// the configuration accepts has one.
pub fn dcm_ratio(system_hz: u64, xclk_hz: u64) -> Option<(u32, u32)> {
    (1..=32u32).find_map(|d| {
        let num = xclk_hz * d as u64;
        (num % system_hz == 0)
            .then(|| (num / system_hz) as u32)
            .filter(|m| (2..=32).contains(m))
            .map(|m| (m, d))
    })
}
