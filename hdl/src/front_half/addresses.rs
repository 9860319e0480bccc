//! The banks' addresses: the scan's (counter 2b + a reads area a's cell of
//! bin b, at the sequencer's angle half), the extraction port's
//! (registered: it fans out to every bank) and the clear pass's (counter
//! 4b + 2a + u zeroes area a's cell of bin b, angle u).

use crate::layout::{BANK_ADDR_BITS, OUTER_BASE, SLICE_ADDR_BITS, UPPER_BASE};
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct BankAddresses {
    pub clock: Signal<In, Clock>,
    /// The sequencer's counter (the clear pass's address).
    pub counter: Signal<In, Bits<16>>,
    /// The same on the next clock, and whether it is the Hold phase (the
    /// banks then read the extraction port's address).
    pub counter_next: Signal<In, Bits<16>>,
    pub upper_next: Signal<In, Bit>,
    pub hold_next: Signal<In, Bit>,
    pub ext_addr: Signal<In, Bits<BANK_ADDR_BITS>>,
    pub ext_upper: Signal<In, Bit>,
    /// Where the banks read (Scan, Hold) and where the clear pass writes.
    pub read_address: Signal<Out, Bits<SLICE_ADDR_BITS>>,
    pub clear_address: Signal<Out, Bits<SLICE_ADDR_BITS>>,

    ext_address: DFF<Bits<SLICE_ADDR_BITS>>,
    /// Where the banks read, registered from the next clock's counter,
    /// half and phase: the same address on every clock, from a register
    /// into the broadcast to every bank on the die.
    read_address_r: DFF<Bits<SLICE_ADDR_BITS>>,
    ext_next: Signal<Local, Bits<SLICE_ADDR_BITS>>,
    scan_area: Signal<Local, Bits<SLICE_ADDR_BITS>>,
    scan_angle: Signal<Local, Bits<SLICE_ADDR_BITS>>,
    clear_angle: Signal<Local, Bits<SLICE_ADDR_BITS>>,
    clear_area: Signal<Local, Bits<SLICE_ADDR_BITS>>,
    outer_base: Constant<Bits<SLICE_ADDR_BITS>>,
    upper_base: Constant<Bits<SLICE_ADDR_BITS>>,
}

impl Default for BankAddresses {
    fn default() -> BankAddresses {
        BankAddresses {
            clock: Default::default(),
            counter: Default::default(),
            counter_next: Default::default(),
            upper_next: Default::default(),
            hold_next: Default::default(),
            ext_addr: Default::default(),
            ext_upper: Default::default(),
            read_address: Default::default(),
            clear_address: Default::default(),
            ext_address: Default::default(),
            read_address_r: Default::default(),
            ext_next: Default::default(),
            scan_area: Default::default(),
            scan_angle: Default::default(),
            clear_angle: Default::default(),
            clear_area: Default::default(),
            outer_base: Constant::new(OUTER_BASE.to_bits()),
            upper_base: Constant::new(UPPER_BASE.to_bits()),
        }
    }
}

impl Logic for BankAddresses {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, ext_address, read_address_r);
        self.scan_area.next = 0.into();
        if self.counter_next.val().get_bit(0) {
            self.scan_area.next = self.outer_base.val();
        }
        self.scan_angle.next = 0.into();
        if self.upper_next.val() {
            self.scan_angle.next = self.upper_base.val();
        }
        self.ext_next.next = bit_cast::<SLICE_ADDR_BITS, BANK_ADDR_BITS>(self.ext_addr.val());
        if self.ext_upper.val() {
            self.ext_next.next = bit_cast::<SLICE_ADDR_BITS, BANK_ADDR_BITS>(self.ext_addr.val())
                | self.upper_base.val();
        }
        self.ext_address.d.next = self.ext_next.val();
        self.read_address_r.d.next = bit_cast::<SLICE_ADDR_BITS, 16>(self.counter_next.val() >> 1)
            | self.scan_area.val()
            | self.scan_angle.val();
        if self.hold_next.val() {
            self.read_address_r.d.next = self.ext_next.val();
        }
        self.read_address.next = self.read_address_r.q.val();
        self.clear_angle.next = 0.into();
        if self.counter.val().get_bit(0) {
            self.clear_angle.next = self.upper_base.val();
        }
        self.clear_area.next = 0.into();
        if self.counter.val().get_bit(1) {
            self.clear_area.next = self.outer_base.val();
        }
        self.clear_address.next = bit_cast::<SLICE_ADDR_BITS, 16>(self.counter.val() >> 2)
            | self.clear_angle.val()
            | self.clear_area.val();
    }
}
