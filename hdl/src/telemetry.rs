//! Telemetry: one ASCII line per frame result on `uart_tx` (8N1 at
//! `telemetry.baud`), so a flight can be logged and compared with the model:
//!
//! `$FFFF,D,IIII,RRRR,LLL,O,PPPP,M,E*CC\r\n`
//!
//! fixed-width upper-case hex fields (`FIELDS`), `CC` the XOR of every
//! character between `$` and `*` (as NMEA does): a reader resynchronises at
//! the next `$` and skips a line whose checksum fails. The record is latched
//! when the yaw control answers a frame; a result that comes while a line is
//! still going out is dropped and the next line's flags say so. Without a
//! bar, the extraction's fields (angle, distance, length) are zeros.

use crate::params::Params;
use rust_hdl::prelude::*;

/// The record's fields in line order: name, hex digits.
pub const FIELDS: [(&str, usize); 9] = [
    // Results since power-up or reset (the first is 0), modulo 2^16.
    ("frame", 4),
    // 1 when a bar was found.
    ("found", 1),
    // The averaged angle index, IDX_FRAC fraction bits.
    ("index_q", 4),
    // The averaged centre distance in ρ bins, IDX_FRAC fraction bits, two's complement.
    ("rho_q", 4),
    // The global length (apparent diameter) in ρ bins.
    ("length", 3),
    // The low-pass filter's outcome: 0 no bar, 1 jump, 2 command.
    ("filter", 1),
    // The yaw command's pulse width in µs (what automatic mode sends).
    ("pulse_us", 4),
    // 1 in automatic yaw (the trigger on), 0 in manual.
    ("mode", 1),
    // Bit 0: a camera fault since the last good frame (the error LED);
    // bit 1: a record was dropped before this one (the line was busy);
    // bits 2 and 3: the frame was refused (no bar whatever was extracted):
    // its threshold untrusted, its inner circle crowded with object pixels.
    ("flags", 1),
];

/// Flag bits of the `flags` field.
pub const FLAG_CAMERA_ERROR: u64 = 1;
pub const FLAG_DROPPED: u64 = 2;
/// The first of the refusal's bits (`FrontHalf::refusal` shifted here).
pub const FLAG_REFUSAL_SHIFT: u32 = 2;
pub const FLAG_UNTRUSTED: u64 = 1 << FLAG_REFUSAL_SHIFT;
pub const FLAG_CROWDED: u64 = 2 << FLAG_REFUSAL_SHIFT;

/// Hex digits of a record.
pub const RECORD_DIGITS: usize = {
    let mut n = 0;
    let mut i = 0;
    while i < FIELDS.len() {
        n += FIELDS[i].1;
        i += 1;
    }
    n
};
/// The record register: the digits, the first at the top.
const RECORD_BITS: usize = 96;
const _: () = assert!(4 * RECORD_DIGITS <= RECORD_BITS);

/// Characters of one line.
pub const LINE_CHARS: usize = 1 + RECORD_DIGITS + (FIELDS.len() - 1) + 1 + 2 + 2;

/// A template position: a literal (in the checksum or not), the next record
/// digit, or a checksum digit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    Literal(u8),
    Checked(u8),
    Digit,
    ChecksumHigh,
    ChecksumLow,
}

/// The line's template, position by position.
pub fn template() -> Vec<Slot> {
    let mut t = vec![Slot::Literal(b'$')];
    for (i, &(_, digits)) in FIELDS.iter().enumerate() {
        if i > 0 {
            t.push(Slot::Checked(b','));
        }
        t.extend(std::iter::repeat_n(Slot::Digit, digits));
    }
    t.extend([
        Slot::Literal(b'*'),
        Slot::ChecksumHigh,
        Slot::ChecksumLow,
        Slot::Literal(b'\r'),
        Slot::Literal(b'\n'),
    ]);
    t
}

/// Template ROM word: code[9:8] (0 literal, 1 literal in the checksum,
/// 2 record digit, 3 checksum digit with bit 0 = high) and the literal.
fn slot_word(s: Slot) -> u64 {
    match s {
        Slot::Literal(c) => c as u64,
        Slot::Checked(c) => 0x100 | c as u64,
        Slot::Digit => 0x200,
        Slot::ChecksumHigh => 0x301,
        Slot::ChecksumLow => 0x300,
    }
}

const _: () = assert!(LINE_CHARS < 64);

#[derive(LogicBlock)]
pub struct UartTx {
    pub clock: Signal<In, Clock>,
    pub start: Signal<In, Bit>,
    pub data: Signal<In, Bits<8>>,
    pub busy: Signal<Out, Bit>,
    pub tx: Signal<Out, Bit>,
    /// Stop bit, data (LSB first), start bit: shifted out from bit 0,
    /// stored inverted so that the power-up zero is the idle line (high).
    frame_n: DFF<Bits<10>>,
    bits_left: DFF<Bits<4>>,
    baud: DFF<Bits<16>>,
    baud_last: Constant<Bits<16>>,
    ones: Constant<Bits<10>>,
    stop_bit: Constant<Bits<10>>,
}

