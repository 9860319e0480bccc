//! What a frame produced, stage by stage, as the co-simulations compare it:
//! the model's expectations and what a hardware run observed have the same
//! shape (`FrameRecord`), and one comparator (`first_difference`,
//! `pulse_differences`) judges them. The fields and their conditions are a
//! table (`record_fields`) that the Verilog testbench's checks are generated
//! from too, so both simulators compare the same things the same way.

use crate::faults::{Effect, Fault};
use crate::frame::Frame;
use crate::model::add_suppress::Combined;
use crate::model::extract::Extraction;
use crate::model::filter::FilterOutcome;
use crate::model::hough::HoughSpaces;
use crate::model::overlay::{dvi_pixels, video_pixels};
use crate::model::{Detector, Mode};
use crate::stimulus::{RcTrain, Receiver};
use perch_hdl::layout::{cell_address, SLICE_ADDR_BITS};
use perch_hdl::Params;

/// Words of one Hough bank (both angles, both areas).
pub const BANK_WORDS: usize = 1 << SLICE_ADDR_BITS;

/// The yaw control's outcome as the hardware encodes it.
pub const OUTCOME_NO_BAR: u32 = 0;
pub const OUTCOME_JUMP: u32 = 1;
pub const OUTCOME_COMMAND: u32 = 2;

/// One frame, stage by stage.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameRecord {
    /// The inner and outer spaces the frame voted (when the scan began) and
    /// the combined space addition and suppression wrote back, with its
    /// maximum; `None` when a run did not observe them.
    pub spaces: Option<(HoughSpaces, Combined)>,
    /// The binarizer's threshold on the frame (static, or Otsu's of the frame before).
    pub y_threshold: u32,
    /// Object pixels inside the inner circle.
    pub inner_objects: u32,
    /// `Refusal::bits`: why the frame gives no bar whatever was extracted.
    pub refusal: u32,
    pub max_vote: u32,
    pub extraction: Extraction,
    /// The whole-shape check's verdict on the extraction (false when
    /// nothing was extracted), whether or not the check is on.
    pub bar_like: bool,
    /// `OUTCOME_*`.
    pub outcome: u32,
    /// The filtered angle command (meaningful when the outcome is a command).
    pub command: u32,
    pub pulse_us: u32,
    /// The low-pass filter after the frame.
    pub filled: bool,
    pub next_slot: u32,
    pub window: Vec<u32>,
    /// The yaw controller after the frame: the last error (two's complement,
    /// 0 when there is none), whether there is one, and Σe (two's complement).
    pub prev_error: u32,
    pub prev_valid: bool,
    pub integral: u32,
    /// The LEDs after the frame: a bar found, a camera fault.
    pub led_found: bool,
    pub led_error: bool,
}

/// The model's records for `frames` in order (the filter carries over).
pub fn expectations(p: &Params, frames: &[Frame]) -> Vec<FrameRecord> {
    let mut detector = Detector::new(p, Mode::Split);
    frames
        .iter()
        .map(|frame| record(&mut detector, frame, false))
        .collect()
}

/// The record of one frame through `detector` (`led_error`: the error LED
/// after it, which only the stream's faults light).
fn record(detector: &mut Detector, frame: &Frame, led_error: bool) -> FrameRecord {
    let step = detector.step(frame);
    let r = step.frame;
    let (outcome, command) = match step.filter {
        FilterOutcome::NoBar => (OUTCOME_NO_BAR, 0),
        FilterOutcome::Jump => (OUTCOME_JUMP, 0),
        FilterOutcome::Command(a) => (OUTCOME_COMMAND, a as u32),
    };
    let lp = &detector.filter;
    let law = &detector.law;
    let led_found = r.found();
    FrameRecord {
        y_threshold: r.y_threshold,
        inner_objects: r.inner_objects,
        refusal: r.refusal.bits(),
        max_vote: r.combined.max_vote,
        spaces: Some((r.spaces, r.combined)),
        extraction: r.extraction,
        bar_like: r.shape.bar_like,
        outcome,
        command,
        pulse_us: step.pulse_us,
        filled: lp.filled,
        next_slot: lp.next as u32,
        window: lp.window.iter().map(|&v| v as u32).collect(),
        prev_error: law.prev_error.unwrap_or(0) as u32,
        prev_valid: law.prev_error.is_some(),
        integral: law.integral as u32,
        led_found,
        led_error,
    }
}

