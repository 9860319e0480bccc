//! Camera setup after power-up: `cam_reset_n` held low for `camera.reset_us`
//! and until XCLK's clock primitive is locked, a wait of `camera.boot_us`, then every entry of the `[camera]` register
//! table written over SCCB (OmniVision's two-wire bus: a 3-phase write
//! cycle of the write address, the sub-address and the value, each 8 bits
//! and a "don't care" bit where the master releases SIOD), each followed by
//! its pause. `done` rises after the last; the top drops camera frames
//! until then. The reset button does not rerun it (a reset in flight must
//! not blank the camera): it happens once, when the FPGA starts.
//!
//! SIOC and SIOD are open drain: the outputs say "pull low" (power-up 0:
//! released), the board wrapper drives 0 or Z and the pins have pull-ups.
//! A bit is four quarters of `sccb_quarter_clocks` (SIOC at most
//! `camera.sccb_hz`): SIOC low; SIOD changes; SIOC high; high. A start is
//! SIOD falling while SIOC is high, held a quarter; a stop is SIOD rising
//! a quarter after SIOC; four idle quarters separate writes. At 100 kHz a
//! quarter is 2.5 µs, above every minimum of the SCCB timing (t_HD:STA,
//! t_SU:STO 0.6 µs, t_BUF, t_LOW 1.3 µs, t_SU:DAT 0.1 µs).

use crate::layout::{SETUP_ROM_BITS, SETUP_US_BITS};
use crate::params::Params;
use rust_hdl::prelude::*;

/// Bits of one 3-phase write: three 8-bit phases, each with its ninth bit.
pub const WRITE_BITS: u64 = 27;
/// Quarters of one write: start (2), the bits (4 each), stop (4), idle (4).
pub const WRITE_QUARTERS: u64 = 2 + 4 * WRITE_BITS + 4 + 4;

/// ROM word: pause in µs (18 bits, up to 255 ms), sub-address, value.
const ENTRY_BITS: usize = 34;

#[derive(Copy, Clone, Debug, PartialEq, LogicState)]
pub enum SetupState {
    Reset,
    Boot,
    Load,
    Start,
    Bits,
    Stop,
    Gap,
    Pause,
    Done,
}

#[derive(LogicBlock)]
pub struct CameraSetup {
    pub clock: Signal<In, Clock>,
    /// One clock in every µs.
    pub us_tick: Signal<In, Bit>,
    /// XCLK's clock primitive is locked (synchronized here).
    pub xclk_locked: Signal<In, Bit>,
    pub cam_reset_n: Signal<Out, Bit>,
    /// Pull SIOC / SIOD low (open drain).
    pub scl_low: Signal<Out, Bit>,
    pub sda_low: Signal<Out, Bit>,
    pub done: Signal<Out, Bit>,

    rom: ROM<Bits<ENTRY_BITS>, SETUP_ROM_BITS>,
    state: DFF<SetupState>,
    index: DFF<Bits<SETUP_ROM_BITS>>,
    us: DFF<Bits<SETUP_US_BITS>>,
    quarter: DFF<Bits<16>>,
    phase: DFF<Bits<2>>,
    bit: DFF<Bits<5>>,
    shift: DFF<Bits<27>>,
    scl_q: DFF<Bit>,
    sda_q: DFF<Bit>,
    locked1: DFF<Bit>,
    locked2: DFF<Bit>,
    qtick: Signal<Local, Bit>,
    pause_us: Signal<Local, Bits<SETUP_US_BITS>>,
    /// The entry's pause, registered: the table's index last moved many
    /// clocks before `Pause` reads it (a write's whole bus cycle), so the
    /// comparison starts at a register, not behind the table's LUTs.
    pause_r: DFF<Bits<SETUP_US_BITS>>,

    entries: Constant<Bits<SETUP_ROM_BITS>>,
    quarter_last: Constant<Bits<16>>,
    reset_us: Constant<Bits<SETUP_US_BITS>>,
    boot_us: Constant<Bits<SETUP_US_BITS>>,
    address: Constant<Bits<27>>,
    last_bit: Constant<Bits<5>>,
    reg_mask: Constant<Bits<ENTRY_BITS>>,
    value_mask: Constant<Bits<ENTRY_BITS>>,
    ninth_bits: Constant<Bits<27>>,
}

