//! The telemetry line (`perch_hdl::telemetry`'s format) written and read in
//! software: the model's expected lines for a stream, and the decoder
//! `perch telemetry` uses on a capture of `uart_tx`.
//!
//! The encoder is written from the format's description (the field table,
//! `$…*CC\r\n`, the XOR checksum), not from the hardware's template.

use crate::expect::{captured, FaultExpectations, FrameRecord};
use crate::faults::{Effect, Fault};
use crate::stimulus::{post_frame_clocks, reset_ps, system_clock_ps, CameraTiming, Receiver};
use perch_hdl::telemetry::{FIELDS, FLAG_CAMERA_ERROR, FLAG_REFUSAL_SHIFT, LINE_CHARS};
use perch_hdl::Params;

/// One telemetry record, the fields' values as the line carries them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Record {
    pub frame: u32,
    pub found: bool,
    pub index_q: u32,
    /// Two's complement in 16 bits on the line; signed here.
    pub rho_q: i32,
    pub length: u32,
    /// 0 no bar, 1 jump, 2 command (`expect::OUTCOME_*`).
    pub filter: u32,
    pub pulse_us: u32,
    pub auto_mode: bool,
    pub flags: u32,
}

impl Record {
    /// The values in `FIELDS` order.
    fn values(&self) -> [u64; FIELDS.len()] {
        [
            self.frame as u64,
            self.found as u64,
            self.index_q as u64,
            (self.rho_q as u64) & 0xFFFF,
            self.length as u64,
            self.filter as u64,
            self.pulse_us as u64,
            self.auto_mode as u64,
            self.flags as u64,
        ]
    }

    /// The record of a frame the chip answered: `frame` results since
    /// power-up or reset, the mode it was in.
    pub fn of(p: &Params, frame: u32, r: &FrameRecord, auto_mode: bool) -> Record {
        let e = &r.shown(p);
        // Without a bar (none found, or the frame refused) the line carries
        // zeros for the extraction's fields.
        let (index_q, rho_q, length) = match e.found {
            true => (e.index_q, e.rho_q, e.length),
            false => (0, 0, 0),
        };
        Record {
            frame: frame & 0xFFFF,
            found: e.found,
            index_q,
            rho_q,
            length,
            filter: r.outcome,
            pulse_us: r.pulse_us,
            auto_mode,
            flags: if r.led_error {
                FLAG_CAMERA_ERROR as u32
            } else {
                0
            } | r.refusal << FLAG_REFUSAL_SHIFT,
        }
    }
}

/// XOR of the bytes (the checksum between `$` and `*`).
fn checksum(body: &str) -> u8 {
    body.bytes().fold(0, |a, b| a ^ b)
}

/// The line for `r`, `\r\n` included.
pub fn encode(r: &Record) -> String {
    let fields: Vec<String> = FIELDS
        .iter()
        .zip(r.values())
        .map(|(&(_, digits), v)| format!("{v:0digits$X}"))
        .collect();
    let body = fields.join(",");
    format!("${body}*{:02X}\r\n", checksum(&body))
}

/// Why a line is not a record.
pub fn decode_line(line: &str) -> Result<Record, String> {
    let line = line.trim_end_matches(['\r', '\n']);
    let rest = line
        .strip_prefix('$')
        .ok_or_else(|| "does not start with `$`".to_string())?;
    let (body, sum) = rest
        .rsplit_once('*')
        .ok_or_else(|| "no `*` before the checksum".to_string())?;
    let want = u8::from_str_radix(sum, 16)
        .ok()
        .filter(|_| sum.len() == 2)
        .ok_or_else(|| format!("checksum `{sum}` is not two hex digits"))?;
    let got = checksum(body);
    if got != want {
        return Err(format!(
            "checksum {want:02X} does not match the line's {got:02X}"
        ));
    }
    let parts: Vec<&str> = body.split(',').collect();
    if parts.len() != FIELDS.len() {
        return Err(format!(
            "{} fields, the format has {}",
            parts.len(),
            FIELDS.len()
        ));
    }
    let mut v = [0u64; FIELDS.len()];
    for (i, (&(name, digits), text)) in FIELDS.iter().zip(&parts).enumerate() {
        if text.len() != digits || !text.bytes().all(|b| b.is_ascii_hexdigit()) {
            return Err(format!(
                "field `{name}` `{text}` is not {digits} hex digits"
            ));
        }
        v[i] = u64::from_str_radix(text, 16).map_err(|e| format!("field `{name}`: {e}"))?;
    }
    Ok(Record {
        frame: v[0] as u32,
        found: v[1] != 0,
        index_q: v[2] as u32,
        rho_q: v[3] as u16 as i16 as i32,
        length: v[4] as u32,
        filter: v[5] as u32,
        pulse_us: v[6] as u32,
        auto_mode: v[7] != 0,
        flags: v[8] as u32,
    })
}

