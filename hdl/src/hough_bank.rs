//! One Hough RAM bank per pipeline slice: the inner and the outer Hough space
//! of the slice's two angles, n and K/2 + n, in one block RAM (Fig. 5 has one
//! RAM per angle; two angles share a RAMB16 here, which halves the voting
//! logic). Address = angle bit (K/2 + n = 1) | area bit (outer = 1) | ρ bin.
//!
//! The front half presents a pixel at most every other clock, so one
//! read-modify-write datapath serves both angles: the clock the unit takes a
//! pixel votes angle n (its `p`), the next clock angle K/2 + n (its `q`).
//!   stage A: cell = round(ρ / 2^(F+1)) + rho_max, computed with one adder as
//!            (ρ + 2^F + rho_max·2^(F+1)) >> (F+1) (exact: rho_max·2^(F+1) is a
//!            whole number of bins); dropped when the sum is negative or the
//!            cell is not below `bins`; the RAM read is issued.
//!   stage B: the read data arrives and is registered (the block RAM's
//!            output delay leaves no time for the arithmetic behind it).
//!   stage C: +1 unless saturated; written back.
//! Two votes of one angle are at least two clocks apart, so a vote's read may
//! be taken on the very clock the previous vote of its angle writes the same
//! cell: that vote's value is forwarded (`c_forward`) instead of the RAM's.
//!
//! Outside voting the read port and the write port serve the post-frame scan
//! (addition and suppression, the extraction's reads, clearing), driven from outside.

use crate::layout::{COUNT_BITS, FIHT2_BITS, OUTER_BASE, SLICE_ADDR_BITS, UPPER_BASE};
use crate::params::Params;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct HoughBank {
    pub clock: Signal<In, Clock>,
    /// The slice's unit took a pixel this clock; `vote_p`, `vote_q` and
    /// `vote_inner` hold it for this clock and the next.
    pub vote_valid: Signal<In, Bit>,
    pub vote_inner: Signal<In, Bit>,
    /// The FIHT2 values of angles n and K/2 + n.
    pub vote_p: Signal<In, Bits<FIHT2_BITS>>,
    pub vote_q: Signal<In, Bits<FIHT2_BITS>>,

    /// Scan mode: the read port follows `scan_addr`.
    pub scan: Signal<In, Bit>,
    pub scan_addr: Signal<In, Bits<SLICE_ADDR_BITS>>,
    /// A write from the scan (taken when no vote is being written).
    pub write_en: Signal<In, Bit>,
    pub write_addr: Signal<In, Bits<SLICE_ADDR_BITS>>,
    pub write_data: Signal<In, Bits<COUNT_BITS>>,
    /// RAM read data, registered (`READ_LATENCY` clocks after the address).
    pub read_data: Signal<Out, Bits<COUNT_BITS>>,

    ram: RAM<Bits<COUNT_BITS>, SLICE_ADDR_BITS>,
    /// The clock after a pixel: angle K/2 + n votes.
    second: DFF<Bit>,
    rho: Signal<Local, Bits<FIHT2_BITS>>,
    biased: Signal<Local, Bits<FIHT2_BITS>>,
    cell_index: Signal<Local, Bits<FIHT2_BITS>>,
    area: Signal<Local, Bits<SLICE_ADDR_BITS>>,
    angle: Signal<Local, Bits<SLICE_ADDR_BITS>>,
    bumped: Signal<Local, Bits<COUNT_BITS>>,
    a_valid: DFF<Bit>,
    a_addr: DFF<Bits<SLICE_ADDR_BITS>>,
    b_valid: DFF<Bit>,
    b_addr: DFF<Bits<SLICE_ADDR_BITS>>,
    read_reg: DFF<Bits<COUNT_BITS>>,
    c_valid: DFF<Bit>,
    c_addr: DFF<Bits<SLICE_ADDR_BITS>>,
    /// The vote in stage B (C) had its read taken on the clock the vote
    /// before it wrote the same cell: stage C uses that vote's value
    /// (`written2`, the value written two clocks before its own write).
    b_forward: DFF<Bit>,
    c_forward: DFF<Bit>,
    written: DFF<Bits<COUNT_BITS>>,
    written2: DFF<Bits<COUNT_BITS>>,
    current: Signal<Local, Bits<COUNT_BITS>>,

    bias: Constant<Bits<FIHT2_BITS>>,
    bin_shift: Constant<Bits<5>>,
    sign: Constant<Bits<FIHT2_BITS>>,
    bin_count: Constant<Bits<FIHT2_BITS>>,
    outer_base: Constant<Bits<SLICE_ADDR_BITS>>,
    upper_base: Constant<Bits<SLICE_ADDR_BITS>>,
    saturate: Constant<Bits<COUNT_BITS>>,
}

