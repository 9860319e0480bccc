//! One TMDS channel's encoder (DVI 1.0 §3.2.2), for the overlay's DVI
//! output (issue 38): a pixel clock in, a 10-bit symbol out one clock later.
//! The transition-minimised word is the value's prefix XOR (XOR chaining),
//! or that with its odd bits inverted (XNOR chaining); the running
//! disparity, ones sent minus zeros sent, is an 8-bit two's-complement
//! register (DVI keeps it within ±10) that chooses whether the low eight go
//! out inverted. In the blanking the control symbol of (C1, C0) goes out and
//! the disparity returns to 0. The model is `perch_sim::model::tmds`.

use rust_hdl::prelude::*;

/// The disparity's width: its range ±10 with room, in two's complement, as
/// wide as the data so that no operation narrows.
pub const DISPARITY_BITS: usize = 8;

#[derive(LogicBlock)]
pub struct TmdsEncoder {
    pub clock: Signal<In, Clock>,
    /// Data enable: the active picture (else the blanking).
    pub de: Signal<In, Bit>,
    pub c0: Signal<In, Bit>,
    pub c1: Signal<In, Bit>,
    pub data: Signal<In, Bits<8>>,
    /// The symbol of the inputs one clock ago, least significant bit first on the wire.
    pub symbol: Signal<Out, Bits<10>>,
    symbol_r: DFF<Bits<10>>,
    disparity: DFF<Bits<DISPARITY_BITS>>,
    /// XNOR chaining (else XOR), the value's prefix XOR, the minimised
    /// low eight, and those plain and inverted as the symbol's low bits.
    xnor_chained: Signal<Local, Bit>,
    prefix: Signal<Local, Bits<8>>,
    qm: Signal<Local, Bits<8>>,
    plain: Signal<Local, Bits<10>>,
    inverted: Signal<Local, Bits<10>>,
    /// Ones in the data, ones in the minimised word (0..=8).
    n1_data: Signal<Local, Bits<8>>,
    n1_qm: Signal<Local, Bits<DISPARITY_BITS>>,
    /// Ones minus zeros of the minimised word: 2·n1 − 8, modulo 2^8.
    balance: Signal<Local, Bits<DISPARITY_BITS>>,
    control: [Constant<Bits<10>>; 4],
    odd_bits: Constant<Bits<8>>,
    eight: Constant<Bits<DISPARITY_BITS>>,
    two: Constant<Bits<DISPARITY_BITS>>,
    bit8: Constant<Bits<10>>,
    bit9: Constant<Bits<10>>,
}

impl Default for TmdsEncoder {
    fn default() -> Self {
        let c = |v: u64| Constant::new(v.to_bits::<10>());
        TmdsEncoder {
            clock: Default::default(),
            de: Default::default(),
            c0: Default::default(),
            c1: Default::default(),
            data: Default::default(),
            symbol: Default::default(),
            symbol_r: Default::default(),
            disparity: Default::default(),
            xnor_chained: Default::default(),
            prefix: Default::default(),
            qm: Default::default(),
            plain: Default::default(),
            inverted: Default::default(),
            n1_data: Default::default(),
            n1_qm: Default::default(),
            balance: Default::default(),
            // (C1, C0) = 00, 01, 10, 11.
            control: [
                c(0b11_0101_0100),
                c(0b00_1010_1011),
                c(0b01_0101_0100),
                c(0b10_1010_1011),
            ],
            odd_bits: Constant::new(0xaa_u64.to_bits()),
            eight: Constant::new(8_u64.to_bits()),
            two: Constant::new(2_u64.to_bits()),
            bit8: c(0x100),
            bit9: c(0x200),
        }
    }
}

impl Logic for TmdsEncoder {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, symbol_r, disparity);
        self.n1_data.next = ((self.data.val() >> 0) & 1)
            + ((self.data.val() >> 1) & 1)
            + ((self.data.val() >> 2) & 1)
            + ((self.data.val() >> 3) & 1)
            + ((self.data.val() >> 4) & 1)
            + ((self.data.val() >> 5) & 1)
            + ((self.data.val() >> 6) & 1)
            + ((self.data.val() >> 7) & 1);
        self.xnor_chained.next =
            (self.n1_data.val() > 4) | ((self.n1_data.val() == 4) & !self.data.val().get_bit(0));
        // The prefix XOR of the value: bit i is d[0] ^ ... ^ d[i].
        self.prefix.next = self.data.val()
            ^ (self.data.val() << 1)
            ^ (self.data.val() << 2)
            ^ (self.data.val() << 3)
            ^ (self.data.val() << 4)
            ^ (self.data.val() << 5)
            ^ (self.data.val() << 6)
            ^ (self.data.val() << 7);
        self.qm.next = self.prefix.val();
        if self.xnor_chained.val() {
            self.qm.next = self.prefix.val() ^ self.odd_bits.val();
        }
        self.n1_qm.next = ((self.qm.val() >> 0) & 1)
            + ((self.qm.val() >> 1) & 1)
            + ((self.qm.val() >> 2) & 1)
            + ((self.qm.val() >> 3) & 1)
            + ((self.qm.val() >> 4) & 1)
            + ((self.qm.val() >> 5) & 1)
            + ((self.qm.val() >> 6) & 1)
            + ((self.qm.val() >> 7) & 1);
        self.balance.next = (self.n1_qm.val() << 1) - self.eight.val();
        self.inverted.next = bit_cast::<10, 8>(!self.qm.val());
        self.plain.next = bit_cast::<10, 8>(self.qm.val());
        if !self.de.val() {
            self.disparity.d.next = 0.into();
            self.symbol_r.d.next = self.control[0].val();
            if self.c0.val() & !self.c1.val() {
                self.symbol_r.d.next = self.control[1].val();
            }
            if !self.c0.val() & self.c1.val() {
                self.symbol_r.d.next = self.control[2].val();
            }
            if self.c0.val() & self.c1.val() {
                self.symbol_r.d.next = self.control[3].val();
            }
        } else if (self.disparity.q.val() == 0) | (self.n1_qm.val() == 4) {
            // Bit 9 is bit 8's complement: the low eight as they are with
            // XOR chaining, inverted with XNOR.
            if !self.xnor_chained.val() {
                self.symbol_r.d.next = self.plain.val() | self.bit8.val();
                self.disparity.d.next = self.disparity.q.val() + self.balance.val();
            } else {
                self.symbol_r.d.next = self.inverted.val() | self.bit9.val();
                self.disparity.d.next = self.disparity.q.val() - self.balance.val();
            }
        } else if (!self.disparity.q.val().get_bit(7) & (self.n1_qm.val() > 4))
            | (self.disparity.q.val().get_bit(7) & (self.n1_qm.val() < 4))
        {
            // Inverted, towards zero.
            if !self.xnor_chained.val() {
                self.symbol_r.d.next = self.inverted.val() | self.bit8.val() | self.bit9.val();
                self.disparity.d.next =
                    self.disparity.q.val() + self.two.val() - self.balance.val();
            } else {
                self.symbol_r.d.next = self.inverted.val() | self.bit9.val();
                self.disparity.d.next = self.disparity.q.val() - self.balance.val();
            }
        } else if !self.xnor_chained.val() {
            self.symbol_r.d.next = self.plain.val() | self.bit8.val();
            self.disparity.d.next = self.disparity.q.val() + self.balance.val();
        } else {
            self.symbol_r.d.next = self.plain.val();
            self.disparity.d.next = self.disparity.q.val() - self.two.val() + self.balance.val();
        }
        self.symbol.next = self.symbol_r.q.val();
    }
}