/// What the chip must do with a stream of frames with faults in it.
#[derive(Debug, Clone)]
pub struct FaultExpectations {
    /// The frames that yield a result: their index in the stream and the
    /// model's record.
    pub results: Vec<(usize, FrameRecord)>,
    /// The frames the front half aborts, in order.
    pub aborts: Vec<usize>,
    /// Per frame of the stream: its video output, where it is compared.
    pub video: Vec<Option<Vec<[u8; 3]>>>,
    /// Per frame, with `video.dvi`: the DVI output's picture of it (drawn
    /// with the same detection), where the frame is whole; a frame cut
    /// short is never shown.
    pub dvi: Vec<Option<Vec<[u8; 3]>>>,
}

/// The model through a stream of `frames` with `plan`'s faults (one entry
/// per frame, as `faults::plan` makes): a faulty frame yields a result only
/// when its effect says so; a reset starts the model afresh; the error LED
/// after a frame is on when the frame before it was faulty in a way that
/// lights it. The video of frame i is drawn with the last result before it.
pub fn fault_expectations(
    p: &Params,
    frames: &[Frame],
    plan: &[Option<Fault>],
) -> FaultExpectations {
    let mut detector = Detector::new(p, Mode::Split);
    let mut out = FaultExpectations {
        results: vec![],
        aborts: vec![],
        video: vec![],
        dvi: vec![],
    };
    let mut drawn = Extraction::default();
    let mut error_before = false;
    for (i, frame) in frames.iter().enumerate() {
        let effect = plan.get(i).copied().flatten().map(|f| f.effect(p));
        let video_on = effect.is_none_or(|e| e.video_intact());
        out.video
            .push(video_on.then(|| overlay_pixels(p, frame, detector.y_threshold.value, &drawn)));
        out.dvi.push(
            (video_on && p.video.dvi)
                .then(|| dvi_pixels(p, frame, detector.y_threshold.value, &drawn)),
        );
        if effect.is_none_or(|e| e.has_result()) {
            let r = record(&mut detector, frame, error_before);
            drawn = r.shown(p);
            out.results.push((i, r));
        }
        if effect.is_some_and(|e| e.aborts()) {
            out.aborts.push(i);
        }
        if effect == Some(Effect::Reset) {
            detector = Detector::new(p, Mode::Split);
        }
        error_before = effect.is_some_and(|e| e.lights_error());
    }
    out
}

/// A frame's video output at the pins' width, drawn with `drawn` and the
/// frame's binarizer threshold.
fn overlay_pixels(p: &Params, frame: &Frame, y_threshold: u32, drawn: &Extraction) -> Vec<[u8; 3]> {
    let shift = 8 - p.video.color_bits;
    video_pixels(p, frame, y_threshold, drawn)
        .into_iter()
        .map(|px| px.map(|c| c >> shift))
        .collect()
}

/// Every pixel of the video output per frame, RGB at the pins' width
/// (`video.color_bits`): frame i drawn with the detection of frame i − 1
/// (handed to the camera clock in the blanking, taken at the frame's first
/// pixel), none on the first; object pixels with the frame's own threshold.
pub fn video_expectations(
    p: &Params,
    frames: &[Frame],
    records: &[FrameRecord],
) -> Vec<Vec<[u8; 3]>> {
    frames
        .iter()
        .enumerate()
        .map(|(i, frame)| {
            let drawn = match i {
                0 => Extraction::default(),
                _ => records[i - 1].shown(p),
            };
            overlay_pixels(p, frame, records[i].y_threshold, &drawn)
        })
        .collect()
}

