//! VGA-style sync for the overlay video, in the camera's clock domain, from
//! the camera's own timing (the chip re-times nothing): data enable is the
//! overlay's delayed HREF; HSYNC a pulse of `video.hsync_width_px` pixel
//! times, `video.hsync_front_px` after a line's last pixel (cut short if the
//! next line begins first); VSYNC the camera's VSYNC pulse delayed like the
//! pixels. Polarities from `video.*_active_low`. HSYNC is a register: it
//! starts `hsync_start_pclk` PCLK after data enable falls. Through the
//! vertical blanking, where the camera sends no lines, HSYNC runs on at the
//! camera's line period (measured from data enable's rising edges, after a
//! whole line of 2·W words: a line a camera fault cut or split does not
//! count), so a monitor or grabber keeps its lock.

use crate::layout::LINE_COUNT_BITS;
use crate::params::Params;
use rust_hdl::prelude::*;

/// PCLK from data enable falling to HSYNC's leading edge (two PCLK a pixel;
/// one more for the output register).
pub fn hsync_start_pclk(p: &Params) -> u64 {
    2 * p.video.hsync_front_px as u64 + 1
}

/// PCLK of a whole HSYNC pulse (when the blanking is long enough).
pub fn hsync_width_pclk(p: &Params) -> u64 {
    2 * p.video.hsync_width_px as u64
}

#[derive(LogicBlock)]
pub struct VideoSync {
    pub pclk: Signal<In, Clock>,
    pub de: Signal<In, Bit>,
    pub vsync: Signal<In, Bit>,
    pub hsync_out: Signal<Out, Bit>,
    pub vsync_out: Signal<Out, Bit>,
    /// PCLK since data enable fell, or since a line period after that (saturating).
    since: DFF<Bits<LINE_COUNT_BITS>>,
    pulse: DFF<Bit>,
    de_d: DFF<Bit>,
    /// PCLK since data enable last rose, and the line period it measured (0: none yet).
    period: DFF<Bits<LINE_COUNT_BITS>>,
    line_len: DFF<Bits<LINE_COUNT_BITS>>,
    /// PCLK data enable has been high, and whether the last run was a whole line.
    run: DFF<Bits<LINE_COUNT_BITS>>,
    whole_line: DFF<Bit>,
    line_words: Constant<Bits<LINE_COUNT_BITS>>,
    pulse_start: Constant<Bits<LINE_COUNT_BITS>>,
    pulse_end: Constant<Bits<LINE_COUNT_BITS>>,
    top: Constant<Bits<LINE_COUNT_BITS>>,
    h_low: Constant<Bit>,
    v_low: Constant<Bit>,
}

impl VideoSync {
    pub fn new(p: &Params) -> VideoSync {
        let v = &p.video;
        let c = |x: u64| Constant::new(x.to_bits::<LINE_COUNT_BITS>());
        VideoSync {
            pclk: Default::default(),
            de: Default::default(),
            vsync: Default::default(),
            hsync_out: Default::default(),
            vsync_out: Default::default(),
            since: Default::default(),
            pulse: Default::default(),
            de_d: Default::default(),
            period: Default::default(),
            line_len: Default::default(),
            run: Default::default(),
            whole_line: Default::default(),
            line_words: c(2 * p.frame.width as u64),
            pulse_start: c(2 * v.hsync_front_px as u64),
            pulse_end: c(2 * (v.hsync_front_px + v.hsync_width_px) as u64),
            top: c((1 << LINE_COUNT_BITS) - 1),
            h_low: Constant::new(v.hsync_active_low),
            v_low: Constant::new(v.vsync_active_low),
        }
    }
}

impl Logic for VideoSync {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, pclk, since, pulse, de_d, period, line_len, run, whole_line);
        self.de_d.d.next = self.de.val();
        if self.period.q.val() != self.top.val() {
            self.period.d.next = self.period.q.val() + 1;
        }
        if self.de.val() & (self.run.q.val() != self.top.val()) {
            self.run.d.next = self.run.q.val() + 1;
        }
        if !self.de.val() & self.de_d.q.val() {
            self.whole_line.d.next = self.run.q.val() == self.line_words.val();
        }
        if self.de.val() & !self.de_d.q.val() {
            self.period.d.next = 1.into();
            self.run.d.next = 1.into();
            if self.whole_line.q.val() {
                self.line_len.d.next = self.period.q.val();
            }
        }
        if self.de.val() {
            self.since.d.next = 0.into();
        } else if (self.line_len.q.val() != 0) & (self.since.q.val() + 1 == self.line_len.q.val()) {
            self.since.d.next = 0.into();
        } else if self.since.q.val() != self.top.val() {
            self.since.d.next = self.since.q.val() + 1;
        }
        self.pulse.d.next = !self.de.val()
            & (self.since.q.val() >= self.pulse_start.val())
            & (self.since.q.val() < self.pulse_end.val());
        self.hsync_out.next = self.pulse.q.val() ^ self.h_low.val();
        self.vsync_out.next = self.vsync.val() ^ self.v_low.val();
    }
}