impl UartTx {
    pub fn new(p: &Params) -> UartTx {
        UartTx {
            clock: Default::default(),
            start: Default::default(),
            data: Default::default(),
            busy: Default::default(),
            tx: Default::default(),
            frame_n: Default::default(),
            bits_left: Default::default(),
            baud: Default::default(),
            baud_last: Constant::new((p.uart_clocks_per_bit() as u64 - 1).to_bits()),
            ones: Constant::new(0x3FFu64.to_bits()),
            stop_bit: Constant::new(0x200u64.to_bits()),
        }
    }
}

impl Logic for UartTx {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, frame_n, bits_left, baud);
        self.busy.next = self.bits_left.q.val() != 0;
        self.tx.next = !self.frame_n.q.val().get_bit(0);
        if self.bits_left.q.val() == 0 {
            if self.start.val() {
                // {stop 1, data, start 0}, inverted.
                self.frame_n.d.next = !((bit_cast::<10, 8>(self.data.val()) << 1)
                    | self.stop_bit.val())
                    & self.ones.val();
                self.bits_left.d.next = 10.into();
                self.baud.d.next = 0.into();
            }
        } else if self.baud.q.val() == self.baud_last.val() {
            self.baud.d.next = 0.into();
            self.frame_n.d.next = self.frame_n.q.val() >> 1;
            self.bits_left.d.next = self.bits_left.q.val() - 1;
        } else {
            self.baud.d.next = self.baud.q.val() + 1;
        }
    }
}

#[derive(Copy, Clone, Debug, PartialEq, LogicState)]
pub enum LineState {
    Idle,
    Char,
    Wait,
}

#[derive(LogicBlock)]
pub struct Telemetry {
    pub clock: Signal<In, Clock>,
    /// Synchronous reset: the frame counter back to 0 (a line going out finishes).
    pub reset: Signal<In, Bit>,
    /// The yaw control answered a frame: latch the record.
    pub send: Signal<In, Bit>,
    pub found: Signal<In, Bit>,
    pub index_q: Signal<In, Bits<16>>,
    pub rho_q: Signal<In, Bits<16>>,
    pub length: Signal<In, Bits<12>>,
    pub outcome: Signal<In, Bits<2>>,
    pub pulse_us: Signal<In, Bits<16>>,
    pub auto_mode: Signal<In, Bit>,
    pub camera_error: Signal<In, Bit>,
    /// The frame's refusal bits (`FrontHalf::refusal`).
    pub refusal: Signal<In, Bits<2>>,
    pub tx: Signal<Out, Bit>,

    pub uart: UartTx,
    template: ROM<Bits<10>, 6>,
    state: DFF<LineState>,
    frame: DFF<Bits<16>>,
    record: DFF<Bits<RECORD_BITS>>,
    pos: DFF<Bits<6>>,
    checksum: DFF<Bits<8>>,
    dropped: DFF<Bit>,
    code: Signal<Local, Bits<2>>,
    nibble: Signal<Local, Bits<4>>,
    ch: Signal<Local, Bits<8>>,
    flag_bits: Signal<Local, Bits<RECORD_BITS>>,
    bar_fields: Signal<Local, Bits<RECORD_BITS>>,
    last_pos: Constant<Bits<6>>,
    low_byte: Constant<Bits<10>>,
    low_nibble: Constant<Bits<8>>,
    ascii_digit: Constant<Bits<8>>,
    ascii_letter: Constant<Bits<8>>,
    zero: Constant<Bits<RECORD_BITS>>,
    found_digit: Constant<Bits<RECORD_BITS>>,
    mode_digit: Constant<Bits<RECORD_BITS>>,
    error_flag: Constant<Bits<RECORD_BITS>>,
    dropped_flag: Constant<Bits<RECORD_BITS>>,
}

impl Telemetry {
    pub fn new(p: &Params) -> Telemetry {
        let t = template();
        Telemetry {
            clock: Default::default(),
            reset: Default::default(),
            send: Default::default(),
            found: Default::default(),
            index_q: Default::default(),
            rho_q: Default::default(),
            length: Default::default(),
            outcome: Default::default(),
            pulse_us: Default::default(),
            auto_mode: Default::default(),
            camera_error: Default::default(),
            refusal: Default::default(),
            tx: Default::default(),
            uart: UartTx::new(p),
            template: ROM::<Bits<10>, 6>::from(
                (0..64usize).map(|i| t.get(i).map_or(0, |&s| slot_word(s)).to_bits()),
            ),
            state: Default::default(),
            frame: Default::default(),
            record: Default::default(),
            pos: Default::default(),
            checksum: Default::default(),
            dropped: Default::default(),
            code: Default::default(),
            nibble: Default::default(),
            ch: Default::default(),
            flag_bits: Default::default(),
            bar_fields: Default::default(),
            last_pos: Constant::new((t.len() as u64 - 1).to_bits()),
            low_byte: Constant::new(0xFFu64.to_bits()),
            low_nibble: Constant::new(0xFu64.to_bits()),
            ascii_digit: Constant::new((b'0' as u64).to_bits()),
            ascii_letter: Constant::new((b'A' as u64 - 10).to_bits()),
            zero: Constant::new(0u64.to_bits()),
            found_digit: Constant::new(1u64.to_bits::<RECORD_BITS>() << 76),
            mode_digit: Constant::new(1u64.to_bits::<RECORD_BITS>() << 8),
            error_flag: Constant::new((FLAG_CAMERA_ERROR).to_bits::<RECORD_BITS>() << 4),
            dropped_flag: Constant::new((FLAG_DROPPED).to_bits::<RECORD_BITS>() << 4),
        }
    }
}