/// The first difference between a frame's video output and the model's.
pub fn video_difference(p: &Params, want: &[[u8; 3]], got: &[[u8; 3]]) -> Option<String> {
    if let Some(i) = (0..want.len().min(got.len())).find(|&i| want[i] != got[i]) {
        let w = p.frame.width as usize;
        return Some(format!(
            "video pixel ({}, {}): hardware {:?}, model {:?}",
            i % w,
            i / w,
            got[i],
            want[i]
        ));
    }
    (want.len() != got.len())
        .then(|| format!("video: hardware {} pixels, model {}", got.len(), want.len()))
}

/// The stage of the chip a field is compared at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// The combined space and its maximum are ready.
    HoughResult,
    /// The extractor is done.
    Extraction,
    /// The yaw control is done.
    YawControl,
}

/// When a field means something (judged on the observed record).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum When {
    Always,
    /// The extraction found a bar.
    Found,
    /// The yaw control's outcome is a command.
    Command,
}

/// A compared value of a frame's record.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    YThreshold,
    InnerObjects,
    Refusal,
    MaxVote,
    Found,
    IndexQ,
    RhoQ,
    Length,
    Rows,
    BarLike,
    Outcome,
    Command,
    PulseUs,
    Filled,
    NextSlot,
    Window(usize),
    PrevError,
    PrevValid,
    Integral,
    LedFound,
    LedError,
}

impl Field {
    pub fn name(self) -> &'static str {
        match self {
            Field::YThreshold => "binarizer threshold",
            Field::InnerObjects => "inner object pixels",
            Field::Refusal => "refusal",
            Field::MaxVote => "maximum vote",
            Field::Found => "extraction found",
            Field::IndexQ => "extraction index_q",
            Field::RhoQ => "extraction rho_q",
            Field::Length => "extraction length",
            Field::Rows => "extraction rows",
            Field::BarLike => "shape bar-like",
            Field::Outcome => "filter outcome",
            Field::Command => "filter command",
            Field::PulseUs => "yaw pulse us",
            Field::Filled => "filter filled",
            Field::NextSlot => "filter next slot",
            Field::Window(_) => "filter window",
            Field::PrevError => "yaw last error",
            Field::PrevValid => "yaw last error valid",
            Field::Integral => "yaw integral",
            Field::LedFound => "led found",
            Field::LedError => "led error",
        }
    }

    /// The slot for a window field, else 0 (for messages).
    pub fn index(self) -> usize {
        match self {
            Field::Window(i) => i,
            _ => 0,
        }
    }

    pub fn stage(self) -> Stage {
        match self {
            Field::YThreshold | Field::InnerObjects | Field::Refusal | Field::MaxVote => {
                Stage::HoughResult
            }
            Field::Found | Field::IndexQ | Field::RhoQ | Field::Length | Field::Rows => {
                Stage::Extraction
            }
            _ => Stage::YawControl,
        }
    }

    pub fn when(self) -> When {
        match self {
            Field::IndexQ | Field::RhoQ | Field::Length | Field::Rows => When::Found,
            Field::Command => When::Command,
            _ => When::Always,
        }
    }
}

/// Every compared field, in the order of a record (the testbench's record file).
pub fn record_fields(p: &Params) -> Vec<Field> {
    let mut f = vec![
        Field::YThreshold,
        Field::InnerObjects,
        Field::Refusal,
        Field::MaxVote,
        Field::Found,
        Field::IndexQ,
        Field::RhoQ,
        Field::Length,
        Field::Rows,
        Field::BarLike,
        Field::Outcome,
        Field::Command,
        Field::PulseUs,
        Field::Filled,
        Field::NextSlot,
    ];
    f.extend((0..p.filter.window as usize).map(Field::Window));
    f.extend([
        Field::PrevError,
        Field::PrevValid,
        Field::Integral,
        Field::LedFound,
        Field::LedError,
    ]);
    f
}

impl FrameRecord {
    /// The extraction as the overlay and the telemetry show it: none when
    /// the frame was refused or (with the check on) the band not bar-like.
    pub fn shown(&self, p: &Params) -> Extraction {
        let mut e = self.extraction;
        e.found &= self.refusal == 0 && (self.bar_like || !p.extract.shape_check);
        e
    }

