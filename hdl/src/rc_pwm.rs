//! The flight-controller side: the yaw PWM output, the radio receiver's
//! manual-yaw and trigger inputs, and the choice between them.
//!
//! - `MicroTick`: one clock in every `system_hz / 1 MHz`, so pulse widths are
//!   counted in whole µs.
//! - `PwmOut`: a `period_us` frame; the width is latched at the frame start so
//!   a change mid-pulse never makes a runt pulse.
//! - `PulseCapture`: the receiver pin through a two-flop synchronizer (a single
//!   asynchronous bit), its high time in µs. A pulse within
//!   `valid_min_us..=valid_max_us` refreshes the channel; a malformed pulse
//!   makes it invalid at once; no good pulse for `timeout_ms` makes it invalid.
//! - `YawSelect`: automatic yaw while the trigger is valid and at least
//!   `trigger_on_us`; else the manual width passes through; with no valid
//!   manual signal, T_stable (no rotation).

use crate::layout::{PULSE_BITS, PWM_COUNT_BITS, RC_AGE_BITS, TICK_BITS};
use crate::params::Params;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct MicroTick {
    pub clock: Signal<In, Clock>,
    pub tick: Signal<Out, Bit>,
    count: DFF<Bits<TICK_BITS>>,
    /// The tick, registered (it fans out across the chip: the receivers, the
    /// PWM, the camera's bring-up), high on the clock `count` is `last`, as
    /// the comparison itself would be.
    tick_r: DFF<Bit>,
    count_next: Signal<Local, Bits<TICK_BITS>>,
    last: Constant<Bits<TICK_BITS>>,
    /// One clock per µs: every clock ticks (the register starts low).
    every_clock: Constant<Bit>,
}

impl MicroTick {
    pub fn new(p: &Params) -> MicroTick {
        let per_us = (p.clock.system_hz / 1_000_000) as u64;
        MicroTick {
            clock: Default::default(),
            tick: Default::default(),
            count: Default::default(),
            tick_r: Default::default(),
            count_next: Default::default(),
            last: Constant::new((per_us - 1).to_bits()),
            every_clock: Constant::new(per_us == 1),
        }
    }
}

impl Logic for MicroTick {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, count, tick_r);
        self.count_next.next = self.count.q.val() + 1;
        if self.count.q.val() == self.last.val() {
            self.count_next.next = 0.into();
        }
        self.count.d.next = self.count_next.val();
        self.tick_r.d.next = self.count_next.val() == self.last.val();
        self.tick.next = self.tick_r.q.val() | self.every_clock.val();
    }
}

#[derive(LogicBlock)]
pub struct PwmOut {
    pub clock: Signal<In, Clock>,
    pub us_tick: Signal<In, Bit>,
    pub width_us: Signal<In, Bits<PULSE_BITS>>,
    /// Registered, so that the comparator's settling never reaches the
    /// flight controller as a glitch (a pulse is a clock late, its width and
    /// period unchanged).
    pub pin: Signal<Out, Bit>,
    /// One clock at the start of each PWM frame.
    pub frame_start: Signal<Out, Bit>,
    us: DFF<Bits<PWM_COUNT_BITS>>,
    latched: DFF<Bits<PWM_COUNT_BITS>>,
    high: DFF<Bit>,
    last: Constant<Bits<PWM_COUNT_BITS>>,
}

impl PwmOut {
    pub fn new(p: &Params) -> PwmOut {
        PwmOut {
            clock: Default::default(),
            us_tick: Default::default(),
            width_us: Default::default(),
            pin: Default::default(),
            frame_start: Default::default(),
            us: Default::default(),
            latched: Default::default(),
            high: Default::default(),
            last: Constant::new(((p.pwm.period_us - 1) as u64).to_bits()),
        }
    }
}

impl Logic for PwmOut {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, us, latched, high);
        self.frame_start.next = false;
        if self.us_tick.val() {
            self.us.d.next = self.us.q.val() + 1;
            if self.us.q.val() == self.last.val() {
                self.us.d.next = 0.into();
                self.latched.d.next = bit_cast::<PWM_COUNT_BITS, PULSE_BITS>(self.width_us.val());
                self.frame_start.next = true;
            }
        }
        self.high.d.next = self.us.q.val() < self.latched.q.val();
        self.pin.next = self.high.q.val();
    }
}

