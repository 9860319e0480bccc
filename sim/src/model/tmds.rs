//! TMDS, DVI 1.0's encoding of one colour channel (§3.2.2): each 8-bit
//! pixel value becomes a 10-bit symbol with few transitions (XOR or XNOR
//! chaining, bit 8 saying which) and the running disparity held near zero
//! (bit 9 inverts the low eight when the line has had too many ones or
//! zeros); in the blanking, one of four control symbols carries HSYNC and
//! VSYNC (on blue) and resets the disparity. Symbols go out least
//! significant bit first. The encoder is the model of the chip's (issue
//! 38); the decoder is the receiver's side, the judge of a link.

/// The control symbols for (C1, C0) = 00, 01, 10, 11 (DVI 1.0 §3.2.2).
pub const CONTROL: [u16; 4] = [
    0b11_0101_0100,
    0b00_1010_1011,
    0b01_0101_0100,
    0b10_1010_1011,
];

/// One channel's encoder: the running disparity it carries from symbol to
/// symbol (ones sent minus zeros sent, in the data period).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TmdsEncoder {
    pub disparity: i32,
}

fn ones(v: u16, bits: u32) -> i32 {
    (v & ((1 << bits) - 1)).count_ones() as i32
}

/// The transition-minimised 9 bits: XOR chaining (bit 8 set) or XNOR
/// chaining (bit 8 clear), whichever the value's ones call for.
pub fn minimised(d: u8) -> u16 {
    let n1 = d.count_ones();
    let xnor = n1 > 4 || (n1 == 4 && d & 1 == 0);
    let mut q = (d & 1) as u16;
    for i in 1..8 {
        let prev = (q >> (i - 1)) & 1;
        let bit = ((d >> i) & 1) as u16;
        let next = if xnor { !(prev ^ bit) & 1 } else { prev ^ bit };
        q |= next << i;
    }
    if !xnor {
        q |= 1 << 8;
    }
    q
}

impl TmdsEncoder {
    /// The symbol for `data` in the data period (`de`), or for the control
    /// bits `(c1, c0)` in the blanking (which resets the disparity).
    pub fn encode(&mut self, de: bool, control: (bool, bool), data: u8) -> u16 {
        if !de {
            self.disparity = 0;
            return CONTROL[(control.0 as usize) << 1 | control.1 as usize];
        }
        let qm = minimised(data);
        let n1 = ones(qm, 8);
        let n0 = 8 - n1;
        let xor = qm >> 8 & 1 == 1;
        let low = qm & 0xff;
        let cnt = self.disparity;
        if cnt == 0 || n1 == n0 {
            // Bit 9 is bit 8's complement: the low eight sent as they are
            // with XOR chaining, inverted with XNOR.
            let sym = if xor {
                1 << 8 | low
            } else {
                1 << 9 | (!low & 0xff)
            };
            self.disparity += if xor { n1 - n0 } else { n0 - n1 };
            sym
        } else if (cnt > 0 && n1 > n0) || (cnt < 0 && n0 > n1) {
            // Inverted, towards zero.
            self.disparity += 2 * xor as i32 + n0 - n1;
            1 << 9 | (xor as u16) << 8 | (!low & 0xff)
        } else {
            self.disparity += -2 * (!xor) as i32 + n1 - n0;
            (xor as u16) << 8 | low
        }
    }
}

/// What a receiver reads from a symbol.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Decoded {
    Data(u8),
    /// The control bits (C1, C0).
    Control(bool, bool),
}

