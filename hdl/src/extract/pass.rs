//! Where a pass reads, and what it sees: the virtual row v, its bank and
//! the cell issued (`PassAddress`), and the read pipeline with the line
//! buffer that shows each cell with its neighbours at angles n−1 and n+1
//! (`CellNeighbours`).

use crate::arith::sign_bit;
use crate::layout::twos;
use crate::layout::{BANK_ADDR_BITS, COUNT_BITS, OUTER_BASE, WRAP_ROWS};
use crate::params::Params;
use rust_hdl::prelude::*;

/// The passes over the virtual rows −5..=K: row v is bank v mod K, read
/// with ρ mirrored (address bins−1−b) below 0 and at K; every bin from the
/// highest down.
#[derive(LogicBlock)]
pub struct PassAddress {
    pub clock: Signal<In, Clock>,
    /// Synchronous reset: no pass issuing.
    pub reset: Signal<In, Bit>,
    /// The scan begins: the pass of v = −5.
    pub first_pass: Signal<In, Bit>,
    /// The pass after this one (none after v = K).
    pub next_pass: Signal<In, Bit>,
    // The front half's extraction port.
    pub ext_addr: Signal<Out, Bits<BANK_ADDR_BITS>>,
    pub ext_slice: Signal<Out, Bits<10>>,
    pub ext_upper: Signal<Out, Bit>,
    /// A cell is issued this clock, and which.
    pub issuing: Signal<Out, Bit>,
    pub bin: Signal<Out, Bits<BANK_ADDR_BITS>>,
    /// Row n = v − 1, the row whose runs this pass measures, from v = −3.
    pub row_n: Signal<Out, Bits<16>>,
    pub measuring: Signal<Out, Bit>,
    /// This pass is v = K, the last.
    pub last_pass: Signal<Out, Bit>,

    /// v (two's complement), its bank (slice, upper), the next cell.
    v: DFF<Bits<16>>,
    slice: DFF<Bits<10>>,
    upper: DFF<Bit>,
    bin_at: DFF<Bits<BANK_ADDR_BITS>>,
    issuing_r: DFF<Bit>,
    mirrored: Signal<Local, Bit>,

    k_angles: Constant<Bits<16>>,
    last_slice: Constant<Bits<10>>,
    first_slice: Constant<Bits<10>>,
    first_v: Constant<Bits<16>>,
    first_measured_v: Constant<Bits<16>>,
    last_cell: Constant<Bits<BANK_ADDR_BITS>>,
    outer_area: Constant<Bits<BANK_ADDR_BITS>>,
    sign16: Constant<Bits<16>>,
}

impl PassAddress {
    pub fn new(p: &Params) -> PassAddress {
        let k = p.angles() as i64;
        let half = p.half_angles() as u64;
        let first = k - WRAP_ROWS as i64 - 1; // bank of virtual row −5
        PassAddress {
            clock: Default::default(),
            reset: Default::default(),
            first_pass: Default::default(),
            next_pass: Default::default(),
            ext_addr: Default::default(),
            ext_slice: Default::default(),
            ext_upper: Default::default(),
            issuing: Default::default(),
            bin: Default::default(),
            row_n: Default::default(),
            measuring: Default::default(),
            last_pass: Default::default(),
            v: Default::default(),
            slice: Default::default(),
            upper: Default::default(),
            bin_at: Default::default(),
            issuing_r: Default::default(),
            mirrored: Default::default(),
            k_angles: Constant::new((k as u64).to_bits()),
            last_slice: Constant::new((half - 1).to_bits()),
            first_slice: Constant::new(((first as u64) % half).to_bits()),
            first_v: Constant::new(twos(-(WRAP_ROWS as i64) - 1)),
            first_measured_v: Constant::new(twos(-(WRAP_ROWS as i64) + 1)),
            last_cell: Constant::new((p.rho_bins() as u64 - 1).to_bits()),
            outer_area: Constant::new(OUTER_BASE.to_bits()),
            sign16: sign_bit(),
        }
    }
}

impl Logic for PassAddress {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, v, slice, upper, bin_at, issuing_r);
        self.mirrored.next =
            (self.v.q.val() & self.sign16.val()).any() | (self.v.q.val() == self.k_angles.val());
        self.measuring.next =
            !((self.v.q.val() - self.first_measured_v.val()) & self.sign16.val()).any();
        self.row_n.next = self.v.q.val() - 1;
        self.last_pass.next = self.v.q.val() == self.k_angles.val();
        // The combined space is the outer area's cells.
        self.ext_slice.next = self.slice.q.val();
        self.ext_upper.next = self.upper.q.val();
        self.ext_addr.next = self.bin_at.q.val() | self.outer_area.val();
        if self.mirrored.val() {
            self.ext_addr.next =
                (self.last_cell.val() - self.bin_at.q.val()) | self.outer_area.val();
        }
        if self.issuing_r.q.val() {
            self.bin_at.d.next = self.bin_at.q.val() - 1;
            if self.bin_at.q.val() == 0 {
                self.issuing_r.d.next = false;
            }
        }
        if self.first_pass.val() {
            self.v.d.next = self.first_v.val();
            self.slice.d.next = self.first_slice.val();
            self.upper.d.next = true;
            self.bin_at.d.next = self.last_cell.val();
            self.issuing_r.d.next = true;
        }
        if self.next_pass.val() {
            self.v.d.next = self.v.q.val() + 1;
            self.slice.d.next = self.slice.q.val() + 1;
            if self.slice.q.val() == self.last_slice.val() {
                self.slice.d.next = 0.into();
                self.upper.d.next = !self.upper.q.val();
            }
            self.bin_at.d.next = self.last_cell.val();
            self.issuing_r.d.next = !self.last_pass.val();
        }
        if self.reset.val() {
            self.issuing_r.d.next = false;
        }
        self.issuing.next = self.issuing_r.q.val();
        self.bin.next = self.bin_at.q.val();
    }
}

