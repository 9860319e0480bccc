//! The camera capture in rust-hdl simulation with two free-running clocks:
//! a DVP stream on PCLK in, tokens on the system clock out.

use perch_hdl::camera_capture::{CameraCapture, KIND_END_BAD, KIND_END_OK, KIND_PIXEL};
use perch_hdl::Params;
use rust_hdl::prelude::*;

/// One PCLK cycle of the camera's output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DvpCycle {
    pub vsync: bool,
    pub href: bool,
    pub data: u16,
}

/// What the system side receives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Token {
    Pixel {
        y: u16,
        sof: bool,
        sol: bool,
        eof: bool,
    },
    EndOk,
    EndBad,
}

/// Camera timing around the active video (in PCLK cycles and lines).
#[derive(Debug, Clone, Copy)]
pub struct DvpTiming {
    pub vsync_cycles: usize,
    pub back_porch_cycles: usize,
    pub h_blank_cycles: usize,
    pub v_blank_cycles: usize,
}

impl Default for DvpTiming {
    fn default() -> Self {
        DvpTiming {
            vsync_cycles: 12,
            back_porch_cycles: 20,
            h_blank_cycles: 16,
            v_blank_cycles: 40,
        }
    }
}

/// The DVP cycles of frames given as lines of 10-bit words (a well-formed
/// line has 2·W words), each frame opened by a VSYNC pulse; a final VSYNC
/// closes the last frame.
pub fn dvp_stream(frames: &[Vec<Vec<u16>>], t: &DvpTiming) -> Vec<DvpCycle> {
    let idle = DvpCycle::default();
    let vsync = DvpCycle {
        vsync: true,
        ..idle
    };
    let mut out = vec![idle; 4];
    for lines in frames {
        out.extend(std::iter::repeat(vsync).take(t.vsync_cycles));
        out.extend(std::iter::repeat(idle).take(t.back_porch_cycles));
        for line in lines {
            out.extend(line.iter().map(|&data| DvpCycle {
                href: true,
                data,
                vsync: false,
            }));
            out.extend(std::iter::repeat(idle).take(t.h_blank_cycles));
        }
        out.extend(std::iter::repeat(idle).take(t.v_blank_cycles));
    }
    out.extend(std::iter::repeat(vsync).take(t.vsync_cycles));
    out.extend(std::iter::repeat(idle).take(8));
    out
}

/// Run the stream through the capture: PCLK period `pclk_ns`, system clock
/// period `sys_ns`; the system side takes every token as soon as it shows.
pub fn capture(params: &Params, stream: &[DvpCycle], pclk_ns: u64, sys_ns: u64) -> Vec<Token> {
    let mut uut = CameraCapture::new(params);
    uut.connect_all();
    let mut tokens = vec![];
    let (mut t_pclk, mut t_sys) = (0u64, 1u64); // next toggle times (ns)
    let (mut pclk, mut sys) = (false, false);
    let mut next = 0usize;
    let drain = 2000 * sys_ns; // let the FIFO empty after the stream
    let end = stream.len() as u64 * pclk_ns + drain;
    while t_pclk.min(t_sys) < end {
        if t_pclk <= t_sys {
            pclk = !pclk;
            if !pclk {
                // Falling edge: the camera presents the next cycle's signals.
                let c = stream.get(next).copied().unwrap_or_default();
                next += 1;
                uut.vsync.next = c.vsync;
                uut.href.next = c.href;
                uut.data.next = (c.data as u64).to_bits();
            }
            uut.pclk.next = Clock::from(pclk);
            t_pclk += pclk_ns / 2;
        } else {
            sys = !sys;
            if !sys {
                // Falling edge: look at the head token and take it at the next rising edge.
                uut.take.next = uut.valid.val();
                if uut.valid.val() {
                    let kind = uut.kind.val().index() as u64;
                    tokens.push(match kind {
                        KIND_PIXEL => Token::Pixel {
                            y: uut.y.val().index() as u16,
                            sof: uut.sof.val(),
                            sol: uut.sol.val(),
                            eof: uut.eof.val(),
                        },
                        KIND_END_OK => Token::EndOk,
                        KIND_END_BAD => Token::EndBad,
                        other => panic!("unknown token kind {other}"),
                    });
                }
            }
            uut.clock.next = Clock::from(sys);
            t_sys += sys_ns / 2;
        }
        assert!(simulate(&mut uut, 1000), "logic did not settle");
    }
    tokens
}