/// One piece of a telemetry stream: a line (from its `$`), or bytes that
/// are not one; its byte offset in the stream, its text, and the record or
/// why not.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Piece {
    pub at: usize,
    pub text: String,
    pub record: Result<Record, String>,
}

/// The stream cut into lines as the bytes arrive, at each `$` (a reader
/// resynchronises there): a line is complete at its `\r\n`, so it is
/// decoded as soon as it has arrived; bytes between a line's end and the
/// next `$` are a piece of their own. The same decoder serves a capture
/// file (`decode_stream`) and a serial port.
#[derive(Debug, Default)]
pub struct LineDecoder {
    /// The bytes of the piece in progress, and where it began.
    pending: Vec<u8>,
    at: usize,
    /// Bytes seen so far.
    seen: usize,
    /// A `$` has been seen (anything before the first is garbage).
    started: bool,
}

impl LineDecoder {
    pub fn new() -> LineDecoder {
        LineDecoder::default()
    }

    /// The pieces these bytes complete.
    pub fn push(&mut self, bytes: &[u8]) -> Vec<Piece> {
        let mut out = vec![];
        for &b in bytes {
            if b == b'$' {
                out.extend(self.close_pending());
                self.started = true;
                self.at = self.seen;
            }
            if self.pending.is_empty() {
                self.at = self.seen;
            }
            self.pending.push(b);
            self.seen += 1;
            if self.pending.first() == Some(&b'$') && self.pending.ends_with(b"\r\n") {
                let text = String::from_utf8_lossy(&self.pending).into_owned();
                out.push(Piece {
                    at: self.at,
                    record: decode_line(&text),
                    text: text.trim_end().to_string(),
                });
                self.pending.clear();
            }
        }
        out
    }

    /// The end of the stream: what is left is a piece cut off.
    pub fn finish(&mut self) -> Vec<Piece> {
        let line = self.pending.first() == Some(&b'$');
        let mut out = self.close_pending();
        if let (true, Some(p)) = (line, out.as_mut()) {
            p.record = Err("cut off (no line end)".to_string());
        }
        out.into_iter().collect()
    }

    /// Bytes that a `$` (or the end) interrupts.
    fn close_pending(&mut self) -> Option<Piece> {
        if self.pending.is_empty() {
            return None;
        }
        let text = String::from_utf8_lossy(&self.pending).into_owned();
        let why = match (self.pending[0] == b'$', self.started) {
            (true, _) => "no line end before the next `$`",
            (false, false) => "garbage before the first `$`",
            (false, true) => "bytes after the line's end",
        };
        self.pending.clear();
        Some(Piece {
            at: self.at,
            text: text.trim_end().to_string(),
            record: Err(why.to_string()),
        })
    }
}

/// A whole capture through the `LineDecoder`.
pub fn decode_stream(bytes: &[u8]) -> Vec<Piece> {
    let mut d = LineDecoder::new();
    let mut out = d.push(bytes);
    out.extend(d.finish());
    out
}

