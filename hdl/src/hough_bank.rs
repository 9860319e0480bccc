//! One Hough RAM bank: the inner and the outer Hough space of one angle in one
//! block RAM (address = area bit, outer = 1, above the ρ bin), as in Fig. 5.
//!
//! Voting is a read-modify-write pipeline, one vote per clock:
//!   stage A: cell = round(p / 2^(F+1)) + rho_max, computed with one adder as
//!            (p + 2^F + rho_max·2^(F+1)) >> (F+1) (exact: rho_max·2^(F+1) is a
//!            whole number of bins); dropped when the sum is negative or the
//!            cell is not below `bins`; the RAM read is issued.
//!   stage B: the read data arrives; +1 unless saturated; written back.
//! A vote in stage B reads the RAM at the same clock edge that writes the
//! previous vote, so it would see the old value when both hit one cell: the
//! last write is forwarded instead. Back-to-back votes on one cell are never lost.
//!
//! Outside voting the bank's read port and write port serve the post-frame
//! scan (addition and suppression, clearing), driven from outside.

use crate::params::{Params, BANK_ADDR_BITS, COUNT_BITS, FIHT2_BITS};
use rust_hdl::prelude::*;

/// Address of the outer area's cell 0.
pub const OUTER_BASE: u64 = 1 << (BANK_ADDR_BITS - 1);

#[derive(LogicBlock)]
pub struct HoughBank {
    pub clock: Signal<In, Clock>,
    pub vote_valid: Signal<In, Bit>,
    pub vote_inner: Signal<In, Bit>,
    /// The FIHT2 value of this bank's angle.
    pub vote_rho: Signal<In, Bits<FIHT2_BITS>>,

    /// Scan mode: the read port follows `scan_addr`.
    pub scan: Signal<In, Bit>,
    pub scan_addr: Signal<In, Bits<BANK_ADDR_BITS>>,
    /// A write from the scan (taken when no vote is being written).
    pub write_en: Signal<In, Bit>,
    pub write_addr: Signal<In, Bits<BANK_ADDR_BITS>>,
    pub write_data: Signal<In, Bits<COUNT_BITS>>,
    /// RAM read data (one clock after the address).
    pub read_data: Signal<Out, Bits<COUNT_BITS>>,

    ram: RAM<Bits<COUNT_BITS>, BANK_ADDR_BITS>,
    biased: Signal<Local, Bits<FIHT2_BITS>>,
    cell_index: Signal<Local, Bits<FIHT2_BITS>>,
    base: Signal<Local, Bits<COUNT_BITS>>,
    bumped: Signal<Local, Bits<COUNT_BITS>>,
    a_valid: DFF<Bit>,
    a_addr: DFF<Bits<BANK_ADDR_BITS>>,
    b_valid: DFF<Bit>,
    b_addr: DFF<Bits<BANK_ADDR_BITS>>,
    fwd_valid: DFF<Bit>,
    fwd_addr: DFF<Bits<BANK_ADDR_BITS>>,
    fwd_data: DFF<Bits<COUNT_BITS>>,

    bias: Constant<Bits<FIHT2_BITS>>,
    bin_shift: Constant<Bits<5>>,
    sign: Constant<Bits<FIHT2_BITS>>,
    bin_count: Constant<Bits<FIHT2_BITS>>,
    outer_base: Constant<Bits<BANK_ADDR_BITS>>,
    saturate: Constant<Bits<COUNT_BITS>>,
}

impl HoughBank {
    pub fn new(p: &Params) -> HoughBank {
        let f = p.hough.frac_bits;
        HoughBank {
            clock: Default::default(),
            vote_valid: Default::default(),
            vote_inner: Default::default(),
            vote_rho: Default::default(),
            scan: Default::default(),
            scan_addr: Default::default(),
            write_en: Default::default(),
            write_addr: Default::default(),
            write_data: Default::default(),
            read_data: Default::default(),
            ram: RAM::from((0..1u32 << BANK_ADDR_BITS).map(|_| Bits::<COUNT_BITS>::from(0u64))),
            biased: Default::default(),
            cell_index: Default::default(),
            base: Default::default(),
            bumped: Default::default(),
            a_valid: Default::default(),
            a_addr: Default::default(),
            b_valid: Default::default(),
            b_addr: Default::default(),
            fwd_valid: Default::default(),
            fwd_addr: Default::default(),
            fwd_data: Default::default(),
            bias: Constant::new(((1u64 << f) + ((p.rho_max() as u64) << (f + 1))).to_bits()),
            bin_shift: Constant::new(((f + 1) as u64).to_bits()),
            sign: Constant::new((1u64 << (FIHT2_BITS - 1)).to_bits()),
            bin_count: Constant::new((p.rho_bins() as u64).to_bits()),
            outer_base: Constant::new(OUTER_BASE.to_bits()),
            saturate: Constant::new((p.vote_max() as u64).to_bits()),
        }
    }
}

impl Logic for HoughBank {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, a_valid, a_addr, b_valid, b_addr, fwd_valid, fwd_addr, fwd_data);
        self.ram.read_clock.next = self.clock.val();
        self.ram.write_clock.next = self.clock.val();

        // Stage A: the cell (ρ bin rounded half up, offset by rho_max), one adder.
        self.biased.next = self.vote_rho.val() + self.bias.val();
        self.cell_index.next = self.biased.val() >> self.bin_shift.val();
        self.a_valid.d.next = self.vote_valid.val()
            & !(self.biased.val() & self.sign.val()).any()
            & (self.cell_index.val() < self.bin_count.val());
        self.a_addr.d.next = bit_cast::<BANK_ADDR_BITS, FIHT2_BITS>(self.cell_index.val());
        if !self.vote_inner.val() {
            self.a_addr.d.next = bit_cast::<BANK_ADDR_BITS, FIHT2_BITS>(self.cell_index.val())
                | self.outer_base.val();
        }
        self.ram.read_address.next = self.a_addr.q.val();
        if self.scan.val() {
            self.ram.read_address.next = self.scan_addr.val();
        }

        // Stage B: increment (saturating), with the last write forwarded.
        self.b_valid.d.next = self.a_valid.q.val();
        self.b_addr.d.next = self.a_addr.q.val();
        self.base.next = self.ram.read_data.val();
        if self.fwd_valid.q.val() & (self.fwd_addr.q.val() == self.b_addr.q.val()) {
            self.base.next = self.fwd_data.q.val();
        }
        self.bumped.next = self.base.val();
        if self.base.val() < self.saturate.val() {
            self.bumped.next = self.base.val() + 1;
        }
        self.fwd_valid.d.next = self.b_valid.q.val();
        self.fwd_addr.d.next = self.b_addr.q.val();
        self.fwd_data.d.next = self.bumped.val();

        self.ram.write_enable.next = self.write_en.val();
        self.ram.write_address.next = self.write_addr.val();
        self.ram.write_data.next = self.write_data.val();
        if self.b_valid.q.val() {
            self.ram.write_enable.next = true;
            self.ram.write_address.next = self.b_addr.q.val();
            self.ram.write_data.next = self.bumped.val();
        }
        self.read_data.next = self.ram.read_data.val();
    }
}