impl CameraSetup {
    pub fn new(p: &Params) -> CameraSetup {
        let c = &p.camera;
        let words: Vec<u64> = c
            .registers
            .iter()
            .map(|r| ((r.delay_ms as u64 * 1000) << 16) | ((r.reg as u64) << 8) | r.value as u64)
            .collect();
        let rom = ROM::<Bits<ENTRY_BITS>, SETUP_ROM_BITS>::from(
            (0..1usize << SETUP_ROM_BITS).map(|i| words.get(i).copied().unwrap_or(0).to_bits()),
        );
        CameraSetup {
            clock: Default::default(),
            us_tick: Default::default(),
            xclk_locked: Default::default(),
            cam_reset_n: Default::default(),
            scl_low: Default::default(),
            sda_low: Default::default(),
            done: Default::default(),
            rom,
            state: Default::default(),
            index: Default::default(),
            us: Default::default(),
            quarter: Default::default(),
            phase: Default::default(),
            bit: Default::default(),
            shift: Default::default(),
            scl_q: Default::default(),
            sda_q: Default::default(),
            locked1: Default::default(),
            locked2: Default::default(),
            qtick: Default::default(),
            pause_us: Default::default(),
            pause_r: Default::default(),
            entries: Constant::new(words.len().to_bits()),
            quarter_last: Constant::new((p.sccb_quarter_clocks() as u64 - 1).to_bits()),
            reset_us: Constant::new((c.reset_us as u64).to_bits()),
            boot_us: Constant::new((c.boot_us as u64).to_bits()),
            // The write address and its ninth bit (released), above the
            // sub-address and value phases the entry fills in.
            address: Constant::new((((c.sccb_address as u64) << 1 | 1) << 18).to_bits()),
            last_bit: Constant::new((WRITE_BITS - 1).to_bits()),
            reg_mask: Constant::new(0xFF00u64.to_bits()),
            value_mask: Constant::new(0xFFu64.to_bits()),
            ninth_bits: Constant::new(0x201u64.to_bits()),
        }
    }
}

/// System clocks from power-up until `done`: the setup's schedule, which
/// the testbenches wait out before the camera's first frame.
pub fn setup_clocks(p: &Params) -> u64 {
    let c = &p.camera;
    let per_us = (p.clock.system_hz / 1_000_000) as u64;
    let quarter = p.sccb_quarter_clocks() as u64;
    let pauses: u64 = c.registers.iter().map(|r| r.delay_ms as u64 * 1000).sum();
    // Each wait ends a µs tick late at most; each write starts on a quarter boundary.
    (c.reset_us as u64 + c.boot_us as u64 + pauses + 2 * (c.registers.len() as u64 + 2)) * per_us
        + c.registers.len() as u64 * (WRITE_QUARTERS + 2) * quarter
}

