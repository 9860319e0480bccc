//! The testbench's checks of the bring-up outputs, as Verilog processes and
//! their `$readmemh` files: the SCCB bus (a slave model that decodes every
//! write and times the bus), `cam_xclk`'s frequency, the video syncs, and
//! the telemetry UART (a receiver at the configured rate whose bytes are
//! compared with the model's lines and written to `uart.txt`). Each prints
//! `<WHAT> MISMATCH ...` on a difference and a summary line at the end
//! (`bringup_summary`).

use perch_hdl::camera_setup::WRITE_BITS;
use perch_hdl::video_sync::{hsync_start_pclk, hsync_width_pclk};
use perch_hdl::Params;
use perch_sim::stimulus::CameraTiming;
use std::fmt::Write as _;

/// The SCCB timing minimums checked (ns), from the SCCB specification's
/// table for 100 kHz: SIOC period, low and high time, start hold, stop
/// setup, bus free time, data setup.
const T_CYC_NS: u64 = 10_000;
const T_LOW_NS: u64 = 1_300;
const T_HIGH_NS: u64 = 600;
const T_HD_STA_NS: u64 = 600;
const T_SU_STO_NS: u64 = 600;
const T_BUF_NS: u64 = 1_300;
const T_SU_DAT_NS: u64 = 100;

/// The file the testbench writes the captured telemetry bytes to.
pub const UART_CAPTURE: &str = "uart.txt";

/// `exp_sccb.hex`: per table entry {address, register, value, pause µs}.
pub fn sccb_table(p: &Params) -> String {
    let c = &p.camera;
    let mut s = String::new();
    for r in &c.registers {
        let _ = writeln!(
            s,
            "{:02x}{:02x}{:02x}{:06x}",
            c.sccb_address,
            r.reg,
            r.value,
            r.delay_ms as u64 * 1000
        );
    }
    if s.is_empty() {
        s.push_str("000000000000\n");
    }
    s
}

/// `exp_uart.hex`: the model's telemetry bytes, {compared, byte}.
pub fn uart_table(bytes: &[(u8, bool)]) -> String {
    let mut s = String::new();
    for &(b, known) in bytes {
        let _ = writeln!(s, "{:03x}", ((known as u16) << 8) | b as u16);
    }
    if s.is_empty() {
        s.push_str("000\n");
    }
    s
}

/// The bring-up checks' fixed part (`testbench/bringup.v`).
pub const CHECKS_V: &str = include_str!("testbench/bringup.v");

/// The localparams `CHECKS_V` reads: the camera's register table and its
/// timing, XCLK, the system clock, HSYNC, the UART and the bytes the model sends.
pub fn localparams(p: &Params, timing: &CameraTiming, uart_bytes: usize) -> String {
    let c = &p.camera;
    let bit_ns = 1e9 / p.telemetry.baud as f64;
    let line_pclk = 2 * p.frame.width as u64 + timing.h_blank_cycles;
    let (hstart, hwidth) = (hsync_start_pclk(p), hsync_width_pclk(p));
    let mut out = String::from("  // The bring-up checks' localparams.\n");
    let mut int = |name: &str, v: u64| {
        let _ = writeln!(out, "  localparam {name} = {v};");
    };
    int("SCCB_N", c.registers.len() as u64);
    int("SETUP_NS", (c.reset_us as u64 + c.boot_us as u64) * 1000);
    int("WRITE_BITS", WRITE_BITS);
    for (name, ns) in [
        ("T_CYC_NS", T_CYC_NS),
        ("T_LOW_NS", T_LOW_NS),
        ("T_HIGH_NS", T_HIGH_NS),
        ("T_HD_STA_NS", T_HD_STA_NS),
        ("T_SU_STO_NS", T_SU_STO_NS),
        ("T_BUF_NS", T_BUF_NS),
        ("T_SU_DAT_NS", T_SU_DAT_NS),
    ] {
        int(name, ns);
    }
    int("HSYNC_LOW", p.video.hsync_active_low as u64);
    int("HS_START", hstart);
    // The configured width, cut where the line period ends.
    int("HS_WANT", hwidth.min(line_pclk.saturating_sub(hstart - 1)));
    int("LINE_PCLK", line_pclk);
    int("UART_N", uart_bytes as u64);
    int("LINE_CHARS", perch_hdl::telemetry::LINE_CHARS as u64);
    let _ = writeln!(
        out,
        "  localparam real XCLK_PS = {:.3};\n  localparam real SYSCLK_PS = {:.3};\n  localparam real UART_BIT_NS = {bit_ns:.3};\n  \
         localparam real UART_HALF_BIT_NS = {:.3};\n  localparam UART_FILE = \"{UART_CAPTURE}\";",
        1e12 / c.xclk_hz as f64,
        1e12 / p.clock.system_hz as f64,
        bit_ns / 2.0,
    );
    out
}