impl Logic for Telemetry {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, state, frame, record, pos, checksum, dropped);
        self.uart.clock.next = self.clock.val();
        self.tx.next = self.uart.tx.val();
        self.template.address.next = self.pos.q.val();
        self.code.next = bit_cast::<2, 10>(self.template.data.val() >> 8);
        // The digit: the record's top nibble, or a checksum half.
        self.nibble.next = bit_cast::<4, RECORD_BITS>(self.record.q.val() >> 92);
        if self.code.val() == 3 {
            self.nibble.next = bit_cast::<4, 8>(self.checksum.q.val() & self.low_nibble.val());
            if self.template.data.val().get_bit(0) {
                self.nibble.next = bit_cast::<4, 8>(self.checksum.q.val() >> 4);
            }
        }
        self.ch.next = bit_cast::<8, 10>(self.template.data.val() & self.low_byte.val());
        if self.code.val().get_bit(1) {
            self.ch.next = bit_cast::<8, 4>(self.nibble.val()) + self.ascii_digit.val();
            if self.nibble.val() > 9 {
                self.ch.next = bit_cast::<8, 4>(self.nibble.val()) + self.ascii_letter.val();
            }
        }
        self.uart.data.next = self.ch.val();
        // The extraction's fields, zeros without a bar.
        self.bar_fields.next = self.zero.val();
        if self.found.val() {
            self.bar_fields.next = (bit_cast::<RECORD_BITS, 16>(self.index_q.val()) << 60)
                | (bit_cast::<RECORD_BITS, 16>(self.rho_q.val()) << 44)
                | (bit_cast::<RECORD_BITS, 12>(self.length.val()) << 32);
        }
        // The one-bit fields' digits: found, mode, the two flags.
        self.flag_bits.next = self.zero.val();
        if self.found.val() {
            self.flag_bits.next = self.flag_bits.val() | self.found_digit.val();
        }
        if self.auto_mode.val() {
            self.flag_bits.next = self.flag_bits.val() | self.mode_digit.val();
        }
        if self.camera_error.val() {
            self.flag_bits.next = self.flag_bits.val() | self.error_flag.val();
        }
        if self.dropped.q.val() {
            self.flag_bits.next = self.flag_bits.val() | self.dropped_flag.val();
        }
        self.flag_bits.next =
            self.flag_bits.val() | (bit_cast::<RECORD_BITS, 2>(self.refusal.val()) << 6);
        self.uart.start.next = self.state.q.val() == LineState::Char;

        match self.state.q.val() {
            LineState::Idle => {
                if self.send.val() {
                    self.record.d.next = (bit_cast::<RECORD_BITS, 16>(self.frame.q.val()) << 80)
                        | self.bar_fields.val()
                        | (bit_cast::<RECORD_BITS, 2>(self.outcome.val()) << 28)
                        | (bit_cast::<RECORD_BITS, 16>(self.pulse_us.val()) << 12)
                        | self.flag_bits.val();
                    self.dropped.d.next = false;
                    self.pos.d.next = 0.into();
                    self.checksum.d.next = 0.into();
                    self.state.d.next = LineState::Char;
                }
            }
            LineState::Char => {
                if self.code.val().get_bit(1) & !self.code.val().get_bit(0) {
                    self.record.d.next = self.record.q.val() << 4;
                }
                if (self.code.val() == 1) | (self.code.val() == 2) {
                    self.checksum.d.next = self.checksum.q.val() ^ self.ch.val();
                }
                self.state.d.next = LineState::Wait;
            }
            LineState::Wait => {
                if !self.uart.busy.val() {
                    self.pos.d.next = self.pos.q.val() + 1;
                    self.state.d.next = LineState::Char;
                    if self.pos.q.val() == self.last_pos.val() {
                        self.state.d.next = LineState::Idle;
                    }
                }
            }
        }
        if self.send.val() & (self.state.q.val() != LineState::Idle) {
            self.dropped.d.next = true;
        }
        if self.send.val() {
            self.frame.d.next = self.frame.q.val() + 1;
        }
        if self.reset.val() {
            self.frame.d.next = 0.into();
            self.dropped.d.next = false;
        }
    }
}