impl HoughBank {
    pub fn new(p: &Params) -> HoughBank {
        let f = p.hough.frac_bits;
        HoughBank {
            clock: Default::default(),
            vote_valid: Default::default(),
            vote_inner: Default::default(),
            vote_p: Default::default(),
            vote_q: Default::default(),
            scan: Default::default(),
            scan_addr: Default::default(),
            write_en: Default::default(),
            write_addr: Default::default(),
            write_data: Default::default(),
            read_data: Default::default(),
            ram: RAM::from((0..1u32 << SLICE_ADDR_BITS).map(|_| Bits::<COUNT_BITS>::from(0u64))),
            second: Default::default(),
            rho: Default::default(),
            biased: Default::default(),
            cell_index: Default::default(),
            area: Default::default(),
            angle: Default::default(),
            bumped: Default::default(),
            a_valid: Default::default(),
            a_addr: Default::default(),
            b_valid: Default::default(),
            b_addr: Default::default(),
            read_reg: Default::default(),
            c_valid: Default::default(),
            c_addr: Default::default(),
            b_forward: Default::default(),
            c_forward: Default::default(),
            written: Default::default(),
            written2: Default::default(),
            current: Default::default(),
            bias: Constant::new(((1u64 << f) + ((p.rho_max() as u64) << (f + 1))).to_bits()),
            bin_shift: Constant::new(((f + 1) as u64).to_bits()),
            sign: Constant::new((1u64 << (FIHT2_BITS - 1)).to_bits()),
            bin_count: Constant::new((p.rho_bins() as u64).to_bits()),
            outer_base: Constant::new(OUTER_BASE.to_bits()),
            upper_base: Constant::new(UPPER_BASE.to_bits()),
            saturate: Constant::new((p.vote_max() as u64).to_bits()),
        }
    }
}

impl Logic for HoughBank {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self, clock, second, a_valid, a_addr, b_valid, b_addr, read_reg, c_valid, c_addr,
            b_forward, c_forward, written, written2
        );
        self.ram.read_clock.next = self.clock.val();
        self.ram.write_clock.next = self.clock.val();

        // Stage A: this clock's angle, its cell (ρ bin rounded half up, offset
        // by rho_max) with one adder.
        self.second.d.next = self.vote_valid.val();
        self.rho.next = self.vote_p.val();
        self.angle.next = 0.into();
        if self.second.q.val() {
            self.rho.next = self.vote_q.val();
            self.angle.next = self.upper_base.val();
        }
        self.area.next = 0.into();
        if !self.vote_inner.val() {
            self.area.next = self.outer_base.val();
        }
        self.biased.next = self.rho.val() + self.bias.val();
        self.cell_index.next = self.biased.val() >> self.bin_shift.val();
        self.a_valid.d.next = (self.vote_valid.val() | self.second.q.val())
            & !(self.biased.val() & self.sign.val()).any()
            & (self.cell_index.val() < self.bin_count.val());
        self.a_addr.d.next = bit_cast::<SLICE_ADDR_BITS, FIHT2_BITS>(self.cell_index.val())
            | self.area.val()
            | self.angle.val();
        self.ram.read_address.next = self.a_addr.q.val();
        if self.scan.val() {
            self.ram.read_address.next = self.scan_addr.val();
        }

        // Stage B: the read data, registered; whether stage C's write was to
        // the cell whose read was taken on the same clock.
        self.b_valid.d.next = self.a_valid.q.val();
        self.b_forward.d.next = self.a_valid.q.val()
            & self.c_valid.q.val()
            & (self.a_addr.q.val() == self.c_addr.q.val());
        self.c_forward.d.next = self.b_forward.q.val();
        self.b_addr.d.next = self.a_addr.q.val();
        self.read_reg.d.next = self.ram.read_data.val();
        self.c_valid.d.next = self.b_valid.q.val();
        self.c_addr.d.next = self.b_addr.q.val();

        // Stage C: increment (saturating) and write back.
        self.current.next = self.read_reg.q.val();
        if self.c_forward.q.val() {
            self.current.next = self.written2.q.val();
        }
        self.bumped.next = self.current.val();
        if self.current.val() < self.saturate.val() {
            self.bumped.next = self.current.val() + 1;
        }
        self.written.d.next = self.bumped.val();
        self.written2.d.next = self.written.q.val();

        self.ram.write_enable.next = self.write_en.val();
        self.ram.write_address.next = self.write_addr.val();
        self.ram.write_data.next = self.write_data.val();
        if self.c_valid.q.val() {
            self.ram.write_enable.next = true;
            self.ram.write_address.next = self.c_addr.q.val();
            self.ram.write_data.next = self.bumped.val();
        }
        self.read_data.next = self.read_reg.q.val();
    }
}
