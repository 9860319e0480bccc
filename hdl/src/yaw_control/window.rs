//! The low-pass filter's window (§3.5): the last W angles, the slot the
//! next angle overwrites (the oldest), and whether the first angle has
//! filled it. The model's `filter::LowPass` holds the same registers.

use super::MAX_WINDOW;
use crate::params::Params;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct FilterWindow {
    pub clock: Signal<In, Clock>,
    /// Synchronous reset: empty (not filled), the next slot 0.
    pub reset: Signal<In, Bit>,
    /// The angle `fill` or `push` writes (Q8 degrees).
    pub theta: Signal<In, Bits<16>>,
    /// Write θ into every slot and mark the window filled (the first angle).
    pub fill: Signal<In, Bit>,
    /// Write θ over the oldest slot and advance to the next (the clock after).
    pub push: Signal<In, Bit>,
    /// The slot `slot` reads: `read_index`, or the oldest with `read_oldest`.
    pub read_index: Signal<In, Bits<5>>,
    pub read_oldest: Signal<In, Bit>,
    pub slot: Signal<Out, Bits<16>>,
    pub filled: Signal<Out, Bit>,

    /// The slots (public for the simulations to compare).
    pub slots: Vec<DFF<Bits<16>>>,
    /// `push`, registered: the write lands a clock later, from a register
    /// placed beside the slots (the filter's `done`, the same function,
    /// then stays beside the yaw control's state: the placed chip's path
    /// ran from the state to the slots and back).
    push_r: DFF<Bit>,
    pub filled_r: DFF<Bit>,
    pub next_slot: DFF<Bits<5>>,
    read: Signal<Local, Bits<5>>,
    last: Constant<Bits<5>>,
}

impl FilterWindow {
    pub fn new(p: &Params) -> FilterWindow {
        FilterWindow {
            clock: Default::default(),
            reset: Default::default(),
            theta: Default::default(),
            fill: Default::default(),
            push: Default::default(),
            read_index: Default::default(),
            read_oldest: Default::default(),
            slot: Default::default(),
            filled: Default::default(),
            slots: (0..MAX_WINDOW).map(|_| Default::default()).collect(),
            push_r: Default::default(),
            filled_r: Default::default(),
            next_slot: Default::default(),
            read: Default::default(),
            last: Constant::new((p.filter.window as u64 - 1).to_bits()),
        }
    }
}

impl Logic for FilterWindow {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, push_r, filled_r, next_slot);
        self.push_r.d.next = self.push.val() & !self.reset.val();
        self.read.next = self.read_index.val();
        if self.read_oldest.val() {
            self.read.next = self.next_slot.q.val();
        }
        self.slot.next = 0.into();
        for i in 0..self.slots.len() {
            self.slots[i].clock.next = self.clock.val();
            self.slots[i].d.next = self.slots[i].q.val();
            if self.read.val().index() == i {
                self.slot.next = self.slots[i].q.val();
            }
            if self.push_r.q.val() {
                if self.next_slot.q.val().index() == i {
                    self.slots[i].d.next = self.theta.val();
                }
            }
            if self.fill.val() {
                self.slots[i].d.next = self.theta.val();
            }
        }
        if self.fill.val() {
            self.filled_r.d.next = true;
        }
        if self.push_r.q.val() {
            self.next_slot.d.next = self.next_slot.q.val() + 1;
            if self.next_slot.q.val() == self.last.val() {
                self.next_slot.d.next = 0.into();
            }
        }
        if self.reset.val() {
            self.filled_r.d.next = false;
            self.next_slot.d.next = 0.into();
            for i in 0..self.slots.len() {
                self.slots[i].d.next = 0.into();
            }
        }
        self.filled.next = self.filled_r.q.val();
    }
}