/// A symbol decoded as a DVI receiver does in the data period (`de`: the
/// receiver has seen the blanking end), or as a control symbol; `None` for
/// a symbol no encoder sends there.
pub fn decode(symbol: u16, de: bool) -> Option<Decoded> {
    if !de {
        return CONTROL
            .iter()
            .position(|&c| c == symbol)
            .map(|i| Decoded::Control(i & 2 != 0, i & 1 != 0));
    }
    if CONTROL.contains(&symbol) {
        return None;
    }
    let low = if symbol >> 9 & 1 == 1 {
        !symbol & 0xff
    } else {
        symbol & 0xff
    };
    let xor = symbol >> 8 & 1 == 1;
    let mut d = (low & 1) as u8;
    for i in 1..8 {
        let a = (low >> i) & 1;
        let b = (low >> (i - 1)) & 1;
        let bit = if xor { a ^ b } else { !(a ^ b) & 1 };
        d |= (bit as u8) << i;
    }
    Some(Decoded::Data(d))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every value, from every disparity the encoder can be at, decodes to
    /// itself; the disparity stays within the bound the standard keeps it
    /// to, and moves by the symbol's own ones minus zeros.
    #[test]
    fn every_value_round_trips_at_every_disparity() {
        for start in (-8..=8).step_by(2) {
            for v in 0..=255u8 {
                let mut e = TmdsEncoder { disparity: start };
                let sym = e.encode(true, (false, false), v);
                assert!(sym < 1 << 10);
                assert_eq!(
                    decode(sym, true),
                    Some(Decoded::Data(v)),
                    "{v} from {start}"
                );
                let moved = e.disparity - start;
                assert_eq!(
                    moved,
                    ones(sym, 10) * 2 - 10,
                    "{v} from {start}: {sym:010b}"
                );
            }
        }
    }

    #[test]
    fn a_long_run_stays_dc_balanced() {
        let mut e = TmdsEncoder::default();
        let mut worst = 0;
        for k in 0..100_000u32 {
            let v = (k.wrapping_mul(2_654_435_761) >> 24) as u8;
            e.encode(true, (false, false), v);
            worst = worst.max(e.disparity.abs());
        }
        assert!(worst <= 10, "disparity reached {worst}");
        // A constant value alternates plain and inverted: no drift.
        let mut e = TmdsEncoder::default();
        for _ in 0..1000 {
            e.encode(true, (false, false), 0x00);
        }
        assert!(e.disparity.abs() <= 10, "{}", e.disparity);
        // The twin: an encoder that forgets its disparity every symbol
        // (never chooses the inverted form by the line's history) drifts.
        let mut line = 0;
        for _ in 0..1000 {
            let mut forgetful = TmdsEncoder::default();
            let sym = forgetful.encode(true, (false, false), 0x00);
            line += ones(sym, 10) * 2 - 10;
        }
        assert!(line.abs() > 1000, "{line}");
    }

    /// The transition-minimised word has at most 3 transitions among its
    /// low eight bits for every value, where the raw values reach 7 (the
    /// point of the encoding).
    #[test]
    fn minimised_words_have_few_transitions() {
        let transitions = |q: u16| {
            (0..7)
                .filter(|i| (q >> i & 1) != (q >> (i + 1) & 1))
                .count()
        };
        let most = (0..=255u8).map(|v| transitions(minimised(v) & 0xff)).max();
        assert_eq!(most, Some(3));
        assert_eq!((0..=255u16).map(transitions).max(), Some(7));
    }

    #[test]
    fn blanking_sends_the_four_control_symbols_and_resets_the_disparity() {
        let mut e = TmdsEncoder { disparity: 6 };
        let symbols: Vec<u16> = [(false, false), (false, true), (true, false), (true, true)]
            .into_iter()
            .map(|c| e.encode(false, c, 0))
            .collect();
        assert_eq!(symbols, [0x354, 0x0ab, 0x154, 0x2ab]);
        assert_eq!(e.disparity, 0);
        for (i, &s) in symbols.iter().enumerate() {
            assert_eq!(
                decode(s, false),
                Some(Decoded::Control(i & 2 != 0, i & 1 != 0))
            );
            assert_eq!(decode(s, true), None, "a control symbol in the data period");
        }
        // A data symbol in the blanking is nothing a receiver expects.
        let data = TmdsEncoder::default().encode(true, (false, false), 0x5a);
        assert_eq!(decode(data, false), None);
    }

    /// Known symbols: 0x00 (XOR chaining) and 0xFF (XNOR chaining) from
    /// zero disparity, bit 9 the complement of bit 8.
    #[test]
    fn known_symbols() {
        assert_eq!(minimised(0x00), 0b1_0000_0000);
        assert_eq!(minimised(0xff), 0b0_1111_1111);
        let mut e = TmdsEncoder::default();
        assert_eq!(e.encode(true, (false, false), 0x00), 0b01_0000_0000);
        assert_eq!(e.disparity, -8);
        let mut e = TmdsEncoder::default();
        assert_eq!(e.encode(true, (false, false), 0xff), 0b10_0000_0000);
        assert_eq!(e.disparity, -8);
    }
}
