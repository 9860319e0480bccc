//! `perch telemetry --port`: the chip's telemetry read from the board's
//! serial port as it arrives, each record a JSON line in the log (flushed
//! line by line, so nothing decoded is lost however the run ends), and what
//! the chip is deciding now: one status line redrawn on a terminal, plain
//! lines otherwise. Ctrl-C ends the run with a summary.

use super::{record_json, skipped};
use anyhow::{bail, Context, Result};
use perch_hdl::Params;
use perch_sim::telemetry::{LineDecoder, Piece, Record};
use std::io::{IsTerminal, Read, Write};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How often the status is redrawn (and a read gives up waiting).
const TICK: Duration = Duration::from_millis(200);
/// Plain status lines (not a terminal): one at most this often.
const PLAIN_EVERY: Duration = Duration::from_secs(5);

pub struct LiveOptions {
    pub port: String,
    pub baud: u32,
    pub log: Option<PathBuf>,
}

/// What has come from the chip so far.
#[derive(Debug, Default)]
pub struct Status {
    pub records: u64,
    pub found: u64,
    /// Pieces that were not records (damaged lines, garbage), and of them
    /// the checksum errors.
    pub skipped: u64,
    pub checksum_errors: u64,
    /// Records missing by the frame counter (lost on the wire or dropped by
    /// the chip; the chip also flags the record after one it dropped).
    pub dropped: u64,
    pub last: Option<(Record, serde_json::Value)>,
    pub last_at: Option<Instant>,
}

impl Status {
    pub fn take(&mut self, params: &Params, piece: &Piece, now: Instant) {
        match &piece.record {
            Ok(r) => {
                if let Some((prev, _)) = &self.last {
                    // The frame counter is 16 bits on the line.
                    let gap = (r.frame.wrapping_sub(prev.frame) & 0xFFFF) as u64;
                    self.dropped += gap.saturating_sub(1);
                }
                self.records += 1;
                self.found += r.found as u64;
                self.last = Some((*r, record_json(params, r)));
                self.last_at = Some(now);
            }
            Err(why) => {
                self.skipped += 1;
                self.checksum_errors += why.starts_with("checksum") as u64;
            }
        }
    }

    /// One line: frames, found rate, the last record's angle, pulse and
    /// mode, the damage, and the time since the last line.
    pub fn line(&self, now: Instant) -> String {
        let rate = match self.records {
            0 => "-".to_string(),
            n => format!("{:.0}%", 100.0 * self.found as f64 / n as f64),
        };
        let (angle, pulse, mode) = match &self.last {
            Some((r, j)) => (
                j["theta_deg"]
                    .as_f64()
                    .map_or("none".to_string(), |t| format!("{t:.1}°")),
                format!("{} µs", r.pulse_us),
                j["mode"].as_str().unwrap_or("?").to_string(),
            ),
            None => ("-".into(), "-".into(), "-".into()),
        };
        let since = self.last_at.map_or("no line yet".to_string(), |t| {
            format!("last line {:.1} s ago", (now - t).as_secs_f64())
        });
        format!(
            "frames {} | found {rate} | angle {angle} | pulse {pulse} | {mode} | \
             {} checksum errors, {} other skipped | {} dropped | {since}",
            self.records,
            self.checksum_errors,
            self.skipped - self.checksum_errors,
            self.dropped
        )
    }
}

/// Where the status goes: redrawn in place on a terminal, else plain lines.
struct Display {
    terminal: bool,
    last_plain: Option<Instant>,
}

impl Display {
    fn show(&mut self, status: &Status, now: Instant) {
        if self.terminal {
            eprint!("\r\x1b[2K{}", status.line(now));
        } else if self.last_plain.is_none_or(|t| now - t >= PLAIN_EVERY) {
            eprintln!("perch telemetry: {}", status.line(now));
            self.last_plain = Some(now);
        }
    }

    /// A message on a line of its own (the status line is redrawn after it).
    fn say(&mut self, message: &str) {
        if self.terminal {
            eprint!("\r\x1b[2K");
        }
        eprintln!("{message}");
    }
}

/// Reads the port until Ctrl-C (`Ok(true)`: a summary, exit 0) or until
/// the port fails (unplugged: an error naming it, after the summary).
pub fn run(params: &Params, opts: &LiveOptions) -> Result<bool> {
    let mut port = serialport::new(&opts.port, opts.baud)
        .timeout(TICK)
        .open()
        .with_context(|| format!("cannot open serial port {}", opts.port))?;
    let mut log = match &opts.log {
        Some(path) => Some(
            std::fs::File::create(path)
                .with_context(|| format!("cannot write the log {}", path.display()))?,
        ),
        None => None,
    };
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        ctrlc::set_handler(move || stop.store(true, Ordering::SeqCst))
            .context("cannot catch Ctrl-C")?;
    }
    // JSON on standard output when it is not a terminal (a pipe, a file),
    // as from a capture file; on a terminal the status shows instead.
    let json_out = !std::io::stdout().is_terminal();
    let mut display = Display {
        terminal: std::io::stderr().is_terminal(),
        last_plain: None,
    };
    eprintln!(
        "perch telemetry: reading {} at {} baud{}; Ctrl-C ends",
        opts.port,
        opts.baud,
        opts.log
            .as_ref()
            .map_or(String::new(), |l| format!(", log {}", l.display()))
    );
    let (mut decoder, mut status) = (LineDecoder::new(), Status::default());
    let mut buf = [0u8; 256];
    let failure = loop {
        if stop.load(Ordering::SeqCst) {
            break None;
        }
        let pieces = match port.read(&mut buf) {
            Ok(0) => break Some("the port closed".to_string()),
            Ok(n) => decoder.push(&buf[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::TimedOut => vec![],
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => vec![],
            Err(e) => break Some(e.to_string()),
        };
        let now = Instant::now();
        for piece in &pieces {
            status.take(params, piece, now);
            match &piece.record {
                Ok(r) => {
                    let line = record_json(params, r).to_string();
                    if let Some(f) = log.as_mut() {
                        writeln!(f, "{line}").context("writing the log")?;
                        f.flush().context("writing the log")?;
                    }
                    if json_out {
                        println!("{line}");
                    }
                }
                Err(why) => display.say(&skipped(piece, why)),
            }
        }
        display.show(&status, now);
    };
    // What was left when the run ended is a line cut off.
    for piece in decoder.finish() {
        if let Err(why) = &piece.record {
            status.take(params, &piece, Instant::now());
            display.say(&skipped(&piece, why));
        }
    }
    display.say(&format!("perch telemetry: {}", status.line(Instant::now())));
    display.say(&format!(
        "perch telemetry: {} records, {} lines skipped ({} checksum errors), {} dropped",
        status.records, status.skipped, status.checksum_errors, status.dropped
    ));
    if let Some(why) = failure {
        bail!(
            "serial port {} stopped: {why} (unplugged?); the {} records decoded before are kept{}",
            opts.port,
            status.records,
            opts.log
                .as_ref()
                .map_or(String::new(), |l| format!(" in {}", l.display()))
        );
    }
    Ok(true)
}