impl Logic for CameraSetup {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self, clock, state, index, us, quarter, phase, bit, shift, scl_q, sda_q, locked1,
            locked2, pause_r
        );
        self.locked1.d.next = self.xclk_locked.val();
        self.locked2.d.next = self.locked1.q.val();
        self.rom.address.next = self.index.q.val();
        self.pause_us.next = bit_cast::<SETUP_US_BITS, ENTRY_BITS>(self.rom.data.val() >> 16);
        self.pause_r.d.next = self.pause_us.val();
        // A free-running quarter-bit strobe.
        self.qtick.next = self.quarter.q.val() == self.quarter_last.val();
        self.quarter.d.next = self.quarter.q.val() + 1;
        if self.qtick.val() {
            self.quarter.d.next = 0.into();
        }
        self.cam_reset_n.next = self.state.q.val() != SetupState::Reset;
        self.scl_low.next = self.scl_q.q.val();
        self.sda_low.next = self.sda_q.q.val();
        self.done.next = self.state.q.val() == SetupState::Done;
        match self.state.q.val() {
            SetupState::Reset => {
                if (self.us.q.val() >= self.reset_us.val()) & self.locked2.q.val() {
                    self.us.d.next = 0.into();
                    self.state.d.next = SetupState::Boot;
                } else if self.us_tick.val() {
                    self.us.d.next = self.us.q.val() + 1;
                }
            }
            SetupState::Boot => {
                if self.us.q.val() >= self.boot_us.val() {
                    self.us.d.next = 0.into();
                    self.state.d.next = SetupState::Load;
                } else if self.us_tick.val() {
                    self.us.d.next = self.us.q.val() + 1;
                }
            }
            SetupState::Load => {
                if self.index.q.val() == self.entries.val() {
                    self.state.d.next = SetupState::Done;
                } else if self.qtick.val() {
                    // {address, X, sub-address, X, value, X}: X released (1).
                    self.shift.d.next = self.address.val()
                        | (bit_cast::<27, ENTRY_BITS>(self.rom.data.val() & self.reg_mask.val())
                            << 2)
                        | (bit_cast::<27, ENTRY_BITS>(self.rom.data.val() & self.value_mask.val())
                            << 1)
                        | self.ninth_bits.val();
                    self.bit.d.next = 0.into();
                    self.phase.d.next = 0.into();
                    self.state.d.next = SetupState::Start;
                }
            }
            SetupState::Start => {
                if self.qtick.val() {
                    self.phase.d.next = self.phase.q.val() + 1;
                    if self.phase.q.val() == 0 {
                        self.sda_q.d.next = true;
                    } else {
                        self.phase.d.next = 0.into();
                        self.state.d.next = SetupState::Bits;
                    }
                }
            }
            SetupState::Bits => {
                if self.qtick.val() {
                    self.phase.d.next = self.phase.q.val() + 1;
                    if self.phase.q.val() == 0 {
                        self.scl_q.d.next = true;
                    }
                    if self.phase.q.val() == 1 {
                        self.sda_q.d.next = !self.shift.q.val().get_bit(26);
                    }
                    if self.phase.q.val() == 2 {
                        self.scl_q.d.next = false;
                    }
                    if self.phase.q.val() == 3 {
                        self.shift.d.next = self.shift.q.val() << 1;
                        self.bit.d.next = self.bit.q.val() + 1;
                        if self.bit.q.val() == self.last_bit.val() {
                            self.state.d.next = SetupState::Stop;
                        }
                    }
                }
            }
            SetupState::Stop => {
                if self.qtick.val() {
                    self.phase.d.next = self.phase.q.val() + 1;
                    if self.phase.q.val() == 0 {
                        self.scl_q.d.next = true;
                    }
                    if self.phase.q.val() == 1 {
                        self.sda_q.d.next = true;
                    }
                    if self.phase.q.val() == 2 {
                        self.scl_q.d.next = false;
                    }
                    if self.phase.q.val() == 3 {
                        self.sda_q.d.next = false;
                        self.state.d.next = SetupState::Gap;
                    }
                }
            }
            SetupState::Gap => {
                if self.qtick.val() {
                    self.phase.d.next = self.phase.q.val() + 1;
                    if self.phase.q.val() == 3 {
                        self.us.d.next = 0.into();
                        self.state.d.next = SetupState::Pause;
                    }
                }
            }
            SetupState::Pause => {
                if self.us.q.val() >= self.pause_r.q.val() {
                    self.index.d.next = self.index.q.val() + 1;
                    self.state.d.next = SetupState::Load;
                } else if self.us_tick.val() {
                    self.us.d.next = self.us.q.val() + 1;
                }
            }
            SetupState::Done => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_setup_takes_under_22_ms() {
        let p = Params::default();
        // 1 ms reset, 1 ms boot, 10 ms after the soft reset, 32 writes of
        // 118 quarters of 2.5 µs (295 µs each), and the bound's slack.
        assert_eq!(p.camera.registers.len(), 32);
        let ms = setup_clocks(&p) as f64 / 1e5;
        assert!((21.0..21.7).contains(&ms), "{ms} ms");
    }
}