/// The mode each result's line reports (`modes[i]` for `expect.results[i]`):
/// the chip's automatic mode (the captured trigger valid and at least
/// `rc.trigger_on_us`) when the record is latched, somewhere between the
/// frame's last pixel and the end of its post-frame work; None (not
/// compared) where the mode may change within that window, or throughout
/// when the scenario switches modes (`scenario_mode: None`).
pub fn result_modes(
    p: &Params,
    timing: &CameraTiming,
    plan: &[Option<Fault>],
    expect: &FaultExpectations,
    receiver: &Receiver,
    scenario_mode: Option<bool>,
) -> Vec<Option<bool>> {
    let auto_at =
        |t: u64| captured(p, &receiver.trigger, t).is_some_and(|w| w >= p.rc.trigger_on_us);
    let post_ps = post_frame_clocks(p) * system_clock_ps(p);
    expect
        .results
        .iter()
        .map(|&(slot, _)| {
            scenario_mode?;
            // The last pixel: the good frames before it, and at most every
            // fault's extra time up to and including its own.
            let start = reset_ps(p) + timing.lead_cycles * timing.pclk_ps;
            let earliest = start
                + (slot as u64 * timing.frame_cycles(p) + timing.last_pixel_cycles(p))
                    * timing.pclk_ps;
            let extra: u64 = plan[..=slot]
                .iter()
                .flatten()
                .map(|f| f.extra_ps(p, timing))
                .sum();
            let latest = earliest + extra + post_ps + 2 * timing.pclk_ps;
            let mode = auto_at(earliest);
            (auto_at(latest) == mode).then_some(mode)
        })
        .collect()
}

/// The model's telemetry for a stream: every result's line in order, with
/// a per-byte mask (false: not compared) for the mode digit and the
/// checksum where the result's mode is not known (`modes`, one per result:
/// `result_modes`).
pub fn expected_bytes(
    p: &Params,
    plan: &[Option<Fault>],
    expect: &FaultExpectations,
    modes: &[Option<bool>],
) -> Vec<(u8, bool)> {
    // Where the mode is unknown: the mode digit, and the checksum (the two
    // digits after `*`, before CR LF).
    let mode_at = mode_offset();
    let checksum_at = LINE_CHARS - 4;
    let known = |mode: Option<bool>, i: usize| {
        mode.is_some() || (i != mode_at && !(checksum_at..checksum_at + 2).contains(&i))
    };
    // Results since power-up or the last reset (a reset fault's frame
    // resets the counter before any result of its own).
    let mut out = vec![];
    let mut results = expect.results.iter().zip(modes).peekable();
    let mut count = 0u32;
    for (slot, fault) in plan.iter().enumerate() {
        if fault.is_some_and(|f| f.effect(p) == Effect::Reset) {
            count = 0;
        }
        while let Some(((_, r), &mode)) = results.next_if(|((s, _), _)| *s == slot) {
            let line = encode(&Record::of(p, count, r, mode.unwrap_or(false)));
            out.extend(line.bytes().enumerate().map(|(i, b)| (b, known(mode, i))));
            count += 1;
        }
    }
    out
}

