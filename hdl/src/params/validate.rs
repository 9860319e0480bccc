//! Every range and cross check of the parameter set, each error naming its key.

use super::{LensModel, Params};
use crate::layout::*;

// The PWM unit counts a whole PWM frame (at most 100 ms) in µs.
const _: () = assert!(100_000 < 1u32 << PWM_COUNT_BITS);
use std::fmt;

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

impl Params {
    /// Every range and cross check; the first violation is returned.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.validate_frame()?;
        self.validate_otsu()?;
        self.validate_region()?;
        self.validate_hough()?;
        self.validate_extract()?;
        self.validate_filter()?;
        self.validate_pwm()?;
        self.validate_receiver()?;
        self.validate_video()?;
        self.validate_yaw_and_clock()?;
        self.validate_bring_up()?;
        self.validate_lens()
    }

    /// The frame: its size, the camera's data pins, the static threshold and Otsu's.
    fn validate_frame(&self) -> Result<(), ConfigError> {
        let f = &self.frame;
        // The capture counts a line's 2·W words in LINE_COUNT_BITS bits.
        let max_width = ((1u32 << LINE_COUNT_BITS) - 1) / 2 & !1;
        check_range("frame.width", f.width, 16, max_width)?;
        check_range("frame.height", f.height, 16, 4096)?;
        if f.width % 2 != 0 {
            return Err(invalid(
                "frame.width",
                format!("must be even (4:2:2 pixel pairs), got {}", f.width),
            ));
        }
        if f.data_bits != 8 && f.data_bits != 10 {
            return Err(invalid(
                "frame.data_bits",
                format!("must be 8 or 10 (camera data pins), got {}", f.data_bits),
            ));
        }
        check_range("binarize.y_threshold", self.binarize.y_threshold, 1, 1023)?;
        Ok(())
    }

    /// The valid region and the bar's diameters: the inner circle fits the frame and one bank.
    fn validate_region(&self) -> Result<(), ConfigError> {
        let f = &self.frame;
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
        Ok(())
    }

    /// The Hough transform's widths and gains.
    fn validate_hough(&self) -> Result<(), ConfigError> {
        let f = &self.frame;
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
        Ok(())
    }

    /// The extraction's thresholds and tail search.
    fn validate_extract(&self) -> Result<(), ConfigError> {
        let e = &self.extract;
        check_range("extract.hough_ratio", e.hough_ratio, 1.0 / 256.0, 1.0)?;
        check_range("extract.hough_floor", e.hough_floor, 1, 2 * self.vote_max())?;
        check_range("extract.blunt_gain", e.blunt_gain, 0.0, 1.0)?;
        check_range("extract.max_gap_bins", e.max_gap_bins, 0, MAX_GAP_BINS)?;
        Ok(())
    }

    /// The low-pass filter's window and jump.
    fn validate_filter(&self) -> Result<(), ConfigError> {
        let fl = &self.filter;
        check_range("filter.window", fl.window, 1, 16)?;
        if !fl.window.is_power_of_two() {
            return Err(invalid(
                "filter.window",
                format!("must be a power of two (1, 2, 4, 8, 16), got {}", fl.window),
            ));
        }
        check_range("filter.max_jump_deg", fl.max_jump_deg, 0.5, 90.0)?;
        Ok(())
    }

    /// The PWM frame and pulses (eq. 2's C− and C+ within them).
    fn validate_pwm(&self) -> Result<(), ConfigError> {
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
        // Pulse widths are PULSE_BITS wide in the hardware.
        let widest = (1u32 << PULSE_BITS) - 1;
        if p.max_us > widest {
            return Err(invalid(
                "pwm.max_us",
                format!(
                    "must be at most {widest} (the hardware's {PULSE_BITS}-bit pulse width), got {}",
                    p.max_us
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
        Ok(())
    }

    /// The receiver's valid pulses, trigger and timeout.
    fn validate_receiver(&self) -> Result<(), ConfigError> {
        let p = &self.pwm;
        let widest = (1u32 << PULSE_BITS) - 1;
        let rc = &self.rc;
        // A receiver pulse is counted in PULSE_BITS bits; the top value means
        // "too long", so a valid pulse is one less at most. A manual pulse
        // goes out on the PWM pin, so it must fit a PWM frame.
        let rc_top = widest - 1;
        check_range("rc.valid_min_us", rc.valid_min_us, 1, rc_top)?;
        let max_hi = rc_top.min(p.period_us - 1);
        if rc.valid_max_us < rc.valid_min_us || rc.valid_max_us > max_hi {
            return Err(invalid(
                "rc.valid_max_us",
                format!(
                    "must be in rc.valid_min_us ({})..={max_hi} (below pwm.period_us, {}, and the hardware's {PULSE_BITS}-bit pulse count), got {}",
                    rc.valid_min_us, p.period_us, rc.valid_max_us
                ),
            ));
        }
        if rc.trigger_on_us < rc.valid_min_us || rc.trigger_on_us > rc.valid_max_us {
            return Err(invalid(
                "rc.trigger_on_us",
                format!(
                    "must be a valid pulse width, rc.valid_min_us..=rc.valid_max_us ({}..={}), got {}",
                    rc.valid_min_us, rc.valid_max_us, rc.trigger_on_us
                ),
            ));
        }
        let timeout_hi = ((1u64 << RC_AGE_BITS) - 1) / 1000;
        check_range("rc.timeout_ms", rc.timeout_ms as u64, 1, timeout_hi).map_err(|_| {
            invalid(
                "rc.timeout_ms",
                format!(
                    "must be in 1..={timeout_hi} (the hardware counts it in µs in {RC_AGE_BITS} bits), got {}",
                    rc.timeout_ms
                ),
            )
        })?;
        Ok(())
    }

    /// The video output's colour bits and syncs.
    fn validate_video(&self) -> Result<(), ConfigError> {
        let v = &self.video;
        check_range("video.color_bits", v.color_bits, 1, 8)?;
        // The sync generator counts PCLK words (two per pixel) in LINE_COUNT_BITS bits.
        let sync_hi = (1u32 << (LINE_COUNT_BITS - 1)) - 1;
        check_range("video.hsync_front_px", v.hsync_front_px, 0, sync_hi)?;
        check_range(
            "video.hsync_width_px",
            v.hsync_width_px,
            1,
            sync_hi - v.hsync_front_px.min(sync_hi - 1),
        )?;
        let (w, h) = (self.frame.width, self.frame.height);
        if v.dvi && (w % 2 == 1 || h % 2 == 1) {
            return Err(invalid(
                "video.dvi",
                format!("the DVI output stores a bit for each 2x2 block: the frame {w}x{h} must have even sides"),
            ));
        }
        if v.dvi && (w > 640 || h > 480) {
            return Err(invalid(
                "video.dvi",
                format!(
                    "the DVI output sends at most VESA's 640x480 from its frame buffer; the \
                     frame is {w}x{h}"
                ),
            ));
        }
        Ok(())
    }

    /// The controller's terms and the system clock.
    fn validate_yaw_and_clock(&self) -> Result<(), ConfigError> {
        let y = &self.yaw;
        check_range("yaw.derivative_frames", y.derivative_frames, 0.0, 30.0)?;
        check_range("yaw.integral_frames", y.integral_frames, 1.0, 3000.0)?;
        check_range("yaw.integral_limit_deg", y.integral_limit_deg, 0.0, 90.0)?;
        // The chip bounds Σe at ±limit·T_i in Q8 degree-frames: a bound that
        // rounds to 0 has no two's complement negative in 32 bits.
        if self.yaw_integral_limit_q() < 1 {
            return Err(invalid(
                "yaw.integral_limit_deg",
                format!(
                    "times yaw.integral_frames ({}) must be at least 1/256 of a degree \
                     (the bound of the integral's sum in the chip's Q8), got {}; for no \
                     integral term choose yaw.controller = \"p\" or \"pd\"",
                    y.integral_frames, y.integral_limit_deg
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

    /// Otsu's bounds (whole histogram bins) and the frame its arithmetic fits.
    fn validate_otsu(&self) -> Result<(), ConfigError> {
        let b = &self.binarize;
        let step = 1u32 << OTSU_BIN_SHIFT;
        let top = (OTSU_BINS as u32 - 1) * step;
        for (key, v) in [
            ("binarize.otsu_min", b.otsu_min),
            ("binarize.otsu_max", b.otsu_max),
        ] {
            check_range(key, v, step, top)?;
            if v % step != 0 {
                return Err(invalid(
                    key,
                    format!("must be a multiple of {step} (a histogram bin is {step} Y10 levels), got {v}"),
                ));
            }
        }
        if b.otsu_max < b.otsu_min {
            return Err(invalid(
                "binarize.otsu_max",
                format!(
                    "must be at least binarize.otsu_min ({}), got {}",
                    b.otsu_min, b.otsu_max
                ),
            ));
        }
        check_range("binarize.otsu_min_contrast", b.otsu_min_contrast, 0, 1023)?;
        check_range("binarize.otsu_object_max", b.otsu_object_max, 0.01, 1.0)?;
        check_range("binarize.otsu_plain_max", b.otsu_plain_max, 0.0, 1.0)?;
        let pixels = self.frame.width * self.frame.height;
        if b.mode == super::ThresholdMode::Otsu && pixels >= OTSU_MAX_PIXELS {
            return Err(invalid(
                "binarize.mode",
                format!(
                    "otsu needs a frame of fewer than {OTSU_MAX_PIXELS} pixels (its exact arithmetic is \
                     128 bits wide), the {}x{} frame has {pixels}",
                    self.frame.width, self.frame.height
                ),
            ));
        }
        Ok(())
    }

    /// The camera's clock, reset and SCCB table, and the telemetry UART.
    fn validate_bring_up(&self) -> Result<(), ConfigError> {
        let c = &self.camera;
        let sys = self.clock.system_hz;
        check_range("camera.xclk_hz", c.xclk_hz, 100_000, 100_000_000)?;
        if super::dcm_ratio(sys as u64, c.xclk_hz as u64).is_none() {
            return Err(invalid(
                "camera.xclk_hz",
                format!(
                    "must be clock.system_hz ({sys}) x M / D with M in 2..=32 and D in 1..=32 \
                     (the clock primitive's ratio), got {}",
                    c.xclk_hz
                ),
            ));
        }
        check_range("camera.sccb_hz", c.sccb_hz, 1_000, 100_000)?;
        check_range("camera.sccb_address", c.sccb_address, 0, 0xfe)?;
        if c.sccb_address % 2 != 0 {
            return Err(invalid(
                "camera.sccb_address",
                format!(
                    "must be the 8-bit write address (even), got {:#04x}",
                    c.sccb_address
                ),
            ));
        }
        check_range("camera.reset_us", c.reset_us, 0, SETUP_MAX_US)?;
        check_range("camera.boot_us", c.boot_us, 0, SETUP_MAX_US)?;
        check_range(
            "camera.registers",
            c.registers.len(),
            0,
            (1usize << SETUP_ROM_BITS) - 1,
        )
        .map_err(|_| {
            invalid(
                "camera.registers",
                format!(
                    "at most {} entries (the table's ROM), got {}",
                    (1usize << SETUP_ROM_BITS) - 1,
                    c.registers.len()
                ),
            )
        })?;
        for (i, r) in c.registers.iter().enumerate() {
            for (what, v, hi) in [
                ("reg", r.reg, 255),
                ("value", r.value, 255),
                ("delay_ms", r.delay_ms, 255),
            ] {
                if v > hi {
                    return Err(invalid(
                        "camera.registers",
                        format!("entry {i}: {what} must be in 0..={hi}, got {v}"),
                    ));
                }
            }
        }
        let t = &self.telemetry;
        check_range("telemetry.baud", t.baud, 1_200, sys / 8)?;
        let err = self.uart_baud_error();
        if err > UART_MAX_BAUD_ERROR {
            return Err(invalid(
                "telemetry.baud",
                format!(
                    "{} clocks per bit at {} Hz is {:.1} % off {} baud (at most {:.1} %)",
                    self.uart_clocks_per_bit(),
                    sys,
                    err * 100.0,
                    t.baud,
                    UART_MAX_BAUD_ERROR * 100.0
                ),
            ));
        }
        Ok(())
    }

    /// The lens: its numbers, its coefficients' count, and an undistortion
    /// that does not fold anywhere the grid reaches.
    fn validate_lens(&self) -> Result<(), ConfigError> {
        let l = &self.lens;
        if l.is_none() {
            return Ok(());
        }
        let (w, h) = (self.frame.width as f64, self.frame.height as f64);
        check_range("lens.fx", l.fx, 1.0, 100_000.0)?;
        check_range("lens.fy", l.fy, 1.0, 100_000.0)?;
        check_range("lens.cx", l.cx, -0.5, w - 0.5)?;
        check_range("lens.cy", l.cy, -0.5, h - 0.5)?;
        check_range("lens.grid_px", l.grid_px, LENS_MIN_GRID_PX, 64)?;
        if !l.grid_px.is_power_of_two() {
            return Err(invalid(
                "lens.grid_px",
                format!("must be a power of two, got {}", l.grid_px),
            ));
        }
        if let Some(k) = l.dist.iter().find(|k| !k.is_finite()) {
            return Err(invalid(
                "lens.dist",
                format!("must be finite numbers, got {k}"),
            ));
        }
        let (model, named, allowed): (&str, &str, &[usize]) = match l.model {
            LensModel::Fisheye => ("fisheye", "k1, k2, k3, k4", &[4]),
            _ => ("pinhole", "k1, k2, p1, p2[, k3]", &[4, 5, 8, 12, 14]),
        };
        if !allowed.contains(&l.dist.len()) {
            return Err(invalid(
                "lens.dist",
                format!(
                    "the {model} model takes {named}, got {} coefficients",
                    l.dist.len()
                ),
            ));
        }
        // OpenCV's longer pinhole lists (rational, thin-prism, tilted
        // models) are taken only when their extra terms are zero.
        if let Some(i) = (5..l.dist.len()).find(|&i| l.dist[i] != 0.0) {
            return Err(invalid(
                "lens.dist",
                format!(
                    "coefficient {} is {}: perch takes OpenCV's k1, k2, p1, p2, k3 and no rational, \
                     thin-prism or tilt terms (calibrate without those flags)",
                    i + 1,
                    l.dist[i]
                ),
            ));
        }
        self.validate_lens_fold()?;
        self.validate_lens_unit()
    }

    /// The chip's lens unit holds the grid: its columns, its table of steps,
    /// and its positions (times the grid's S, two's complement).
    fn validate_lens_unit(&self) -> Result<(), ConfigError> {
        let (cols, rows) = self.lens_grid_size();
        let s = self.lens.grid_px;
        if cols > 1 << LENS_COL_BITS || (rows - 1) * cols > 1 << LENS_ADDR_BITS {
            return Err(invalid(
                "lens.grid_px",
                format!(
                    "a grid every {s} px is {cols} x {rows} nodes for a {}x{} frame; the chip's \
                     lens unit holds at most {} columns and {} steps down (a coarser grid)",
                    self.frame.width,
                    self.frame.height,
                    1 << LENS_COL_BITS,
                    1 << LENS_ADDR_BITS
                ),
            ));
        }
        let grid = self.lens_grid().expect("a lens");
        let reach = grid
            .nodes
            .iter()
            .map(|&(x, y)| x.abs().max(y.abs()))
            .max()
            .unwrap_or(0);
        let limit = (1i64 << (LENS_R_BITS - 2)) / s as i64;
        if reach >= limit {
            let px = |v: i64| v >> (self.hough.frac_bits + 1);
            return Err(invalid(
                "lens",
                format!(
                    "the pinhole view reaches {} px from the frame's centre at the grid's nodes; \
                     the chip's lens unit holds {} px at grid_px = {s} (a smaller fx, fy or grid)",
                    px(reach),
                    px(limit)
                ),
            ));
        }
        Ok(())
    }

    /// The undistortion must be one-to-one out to the grid's last node: the
    /// radial profile must rise that far (and a fisheye's reach stay short
    /// of 90° off the axis, where a pinhole view has no place).
    fn validate_lens_fold(&self) -> Result<(), ConfigError> {
        let l = &self.lens;
        let needed = self.lens_grid_radius();
        let fold = l.fold_ray();
        let reach = l.radial_profile(fold).0;
        if reach > needed {
            return match self.lens_node_positions() {
                Ok(_) => Ok(()),
                Err((u, v)) => Err(invalid(
                    "lens.dist",
                    format!(
                        "the pixel at ({u}, {v}) cannot be undistorted: the tangential terms \
                         p1, p2 fold the lens's map there"
                    ),
                )),
            };
        }
        let px = |r: f64| (r * l.fx).round();
        let corner = px(l.frame_radius(self.frame.width, self.frame.height));
        if l.model == LensModel::Fisheye && fold >= std::f64::consts::FRAC_PI_2 - 1e-6 {
            return Err(invalid(
                "lens.dist",
                format!(
                    "the fisheye reaches 90° off the axis at {} px from the principal point, \
                     inside the grid (the frame's farthest corner is {corner} px out): a pinhole \
                     view has no place for it",
                    px(reach)
                ),
            ));
        }
        Err(invalid(
            "lens.dist",
            format!(
                "the undistortion folds at {} px from the principal point, inside the grid \
                 (the frame's farthest corner is {corner} px out): these coefficients do not \
                 describe the frame's edges (calibrate with corners near them)",
                px(reach)
            ),
        ))
    }
}
