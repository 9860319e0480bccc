//! The one parameter set of perch: the hardware is generated from it and the
//! golden model computes with it. Loaded from TOML (unknown keys rejected),
//! every value range-checked and cross-checked before use.
//!
//! Ratios are written as decimals in TOML for people, but both the model and
//! the hardware use them as Q8 fixed point (`round(ratio * 256)`); the `*_q8`
//! methods are the values that are actually computed with.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Fraction bits of the averaged angle index and distance (blunt-tip averaging).
pub const IDX_FRAC: u32 = 4;
/// Angles are carried in degrees with this many fraction bits (filter, PWM).
pub const DEG_FRAC: u32 = 8;
/// Extra angle rows the extraction scans before index 0 (rows K-4..K-1 with
/// rho negated) so that a blunt tip straddling 0°/180° is averaged as one.
pub const WRAP_ROWS: usize = 4;

/// Fraction bits of the overlay's line coefficients.
pub const LINE_FRAC: u32 = 12;
/// Half the overlay line's width: 0.75 px in doubled coordinates at 2^LINE_FRAC.
pub const LINE_HALF_WIDTH: i64 = 3 << (LINE_FRAC - 1);

// Fixed widths of the hardware (rust-hdl widths are compile-time constants);
// `validate` refuses configurations that do not fit them.
/// Width of a FIHT2 register (two's complement).
pub const FIHT2_BITS: usize = 20;
/// Width of a Hough RAM word: a vote counter, or inner + outer after suppression.
pub const COUNT_BITS: usize = 12;
/// Address bits of one Hough bank: the area bit (outer = 1) above 8 ρ-bin bits.
pub const BANK_ADDR_BITS: usize = 9;
/// The largest inner radius whose 2 x (2 R_i − 1) cells fit one bank.
pub const MAX_INNER_RADIUS: u32 = 1 << (BANK_ADDR_BITS - 2);
/// Width of the pixel coordinate and square registers of the binarizer.
pub const COORD_BITS: usize = 26;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum YuvOrder {
    /// Y0 U Y1 V
    Yuyv,
    /// U Y0 V Y1
    Uyvy,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FrameParams {
    /// Pixels per line.
    pub width: u32,
    /// Lines per frame.
    pub height: u32,
    /// Order of the 10-bit words of the camera's 4:2:2 stream.
    pub yuv_order: YuvOrder,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BinarizeParams {
    /// A pixel is object (darker than the sky) when Y10 < this value.
    pub y_threshold: u32,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RegionParams {
    /// R_v: a bar's centre line must pass within this many pixels of the image centre.
    pub valid_radius: u32,
    /// Smallest accepted apparent bar diameter, pixels.
    pub bar_diameter_min: u32,
    /// Largest accepted apparent bar diameter, pixels. The inner circle radius
    /// is derived: R_i = R_v + ceil(bar_diameter_max / 2).
    pub bar_diameter_max: u32,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HoughParams {
    /// FIHT2 step ε = 2^-shift. The number of angles follows from it:
    /// K/2 = ceil(90° / atan(ε)).
    pub shift: u32,
    /// Fraction bits of the FIHT2 fixed point (below half-pixel units).
    pub frac_bits: u32,
    /// Width of each Hough vote counter; counters saturate at 2^bits - 1.
    pub vote_bits: u32,
    /// T_in = round(ratio * 256) * (2 R_i) / 256: a cell survives addition and
    /// suppression only when its inner vote is above T_in.
    pub inner_vote_ratio: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExtractParams {
    /// Hough threshold = ratio * maximum combined vote inside the valid region ...
    pub hough_ratio: f64,
    /// ... or this floor, whichever is larger (a small maximum means no bar).
    pub hough_floor: u32,
    /// P of Algorithm 1: a row continues a blunt tip when its length is at
    /// least P times the global length.
    pub blunt_gain: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FilterParams {
    /// Number of recent results averaged (a power of two).
    pub window: u32,
    /// A result further than this from the window's mean commands no rotation.
    pub max_jump_deg: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PwmParams {
    /// PWM frame (20000 µs = 50 Hz).
    pub period_us: u32,
    /// Shortest pulse the flight controller accepts.
    pub min_us: u32,
    /// Longest pulse the flight controller accepts.
    pub max_us: u32,
    /// T_stable: the pulse that commands no rotation.
    pub stable_us: u32,
    /// C+ = T_stable + gain * (max - min) / 2, C- = T_stable - the same.
    pub max_speed_gain: f64,
    /// Swap the rotation direction (camera mounted the other way round).
    pub reverse: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RcParams {
    /// A receiver pulse is well formed when its width is within these bounds (µs).
    pub valid_min_us: u32,
    pub valid_max_us: u32,
    /// With no well-formed pulse for this long a channel is lost (ms).
    pub timeout_ms: u32,
    /// Automatic yaw while the trigger channel's pulse is at least this wide (µs).
    pub trigger_on_us: u32,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VideoParams {
    /// Bits per colour channel of the overlay output (a board may wire fewer pins).
    pub color_bits: u32,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ClockParams {
    /// System clock of the pipeline, Hz (a whole number of MHz).
    pub system_hz: u32,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    pub frame: FrameParams,
    pub binarize: BinarizeParams,
    pub region: RegionParams,
    pub hough: HoughParams,
    pub extract: ExtractParams,
    pub filter: FilterParams,
    pub pwm: PwmParams,
    pub rc: RcParams,
    pub video: VideoParams,
    pub clock: ClockParams,
}

impl Default for FrameParams {
    fn default() -> Self {
        FrameParams {
            width: 640,
            height: 480,
            yuv_order: YuvOrder::Yuyv,
        }
    }
}
impl Default for BinarizeParams {
    fn default() -> Self {
        BinarizeParams { y_threshold: 320 }
    }
}
impl Default for RegionParams {
    fn default() -> Self {
        RegionParams {
            valid_radius: 96,
            bar_diameter_min: 6,
            bar_diameter_max: 64,
        }
    }
}
impl Default for HoughParams {
    fn default() -> Self {
        HoughParams {
            shift: 6,
            frac_bits: 8,
            vote_bits: 10,
            inner_vote_ratio: 0.25,
        }
    }
}
impl Default for ExtractParams {
    fn default() -> Self {
        ExtractParams {
            hough_ratio: 0.7,
            hough_floor: 160,
            blunt_gain: 0.9,
        }
    }
}
impl Default for FilterParams {
    fn default() -> Self {
        FilterParams {
            window: 4,
            max_jump_deg: 15.0,
        }
    }
}
impl Default for PwmParams {
    fn default() -> Self {
        PwmParams {
            period_us: 20000,
            min_us: 1000,
            max_us: 2000,
            stable_us: 1500,
            max_speed_gain: 0.45,
            reverse: false,
        }
    }
}
impl Default for RcParams {
    fn default() -> Self {
        RcParams {
            valid_min_us: 800,
            valid_max_us: 2200,
            timeout_ms: 60,
            trigger_on_us: 1500,
        }
    }
}
impl Default for VideoParams {
    fn default() -> Self {
        VideoParams { color_bits: 8 }
    }
}
impl Default for ClockParams {
    fn default() -> Self {
        ClockParams {
            system_hz: 100_000_000,
        }
    }
}

/// A configuration problem, naming the key.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ConfigError {
    /// The TOML text itself is malformed, or has an unknown key or wrong type.
    Parse(String),
    /// A value is out of range or inconsistent with another.
    Invalid { key: &'static str, message: String },
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConfigError::Parse(m) => write!(f, "config: {m}"),
            ConfigError::Invalid { key, message } => write!(f, "config key `{key}`: {message}"),
        }
    }
}

impl std::error::Error for ConfigError {}

fn check_range<T: PartialOrd + fmt::Display + Copy>(
    key: &'static str,
    v: T,
    lo: T,
    hi: T,
) -> Result<(), ConfigError> {
    if v < lo || v > hi || v.partial_cmp(&v).is_none() {
        return Err(ConfigError::Invalid {
            key,
            message: format!("must be in {lo}..={hi}, got {v}"),
        });
    }
    Ok(())
}

fn invalid(key: &'static str, message: String) -> ConfigError {
    ConfigError::Invalid { key, message }
}

fn q8(ratio: f64) -> u32 {
    (ratio * 256.0).round() as u32
}

impl Params {
    /// Parse and validate a TOML configuration. Missing keys take their defaults.
    pub fn from_toml(text: &str) -> Result<Params, ConfigError> {
        let p: Params =
            toml::from_str(text).map_err(|e| ConfigError::Parse(e.message().to_string()))?;
        p.validate()?;
        Ok(p)
    }

    /// The defaults as TOML, with the derived values as comments.
    pub fn to_toml(&self) -> String {
        let body = toml::to_string(self).expect("Params always serializes");
        format!(
            "# perch configuration (every key optional; missing keys take these defaults)\n\
             # derived: inner_radius = {}, angles K = {} (K/2 = {} FIHT2 units), rho bins = {} \
             (|rho| <= {}), T_in = {}, C+ = {} us, C- = {} us\n\n{}",
            self.inner_radius(),
            self.angles(),
            self.half_angles(),
            self.rho_bins(),
            self.rho_max(),
            self.t_in(),
            self.c_plus_us(),
            self.c_minus_us(),
            body
        )
    }

    /// Every range and cross check; the first violation is returned.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let f = &self.frame;
        check_range("frame.width", f.width, 16, 4096)?;
        check_range("frame.height", f.height, 16, 4096)?;
        if f.width % 2 != 0 {
            return Err(invalid(
                "frame.width",
                format!("must be even (4:2:2 pixel pairs), got {}", f.width),
            ));
        }
        check_range("binarize.y_threshold", self.binarize.y_threshold, 1, 1023)?;

        let r = &self.region;
        check_range("region.valid_radius", r.valid_radius, 1, 2048)?;
        check_range("region.bar_diameter_min", r.bar_diameter_min, 1, 1024)?;
        check_range(
            "region.bar_diameter_max",
            r.bar_diameter_max,
            r.bar_diameter_min,
            1024,
        )
        .map_err(|_| {
            invalid(
                "region.bar_diameter_max",
                format!(
                    "must be in region.bar_diameter_min ({})..=1024, got {}",
                    r.bar_diameter_min, r.bar_diameter_max
                ),
            )
        })?;
        let ri = self.inner_radius();
        if 2 * ri > f.width.min(f.height) {
            return Err(invalid(
                "region.valid_radius",
                format!(
                    "the inner circle (radius valid_radius + bar_diameter_max/2 = {ri}) must fit in the \
                     {}x{} frame: need valid_radius + ceil(bar_diameter_max/2) <= {}",
                    f.width,
                    f.height,
                    f.width.min(f.height) / 2
                ),
            ));
        }

        if ri > MAX_INNER_RADIUS {
            return Err(invalid(
                "region.valid_radius",
                format!(
                    "the inner radius valid_radius + ceil(bar_diameter_max/2) = {ri} exceeds {MAX_INNER_RADIUS}: \
                     the inner and outer Hough space of one angle (2 x (2 R_i - 1) cells) must fit one \
                     {}-cell bank",
                    1 << BANK_ADDR_BITS
                ),
            ));
        }

        let h = &self.hough;
        check_range("hough.shift", h.shift, 3, 8)?;
        check_range("hough.frac_bits", h.frac_bits, 0, 12)?;
        check_range("hough.vote_bits", h.vote_bits, 4, COUNT_BITS as u32 - 1)?;
        check_range(
            "hough.inner_vote_ratio",
            h.inner_vote_ratio,
            1.0 / 256.0,
            1.0,
        )?;
        if self.fiht2_width() > FIHT2_BITS as u32 {
            return Err(invalid(
                "hough.frac_bits",
                format!(
                    "FIHT2 registers would need {} bits for a {}x{} frame; the hardware has {FIHT2_BITS} (lower frac_bits)",
                    self.fiht2_width(),
                    f.width,
                    f.height
                ),
            ));
        }

        let e = &self.extract;
        check_range("extract.hough_ratio", e.hough_ratio, 1.0 / 256.0, 1.0)?;
        check_range("extract.hough_floor", e.hough_floor, 1, 2 * self.vote_max())?;
        check_range("extract.blunt_gain", e.blunt_gain, 0.0, 1.0)?;

        let fl = &self.filter;
        check_range("filter.window", fl.window, 1, 16)?;
        if !fl.window.is_power_of_two() {
            return Err(invalid(
                "filter.window",
                format!("must be a power of two (1, 2, 4, 8, 16), got {}", fl.window),
            ));
        }
        check_range("filter.max_jump_deg", fl.max_jump_deg, 0.5, 90.0)?;

        let p = &self.pwm;
        check_range("pwm.period_us", p.period_us, 2500, 100_000)?;
        check_range("pwm.min_us", p.min_us, 1, p.period_us - 1).map_err(|_| {
            invalid(
                "pwm.min_us",
                format!(
                    "must be in 1..pwm.period_us ({}), got {}",
                    p.period_us, p.min_us
                ),
            )
        })?;
        if p.max_us <= p.min_us || p.max_us >= p.period_us {
            return Err(invalid(
                "pwm.max_us",
                format!(
                    "must be above pwm.min_us ({}) and below pwm.period_us ({}), got {}",
                    p.min_us, p.period_us, p.max_us
                ),
            ));
        }
        if p.stable_us <= p.min_us || p.stable_us >= p.max_us {
            return Err(invalid(
                "pwm.stable_us",
                format!(
                    "must lie strictly between pwm.min_us ({}) and pwm.max_us ({}), got {}",
                    p.min_us, p.max_us, p.stable_us
                ),
            ));
        }
        check_range("pwm.max_speed_gain", p.max_speed_gain, 0.0, 1.0)?;
        if self.c_plus_us() > p.max_us || self.c_minus_us() < p.min_us {
            return Err(invalid(
                "pwm.max_speed_gain",
                format!(
                    "C+ = {} us and C- = {} us must stay within pwm.min_us..=pwm.max_us ({}..={}); \
                     lower the gain or centre stable_us",
                    self.c_plus_us(),
                    self.c_minus_us(),
                    p.min_us,
                    p.max_us
                ),
            ));
        }

        check_range(
            "clock.system_hz",
            self.clock.system_hz,
            1_000_000,
            400_000_000,
        )?;
        if self.clock.system_hz % 1_000_000 != 0 {
            return Err(invalid(
                "clock.system_hz",
                format!(
                    "must be a whole number of MHz (pulse widths are counted in µs), got {}",
                    self.clock.system_hz
                ),
            ));
        }
        Ok(())
    }

    // ---- derived values: the model and the hardware both use these ----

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
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_derive_the_paper_values() {
        let p = Params::default();
        p.validate().unwrap();
        assert_eq!(p.inner_radius(), 128);
        assert_eq!(p.half_angles(), 101);
        assert_eq!(p.angles(), 202);
        assert_eq!(p.rho_bins(), 255);
        assert_eq!(p.c_plus_us(), 1725);
        assert_eq!(p.c_minus_us(), 1275);
        assert_eq!(p.t_in(), 64);
        // Every gap between neighbouring angles is under 1°.
        let k = p.angles();
        for n in 0..k {
            let next = if n + 1 < k { p.angle_deg(n + 1) } else { 180.0 };
            let gap = next - p.angle_deg(n);
            assert!(gap > 0.0 && gap < 1.0, "gap after {n}: {gap}");
        }
    }

    #[test]
    fn defaults_round_trip_through_toml() {
        let p = Params::default();
        let back = Params::from_toml(&p.to_toml()).unwrap();
        assert_eq!(p, back);
    }

    #[test]
    fn unknown_key_is_named() {
        let e = Params::from_toml("[hough]\nshfit = 6\n").unwrap_err();
        let m = e.to_string();
        assert!(m.contains("unknown field `shfit`"), "{m}");
    }

    #[test]
    fn out_of_range_value_names_key_and_range() {
        let e = Params::from_toml("[hough]\nshift = 12\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "config key `hough.shift`: must be in 3..=8, got 12"
        );
    }

    #[test]
    fn inconsistent_values_are_named() {
        let e = Params::from_toml("[pwm]\nstable_us = 2100\n").unwrap_err();
        assert!(
            e.to_string().starts_with("config key `pwm.stable_us`"),
            "{e}"
        );
        let e = Params::from_toml("[region]\nbar_diameter_min = 70\n").unwrap_err();
        assert!(
            e.to_string()
                .starts_with("config key `region.bar_diameter_max`"),
            "{e}"
        );
        let e = Params::from_toml("[region]\nvalid_radius = 300\n").unwrap_err();
        assert!(e.to_string().contains("inner circle"), "{e}");
        let e = Params::from_toml("[filter]\nwindow = 3\n").unwrap_err();
        assert!(e.to_string().contains("power of two"), "{e}");
    }

    #[test]
    fn wrong_type_is_a_parse_error() {
        let e = Params::from_toml("[frame]\nwidth = \"wide\"\n").unwrap_err();
        assert!(matches!(e, ConfigError::Parse(_)), "{e:?}");
    }
}
