//! Camera faults at the pins, declared once: the kinds, their shape on the
//! DVP lines (the Verilog testbench renders them from `Fault::word`), and
//! what the chip does with each (`Fault::effect`), which the expectations
//! (`expect::fault_expectations`) and the verdicts of `perch sim --faults`
//! follow.
//!
//! What the chip can see: the capture counts words per line and lines per
//! frame; a wrong count while the frame is still open aborts it (banks
//! cleared, no result, the yaw command left as it was, the error LED on
//! until a frame ends well). A wrong count seen only after the frame's last
//! pixel (extra lines, a long last line) comes too late: the frame's result
//! stands, and the error LED reports it. A frame whose VSYNC is missing runs
//! into the one before: the capture sees a line beyond the last and drops
//! everything up to the next VSYNC. A PCLK pause loses nothing. A reset
//! mid-frame aborts the frame and returns the chip to its power-up state.

use crate::stimulus::{run_end_ps, CameraTiming};
use perch_hdl::Params;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};

/// A fault of the camera's stream (or of the reset line) in one frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FaultKind {
    /// Line `row` ends `amount` pixels early.
    ShortLine,
    /// Line `row` runs `amount` pixels long.
    LongLine,
    /// Lines `row .. row + amount` are not sent.
    MissingLines,
    /// `amount` lines more after the last one.
    ExtraLines,
    /// No VSYNC pulse before this frame (the line stays low as long).
    MissingVsync,
    /// HREF low for `amount` pixel times at (`col`, `row`), the data going on.
    HrefGlitch,
    /// PCLK stops for `amount` µs at (`col`, `row`), then resumes.
    PclkStop,
    /// The reset button pressed for `amount` µs at (`col`, `row`).
    ResetPulse,
}

impl FaultKind {
    pub const ALL: [FaultKind; 8] = [
        FaultKind::ShortLine,
        FaultKind::LongLine,
        FaultKind::MissingLines,
        FaultKind::ExtraLines,
        FaultKind::MissingVsync,
        FaultKind::HrefGlitch,
        FaultKind::PclkStop,
        FaultKind::ResetPulse,
    ];

    pub fn name(self) -> &'static str {
        match self {
            FaultKind::ShortLine => "short-line",
            FaultKind::LongLine => "long-line",
            FaultKind::MissingLines => "missing-lines",
            FaultKind::ExtraLines => "extra-lines",
            FaultKind::MissingVsync => "missing-vsync",
            FaultKind::HrefGlitch => "href-glitch",
            FaultKind::PclkStop => "pclk-stop",
            FaultKind::ResetPulse => "reset-pulse",
        }
    }

    /// The kind's number in the testbench's fault table (0: no fault).
    pub fn code(self) -> u64 {
        1 + FaultKind::ALL.iter().position(|&k| k == self).unwrap_or(0) as u64
    }
}

/// A field of a packed word: its name, lowest bit and width.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WordField {
    pub name: &'static str,
    pub low: u32,
    pub bits: u32,
}

impl WordField {
    /// Its bits as a Verilog part-select, `[47:44]`.
    pub fn slice(&self) -> String {
        format!("[{}:{}]", self.low + self.bits - 1, self.low)
    }
}

/// The fault word of the testbench's table, declared once: the kind's code
/// (0 for none), the row, the column and the amount, in these bits.
pub const FAULT_WORD: [WordField; 4] = [
    WordField {
        name: "kind",
        low: 44,
        bits: 4,
    },
    WordField {
        name: "row",
        low: 32,
        bits: 12,
    },
    WordField {
        name: "col",
        low: 20,
        bits: 12,
    },
    WordField {
        name: "amount",
        low: 0,
        bits: 20,
    },
];

/// What the chip does with a faulty frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Effect {
    /// Seen while the frame is open: aborted (banks cleared), no result,
    /// the error LED on.
    Aborted,
    /// Seen only after the frame's last pixel: the frame's result stands,
    /// the error LED on.
    Late,
    /// Merged into the frame before (no VSYNC): never opened, no result,
    /// the error LED on.
    Swallowed,
    /// Nothing lost: processed as usual.
    Intact,
    /// The frame aborted, the chip back to its power-up state (LEDs off).
    Reset,
}

impl Effect {
    /// The frame yields a result.
    pub fn has_result(self) -> bool {
        matches!(self, Effect::Late | Effect::Intact)
    }
    /// The front half runs an aborted pass for it.
    pub fn aborts(self) -> bool {
        matches!(self, Effect::Aborted | Effect::Reset)
    }
    /// The error LED is on at the next frame's result.
    pub fn lights_error(self) -> bool {
        matches!(self, Effect::Aborted | Effect::Late | Effect::Swallowed)
    }
    /// The video output of the frame is the model's (the camera side is
    /// untouched, or the damage comes after the last pixel).
    pub fn video_intact(self) -> bool {
        matches!(self, Effect::Late | Effect::Intact | Effect::Reset)
    }
}

/// One fault: its kind and where (fields unused by a kind are 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fault {
    pub kind: FaultKind,
    pub row: u32,
    pub col: u32,
    pub amount: u32,
}

/// The fault table word: kind[47:44], row[43:32], col[31:20], amount[19:0].
pub const FAULT_WORD_BITS: usize = 48;

