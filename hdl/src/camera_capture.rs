//! Camera capture: a parallel DVP-style input (PCLK, HREF, VSYNC, D[9:0]) in
//! the camera's clock domain, handing tokens to the system clock domain
//! through an asynchronous FIFO (rust-hdl's `AsynchronousFIFO`, whose read
//! and write pointers cross with its `VectorSynchronizer` request/acknowledge
//! handshake: never a bare two-flop on a bus). The pipeline runs from the
//! board's system clock; only this block sees PCLK.
//!
//! Camera side, on every PCLK rising edge:
//! - VSYNC rising starts a frame. It also ends the previous one with a
//!   verdict token: `END_OK` when the frame had exactly H lines of 2·W words
//!   and nothing was lost, `END_BAD` otherwise (unless one was already sent).
//! - While HREF is high, words are counted; every second word (the Y of
//!   YUYV, or of UYVY: `yuv_order`) becomes a `PIXEL` token with its
//!   start-of-frame, start-of-line and end-of-frame flags.
//! - A line longer or shorter than 2·W words, or a line beyond H, sends
//!   `END_BAD` at once and drops everything until the next VSYNC, where
//!   capture resynchronizes.
//!
//! System side: `valid` shows a token, `take` pops it (first-word fall-through).
//! The token shown is held in a register (`held`) refilled from the FIFO,
//! so that `valid` and the token leave registers: the FIFO's empty test
//! (its pointers compared) stays inside this block instead of running
//! through the front half's accept (the placed chip's longest path at
//! 100 MHz). It adds one clock between the camera and the front half.

use crate::layout::LINE_COUNT_BITS;
use crate::params::Params;
use crate::params::YuvOrder;
use rust_hdl::prelude::*;

/// Token word: y[9:0], sof (bit 10), sol (11), eof (12), kind[14:13].
pub const TOKEN_BITS: usize = 15;
pub const KIND_PIXEL: u64 = 0;
pub const KIND_END_BAD: u64 = 1;
pub const KIND_END_OK: u64 = 2;

/// 64-entry FIFO: the system clock drains one token a clock, so it only
/// fills while the front half is busy between frames (about 1,100 clocks at
/// the default configuration, inside the camera's vertical blanking).
pub type TokenFifo = AsynchronousFIFO<Bits<TOKEN_BITS>, 6, 7, 1>;

#[derive(Copy, Clone, Debug, PartialEq, LogicState)]
pub enum CaptureState {
    /// After power-up: wait for the first VSYNC.
    WaitSync,
    InFrame,
    /// An error was seen: ignore everything until the next VSYNC.
    Dropping,
}

#[derive(LogicBlock)]
pub struct CameraCapture {
    // Camera side
    pub pclk: Signal<In, Clock>,
    pub href: Signal<In, Bit>,
    pub vsync: Signal<In, Bit>,
    pub data: Signal<In, Bits<10>>,
    // System side
    pub clock: Signal<In, Clock>,
    pub take: Signal<In, Bit>,
    pub valid: Signal<Out, Bit>,
    pub kind: Signal<Out, Bits<2>>,
    pub y: Signal<Out, Bits<10>>,
    pub sof: Signal<Out, Bit>,
    pub sol: Signal<Out, Bit>,
    pub eof: Signal<Out, Bit>,

    pub fifo: TokenFifo,
    /// The token shown on the system side, and whether there is one.
    held: DFF<Bits<TOKEN_BITS>>,
    held_valid: DFF<Bit>,
    /// The FIFO's head moves into `held` this clock.
    refill: Signal<Local, Bit>,
    state: DFF<CaptureState>,
    vsync_d: DFF<Bit>,
    href_d: DFF<Bit>,
    words: DFF<Bits<LINE_COUNT_BITS>>,
    lines: DFF<Bits<LINE_COUNT_BITS>>,
    eof_sent: DFF<Bit>,
    lost: DFF<Bit>,
    col: Signal<Local, Bits<LINE_COUNT_BITS>>,
    token: Signal<Local, Bits<TOKEN_BITS>>,
    head: Signal<Local, Bits<TOKEN_BITS>>,

    words_per_line: Constant<Bits<LINE_COUNT_BITS>>,
    lines_per_frame: Constant<Bits<LINE_COUNT_BITS>>,
    last_col: Constant<Bits<LINE_COUNT_BITS>>,
    last_line: Constant<Bits<LINE_COUNT_BITS>>,
    y_phase: Constant<Bit>,
    bit_sof: Constant<Bits<TOKEN_BITS>>,
    bit_sol: Constant<Bits<TOKEN_BITS>>,
    bit_eof: Constant<Bits<TOKEN_BITS>>,
    end_bad: Constant<Bits<TOKEN_BITS>>,
    end_ok: Constant<Bits<TOKEN_BITS>>,
}

