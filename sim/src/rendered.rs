//! Scenes perch did not paint: frames rendered by Blender's Cycles path
//! tracer (`scripts/render_scenes.py`), each with the frame before it and its
//! truth from the geometry, judged the chip's way.
//!
//! A scene is three files in one folder: `NAME.png` (the judged frame),
//! `NAME.prev.png` (the same view with its own noise: the frame whose
//! threshold the chip binarizes it with) and `NAME.json` (the renderer's
//! description; `kind`, `seed` and `truth` are read here, `truth` null for a
//! negative, and `lens` when the frame was rendered through one: the truth
//! is then what the pinhole camera with the lens's fx, fy, cx, cy sees).

use crate::accuracy::{RHO_TOL_PX, THETA_TOL_DEG};
use crate::frame::Frame;
use crate::model::binarize::is_inner;
use crate::model::{geometry, Detector, Mode};
use crate::scene::Bar;
use perch_hdl::{LensParams, Params};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

/// Seeds below this are the tuning split of every rendered kind; the rest
/// the judging split (never used to choose a rule, a fraction or a limit).
pub const JUDGE_FROM_SEED: u64 = 16;

/// Which split a scene belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Split {
    Tuning,
    Judging,
}

impl Split {
    pub fn of_seed(seed: u64) -> Split {
        if seed < JUDGE_FROM_SEED {
            Split::Tuning
        } else {
            Split::Judging
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Split::Tuning => "tuning",
            Split::Judging => "judging",
        }
    }
}

#[derive(Debug, Deserialize)]
struct Description {
    kind: String,
    seed: u64,
    truth: Option<Truth>,
    #[serde(default)]
    lens: Option<LensParams>,
}

#[derive(Debug, Deserialize)]
struct Truth {
    theta_deg: f64,
    rho_px: f64,
    diameter_px: f64,
}

/// One rendered scene, loaded.
#[derive(Debug, Clone)]
pub struct RenderedScene {
    pub name: String,
    pub kind: String,
    pub seed: u64,
    pub frame: Frame,
    pub prev: Frame,
    pub truth: Option<Bar>,
    /// The lens the frames were rendered through, if any (its `grid_px`
    /// the default: a rendering has no grid).
    pub lens: Option<LensParams>,
}

impl RenderedScene {
    pub fn split(&self) -> Split {
        Split::of_seed(self.seed)
    }
}

/// Why a folder of rendered scenes could not be read.
#[derive(Debug)]
pub enum RenderedError {
    Folder { dir: String, message: String },
    Description { file: String, message: String },
    Frame(crate::frame::FrameError),
    Empty { dir: String },
}

impl fmt::Display for RenderedError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderedError::Folder { dir, message } => write!(f, "{dir}: cannot list: {message}"),
            RenderedError::Description { file, message } => {
                write!(f, "{file}: not a rendered scene's description: {message}")
            }
            RenderedError::Frame(e) => write!(f, "{e}"),
            RenderedError::Empty { dir } => write!(
                f,
                "{dir}: no rendered scenes (NAME.json with NAME.png and NAME.prev.png; scripts/render-scenes.sh makes them)"
            ),
        }
    }
}

impl std::error::Error for RenderedError {}

/// The names (NAME of NAME.json) of the scenes in `dir`, sorted.
pub fn names(dir: &Path) -> Result<Vec<String>, RenderedError> {
    let folder = |e: std::io::Error| RenderedError::Folder {
        dir: dir.display().to_string(),
        message: e.to_string(),
    };
    let mut names = vec![];
    for entry in std::fs::read_dir(dir).map_err(folder)? {
        let path = entry.map_err(folder)?.path();
        if path.extension().is_some_and(|e| e == "json") {
            if let Some(stem) = path.file_stem() {
                names.push(stem.to_string_lossy().into_owned());
            }
        }
    }
    names.sort();
    if names.is_empty() {
        return Err(RenderedError::Empty {
            dir: dir.display().to_string(),
        });
    }
    Ok(names)
}

fn describe(dir: &Path, name: &str) -> Result<Description, RenderedError> {
    let json = dir.join(format!("{name}.json"));
    let bad = |message: String| RenderedError::Description {
        file: json.display().to_string(),
        message,
    };
    let text = std::fs::read_to_string(&json).map_err(|e| bad(e.to_string()))?;
    serde_json::from_str(&text).map_err(|e| bad(e.to_string()))
}