impl Fault {
    pub fn effect(&self, p: &Params) -> Effect {
        match self.kind {
            // The last pixel (end of frame) is sent before the extra words.
            FaultKind::LongLine if self.row + 1 == p.frame.height => Effect::Late,
            FaultKind::ExtraLines => Effect::Late,
            FaultKind::MissingVsync => Effect::Swallowed,
            FaultKind::PclkStop => Effect::Intact,
            FaultKind::ResetPulse => Effect::Reset,
            _ => Effect::Aborted,
        }
    }

    /// The word of the testbench's fault table (`FAULT_WORD`'s fields).
    pub fn word(&self) -> u64 {
        let values = [
            self.kind.code(),
            self.row as u64,
            self.col as u64,
            self.amount as u64,
        ];
        FAULT_WORD
            .iter()
            .zip(values)
            .map(|(f, v)| (v & ((1 << f.bits) - 1)) << f.low)
            .fold(0, |w, field| w | field)
    }

    pub fn describe(&self) -> String {
        let (r, c, a) = (self.row, self.col, self.amount);
        match self.kind {
            FaultKind::ShortLine => format!("line {r} {a} pixels short"),
            FaultKind::LongLine => format!("line {r} {a} pixels long"),
            FaultKind::MissingLines if a == 1 => format!("line {r} missing"),
            FaultKind::MissingLines => format!("lines {r}..{} missing", r + a - 1),
            FaultKind::ExtraLines => format!("{a} lines after the last"),
            FaultKind::MissingVsync => "no VSYNC before the frame".into(),
            FaultKind::HrefGlitch => format!("HREF low for {a} pixels at ({c}, {r})"),
            FaultKind::PclkStop => format!("PCLK stopped {a} us at ({c}, {r})"),
            FaultKind::ResetPulse => format!("reset held {a} us at ({c}, {r})"),
        }
    }

    /// How much longer the frame takes on the pins than a good one (at most).
    pub fn extra_ps(&self, p: &Params, t: &CameraTiming) -> u64 {
        let line = 2 * p.frame.width as u64 + t.h_blank_cycles;
        let a = self.amount as u64;
        match self.kind {
            FaultKind::LongLine => 2 * a * t.pclk_ps,
            FaultKind::ExtraLines => a * line * t.pclk_ps,
            FaultKind::PclkStop => a * 1_000_000 + t.pclk_ps,
            _ => 0,
        }
    }

    /// A fault of `kind` at a random place of a `p`-sized frame.
    fn random(p: &Params, kind: FaultKind, rng: &mut impl Rng) -> Fault {
        let (w, h) = (p.frame.width, p.frame.height);
        let row = rng.gen_range(0..h);
        let col = rng.gen_range(0..w);
        let (row, col, amount) = match kind {
            FaultKind::ShortLine => (row, 0, rng.gen_range(1..=(w / 2).max(1))),
            FaultKind::LongLine => (row, 0, rng.gen_range(1..=8)),
            FaultKind::MissingLines => {
                let amount = rng.gen_range(1..=8.min(h - row));
                (row, 0, amount)
            }
            FaultKind::ExtraLines => (0, 0, rng.gen_range(1..=4)),
            FaultKind::MissingVsync => (0, 0, 0),
            FaultKind::HrefGlitch => (row, col, rng.gen_range(1..=3)),
            FaultKind::PclkStop => (row, col, rng.gen_range(1..=300)),
            // Inside the frame's open part: after its first line, before its last.
            FaultKind::ResetPulse => (rng.gen_range(1..h - 1), col, rng.gen_range(1..=50)),
        };
        Fault {
            kind,
            row,
            col,
            amount,
        }
    }
}

/// `faults` faults spread over `frames` frames (seeded): never on the first
/// or the last frame, never on two neighbours (each is followed by a good
/// frame, which must match), the kinds drawn in rounds of all eight, so
/// that each occurs ⌊faults / 8⌋ times or once more. The plan has one entry per
/// frame.
pub fn plan(
    p: &Params,
    frames: usize,
    faults: usize,
    seed: u64,
) -> Result<Vec<Option<Fault>>, String> {
    if faults == 0 {
        return Ok(vec![None; frames]);
    }
    if p.frame.height < 3 {
        return Err("fault injection needs frames of at least 3 lines".into());
    }
    // Each fault takes its frame and the good one after it; the frames to
    // spare become gaps before random faults (and after the last).
    let need = 2 * faults + 1;
    if frames < need {
        return Err(format!(
            "{faults} faults need at least {need} frames (each fault between good frames), got {frames}"
        ));
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut gaps = vec![0usize; faults + 1];
    for _ in 0..frames - need {
        let i = rng.gen_range(0..gaps.len());
        gaps[i] += 1;
    }
    // Rounds of all the kinds, each round shuffled, cut at `faults`.
    let mut kinds = vec![];
    while kinds.len() < faults {
        let mut round = FaultKind::ALL;
        round.shuffle(&mut rng);
        kinds.extend(round);
    }
    kinds.truncate(faults);
    kinds.shuffle(&mut rng);
    let mut out = vec![None; frames];
    let mut at = 1 + gaps[0];
    for (i, &kind) in kinds.iter().enumerate() {
        out[at] = Some(Fault::random(p, kind, &mut rng));
        at += 2 + gaps[i + 1];
    }
    Ok(out)
}

/// When a run of the stream `plan` describes is over (`stimulus::run_end_ps`
/// plus the time the faults add).
pub fn stream_end_ps(p: &Params, t: &CameraTiming, plan: &[Option<Fault>]) -> u64 {
    let extra: u64 = plan.iter().flatten().map(|f| f.extra_ps(p, t)).sum();
    run_end_ps(p, t, plan.len()) + extra
}