/// The byte offset of the mode digit in a line.
fn mode_offset() -> usize {
    let at = FIELDS
        .iter()
        .position(|&(n, _)| n == "mode")
        .expect("the format has a mode field");
    1 + FIELDS[..at].iter().map(|&(_, d)| d + 1).sum::<usize>()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A line's mode is the chip's when its record is latched: before the
    /// receiver's first trigger pulse has been captured the chip is still
    /// in manual mode (found by the configuration fuzzer: a small fast
    /// frame's first result came before it), after it automatic, and not
    /// compared where the latch window straddles the capture.
    #[test]
    fn a_lines_mode_is_the_chips_when_its_record_is_latched() {
        use crate::configs::chip_64x48;
        use crate::expect::fault_expectations;
        use crate::scene::{synthesize, SceneKind};
        use crate::stimulus::{delivered, Camera};
        let p = chip_64x48();
        let frames: Vec<_> = (0..8)
            .map(|i| delivered(&p, &synthesize(&p, SceneKind::Clean, i).frame))
            .collect();
        let plan = vec![None; frames.len()];
        let expect = fault_expectations(&p, &frames, &plan);
        let timing = Camera::Fast.timing(&p);
        // The trigger's first pulse only after a few frames.
        let mut receiver = Receiver::automatic(&p, 1_000_000_000_000);
        let late = 4 * timing.frame_cycles(&p) * timing.pclk_ps;
        for pulse in receiver.trigger.0.iter_mut() {
            pulse.0 += late;
        }
        let modes = result_modes(&p, &timing, &plan, &expect, &receiver, Some(true));
        assert_eq!(modes.len(), expect.results.len());
        let manual = modes.iter().filter(|m| **m == Some(false)).count();
        let auto = modes.iter().filter(|m| **m == Some(true)).count();
        assert!(manual >= 2 && auto >= 2, "{modes:?}");
        // Manual, then at most one unknown, then automatic: never back.
        let first_auto = modes.iter().position(|m| *m == Some(true)).unwrap();
        assert!(
            modes[..first_auto].iter().filter(|m| m.is_none()).count() <= 1,
            "{modes:?}"
        );
        assert!(
            modes[first_auto..].iter().all(|m| *m == Some(true)),
            "{modes:?}"
        );
        // A switching scenario compares no mode.
        let none = result_modes(&p, &timing, &plan, &expect, &receiver, None);
        assert!(none.iter().all(Option::is_none));
        // The bytes: the manual lines say 0, the automatic ones 1.
        let bytes = expected_bytes(&p, &plan, &expect, &modes);
        let at = mode_offset();
        let line = |k: usize| &bytes[k * LINE_CHARS..(k + 1) * LINE_CHARS];
        assert_eq!(line(0)[at], (b'0', true));
        assert_eq!(line(modes.len() - 1)[at], (b'1', true));
    }

    #[test]
    fn a_record_round_trips_and_a_damaged_line_is_named() {
        let r = Record {
            frame: 0x12,
            found: true,
            index_q: 0x0A3F,
            rho_q: -223,
            length: 0x38,
            filter: 2,
            pulse_us: 1500,
            auto_mode: true,
            flags: 0,
        };
        let line = encode(&r);
        assert_eq!(&line[..25], "$0012,1,0A3F,FF21,038,2,0");
        assert_eq!(line.len(), perch_hdl::telemetry::LINE_CHARS);
        // docs/bring-up.md: 37 characters, 3.2 ms at 115200 baud.
        assert_eq!(line.len(), 37);
        assert_eq!(decode_line(&line), Ok(r));
        assert_eq!(&line[mode_offset()..mode_offset() + 1], "1");
        let bad = line.replace("0A3F", "0A3E");
        assert!(decode_line(&bad).unwrap_err().contains("checksum"));
        let mut stream = b"xx".to_vec();
        stream.extend(line.as_bytes());
        stream.extend(&line.as_bytes()[..10]);
        stream.extend(line.as_bytes());
        stream.extend(b"\n~");
        stream.extend(line.as_bytes());
        stream.extend(&line.as_bytes()[..20]);
        let d = decode_stream(&stream);
        let why: Vec<&str> = d
            .iter()
            .map(|p| p.record.as_ref().err().map_or("ok", |e| e.as_str()))
            .collect();
        assert_eq!(
            why,
            [
                "garbage before the first `$`",
                "ok",
                "no line end before the next `$`",
                "ok",
                "bytes after the line's end",
                "ok",
                "cut off (no line end)"
            ]
        );
        assert_eq!(d[1].at, 2);
        assert_eq!(d[4].at, 2 + 2 * 37 + 10);
        // The same pieces however the bytes arrive: a byte at a time.
        let mut one = LineDecoder::new();
        let mut pieces: Vec<Piece> = stream.iter().flat_map(|b| one.push(&[*b])).collect();
        pieces.extend(one.finish());
        assert_eq!(pieces, d);
    }
}
