//! From the extraction result to the yaw pulse width: the angle in Q8
//! degrees, the low-pass filter (§3.5) and eq. (2), in the model's integer
//! arithmetic (see the model's `filter` and `pwm` modules for the readings).
//!
//! Once per frame, sequentially:
//!   θ      = n·δ or 90° + (n − K/2)·δ from the Q4 index (one multiply)
//!   filter = window of the last W angles; a jump beyond max_jump → no rotation
//!   D      = T_stable ± (sum + 2^15) >> 16, clamped to C−..C+, where the
//!            Q16 sum is e·G (eq. 2), + Δe·GD (PD, PID), + Σe·GI >> 8 (PID):
//!            one multiply per term, each an unsigned magnitude and a sign
//!
//! Timing: every arithmetic step is a register of its own (the child
//! blocks in `arith`, each register computed every clock from registers),
//! so no path holds more than one carry chain and a multiplexer. A state
//! acts only once its operands have run through that pipeline: `settle`
//! counts `SETTLE` clocks after each action (and after the multiplier
//! finishes), at a few hundred clocks per frame. This block is the
//! sequencer: the states and the one multiplier the angle and the terms
//! share; the filter (`filter`, `window`), the controller's memory
//! (`history`) and eq. (2)'s sum (`terms`) are its children.

pub mod arith;
pub mod filter;
pub mod history;
pub mod terms;
pub mod window;

use crate::arith::SeqMultiplier;
use crate::layout::IDX_FRAC;
use crate::params::Params;
use arith::{AngleOfIndex, ControllerOperands};
use filter::LowPassFilter;
use history::ControllerHistory;
use rust_hdl::prelude::*;
use terms::TermSum;

/// Largest filter window (a power of two up to 16, validated in `Params`).
pub const MAX_WINDOW: usize = 16;

#[derive(Copy, Clone, Debug, PartialEq, LogicState)]
pub enum YawState {
    Idle,
    Angle,
    /// The low-pass filter's pass over the window.
    Filter,
    /// The first angle fills the window; then the P term begins.
    Pulse,
    /// One multiply per controller term, summed.
    Terms,
    Clamp,
}

#[derive(LogicBlock)]
pub struct YawControl {
    pub clock: Signal<In, Clock>,
    /// Synchronous reset: the power-up state (filter empty, no controller
    /// history, the pulse T_stable).
    pub reset: Signal<In, Bit>,
    /// One clock with a new extraction result.
    pub update: Signal<In, Bit>,
    pub found: Signal<In, Bit>,
    pub index_q: Signal<In, Bits<16>>,
    /// The yaw pulse width in µs, and its outcome (0 no bar, 1 jump, 2 command).
    pub pulse_us: Signal<Out, Bits<16>>,
    pub outcome: Signal<Out, Bits<2>>,
    /// The commanded (filtered) angle, Q8 degrees, valid with outcome 2.
    pub command: Signal<Out, Bits<16>>,
    /// One clock when `pulse_us` has been updated.
    pub done: Signal<Out, Bit>,

    mul: SeqMultiplier,
    /// The low-pass filter and the controller's memory (public for the
    /// simulations to compare their registers).
    pub filter: LowPassFilter,
    pub history: ControllerHistory,
    angle: AngleOfIndex,
    operands: ControllerOperands,
    terms: TermSum,
    state: DFF<YawState>,
    started: DFF<Bit>,
    theta: DFF<Bits<16>>,
    /// This frame's e and Δe (two's complement Q8).
    error: DFF<Bits<32>>,
    delta: DFF<Bits<32>>,
    /// Starts at T_stable: no rotation before the first frame.
    r_pulse: DFFWithInit<Bits<16>>,
    r_outcome: DFF<Bits<2>>,
    r_done: DFF<Bit>,
    /// Clocks left before the pipeline registers hold the current state's values.
    settle: DFF<Bits<3>>,
    /// `settle` is not zero: the same register's test, made a clock ahead,
    /// so that `ready` is this register's output.
    unsettled: DFF<Bit>,
    upper_r: DFF<Bit>,
    /// The first angle's fill of the window, registered: it reaches the
    /// window's slots a clock later (the state's `SETTLE` clocks after it
    /// cover that), so the state's own logic does not wait on a net that
    /// fans out to every slot. A reset in the clock of the fill cancels it,
    /// as it did when the window saw both at once.
    fill_r: DFF<Bit>,

