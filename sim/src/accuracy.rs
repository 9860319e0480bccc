//! Accuracy of the detector on synthesized scenes with ground truth.

use crate::model::{geometry, process_frame, Mode};
use crate::scene::{synthesize, SceneKind};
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

/// Is the model's answer on this scene correct?
pub fn judge(params: &Params, scene: &crate::scene::Scene, mode: Mode) -> bool {
    let r = process_frame(params, &scene.frame, mode);
    match (scene.truth, geometry(params, &r.extraction)) {
        (None, None) => true,
        (Some(bar), Some(g)) => bar.matches(g.theta_deg, g.rho_px, THETA_TOL_DEG, RHO_TOL_PX),
        _ => false,
    }
}

/// Score `per_kind` scenes of each kind (seeds 0..per_kind).
pub fn score(params: &Params, per_kind: usize, mode: Mode, kinds: &[SceneKind]) -> Vec<KindScore> {
    kinds
        .iter()
        .map(|&kind| {
            let mut s = KindScore {
                kind,
                scenes: per_kind,
                correct: 0,
                wrong_seeds: vec![],
            };
            for seed in 0..per_kind as u64 {
                if judge(params, &synthesize(params, kind, seed), mode) {
                    s.correct += 1;
                } else {
                    s.wrong_seeds.push(seed);
                }
            }
            s
        })
        .collect()
}

/// A Markdown table of split-mode and whole-image scores side by side.
pub fn table(split: &[KindScore], whole: &[KindScore]) -> String {
    let mut out = String::from(
        "| scene kind | scenes | split (perch) | whole image |\n|---|---:|---:|---:|\n",
    );
    let pct = |c: usize, n: usize| 100.0 * c as f64 / n.max(1) as f64;
    for (s, w) in split.iter().zip(whole) {
        out += &format!(
            "| {} | {} | {} ({:.0}%) | {} ({:.0}%) |\n",
            s.kind.name(),
            s.scenes,
            s.correct,
            pct(s.correct, s.scenes),
            w.correct,
            pct(w.correct, w.scenes)
        );
    }
    let total = |v: &[KindScore]| {
        (
            v.iter().map(|s| s.correct).sum::<usize>(),
            v.iter().map(|s| s.scenes).sum::<usize>(),
        )
    };
    let (sc, sn) = total(split);
    let (wc, wn) = total(whole);
    out += &format!(
        "| **all** | {sn} | **{sc} ({:.1}%)** | {wc} ({:.1}%) |\n",
        pct(sc, sn),
        pct(wc, wn)
    );
    out
}
