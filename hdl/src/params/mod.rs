//! The one parameter set of perch: the hardware is generated from it and the
//! golden model computes with it. Loaded from TOML (unknown keys rejected),
//! every value range-checked and cross-checked before use.
//!
//! Ratios are written as decimals in TOML for people, but both the model and
//! the hardware use them as Q8 fixed point (`round(ratio * 256)`); the `*_q8`
//! methods are the values that are actually computed with.
//!
//! `mod.rs`: the schema and its defaults, TOML in and out; `validate.rs`: the
//! range and cross checks; `derived.rs`: the values computed from the set.
//! The fixed hardware widths are in `crate::layout`.

mod camera;
mod derived;
mod dvi;
mod lens;
mod validate;

pub use camera::{CameraParams, Register, TelemetryParams};
pub use derived::dcm_ratio;
pub use dvi::{VideoTiming, DVI_BUFFERS, DVI_PIXEL_HZ, DVI_SERIAL_HZ, VGA_640X480_60};
pub use lens::{LensGrid, LensModel, LensParams, Undistortion};

pub use validate::ConfigError;

use serde::{Deserialize, Serialize};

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
    /// Data pins of the camera: 10, or 8 (an 8-bit camera's Y8 enters as
    /// Y10 = Y8 << 2, as `perch detect` reads an 8-bit image).
    pub data_bits: u32,
}

/// Where the binarizer's threshold comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ThresholdMode {
    /// `y_threshold` on every frame (the paper's static threshold).
    Static,
    /// Otsu's threshold of the previous frame's Y histogram, searched within
    /// `otsu_min..=otsu_max` (§5's proposal); `y_threshold` on the first frame
    /// and whenever the previous frame gave none.
    Otsu,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BinarizeParams {
    /// A pixel is object (darker than the sky) when Y10 < this value.
    pub y_threshold: u32,
    /// `static` or `otsu`.
    pub mode: ThresholdMode,
    /// The lower bound of Otsu's threshold search (Y10, a multiple of the
    /// histogram's 4-level bins).
    pub otsu_min: u32,
    /// The upper bound of Otsu's search (Y10, a multiple of 4).
    pub otsu_max: u32,
    /// Otsu's threshold is used only when the means of its two classes are at
    /// least this far apart (Y10); otherwise `y_threshold` (sky alone).
    pub otsu_min_contrast: u32,
    /// The largest share of the frame's pixels Otsu's darker (object) class
    /// may hold: a split whose object class is larger is no candidate. Under
    /// a sky with white clouds the plain two-class split falls between blue
    /// sky and cloud and makes the whole sky object; a bar covers far less.
    /// 1.0: no limit (the plain two-class split).
    pub otsu_object_max: f64,
    /// The plain two-class split is taken after all when its object class
    /// holds at most this share of the frame (two thick bars together, a
    /// wide cloud shadow: more than `otsu_object_max` covers, far less than
    /// a whole sky); otherwise the limited split. 0: the limited split always.
    pub otsu_plain_max: f64,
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
    /// The tail search steps over up to this many blank ρ bins inside a run
    /// (a specular stripe along a bar splits its blob in two); 0 is the paper's
    /// "first blank cell ends the run".
    pub max_gap_bins: u32,
    /// The whole-shape check (§5): a found bar is accepted only when its
    /// band in the inner Hough space at the found angle is bar-like across
    /// the inner circle (filled, or evenly half filled); `false` is the
    /// paper's tip-only extraction.
    pub shape_check: bool,
    /// Votes normalised by the chord the inner circle allows at their ρ
    /// before the maximum search and the Hough threshold (the nearer of two
    /// crossing bars wins by its thickness, not its chord's length); `false`
    /// is the paper's raw votes.
    pub chord_normalize: bool,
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

/// The yaw control law after the low-pass filter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Controller {
    /// Eq. (2): the pulse is proportional to the error (the paper's controller).
    P,
    /// Eq. (2) plus a derivative term on the error's change per frame.
    Pd,
    /// PD plus an integral term, with anti-windup.
    Pid,
}

/// The yaw controller. The error is e = 90° − the filtered angle; the terms
/// are in units of eq. (2)'s proportional gain, so `pwm.max_speed_gain`
/// scales all three:
///   D = T_stable + G·(e + T_d·Δe + Σe / T_i), clamped to C−..C+,
/// with Δe the change of e since the previous frame and Σe the sum of e over
/// frames, clamped so that |Σe / T_i| ≤ `integral_limit_deg`. A frame that
/// commands no rotation (no bar, a jump) clears Δe's history and Σe.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct YawParams {
    /// The control law: `p` (eq. 2, the paper's), `pd` or `pid`.
    pub controller: Controller,
    /// T_d in frames (with `pd` and `pid`).
    pub derivative_frames: f64,
    /// T_i in frames (with `pid`).
    pub integral_frames: f64,
    /// The integral term never commands more than eq. (2) does at this error.
    pub integral_limit_deg: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RcParams {
    /// A receiver pulse is well formed when its width is at least this (µs) ...
    pub valid_min_us: u32,
    /// The upper bound of a well-formed pulse (µs).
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
    /// HSYNC starts this many pixel times after a line's last pixel leaves
    /// (the front porch) ...
    pub hsync_front_px: u32,
    /// ... and lasts this many (cut short if the next line begins first).
    pub hsync_width_px: u32,
    /// HSYNC is low during the pulse (VGA 640x480: negative).
    pub hsync_active_low: bool,
    /// VSYNC (the camera's VSYNC pulse, delayed like the pixels) is low during
    /// the pulse.
    pub vsync_active_low: bool,
    /// Also send the overlay as DVI (a board with an HDMI port sets it: the
    /// ULX3S's GPDI): the binarized frame, the bar and the circles from a
    /// frame buffer in block RAM, at `Params::dvi_timing`, TMDS-encoded.
    pub dvi: bool,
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
    pub yaw: YawParams,
    pub rc: RcParams,
    pub video: VideoParams,
    pub clock: ClockParams,
    pub camera: CameraParams,
    pub telemetry: TelemetryParams,
    pub lens: LensParams,
}