    ready: Signal<Local, Bit>,
    settle_next: Signal<Local, Bits<3>>,
    upper_half: Signal<Local, Bit>,
    u_rel: Signal<Local, Bits<16>>,
    start_angle: Signal<Local, Bit>,
    fill: Signal<Local, Bit>,
    begin_terms: Signal<Local, Bit>,
    add_term: Signal<Local, Bit>,
    /// This frame commands no rotation, with this outcome (0 no bar, 1 jump).
    refuse: Signal<Local, Bit>,
    refuse_outcome: Signal<Local, Bits<2>>,

    half_q: Constant<Bits<16>>,
    deg_per_index: Constant<Bits<32>>,
    stable: Constant<Bits<32>>,
    settle_clocks: Constant<Bits<3>>,
}

/// Clocks a state waits after an action before it acts again: the depth
/// of the pipeline registers (four stages at most, from a window slot to
/// its relative angle) with one to spare.
pub const SETTLE: u64 = 5;

impl YawControl {
    pub fn new(p: &Params) -> YawControl {
        YawControl {
            clock: Default::default(),
            reset: Default::default(),
            update: Default::default(),
            found: Default::default(),
            index_q: Default::default(),
            pulse_us: Default::default(),
            outcome: Default::default(),
            command: Default::default(),
            done: Default::default(),
            mul: Default::default(),
            filter: LowPassFilter::new(p),
            history: ControllerHistory::new(p),
            angle: Default::default(),
            operands: ControllerOperands::new(p),
            terms: TermSum::new(p),
            state: Default::default(),
            started: Default::default(),
            theta: Default::default(),
            error: Default::default(),
            delta: Default::default(),
            r_pulse: DFFWithInit::new((p.pwm.stable_us as u64).to_bits()),
            r_outcome: Default::default(),
            r_done: Default::default(),
            settle: Default::default(),
            unsettled: Default::default(),
            upper_r: Default::default(),
            fill_r: Default::default(),
            ready: Default::default(),
            settle_next: Default::default(),
            upper_half: Default::default(),
            u_rel: Default::default(),
            start_angle: Default::default(),
            fill: Default::default(),
            begin_terms: Default::default(),
            add_term: Default::default(),
            refuse: Default::default(),
            refuse_outcome: Default::default(),
            half_q: Constant::new(((p.half_angles() as u64) << IDX_FRAC).to_bits()),
            deg_per_index: Constant::new((p.deg_per_index_q() as u64).to_bits()),
            stable: Constant::new((p.pwm.stable_us as u64).to_bits()),
            settle_clocks: Constant::new(SETTLE.to_bits()),
        }
    }
}

