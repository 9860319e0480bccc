//! Accuracy of the detector on synthesized scenes with ground truth.

use crate::model::{geometry, process_frame, Detector, Mode};
use crate::scene::{light_sequence, synthesize, synthesize_pair, Scene, SceneKind};
use perch_hdl::Params;

/// Tolerances of a correct detection.
pub const THETA_TOL_DEG: f64 = 2.0;
pub const RHO_TOL_PX: f64 = 4.0;

/// Per-kind tally.
#[derive(Debug, Clone, PartialEq)]
pub struct KindScore {
    pub kind: SceneKind,
    pub scenes: usize,
    pub correct: usize,
    /// Seeds of the scenes that were wrong (for looking at them).
    pub wrong_seeds: Vec<u64>,
}

/// Is this extraction the right answer for the scene?
fn right(params: &Params, scene: &Scene, e: &crate::model::extract::Extraction) -> bool {
    match (scene.truth, geometry(params, e)) {
        (None, None) => true,
        (Some(bar), Some(g)) => bar.matches(g.theta_deg, g.rho_px, THETA_TOL_DEG, RHO_TOL_PX),
        _ => false,
    }
}

/// Is the model's answer on scene `seed` of `kind` correct? A single scene is
/// one image (in Otsu mode binarized with its own threshold, as `perch
/// detect` does); a lighting-change sequence goes through the detector frame
/// by frame (each frame with the threshold of the one before, as the chip
/// does) and is correct when every frame is.
pub fn judge(params: &Params, kind: SceneKind, seed: u64, mode: Mode) -> bool {
    if kind == SceneKind::LightingChange {
        let mut detector = Detector::new(params, mode);
        return light_sequence(params, seed)
            .iter()
            .all(|scene| right(params, scene, &detector.step(&scene.frame).frame.reported()));
    }
    let scene = synthesize(params, kind, seed);
    right(
        params,
        &scene,
        &process_frame(params, &scene.frame, mode).reported(),
    )
}

/// The chip's way: the scene is the second frame of a pair (the first the
/// same view with its own noise), binarized with the first one's threshold
/// (Otsu's of it, untrusted when its split failed) from a fresh detector.
/// A lighting-change sequence is judged frame by frame as in `judge`.
pub fn judge_chip_way(params: &Params, kind: SceneKind, seed: u64, mode: Mode) -> bool {
    if kind == SceneKind::LightingChange {
        return judge(params, kind, seed, mode);
    }
    let (before, scene) = synthesize_pair(params, kind, seed);
    let mut detector = Detector::new(params, mode);
    detector.step(&before);
    right(
        params,
        &scene,
        &detector.step(&scene.frame).frame.reported(),
    )
}

/// How a scene is judged: on its own (`judge`) or the chip's way.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Judging {
    Own,
    ChipWay,
}

/// Score `per_kind` scenes of each kind (seeds 0..per_kind), each on its own.
pub fn score(params: &Params, per_kind: usize, mode: Mode, kinds: &[SceneKind]) -> Vec<KindScore> {
    score_by(params, per_kind, mode, kinds, Judging::Own)
}

/// Score `per_kind` scenes of each kind, judged as `judging` says.
pub fn score_by(
    params: &Params,
    per_kind: usize,
    mode: Mode,
    kinds: &[SceneKind],
    judging: Judging,
) -> Vec<KindScore> {
    score_seeds(params, 0..per_kind as u64, mode, kinds, judging)
}

/// The painted scenes' judging split starts here: seeds 0.. chose the rules
/// (the tables and tests before issue 35 used seeds 0..50); seeds
/// `JUDGING_SEEDS..` were never looked at while choosing one.
pub const JUDGING_SEEDS: u64 = 1000;

/// Score the scenes of `seeds` of each kind, judged as `judging` says.
pub fn score_seeds(
    params: &Params,
    seeds: std::ops::Range<u64>,
    mode: Mode,
    kinds: &[SceneKind],
    judging: Judging,
) -> Vec<KindScore> {
    let per_kind = (seeds.end - seeds.start) as usize;
    kinds
        .iter()
        .map(|&kind| {
            let mut s = KindScore {
                kind,
                scenes: per_kind,
                correct: 0,
                wrong_seeds: vec![],
            };
            for seed in seeds.clone() {
                let ok = match judging {
                    Judging::Own => judge(params, kind, seed, mode),
                    Judging::ChipWay => judge_chip_way(params, kind, seed, mode),
                };
                if ok {
                    s.correct += 1;
                } else {
                    s.wrong_seeds.push(seed);
                }
            }
            s
        })
        .collect()
}

/// Correct and total over some kinds.
pub fn total(scores: &[KindScore]) -> (usize, usize) {
    (
        scores.iter().map(|s| s.correct).sum(),
        scores.iter().map(|s| s.scenes).sum(),
    )
}

/// A Markdown table of the scores of several detectors side by side (one
/// column per detector, the same kinds in each), the first column in bold.
pub fn table(columns: &[(&str, &[KindScore])]) -> String {
    let pct = |c: usize, n: usize| 100.0 * c as f64 / n.max(1) as f64;
    let mut out = String::from("| scene kind | scenes |");
    for (name, _) in columns {
        out += &format!(" {name} |");
    }
    out += "\n|---|---:|";
    out += &"---:|".repeat(columns.len());
    out += "\n";
    let rows = columns.first().map_or(0, |c| c.1.len());
    for i in 0..rows {
        let first = &columns[0].1[i];
        out += &format!("| {} | {} |", first.kind.name(), first.scenes);
        for (_, scores) in columns {
            let s = &scores[i];
            out += &format!(" {} ({:.0}%) |", s.correct, pct(s.correct, s.scenes));
        }
        out += "\n";
    }
    let (_, n) = total(columns.first().map_or(&[][..], |c| c.1));
    out += &format!("| **all** | {n} |");
    for (i, (_, scores)) in columns.iter().enumerate() {
        let (c, n) = total(scores);
        if i == 0 {
            out += &format!(" **{c} ({:.1}%)** |", pct(c, n));
        } else {
            out += &format!(" {c} ({:.1}%) |", pct(c, n));
        }
    }
    out + "\n"
}