impl Default for FrameParams {
    fn default() -> Self {
        FrameParams {
            width: 640,
            height: 480,
            yuv_order: YuvOrder::Yuyv,
            data_bits: 10,
        }
    }
}
impl Default for BinarizeParams {
    fn default() -> Self {
        BinarizeParams {
            y_threshold: 320,
            mode: ThresholdMode::Otsu,
            otsu_min: 64,
            otsu_max: 768,
            otsu_min_contrast: 128,
            otsu_object_max: 0.10,
            otsu_plain_max: 0.20,
        }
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
            max_gap_bins: 7,
            shape_check: true,
            chord_normalize: true,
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
impl Default for YawParams {
    fn default() -> Self {
        YawParams {
            controller: Controller::P,
            derivative_frames: 3.0,
            integral_frames: 30.0,
            integral_limit_deg: 5.0,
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
        VideoParams {
            color_bits: 8,
            hsync_front_px: 16,
            hsync_width_px: 96,
            hsync_active_low: true,
            vsync_active_low: true,
            dvi: false,
        }
    }
}
impl Default for ClockParams {
    fn default() -> Self {
        ClockParams {
            system_hz: 100_000_000,
        }
    }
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
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dvi_output_takes_at_most_vesas_640x480() {
        let mut p = Params::default();
        p.video.dvi = true;
        assert_eq!(p.validate(), Ok(()));
        assert_eq!(p.dvi_timing(), super::VGA_640X480_60);
        assert_eq!(p.dvi_buffer_bits(), 3 * 320 * 240);
        p.frame.width = 800;
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains("video.dvi") && e.contains("800x480"), "{e}");
    }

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
        // A 64-pixel band through the centre of the R_i = 128 disk: its
        // area, 2·(h·sqrt(R² − h²) + R²·asin(h/R)) with h = 32, on the grid.
        let (r, h) = (128f64, 32f64);
        let area = 2.0 * (h * (r * r - h * h).sqrt() + r * r * (h / r).asin());
        let limit = p.bar_cover_limit() as f64;
        assert!((limit - area).abs() < 0.01 * area, "{limit} pixels, {area}");
        assert_eq!(p.bar_cover_limit(), 16_216);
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
    fn an_integral_limit_that_rounds_to_zero_is_refused_by_name() {
        for limit in ["0.0", "0.001"] {
            let toml = format!("[yaw]\nintegral_frames = 1.0\nintegral_limit_deg = {limit}\n");
            let e = Params::from_toml(&toml).unwrap_err().to_string();
            assert!(
                e.starts_with("config key `yaw.integral_limit_deg`: times"),
                "{e}"
            );
        }
        // The smallest bound that is not 0 is taken.
        let p = Params::from_toml("[yaw]\nintegral_frames = 1.0\nintegral_limit_deg = 0.004\n")
            .unwrap();
        assert_eq!(p.yaw_integral_limit_q(), 1);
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
    fn bring_up_values_are_range_checked_by_name() {
        for (toml, key) in [
            ("[frame]\ndata_bits = 9\n", "frame.data_bits"),
            ("[camera]\nsccb_hz = 400000\n", "camera.sccb_hz"),
            ("[camera]\nsccb_address = 0x43\n", "camera.sccb_address"),
            ("[camera]\nxclk_hz = 23456789\n", "camera.xclk_hz"),
            ("[camera]\nreset_us = 2000000\n", "camera.reset_us"),
            (
                "[camera]\nregisters = [{ reg = 0x112, value = 1 }]\n",
                "camera.registers",
            ),
            (
                "[camera]\nregisters = [{ reg = 0x12, value = 1, delay_ms = 300 }]\n",
                "camera.registers",
            ),
            ("[telemetry]\nbaud = 100\n", "telemetry.baud"),
            ("[video]\nhsync_width_px = 0\n", "video.hsync_width_px"),
        ] {
            let e = Params::from_toml(toml).unwrap_err().to_string();
            assert!(e.starts_with(&format!("config key `{key}`")), "{toml}: {e}");
        }
        // 115200 baud from 2 MHz is 17 clocks a bit (2.1 % fast): accepted;
        // 230400 is 9 (3.5 % slow): refused, naming the error.
        let mut p = Params::default();
        p.clock.system_hz = 2_000_000;
        p.camera.xclk_hz = 1_000_000;
        assert_eq!(p.validate(), Ok(()));
        p.telemetry.baud = 230_400;
        let e = p.validate().unwrap_err().to_string();
        assert!(
            e.contains("9 clocks per bit at 2000000 Hz is 3.5 % off 230400 baud"),
            "{e}"
        );
        let e = Params::from_toml("[camera]\nregisters = [{ reg = 1 }]\n").unwrap_err();
        assert!(matches!(e, ConfigError::Parse(_)), "{e:?}");
    }

    #[test]
    fn wrong_type_is_a_parse_error() {
        let e = Params::from_toml("[frame]\nwidth = \"wide\"\n").unwrap_err();
        assert!(matches!(e, ConfigError::Parse(_)), "{e:?}");
    }
}