impl Logic for YawControl {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self, clock, state, started, theta, error, delta, r_pulse, r_outcome, r_done, settle,
            unsettled, upper_r, fill_r
        );
        self.start_angle.next = false;
        self.fill.next = false;
        self.begin_terms.next = false;
        self.add_term.next = false;
        self.refuse.next = false;
        self.refuse_outcome.next = 0.into();
        self.r_done.d.next = false;

        // A state acts once the pipeline holds its operands: `SETTLE`
        // clocks after its last action, and never while multiplying. The
        // register alone says both: every clock the multiplier is busy, and
        // every clock it is started, reloads `settle` below, so `unsettled`
        // is high on each clock `mul.busy` is (the placed chip's path from
        // `busy` across the die into `state` is gone).
        self.ready.next = !self.unsettled.q.val();
        self.settle_next.next = self.settle.q.val();
        if self.settle.q.val().any() {
            self.settle_next.next = self.settle.q.val() - 1;
        }

        // The angle: which half of the index range, and the index within it.
        self.upper_half.next = self.index_q.val() >= self.half_q.val();
        self.u_rel.next = self.index_q.val();
        if self.upper_half.val() {
            self.u_rel.next = self.index_q.val() - self.half_q.val();
        }
        self.angle.clock.next = self.clock.val();
        self.angle.product.next = self.mul.product.val();
        self.angle.upper.next = self.upper_r.q.val();

        match self.state.q.val() {
            YawState::Idle => {
                if self.update.val() {
                    if self.found.val() {
                        self.start_angle.next = true;
                        self.upper_r.d.next = self.upper_half.val();
                        self.state.d.next = YawState::Angle;
                    } else {
                        self.refuse.next = true;
                    }
                }
            }
            YawState::Angle => {
                if self.ready.val() {
                    self.theta.d.next = self.angle.theta.val();
                    self.started.d.next = false;
                    self.state.d.next = YawState::Filter;
                    if !self.filter.filled.val() {
                        self.state.d.next = YawState::Pulse;
                    }
                }
            }
            YawState::Filter => {
                if self.filter.done.val() {
                    self.state.d.next = YawState::Pulse;
                }
            }
            YawState::Pulse => {
                if self.ready.val() {
                    if !self.filter.filled.val() {
                        self.fill.next = true;
                    } else if self.filter.jump.val() {
                        self.refuse.next = true;
                        self.refuse_outcome.next = 1.into();
                        self.state.d.next = YawState::Idle;
                    } else if !self.started.q.val() {
                        self.started.d.next = true;
                        self.error.d.next = self.operands.error.val();
                        self.delta.d.next = 0.into();
                        if self.history.has_last.val() {
                            self.delta.d.next = self.operands.delta.val();
                        }
                        self.begin_terms.next = true;
                        self.state.d.next = YawState::Terms;
                    }
                }
            }
            YawState::Terms => {
                if self.ready.val() {
                    self.add_term.next = true;
                    self.state.d.next = YawState::Clamp;
                    if self.terms.more.val() {
                        self.state.d.next = YawState::Terms;
                    }
                }
            }
            YawState::Clamp => {
                if self.ready.val() {
                    self.r_outcome.d.next = 2.into();
                    self.r_pulse.d.next = bit_cast::<16, 32>(self.terms.pulse.val());
                    self.r_done.d.next = true;
                    self.state.d.next = YawState::Idle;
                }
            }
            _ => {
                self.state.d.next = YawState::Idle;
            }
        }
        // Every action (a ready state's step, a multiplier pass) waits for
        // the pipeline again.
        if (self.ready.val() & (self.state.q.val() != YawState::Idle))
            | self.start_angle.val()
            | self.mul.busy.val()
        {
            self.settle_next.next = self.settle_clocks.val();
        }
        // Through a local: a child's input read back here is a delta late
        // in rust-hdl's simulation.
        self.settle.d.next = self.settle_next.val();
        self.unsettled.d.next = self.settle_next.val().any();

        // The filter's pass, the controller's memory and operands, eq. (2)'s sum.
        self.filter.clock.next = self.clock.val();
        self.filter.reset.next = self.reset.val();
        self.filter.ready.next = self.ready.val();
        self.filter.run.next = self.state.q.val() == YawState::Filter;
        self.fill_r.d.next = self.fill.val() & !self.reset.val();
        self.filter.fill.next = self.fill_r.q.val();
        self.filter.theta.next = self.theta.q.val();
        self.history.clock.next = self.clock.val();
        self.history.forget.next = self.refuse.val() | self.reset.val();
        self.history.integrate.next = self.begin_terms.val();
        self.history.integral_next.next = self.operands.integral_next.val();
        self.history.remember.next = (self.state.q.val() == YawState::Clamp) & self.ready.val();
        self.history.error.next = self.error.q.val();
        self.operands.clock.next = self.clock.val();
        self.operands.command.next = self.filter.command.val();
        self.operands.prev_error.next = self.history.last_error.val();
        self.operands.integral.next = self.history.error_sum.val();
        self.terms.clock.next = self.clock.val();
        self.terms.first.next = self.begin_terms.val();
        self.terms.add.next = self.add_term.val();
        self.terms.error.next = self.operands.error.val();
        self.terms.delta.next = self.delta.q.val();
        self.terms.integral.next = self.history.error_sum.val();
        self.terms.product.next = self.mul.product.val();

        // The multiplier: the index times δ for the angle (started from
        // Idle), or a term's |operand|·gain (from the later states). The
        // operands are chosen by the state, not by `start`: the multiplier
        // registers them every clock and uses them the clock after `start`.
        self.mul.clock.next = self.clock.val();
        self.mul.start.next = self.start_angle.val() | self.terms.start.val();
        self.mul.a.next = bit_cast::<32, 16>(self.u_rel.val());
        self.mul.b.next = self.deg_per_index.val();
        if self.state.q.val() != YawState::Idle {
            self.mul.a.next = self.terms.mul_a.val();
            self.mul.b.next = self.terms.mul_b.val();
        }
        // No rotation (no bar, or a jump): T_stable, and the controller forgets.
        if self.refuse.val() {
            self.r_outcome.d.next = self.refuse_outcome.val();
            self.r_pulse.d.next = bit_cast::<16, 32>(self.stable.val());
            self.r_done.d.next = true;
        }
        if self.reset.val() {
            self.state.d.next = YawState::Idle;
            self.r_pulse.d.next = bit_cast::<16, 32>(self.stable.val());
            self.r_outcome.d.next = 0.into();
            self.r_done.d.next = false;
        }
        self.pulse_us.next = self.r_pulse.q.val();
        self.outcome.next = self.r_outcome.q.val();
        self.command.next = self.filter.command.val();
        self.done.next = self.r_done.q.val();
    }
}
