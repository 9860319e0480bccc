//! Reduced configurations for tests and experiments: the default parameters
//! scaled down so that rust-hdl simulations of whole frames stay short.

use perch_hdl::params::Register;
use perch_hdl::{Params, ThresholdMode};

/// A camera setup short enough for simulation: a soft reset with a 1 ms
/// pause, two more writes, 20 µs of reset and of boot.
pub fn short_camera_setup(p: &mut Params) {
    let c = &mut p.camera;
    c.reset_us = 20;
    c.boot_us = 20;
    c.registers = vec![
        Register {
            reg: 0x12,
            value: 0x80,
            delay_ms: 1,
        },
        Register {
            reg: 0x11,
            value: 0x40,
            delay_ms: 0,
        },
        Register {
            reg: 0x12,
            value: 0x00,
            delay_ms: 0,
        },
    ];
}

/// A frame of `width` x `height` with proportionate regions, FIHT2 shift
/// `shift` (K = 2·⌈90°/atan 2^-shift⌉) and bar diameters 3..16.
pub fn reduced(width: u32, height: u32, valid_radius: u32, shift: u32) -> Params {
    let mut p = Params::default();
    p.frame.width = width;
    p.frame.height = height;
    p.region.valid_radius = valid_radius;
    p.region.bar_diameter_min = 3;
    p.region.bar_diameter_max = 16;
    p.hough.shift = shift;
    // The static threshold: Otsu's pass (about 20,000 clocks) after every
    // frame would lengthen every small simulation; `chip_otsu_64x48` has it.
    p.binarize.mode = ThresholdMode::Static;
    short_camera_setup(&mut p);
    p.validate().expect("reduced configuration");
    p
}

/// The whole chip, small enough for event simulators: 64x48, K = 32, a
/// 2 MHz system clock and a 2.5 ms PWM frame, the Hough floor scaled to the
/// frame (a 64-pixel chord cannot reach 160 votes).
pub fn chip_64x48() -> Params {
    let mut p = reduced(64, 48, 10, 4);
    p.extract.hough_floor = 16;
    p.clock.system_hz = 2_000_000;
    p.camera.xclk_hz = 1_000_000;
    // HSYNC within the short lines' blanking (16 pixel times).
    p.video.hsync_front_px = 2;
    p.video.hsync_width_px = 6;
    p.pwm.period_us = 2500;
    p.validate().expect("chip_64x48");
    p
}

/// `chip_64x48` with Otsu's threshold.
pub fn chip_otsu_64x48() -> Params {
    let mut p = chip_64x48();
    p.binarize.mode = ThresholdMode::Otsu;
    p.validate().expect("chip_otsu_64x48");
    p
}

/// 160x120, R_v = 24, K = 102, the Hough floor scaled to the frame.
pub fn small_160x120() -> Params {
    let mut p = reduced(160, 120, 24, 5);
    p.extract.hough_floor = 40;
    p
}
