//! The golden model: the bar detector of the paper, frame at a time, in the
//! integer arithmetic the FPGA computes. Every stage's result is returned so
//! tests can compare the hardware with any of them.

pub mod add_suppress;
pub mod binarize;
pub mod dvi;
pub mod extract;
pub mod fiht2;
pub mod filter;
pub mod hough;
pub mod hough_threshold;
pub mod lens;
pub mod otsu;
pub mod overlay;
pub mod pwm;
pub mod reference;
pub mod shape;
pub mod tip_template;
pub mod tmds;
pub mod video_sync;

use crate::frame::Frame;
use add_suppress::Combined;
use binarize::PixelClass;
use extract::Extraction;
use filter::{FilterOutcome, LowPass};
use hough::HoughSpaces;
use otsu::{Histogram, Threshold};
use perch_hdl::{Params, ThresholdMode, DEG_FRAC, IDX_FRAC};
use pwm::YawLaw;
use shape::Shape;

/// With the paper's inner/outer split, or the whole-image comparison (Fig. 9/10).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Split,
    Whole,
}

/// Why a frame gives no bar whatever its extraction found: the threshold
/// cannot serve it. The chip's `refusal` bits (and telemetry's flags).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Refusal {
    /// The frame was binarized with an untrusted threshold (Otsu's split of
    /// the frame before failed its contrast floor).
    pub untrusted: bool,
    /// More object pixels inside the inner circle than a bar of
    /// `bar_diameter_max` covers (`Params::bar_cover_limit`).
    pub crowded: bool,
}

impl Refusal {
    pub fn any(self) -> bool {
        self.untrusted | self.crowded
    }
    /// As the chip's register holds it: bit 0 untrusted, bit 1 crowded.
    pub fn bits(self) -> u32 {
        self.untrusted as u32 | (self.crowded as u32) << 1
    }
    /// Its name in JSON (`perch detect`, `perch telemetry`); `None` when
    /// the frame was not refused.
    pub fn name(self) -> Option<&'static str> {
        match (self.untrusted, self.crowded) {
            (false, false) => None,
            (true, false) => Some("untrusted-threshold"),
            (false, true) => Some("crowded"),
            (true, true) => Some("untrusted-threshold,crowded"),
        }
    }
}

/// Everything the model computes for one frame, stage by stage.
#[derive(Debug, Clone)]
pub struct FrameResult {
    /// The binarizer's threshold on this frame (Y10: object when below).
    pub y_threshold: u32,
    /// Whether that threshold could be trusted.
    pub trusted: bool,
    /// The threshold the next frame is binarized with: Otsu's of this frame
    /// (or its fallback when Otsu's has none) in Otsu mode, else the static one.
    pub next_threshold: Threshold,
    /// Object pixels inside the inner circle.
    pub inner_objects: u32,
    /// Why the frame gives no bar, if it is refused.
    pub refusal: Refusal,
    pub classes: Vec<PixelClass>,
    pub spaces: HoughSpaces,
    pub combined: Combined,
    pub threshold: u32,
    pub extraction: Extraction,
    /// The whole-shape check of the extraction's band (zero when nothing
    /// was extracted).
    pub shape: Shape,
    /// The extraction passed the whole-shape check (or the check is off).
    pub bar_like: bool,
    /// The extracted angle in Q8 degrees, when found and not refused.
    pub theta_q: Option<i32>,
}

impl FrameResult {
    /// A bar found, bar-like and not refused: what the filter, the LED and
    /// the telemetry see.
    pub fn found(&self) -> bool {
        self.extraction.found && self.bar_like && !self.refusal.any()
    }

    /// The extraction as the chip reports it (LEDs, overlay, telemetry):
    /// not found when the frame was refused.
    pub fn reported(&self) -> Extraction {
        let mut e = self.extraction;
        e.found = self.found();
        e
    }
}

/// The threshold the next frame gets after `frame`.
pub fn next_threshold(params: &Params, frame: &Frame) -> Threshold {
    match params.binarize.mode {
        ThresholdMode::Static => Threshold::configured(params),
        ThresholdMode::Otsu => otsu::next_threshold(params, &Histogram::of(frame)),
    }
}

/// One image on its own: binarized with the static threshold, or in Otsu
/// mode with Otsu's threshold of the image itself (`perch detect` on single
/// images; the chip uses the previous frame's, as `Detector` does).
pub fn process_frame(params: &Params, frame: &Frame, mode: Mode) -> FrameResult {
    let own = next_threshold(params, frame);
    detect(params, frame, mode, own, own)
}

