//! The camera capture in rust-hdl simulation with two free-running clocks:
//! a DVP stream on PCLK in (`crate::stimulus`), tokens on the system clock out.

use crate::stimulus::{DvpCycle, DvpPlayer, Toggle, TwoClocks};
use perch_hdl::camera_capture::{CameraCapture, KIND_END_BAD, KIND_END_OK, KIND_PIXEL};
use perch_hdl::Params;
use rust_hdl::prelude::*;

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

/// Run the stream through the capture: PCLK period `pclk_ps`, system clock
/// period `sys_ps`; the system side takes every token as soon as it shows.
pub fn capture(params: &Params, stream: &[DvpCycle], pclk_ps: u64, sys_ps: u64) -> Vec<Token> {
    let mut uut = CameraCapture::new(params);
    uut.connect_all();
    let mut tokens = vec![];
    let mut clocks = TwoClocks::new(pclk_ps, sys_ps, 1000);
    let mut camera = DvpPlayer::new(stream);
    let drain = 2000 * sys_ps; // let the FIFO empty after the stream
    let end = stream.len() as u64 * pclk_ps + drain;
    while clocks.now_ps() < end {
        match clocks.next() {
            Toggle::Pclk(level) => {
                if !level {
                    // Falling edge: the camera presents the next cycle's signals.
                    let c = camera.next_cycle();
                    uut.vsync.next = c.vsync;
                    uut.href.next = c.href;
                    uut.data.next = (c.data as u64).to_bits();
                }
                uut.pclk.next = Clock::from(level);
            }
            Toggle::System(level) => {
                if !level {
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
                uut.clock.next = Clock::from(level);
            }
        }
        assert!(simulate(&mut uut, 1000), "logic did not settle");
    }
    tokens
}