    /// A field's value as the hardware's register holds it (ρ as 16-bit
    /// two's complement).
    pub fn get(&self, f: Field) -> u64 {
        let x = &self.extraction;
        match f {
            Field::YThreshold => self.y_threshold as u64,
            Field::InnerObjects => self.inner_objects as u64,
            Field::Refusal => self.refusal as u64,
            Field::MaxVote => self.max_vote as u64,
            Field::Found => x.found as u64,
            Field::IndexQ => x.index_q as u64,
            Field::RhoQ => (x.rho_q as u16) as u64,
            Field::Length => x.length as u64,
            Field::Rows => x.rows as u64,
            Field::BarLike => self.bar_like as u64,
            Field::Outcome => self.outcome as u64,
            Field::Command => self.command as u64,
            Field::PulseUs => self.pulse_us as u64,
            Field::Filled => self.filled as u64,
            Field::NextSlot => self.next_slot as u64,
            Field::Window(i) => self.window.get(i).copied().unwrap_or(0) as u64,
            Field::PrevError => self.prev_error as u64,
            Field::PrevValid => self.prev_valid as u64,
            Field::Integral => self.integral as u64,
            Field::LedFound => self.led_found as u64,
            Field::LedError => self.led_error as u64,
        }
    }

    fn applies(&self, when: When) -> bool {
        match when {
            When::Always => true,
            When::Found => self.extraction.found,
            When::Command => self.outcome == OUTCOME_COMMAND,
        }
    }

    /// The record's spaces as the Hough banks hold them: slice-major, each
    /// bank in `cell_address` order; (voted inner and outer, after addition
    /// and suppression: the inner votes kept, the combined in the outer cells).
    pub fn bank_words(&self, p: &Params) -> Option<(Vec<u16>, Vec<u16>)> {
        let (spaces, combined) = self.spaces.as_ref()?;
        let (half, bins) = (p.half_angles(), p.rho_bins());
        let mut raw = vec![0u16; half * BANK_WORDS];
        let mut comb = vec![0u16; half * BANK_WORDS];
        for n in 0..p.angles() {
            let (slice, upper) = (n % half, n >= half);
            for b in 0..bins {
                let at = |outer| slice * BANK_WORDS + cell_address(upper, outer, b);
                raw[at(false)] = spaces.inner.cells[n * bins + b];
                raw[at(true)] = spaces.outer.cells[n * bins + b];
                comb[at(false)] = spaces.inner.cells[n * bins + b];
                comb[at(true)] = combined.space.cells[n * bins + b] as u16;
            }
        }
        Some((raw, comb))
    }
}

/// The first stage where a run's record `got` differs from the model's
/// `want`: the Hough spaces cell by cell (when the run observed them), then
/// the fields in record order.
pub fn first_difference(p: &Params, want: &FrameRecord, got: &FrameRecord) -> Option<String> {
    if let (Some((ws, wc)), Some((gs, gc))) = (&want.spaces, &got.spaces) {
        let bins = p.rho_bins();
        for n in 0..p.angles() {
            for b in 0..bins {
                let cell = n * bins + b;
                for (what, area, g, w) in [
                    (
                        "Hough space",
                        "inner",
                        gs.inner.cells[cell] as u32,
                        ws.inner.cells[cell] as u32,
                    ),
                    (
                        "Hough space",
                        "outer",
                        gs.outer.cells[cell] as u32,
                        ws.outer.cells[cell] as u32,
                    ),
                    (
                        "combined space",
                        "inner",
                        gc.space.cells[cell],
                        wc.space.cells[cell],
                    ),
                ] {
                    if g != w {
                        return Some(format!(
                            "{what} angle {n} {area} bin {b}: hardware {g}, model {w}"
                        ));
                    }
                }
            }
        }
    }
    record_fields(p)
        .into_iter()
        .filter(|f| got.applies(f.when()))
        .find(|&f| got.get(f) != want.get(f))
        .map(|f| {
            format!(
                "{} {}: hardware {}, model {}",
                f.name(),
                f.index(),
                got.get(f),
                want.get(f)
            )
        })
}