/// Binarize with `y_threshold`, vote, add and suppress (or not), threshold
/// and extract.
pub fn process_frame_at(
    params: &Params,
    frame: &Frame,
    mode: Mode,
    y_threshold: Threshold,
) -> FrameResult {
    detect(
        params,
        frame,
        mode,
        y_threshold,
        next_threshold(params, frame),
    )
}

/// The stages of one frame binarized with `y_threshold`; `next_threshold`
/// is the frame's own (computed once by the callers).
fn detect(
    params: &Params,
    frame: &Frame,
    mode: Mode,
    threshold_in_force: Threshold,
    next_threshold: Threshold,
) -> FrameResult {
    let y_threshold = threshold_in_force.value;
    let classes = binarize::classify(params, frame, y_threshold);
    let inner_objects = classes.iter().filter(|&&c| c == PixelClass::Inner).count() as u32;
    let refusal = Refusal {
        untrusted: !threshold_in_force.trusted,
        crowded: inner_objects > params.bar_cover_limit(),
    };
    let spaces = hough::vote(params, &classes);
    let combined = match mode {
        Mode::Split => add_suppress::add_suppress(params, &spaces),
        Mode::Whole => add_suppress::whole_image(params, &spaces),
    };
    let threshold = hough_threshold::hough_threshold(params, combined.max_vote);
    let extraction = extract::extract(params, &combined, threshold);
    let shape = if extraction.found {
        shape::check(params, &spaces.inner, &extraction)
    } else {
        Shape::default()
    };
    let bar_like = !params.extract.shape_check || shape.bar_like;
    let theta_q = (extraction.found && bar_like && !refusal.any())
        .then(|| pwm::index_to_theta_q(params, extraction.index_q));
    FrameResult {
        y_threshold,
        trusted: threshold_in_force.trusted,
        next_threshold,
        inner_objects,
        refusal,
        classes,
        spaces,
        combined,
        threshold,
        extraction,
        shape,
        bar_like,
        theta_q,
    }
}

/// One frame's outcome including the filter and the yaw pulse.
#[derive(Debug, Clone)]
pub struct Step {
    pub frame: FrameResult,
    pub filter: FilterOutcome,
    pub pulse_us: u32,
}

/// The model across frames: the low-pass filter and the yaw controller carry
/// state from one to the next.
#[derive(Debug, Clone)]
pub struct Detector {
    pub params: Params,
    pub mode: Mode,
    pub filter: LowPass,
    pub law: YawLaw,
    /// The threshold the next frame is binarized with (the configured one first).
    pub y_threshold: Threshold,
}

impl Detector {
    pub fn new(params: &Params, mode: Mode) -> Detector {
        Detector {
            params: params.clone(),
            mode,
            filter: LowPass::new(params),
            law: YawLaw::default(),
            y_threshold: Threshold::configured(params),
        }
    }

    /// The next frame of a sequence, binarized with the threshold the frames
    /// before it left (the static one on the first frame).
    pub fn step(&mut self, frame: &Frame) -> Step {
        let result = process_frame_at(&self.params, frame, self.mode, self.y_threshold);
        self.finish(result)
    }

    /// The filter and the yaw pulse for a processed frame (frames can be
    /// processed on other threads; the filter takes them in order); the
    /// frame's own threshold becomes the next frame's.
    pub fn finish(&mut self, result: FrameResult) -> Step {
        self.y_threshold = result.next_threshold;
        let filter = self.filter.step(&self.params, result.theta_q);
        let pulse_us = self.law.step(&self.params, filter);
        Step {
            frame: result,
            filter,
            pulse_us,
        }
    }
}

/// The extraction in physical units, for people: θ (the normal of the bar's
/// centre line, [0°, 180°)), signed distance and apparent diameter in pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geometry {
    pub theta_deg: f64,
    pub rho_px: f64,
    pub diameter_px: f64,
}

/// θ is the hardware's Q8 angle; ρ and the diameter divide FIHT2's gain out.
pub fn geometry(params: &Params, e: &Extraction) -> Option<Geometry> {
    if !e.found {
        return None;
    }
    let theta_q = pwm::index_to_theta_q(params, e.index_q);
    let n = ((e.index_q + (1 << (IDX_FRAC - 1))) >> IDX_FRAC) as usize % params.angles();
    let g = params.fiht2_gain(n);
    Some(Geometry {
        theta_deg: theta_q as f64 / (1 << DEG_FRAC) as f64,
        rho_px: e.rho_q as f64 / (1 << IDX_FRAC) as f64 / g,
        diameter_px: e.length as f64 / g,
    })
}