/// The seed of scene `name` of `dir` (its description alone is read):
/// shard K of N holds the seeds s with s mod N = K − 1, as the renderer's.
pub fn seed_of(dir: &Path, name: &str) -> Result<u64, RenderedError> {
    Ok(describe(dir, name)?.seed)
}

/// Load scene `name` of `dir`.
pub fn load(params: &Params, dir: &Path, name: &str) -> Result<RenderedScene, RenderedError> {
    let file = |ext: &str| -> PathBuf { dir.join(format!("{name}.{ext}")) };
    let d = describe(dir, name)?;
    if let Some(lens) = &d.lens {
        // A lens the chip's configuration would refuse is no scene's.
        let mut p = params.clone();
        p.lens = lens.clone();
        p.validate().map_err(|e| RenderedError::Description {
            file: file("json").display().to_string(),
            message: format!("its lens: {e}"),
        })?;
    }
    let frame = Frame::load(&file("png"), params).map_err(RenderedError::Frame)?;
    let prev = Frame::load(&file("prev.png"), params).map_err(RenderedError::Frame)?;
    Ok(RenderedScene {
        name: name.to_string(),
        kind: d.kind,
        seed: d.seed,
        frame,
        prev,
        truth: d.truth.map(|t| Bar {
            theta_deg: t.theta_deg,
            rho_px: t.rho_px,
            diameter_px: t.diameter_px,
        }),
        lens: d.lens,
    })
}

/// What the model said of one rendered scene, the chip's way (a JSON line
/// of `perch accuracy --rendered --verdicts`, merged by `--merge`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    pub name: String,
    pub kind: String,
    pub split: Split,
    pub correct: bool,
    /// The bar the model reported (θ°, ρ px), if any.
    pub found: Option<(f64, f64)>,
    /// The frame's refusal, if it was refused.
    pub refused: Option<String>,
    pub negative: bool,
    /// The bar's contrast with the sky beside it (`contrast`); none for a
    /// negative.
    #[serde(default)]
    pub contrast: Option<f64>,
}

/// Bars whose contrast is below this are darker than the sky beside them
/// by at least a fifth: what a detector that marks the pixels darker than
/// the sky can see. A class of the scenes, for reporting (not a rule of the
/// detector's).
pub const DARK_BAR_CONTRAST: f64 = 0.8;

/// How far pixel (col, row) of `frame` lies beyond bar `b`'s nearer edge,
/// in pixels (negative inside the bar), in perch's ρ/θ convention.
pub fn beyond_edge(frame: &Frame, b: Bar) -> impl Fn(usize, usize) -> f64 {
    let (w, h) = (frame.width as f64, frame.height as f64);
    let at = beyond_edge_at(b);
    move |col, row| at(col as f64 + 0.5 - w / 2.0, row as f64 + 0.5 - h / 2.0)
}

/// How far the point (x, y) of the view lies beyond bar `b`'s nearer edge.
fn beyond_edge_at(b: Bar) -> impl Fn(f64, f64) -> f64 {
    let (cos, sin) = (
        b.theta_deg.to_radians().cos(),
        b.theta_deg.to_radians().sin(),
    );
    move |x, y| (x * cos + y * sin - b.rho_px).abs() - b.diameter_px / 2.0
}

/// How dark bar `b` is against the sky beside it in the scene's frame: the
/// median Y of its core (more than 1.5 px inside its edges) over the median
/// of the band 4 to 24 px beyond its edges, both inside the inner circle,
/// where the detector looks. Under 1 the bar is darker. A bare metal pipe
/// mirrors the sky (about 1), a sunlit white tube is brighter. Through a
/// lens, each pixel is taken where the pinhole view of the truth has it.
pub fn contrast(params: &Params, scene: &RenderedScene, b: Bar) -> f64 {
    let frame = &scene.frame;
    let beyond = beyond_edge(frame, b);
    let at = beyond_edge_at(b);
    let undistortion = scene
        .lens
        .as_ref()
        .filter(|l| !l.is_none())
        .map(LensParams::undistortion);
    let (w, h) = (frame.width as f64, frame.height as f64);
    let r_i = params.inner_radius() as f64;
    // Beyond the edge, and inside the inner circle, at the pixel's place.
    let place = |col: usize, row: usize| -> Option<f64> {
        let Some(u) = &undistortion else {
            return is_inner(params, col, row).then(|| beyond(col, row));
        };
        let (uu, vv) = u.px(col as f64, row as f64)?;
        let (x, y) = (uu + 0.5 - w / 2.0, vv + 0.5 - h / 2.0);
        (x * x + y * y <= r_i * r_i).then(|| at(x, y))
    };
    let (mut core, mut beside) = (vec![], vec![]);
    for row in 0..frame.height {
        for col in 0..frame.width {
            let Some(beyond_edge) = place(col, row) else {
                continue;
            };
            if beyond_edge < -1.5 {
                core.push(frame.at(col, row));
            } else if (4.0..24.0).contains(&beyond_edge) {
                beside.push(frame.at(col, row));
            }
        }
    }
    let median = |v: &mut Vec<u16>| {
        v.sort_unstable();
        v.get(v.len() / 2).copied().unwrap_or(0) as f64
    };
    median(&mut core) / median(&mut beside).max(1.0)
}