/// A pulse measured on the PWM pin.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Pulse {
    /// System clock cycle of its rising edge.
    pub start: u64,
    pub width_us: u32,
    /// The chip was in automatic mode when it began.
    pub auto: bool,
}

/// A receiver channel as the chip's capture holds it at `t_ps`: the width of
/// the last pulse that ended, when that pulse was well formed and ended at
/// most `rc.timeout_ms` ago; else nothing (lost, malformed, never seen).
pub fn captured(p: &Params, train: &RcTrain, t_ps: u64) -> Option<u32> {
    let us = 1_000_000u64;
    // The pulses are in order and do not overlap, so their ends are sorted.
    let ended = train
        .0
        .partition_point(|&(start, w)| start + w as u64 * us < t_ps);
    let (start, w) = *train.0.get(ended.checked_sub(1)?)?;
    let end = start + w as u64 * us;
    let good = (p.rc.valid_min_us..=p.rc.valid_max_us).contains(&w);
    (good && t_ps - end <= p.rc.timeout_ms as u64 * 1000 * us).then_some(w)
}

/// What the chip's PWM unit chooses for one PWM frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PwmFrame {
    /// Automatic yaw (the trigger valid and at least `rc.trigger_on_us`).
    pub auto: bool,
    /// The width in manual mode: the manual channel's, or T_stable without one.
    pub manual_us: u32,
}

/// PWM frame j begins at `origin_ps` + (j + 1)·`pwm.period_us` (the unit
/// counts from reset); the receiver's state then decides each one.
pub fn pwm_frames(p: &Params, receiver: &Receiver, origin_ps: u64, count: usize) -> Vec<PwmFrame> {
    (0..count as u64)
        .map(|j| {
            let t = origin_ps + (j + 1) * p.pwm.period_us as u64 * 1_000_000;
            PwmFrame {
                auto: captured(p, &receiver.trigger, t).is_some_and(|w| w >= p.rc.trigger_on_us),
                manual_us: captured(p, &receiver.manual, t).unwrap_or(p.pwm.stable_us),
            }
        })
        .collect()
}

/// Every pulse on the pin, in order, one per PWM frame (`frames[j]` for the
/// j-th pulse, a PWM frame apart): its mode as `frames` says, and its width
/// the command in force when it began in automatic mode (`pwm.stable_us`
/// before the first frame's update, `updates[i]`: the cycle frame i's yaw
/// control finished), the manual width in manual mode. Returns (frame in
/// force, or None before the first; the difference) per bad pulse.
pub fn pulse_differences(
    p: &Params,
    want: &[FrameRecord],
    updates: &[u64],
    pulses: &[Pulse],
    frames: &[PwmFrame],
) -> Vec<(Option<usize>, String)> {
    let mut out = vec![];
    let period = p.pwm.period_us as u64 * (p.clock.system_hz as u64 / 1_000_000);
    for (j, pulse) in pulses.iter().enumerate() {
        let frame = updates.iter().rposition(|&u| u < pulse.start);
        let mut bad = |what: String| {
            out.push((
                frame,
                format!("pwm pulse {j} at cycle {}: {what}", pulse.start),
            ))
        };
        if j > 0 && pulse.start - pulses[j - 1].start != period {
            bad(format!(
                "began {} cycles after the one before, not one PWM frame ({period})",
                pulse.start - pulses[j - 1].start
            ));
            continue;
        }
        let Some(f) = frames.get(j) else {
            continue;
        };
        if pulse.auto != f.auto {
            let mode = |a: bool| if a { "automatic" } else { "manual" };
            bad(format!(
                "hardware {}, model {}",
                mode(pulse.auto),
                mode(f.auto)
            ));
            continue;
        }
        let expected = if f.auto {
            match frame {
                None => p.pwm.stable_us,
                Some(i) => match want.get(i) {
                    Some(r) => r.pulse_us,
                    None => continue,
                },
            }
        } else {
            f.manual_us
        };
        if pulse.width_us != expected {
            bad(format!(
                "hardware {} us, model {expected} us",
                pulse.width_us
            ));
        }
    }
    out
}