impl CameraCapture {
    pub fn new(p: &Params) -> CameraCapture {
        let (w, h) = (p.frame.width as u64, p.frame.height as u64);
        let c13 = |v: u64| Constant::new(v.to_bits::<LINE_COUNT_BITS>());
        let tok = |v: u64| Constant::new(v.to_bits::<TOKEN_BITS>());
        CameraCapture {
            pclk: Default::default(),
            href: Default::default(),
            vsync: Default::default(),
            data: Default::default(),
            clock: Default::default(),
            take: Default::default(),
            valid: Default::default(),
            kind: Default::default(),
            y: Default::default(),
            sof: Default::default(),
            sol: Default::default(),
            eof: Default::default(),
            fifo: Default::default(),
            held: Default::default(),
            held_valid: Default::default(),
            refill: Default::default(),
            state: Default::default(),
            vsync_d: Default::default(),
            href_d: Default::default(),
            words: Default::default(),
            lines: Default::default(),
            eof_sent: Default::default(),
            lost: Default::default(),
            col: Default::default(),
            token: Default::default(),
            head: Default::default(),
            words_per_line: c13(2 * w),
            lines_per_frame: c13(h),
            last_col: c13(w - 1),
            last_line: c13(h - 1),
            y_phase: Constant::new(p.frame.yuv_order == YuvOrder::Uyvy),
            bit_sof: tok(1 << 10),
            bit_sol: tok(1 << 11),
            bit_eof: tok(1 << 12),
            end_bad: tok(KIND_END_BAD << 13),
            end_ok: tok(KIND_END_OK << 13),
        }
    }
}

impl Logic for CameraCapture {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, pclk, state, vsync_d, href_d, words, lines, eof_sent, lost);
        self.fifo.write_clock.next = self.pclk.val();
        self.fifo.read_clock.next = self.clock.val();
        self.vsync_d.d.next = self.vsync.val();
        self.href_d.d.next = self.href.val();

        // The pixel token of this word, if it is a Y word.
        self.col.next = self.words.q.val() >> 1;
        self.token.next = bit_cast::<TOKEN_BITS, 10>(self.data.val());
        if (self.lines.q.val() == 0) & (self.col.val() == 0) {
            self.token.next = bit_cast::<TOKEN_BITS, 10>(self.data.val())
                | self.bit_sof.val()
                | self.bit_sol.val();
        } else if self.col.val() == 0 {
            self.token.next = bit_cast::<TOKEN_BITS, 10>(self.data.val()) | self.bit_sol.val();
        } else if (self.lines.q.val() == self.last_line.val())
            & (self.col.val() == self.last_col.val())
        {
            self.token.next = bit_cast::<TOKEN_BITS, 10>(self.data.val()) | self.bit_eof.val();
        }
        self.fifo.write.next = false;
        self.fifo.data_in.next = self.token.val();

        if self.vsync.val() & !self.vsync_d.q.val() {
            // A new frame; the verdict on the one before.
            if self.state.q.val() == CaptureState::InFrame {
                self.fifo.write.next = true;
                self.fifo.data_in.next = self.end_bad.val();
                if self.eof_sent.q.val()
                    & (self.lines.q.val() == self.lines_per_frame.val())
                    & !self.lost.q.val()
                {
                    self.fifo.data_in.next = self.end_ok.val();
                }
            }
            self.state.d.next = CaptureState::InFrame;
            self.words.d.next = 0.into();
            self.lines.d.next = 0.into();
            self.eof_sent.d.next = false;
            self.lost.d.next = false;
        } else if self.state.q.val() == CaptureState::InFrame {
            if self.href.val() {
                self.words.d.next = self.words.q.val() + 1;
                if (self.words.q.val() >= self.words_per_line.val())
                    | (self.lines.q.val() >= self.lines_per_frame.val())
                {
                    self.fifo.write.next = true;
                    self.fifo.data_in.next = self.end_bad.val();
                    self.state.d.next = CaptureState::Dropping;
                } else if self.words.q.val().get_bit(0) == self.y_phase.val() {
                    self.fifo.write.next = true;
                    if (self.lines.q.val() == self.last_line.val())
                        & (self.col.val() == self.last_col.val())
                    {
                        self.eof_sent.d.next = true;
                    }
                }
            } else if self.href_d.q.val() {
                // The end of a line.
                if self.words.q.val() == self.words_per_line.val() {
                    self.lines.d.next = self.lines.q.val() + 1;
                    self.words.d.next = 0.into();
                } else {
                    self.fifo.write.next = true;
                    self.fifo.data_in.next = self.end_bad.val();
                    self.state.d.next = CaptureState::Dropping;
                }
            }
        }
        // A token written into a full FIFO is lost: the frame cannot be trusted.
        if self.fifo.write.val() & self.fifo.full.val() {
            self.lost.d.next = true;
        }

        // System side.
        // `held` is refilled when it is empty or taken this clock, so a
        // token a clock still flows.
        self.held.clock.next = self.clock.val();
        self.held_valid.clock.next = self.clock.val();
        self.refill.next = !self.fifo.empty.val() & (!self.held_valid.q.val() | self.take.val());
        self.fifo.read.next = self.refill.val();
        self.held.d.next = self.held.q.val();
        self.held_valid.d.next = self.held_valid.q.val() & !self.take.val();
        if self.refill.val() {
            self.held.d.next = self.fifo.data_out.val();
            self.held_valid.d.next = true;
        }
        self.head.next = self.held.q.val();
        self.valid.next = self.held_valid.q.val();
        self.y.next = bit_cast::<10, TOKEN_BITS>(self.head.val());
        self.sof.next = self.head.val().get_bit(10);
        self.sol.next = self.head.val().get_bit(11);
        self.eof.next = self.head.val().get_bit(12);
        self.kind.next = bit_cast::<2, TOKEN_BITS>(self.head.val() >> 13);
    }
}