/// The scene the chip's way: a fresh detector takes the frame before, then
/// the judged frame with the threshold that one left.
pub fn judge(params: &Params, scene: &RenderedScene) -> Verdict {
    let mut detector = Detector::new(params, Mode::Split);
    detector.step(&scene.prev);
    let result = detector.step(&scene.frame).frame;
    let reported = result.reported();
    let g = geometry(params, &reported);
    let correct = match (scene.truth, g) {
        (None, None) => true,
        (Some(bar), Some(g)) => bar.matches(g.theta_deg, g.rho_px, THETA_TOL_DEG, RHO_TOL_PX),
        _ => false,
    };
    Verdict {
        name: scene.name.clone(),
        kind: scene.kind.clone(),
        split: scene.split(),
        correct,
        found: g.map(|g| (g.theta_deg, g.rho_px)),
        refused: result.refusal.name().map(str::to_string),
        negative: scene.truth.is_none(),
        contrast: scene.truth.map(|b| contrast(params, scene, b)),
    }
}

/// Correct and total per (kind, split).
pub type Tally = BTreeMap<(String, Split), (usize, usize)>;

pub fn tally(verdicts: &[Verdict]) -> Tally {
    let mut t = Tally::new();
    for v in verdicts {
        let e = t.entry((v.kind.clone(), v.split)).or_default();
        e.0 += v.correct as usize;
        e.1 += 1;
    }
    t
}

/// Correct and total of one split over every kind.
pub fn split_total(t: &Tally, split: Split) -> (usize, usize) {
    t.iter()
        .filter(|((_, s), _)| *s == split)
        .fold((0, 0), |a, (_, &(c, n))| (a.0 + c, a.1 + n))
}

/// A Markdown table: one row per kind, the tuning and judging splits side by side.
pub fn table(t: &Tally) -> String {
    let cell = |v: Option<&(usize, usize)>| match v {
        Some(&(c, n)) => format!("{c}/{n} ({:.0}%)", 100.0 * c as f64 / n.max(1) as f64),
        None => "–".to_string(),
    };
    let mut kinds: Vec<&String> = t.keys().map(|(k, _)| k).collect();
    kinds.dedup();
    let mut out = String::from("| rendered kind | tuning | judging |\n|---|---:|---:|\n");
    for k in kinds {
        out += &format!(
            "| {k} | {} | {} |\n",
            cell(t.get(&(k.clone(), Split::Tuning))),
            cell(t.get(&(k.clone(), Split::Judging)))
        );
    }
    let all = |s| match split_total(t, s) {
        (_, 0) => "–".to_string(),
        (c, n) => format!("**{c}/{n} ({:.1}%)**", 100.0 * c as f64 / n as f64),
    };
    out += &format!(
        "| **all** | {} | {} |\n",
        all(Split::Tuning),
        all(Split::Judging)
    );
    out
}

/// The scenes by what a darkness detector can see: bars darker than the sky
/// beside them (`DARK_BAR_CONTRAST`), bars as bright as it or brighter, and
/// the negatives; correct and total per split.
pub fn contrast_table(verdicts: &[Verdict]) -> String {
    let class = |v: &Verdict| match v.contrast {
        None => "no bar (negatives)",
        Some(c) if c < DARK_BAR_CONTRAST => {
            "bar darker than the sky beside it (contrast under 0.8)"
        }
        Some(_) => "bar as bright as the sky beside it or brighter (0.8 or more)",
    };
    let mut t = Tally::new();
    for v in verdicts {
        let e = t.entry((class(v).to_string(), v.split)).or_default();
        e.0 += v.correct as usize;
        e.1 += 1;
    }
    table(&t).replacen("| rendered kind |", "| rendered scenes |", 1)
}