/// The read pipeline: the cell issued one to four clocks ago (the
/// port's read takes `EXT_LATENCY` = 5; the line buffer, a 256x2 RAM, is
/// read a clock before the data). At the data stage row n+1's cell is the
/// port's count against the threshold, rows n and n−1's come from the line
/// buffer (bit 0 the previous row, bit 1 the one before), and rows n+1 and
/// n go back into it for the next two passes.
#[derive(LogicBlock)]
pub struct CellNeighbours {
    pub clock: Signal<In, Clock>,
    /// The cell issued this clock (`PassAddress`).
    pub issuing: Signal<In, Bit>,
    pub bin: Signal<In, Bits<BANK_ADDR_BITS>>,
    /// The port's count for the cell issued `EXT_LATENCY` clocks ago.
    pub ext_data: Signal<In, Bits<COUNT_BITS>>,
    pub threshold: Signal<In, Bits<COUNT_BITS>>,
    /// The data stage: its bin, and that cell in rows n−1, n and n+1.
    pub valid: Signal<Out, Bit>,
    pub at_bin: Signal<Out, Bits<BANK_ADDR_BITS>>,
    pub above: Signal<Out, Bit>,
    pub here: Signal<Out, Bit>,
    pub below: Signal<Out, Bit>,

    line_buffer: RAM<Bits<2>, 8>,
    i_valid: DFF<Bit>,
    i_cell: DFF<Bits<BANK_ADDR_BITS>>,
    i2_valid: DFF<Bit>,
    i2_cell: DFF<Bits<BANK_ADDR_BITS>>,
    i3_valid: DFF<Bit>,
    i3_cell: DFF<Bits<BANK_ADDR_BITS>>,
    i4_valid: DFF<Bit>,
    i4_cell: DFF<Bits<BANK_ADDR_BITS>>,
    d_valid: DFF<Bit>,
    d_cell: DFF<Bits<BANK_ADDR_BITS>>,
    set_below: Signal<Local, Bit>,
    set_here: Signal<Local, Bit>,
}

impl Default for CellNeighbours {
    fn default() -> CellNeighbours {
        CellNeighbours {
            clock: Default::default(),
            issuing: Default::default(),
            bin: Default::default(),
            ext_data: Default::default(),
            threshold: Default::default(),
            valid: Default::default(),
            at_bin: Default::default(),
            above: Default::default(),
            here: Default::default(),
            below: Default::default(),
            line_buffer: RAM::from((0..256).map(|_| Bits::<2>::from(0u64))),
            i_valid: Default::default(),
            i_cell: Default::default(),
            i2_valid: Default::default(),
            i2_cell: Default::default(),
            i3_valid: Default::default(),
            i3_cell: Default::default(),
            i4_valid: Default::default(),
            i4_cell: Default::default(),
            d_valid: Default::default(),
            d_cell: Default::default(),
            set_below: Default::default(),
            set_here: Default::default(),
        }
    }
}

impl Logic for CellNeighbours {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self, clock, i_valid, i_cell, i2_valid, i2_cell, i3_valid, i3_cell, i4_valid, i4_cell,
            d_valid, d_cell
        );
        self.line_buffer.read_clock.next = self.clock.val();
        self.line_buffer.write_clock.next = self.clock.val();
        self.i_valid.d.next = self.issuing.val();
        self.i_cell.d.next = self.bin.val();
        self.i2_valid.d.next = self.i_valid.q.val();
        self.i2_cell.d.next = self.i_cell.q.val();
        self.i3_valid.d.next = self.i2_valid.q.val();
        self.i3_cell.d.next = self.i2_cell.q.val();
        self.i4_valid.d.next = self.i3_valid.q.val();
        self.i4_cell.d.next = self.i3_cell.q.val();
        self.line_buffer.read_address.next = bit_cast::<8, BANK_ADDR_BITS>(self.i4_cell.q.val());
        self.d_valid.d.next = self.i4_valid.q.val();
        self.d_cell.d.next = self.i4_cell.q.val();

        self.set_below.next = self.ext_data.val() >= self.threshold.val();
        self.set_here.next = self.line_buffer.read_data.val().get_bit(0);
        self.line_buffer.write_enable.next = self.d_valid.q.val();
        self.line_buffer.write_address.next = bit_cast::<8, BANK_ADDR_BITS>(self.d_cell.q.val());
        self.line_buffer.write_data.next = 0.into();
        if self.set_below.val() & self.set_here.val() {
            self.line_buffer.write_data.next = 3.into();
        } else if self.set_here.val() {
            self.line_buffer.write_data.next = 2.into();
        } else if self.set_below.val() {
            self.line_buffer.write_data.next = 1.into();
        }
        self.valid.next = self.d_valid.q.val();
        self.at_bin.next = self.d_cell.q.val();
        self.above.next = self.line_buffer.read_data.val().get_bit(1);
        self.here.next = self.set_here.val();
        self.below.next = self.set_below.val();
    }
}
