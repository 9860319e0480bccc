//! The bring-up blocks in rust-hdl's simulator: the telemetry line's bits
//! on `uart_tx` decoded as a UART would, against the line the software
//! encoder writes for the same record; the camera setup's SCCB writes
//! decoded from SIOC/SIOD against the register table.

use perch_hdl::camera_setup::CameraSetup;
use perch_hdl::params::Register;
use perch_hdl::rc_pwm::MicroTick;
use perch_hdl::telemetry::Telemetry;
use perch_hdl::Params;
use perch_sim::harness::tick;
use perch_sim::telemetry::{encode, Record};
use rust_hdl::prelude::*;

fn params() -> Params {
    let mut p = perch_sim::configs::chip_64x48();
    p.telemetry.baud = 100_000; // 20 clocks a bit at 2 MHz
    p.validate().unwrap();
    p
}

/// The bytes on a UART line sampled once a clock, `bit` clocks a bit.
fn uart_bytes(samples: &[bool], bit: usize) -> Vec<u8> {
    let mut out = vec![];
    let mut i = 1;
    while i < samples.len() {
        if samples[i - 1] && !samples[i] {
            let mid = i + bit / 2;
            if mid + 9 * bit >= samples.len() {
                break;
            }
            let byte = (0..8).fold(0u8, |b, k| b | ((samples[mid + (k + 1) * bit] as u8) << k));
            assert!(samples[mid + 9 * bit], "stop bit of byte {}", out.len());
            out.push(byte);
            i = mid + 9 * bit;
        } else {
            i += 1;
        }
    }
    out
}

#[test]
fn the_telemetry_line_is_the_encoders_bit_for_bit() {
    let p = params();
    let mut t = Telemetry::new(&p);
    t.connect_all();
    let records = [
        Record {
            frame: 0,
            found: true,
            index_q: 0x0A3F,
            rho_q: -223,
            length: 0x38,
            filter: 2,
            pulse_us: 1725,
            auto_mode: true,
            flags: 0,
        },
        Record {
            frame: 1,
            found: false,
            filter: 0,
            pulse_us: 1500,
            auto_mode: false,
            flags: 1,
            ..Default::default()
        },
        Record {
            frame: 2,
            found: true,
            index_q: 0xFFF0,
            rho_q: 0x7FFF,
            length: 0xFFF,
            filter: 1,
            pulse_us: 0xFFFF,
            auto_mode: true,
            flags: 0,
        },
    ];
    // The idle line before the first start bit.
    let mut samples = vec![true];
    // A line: 10 bits of 20 clocks a character, and two clocks between characters.
    let line_clocks = perch_hdl::telemetry::LINE_CHARS * (10 * 20 + 2) + 50;
    let send = |t: &mut Telemetry, r: &Record, clocks: usize, samples: &mut Vec<bool>| {
        t.found.next = r.found;
        // A result without a bar: the hardware's stale fields must not show.
        t.index_q.next = (if r.found { r.index_q } else { 0x1234 } as u64).to_bits();
        t.rho_q.next = ((r.rho_q as u16) as u64).to_bits();
        t.length.next = (r.length as u64).to_bits();
        t.outcome.next = (r.filter as u64).to_bits();
        t.pulse_us.next = (r.pulse_us as u64).to_bits();
        t.auto_mode.next = r.auto_mode;
        t.camera_error.next = r.flags & 1 != 0;
        t.send.next = true;
        tick(t, |t| &mut t.clock);
        samples.push(t.tx.val());
        t.send.next = false;
        for _ in 0..clocks {
            tick(t, |t| &mut t.clock);
            samples.push(t.tx.val());
        }
    };
    for r in &records {
        send(&mut t, r, line_clocks, &mut samples);
    }
    // A result while a line is going out is dropped: the next line says so
    // and its frame counter has moved on by two.
    send(&mut t, &records[0], 10, &mut samples);
    send(&mut t, &records[1], line_clocks, &mut samples);
    send(&mut t, &records[2], line_clocks, &mut samples);
    let mut want: Vec<u8> = records
        .iter()
        .flat_map(|r| encode(r).into_bytes())
        .collect();
    want.extend(
        encode(&Record {
            frame: 3,
            ..records[0]
        })
        .into_bytes(),
    );
    want.extend(
        encode(&Record {
            frame: 5,
            flags: perch_hdl::telemetry::FLAG_DROPPED as u32,
            ..records[2]
        })
        .into_bytes(),
    );
    let got = uart_bytes(&samples, 20);
    assert_eq!(
        String::from_utf8_lossy(&got),
        String::from_utf8_lossy(&want)
    );
}

#[derive(LogicBlock)]
struct SetupRig {
    clock: Signal<In, Clock>,
    locked: Signal<In, Bit>,
    us: MicroTick,
    setup: CameraSetup,
}

impl Logic for SetupRig {
    #[hdl_gen]
    fn update(&mut self) {
        self.us.clock.next = self.clock.val();
        self.setup.clock.next = self.clock.val();
        self.setup.us_tick.next = self.us.tick.val();
        self.setup.xclk_locked.next = self.locked.val();
    }
}

#[test]
fn the_camera_setup_writes_the_table_over_sccb_after_reset_and_lock() {
    let mut p = params();
    p.camera.registers = vec![
        Register {
            reg: 0x12,
            value: 0x80,
            delay_ms: 1,
        },
        Register {
            reg: 0x3a,
            value: 0x04,
            delay_ms: 0,
        },
        Register {
            reg: 0xff,
            value: 0x01,
            delay_ms: 0,
        },
    ];
    let mut r = SetupRig {
        clock: Default::default(),
        locked: Default::default(),
        us: MicroTick::new(&p),
        setup: CameraSetup::new(&p),
    };
    r.connect_all();
    let per_us = 2u64;
    let lock_at = 100 * per_us; // XCLK locks after the reset time
    let limit = perch_hdl::camera_setup::setup_clocks(&p) + lock_at;
    let (mut writes, mut bits, mut word) = (vec![], 0, 0u32);
    let (mut scl, mut sda) = (true, true);
    let (mut released_at, mut first_start, mut done_at) = (None, None, None);
    for n in 0..limit + 1000 {
        r.locked.next = n >= lock_at;
        tick(&mut r, |r| &mut r.clock);
        let s = &r.setup;
        if released_at.is_none() && s.cam_reset_n.val() {
            released_at = Some(n);
        }
        let (c, d) = (!s.scl_low.val(), !s.sda_low.val());
        if c && scl && sda && !d {
            first_start.get_or_insert(n);
            bits = 0;
            word = 0;
        } else if c && scl && !sda && d {
            assert_eq!(bits, 28, "27 bits and the stop's SIOC rise");
            writes.push(word >> 1);
        } else if c && !scl {
            bits += 1;
            word = (word << 1) | d as u32;
        }
        (scl, sda) = (c, d);
        if done_at.is_none() && s.done.val() {
            done_at = Some(n);
        }
    }
    let released = released_at.expect("the camera's reset released");
    assert!(
        released >= lock_at,
        "reset released at {released}, before XCLK locked at {lock_at}"
    );
    let start = first_start.expect("a write");
    assert!(start >= released + p.camera.boot_us as u64 * per_us);
    let want: Vec<u32> = p
        .camera
        .registers
        .iter()
        .map(|r| (0x42 << 19) | (1 << 18) | (r.reg << 10) | (1 << 9) | (r.value << 1) | 1)
        .collect();
    assert_eq!(writes, want);
    let done = done_at.expect("the setup finishes");
    assert!(done <= limit, "done at {done}, the bound says {limit}");
}