#[derive(LogicBlock)]
pub struct PulseCapture {
    pub clock: Signal<In, Clock>,
    pub us_tick: Signal<In, Bit>,
    /// The receiver pin (asynchronous).
    pub pin: Signal<In, Bit>,
    pub width_us: Signal<Out, Bits<PULSE_BITS>>,
    pub valid: Signal<Out, Bit>,
    sync1: DFF<Bit>,
    sync2: DFF<Bit>,
    level: DFF<Bit>,
    /// The synchronized pin, its edges and the µs tick, registered: the
    /// counter and its judgement start from registers, wherever the placer
    /// puts the synchronizer (near the pin).
    high_r: DFF<Bit>,
    rise_r: DFF<Bit>,
    fall_r: DFF<Bit>,
    tick_r: DFF<Bit>,
    high_us: DFF<Bits<PULSE_BITS>>,
    age_us: DFF<Bits<RC_AGE_BITS>>,
    width: DFF<Bits<PULSE_BITS>>,
    good: DFF<Bit>,
    min_us: Constant<Bits<PULSE_BITS>>,
    max_us: Constant<Bits<PULSE_BITS>>,
    timeout_us: Constant<Bits<RC_AGE_BITS>>,
    saturate: Constant<Bits<PULSE_BITS>>,
}

impl PulseCapture {
    pub fn new(p: &Params) -> PulseCapture {
        PulseCapture {
            clock: Default::default(),
            us_tick: Default::default(),
            pin: Default::default(),
            width_us: Default::default(),
            valid: Default::default(),
            sync1: Default::default(),
            sync2: Default::default(),
            level: Default::default(),
            high_r: Default::default(),
            rise_r: Default::default(),
            fall_r: Default::default(),
            tick_r: Default::default(),
            high_us: Default::default(),
            age_us: Default::default(),
            width: Default::default(),
            good: Default::default(),
            min_us: Constant::new((p.rc.valid_min_us as u64).to_bits()),
            max_us: Constant::new((p.rc.valid_max_us as u64).to_bits()),
            timeout_us: Constant::new(((p.rc.timeout_ms * 1000) as u64).to_bits()),
            saturate: Constant::new(0xFFFFu64.to_bits()),
        }
    }
}

impl Logic for PulseCapture {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self, clock, sync1, sync2, level, high_r, rise_r, fall_r, tick_r, high_us, age_us,
            width, good
        );
        self.sync1.d.next = self.pin.val();
        self.sync2.d.next = self.sync1.q.val();
        self.level.d.next = self.sync2.q.val();
        self.high_r.d.next = self.sync2.q.val();
        self.rise_r.d.next = self.sync2.q.val() & !self.level.q.val();
        self.fall_r.d.next = !self.sync2.q.val() & self.level.q.val();
        self.tick_r.d.next = self.us_tick.val();
        if self.tick_r.q.val() {
            if self.high_r.q.val() & (self.high_us.q.val() != self.saturate.val()) {
                self.high_us.d.next = self.high_us.q.val() + 1;
            }
            if self.age_us.q.val() < self.timeout_us.val() {
                self.age_us.d.next = self.age_us.q.val() + 1;
            } else {
                self.good.d.next = false;
            }
        }
        if self.rise_r.q.val() {
            // Rising edge: start counting, this clock's tick included (a
            // pulse of a whole number of µs then measures exactly that).
            self.high_us.d.next = 0.into();
            if self.tick_r.q.val() {
                self.high_us.d.next = 1.into();
            }
        }
        if self.fall_r.q.val() {
            // Falling edge: judge the pulse.
            if (self.high_us.q.val() >= self.min_us.val())
                & (self.high_us.q.val() <= self.max_us.val())
            {
                self.width.d.next = self.high_us.q.val();
                self.good.d.next = true;
                self.age_us.d.next = 0.into();
            } else {
                self.good.d.next = false;
            }
        }
        self.width_us.next = self.width.q.val();
        self.valid.next = self.good.q.val();
    }
}

#[derive(LogicBlock)]
pub struct YawSelect {
    pub auto_width: Signal<In, Bits<PULSE_BITS>>,
    pub manual_width: Signal<In, Bits<PULSE_BITS>>,
    pub manual_valid: Signal<In, Bit>,
    pub trigger_width: Signal<In, Bits<PULSE_BITS>>,
    pub trigger_valid: Signal<In, Bit>,
    pub width_us: Signal<Out, Bits<PULSE_BITS>>,
    pub auto_mode: Signal<Out, Bit>,
    stable: Constant<Bits<PULSE_BITS>>,
    trigger_on: Constant<Bits<PULSE_BITS>>,
}

impl YawSelect {
    pub fn new(p: &Params) -> YawSelect {
        YawSelect {
            auto_width: Default::default(),
            manual_width: Default::default(),
            manual_valid: Default::default(),
            trigger_width: Default::default(),
            trigger_valid: Default::default(),
            width_us: Default::default(),
            auto_mode: Default::default(),
            stable: Constant::new((p.pwm.stable_us as u64).to_bits()),
            trigger_on: Constant::new((p.rc.trigger_on_us as u64).to_bits()),
        }
    }
}

impl Logic for YawSelect {
    #[hdl_gen]
    fn update(&mut self) {
        self.auto_mode.next =
            self.trigger_valid.val() & (self.trigger_width.val() >= self.trigger_on.val());
        self.width_us.next = self.stable.val();
        if self.auto_mode.val() {
            self.width_us.next = self.auto_width.val();
        } else if self.manual_valid.val() {
            self.width_us.next = self.manual_width.val();
        }
    }
}
