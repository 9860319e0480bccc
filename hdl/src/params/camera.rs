//! The board bring-up parameters: the camera's clock, reset and SCCB
//! register table (`[camera]`), and the telemetry UART (`[telemetry]`).

use serde::{Deserialize, Serialize};

/// One SCCB write of the camera's register table, then an optional pause
/// (for example after a soft reset).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Register {
    /// Sub-address (register), 0..=255.
    pub reg: u32,
    /// Value written, 0..=255.
    pub value: u32,
    /// Pause after the write, ms (0..=255).
    #[serde(default)]
    pub delay_ms: u32,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CameraParams {
    /// XCLK, the clock the chip gives the camera (Hz): the system clock
    /// times M/D through the board's clock primitive (DCM_SP, MMCM).
    pub xclk_hz: u32,
    /// The camera's SCCB write address (8-bit form: 0x42 for an OV7670).
    pub sccb_address: u32,
    /// SIOC frequency, Hz (SCCB allows at most 100 kHz); the chip rounds
    /// the bit time up to whole system clocks, never faster.
    pub sccb_hz: u32,
    /// `cam_reset_n` is held low this long after power-up (µs).
    pub reset_us: u32,
    /// Wait after releasing the reset before the first SCCB write (µs).
    pub boot_us: u32,
    /// Written in order after the wait; capture starts after the last.
    pub registers: Vec<Register>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TelemetryParams {
    /// `uart_tx` bit rate (8N1).
    pub baud: u32,
}

impl Default for TelemetryParams {
    fn default() -> Self {
        TelemetryParams { baud: 115_200 }
    }
}

impl Default for CameraParams {
    fn default() -> Self {
        CameraParams {
            xclk_hz: 24_000_000,
            sccb_address: 0x42,
            sccb_hz: 100_000,
            reset_us: 1_000,
            boot_us: 1_000,
            registers: ov7670_vga_yuv(),
        }
    }
}

/// An OV7670-class camera at VGA, YUV 4:2:2 (YUYV), 30 fps from a 24 MHz
/// XCLK (PCLK = XCLK): the register values of OmniVision's OV7670
/// datasheet (v1.4) and implementation guide (v1.0), as the Linux driver
/// (drivers/media/i2c/ov7670.c) writes them; see docs/bring-up.md.
fn ov7670_vga_yuv() -> Vec<Register> {
    let w = |reg, value| Register {
        reg,
        value,
        delay_ms: 0,
    };
    vec![
        // COM7: soft reset of every register; the datasheet asks for 1 ms.
        Register {
            reg: 0x12,
            value: 0x80,
            delay_ms: 10,
        },
        w(0x11, 0x40), // CLKRC: XCLK used directly (no prescaler): PCLK = XCLK
        w(0x6b, 0x0a), // DBLV: PLL bypassed
        w(0x12, 0x00), // COM7: VGA, YUV
        w(0x0c, 0x00), // COM3: no scaling or windowing
        w(0x3e, 0x00), // COM14: PCLK not divided, no manual scaling
        w(0x3a, 0x04), // TSLB: YUYV order (with COM13), auto window off
        w(0x3d, 0x88), // COM13: gamma on, UV saturation auto; YUYV
        w(0x40, 0xc0), // COM15: full output range 00..FF
        w(0x15, 0x00), // COM10: VSYNC active high, HREF (not HSYNC), PCLK free-running
        w(0x17, 0x13), // HSTART
        w(0x18, 0x01), // HSTOP
        w(0x32, 0xb6), // HREF: edge offsets
        w(0x19, 0x02), // VSTART
        w(0x1a, 0x7a), // VSTOP
        w(0x03, 0x0a), // VREF
        w(0x70, 0x3a), // SCALING_XSC
        w(0x71, 0x35), // SCALING_YSC
        w(0x72, 0x11), // SCALING_DCWCTR
        w(0x73, 0xf0), // SCALING_PCLK_DIV
        w(0xa2, 0x02), // SCALING_PCLK_DELAY
        w(0x13, 0xe0), // COM8: fast AGC/AEC, AEC step unlimited; AGC/AEC off while set up
        w(0x00, 0x00), // GAIN
        w(0x10, 0x00), // AECH
        w(0x0d, 0x40), // COM4: full window for AEC
        w(0x14, 0x18), // COM9: AGC ceiling 4x
        w(0xa5, 0x05), // BD50MAX
        w(0xab, 0x07), // BD60MAX
        w(0x24, 0x95), // AEW: AGC/AEC upper limit
        w(0x25, 0x33), // AEB: lower limit
        w(0x26, 0xe3), // VPT: fast mode region
        w(0x13, 0xe5), // COM8: AGC and AEC on (AWB off: the chip reads Y only)
    ]
}
