//! `perch accuracy --rendered`: the model judged the chip's way on scenes a
//! renderer made (`scripts/render-scenes.sh`), in shards whose verdicts one
//! command merges.

use anyhow::{bail, Context, Result};
use perch_hdl::{LensModel, LensParams, Params};
use perch_sim::rendered::{self, Verdict};
use std::io::Write;
use std::path::Path;

/// A shard K of N (1-based): the scenes whose seed s has s mod N = K − 1
/// (the renderer's shards, `scripts/render_scenes.py --shard`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub k: usize,
    pub n: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("shard {s:?}: expected K/N with 1 <= K <= N (e.g. 2/8)");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (k.parse().map_err(|_| bad())?, n.parse().map_err(|_| bad())?);
        if k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
}

/// Judge the scenes of `dir` in `shard` (all of them by default).
/// A scene rendered through a lens other than the configuration's is
/// judged all the same (without `[lens]` it is the broken twin), with a
/// note on standard error, once per folder.
pub fn judge_dir(params: &Params, dir: &Path, shard: Shard) -> Result<Vec<Verdict>> {
    let mut verdicts = vec![];
    let mut noted = false;
    for name in rendered::names(dir)? {
        if rendered::seed_of(dir, &name)? % shard.n as u64 == shard.k as u64 - 1 {
            let scene = rendered::load(params, dir, &name)?;
            if !noted {
                if let Some(note) = lens_note(params, &scene) {
                    eprintln!("perch accuracy: note: {}: {note}", dir.display());
                    noted = true;
                }
            }
            verdicts.push(rendered::judge(params, &scene));
        }
    }
    Ok(verdicts)
}

/// What to say when the scene's lens is not the configuration's.
fn lens_note(params: &Params, scene: &rendered::RenderedScene) -> Option<String> {
    let none = LensParams::default();
    let rendered = scene.lens.as_ref().unwrap_or(&none);
    let configured = &params.lens;
    let same = rendered.model == configured.model
        && (rendered.is_none()
            || (
                rendered.fx,
                rendered.fy,
                rendered.cx,
                rendered.cy,
                &rendered.dist,
            ) == (
                configured.fx,
                configured.fy,
                configured.cx,
                configured.cy,
                &configured.dist,
            ));
    let describe = |l: &LensParams| match l.model {
        LensModel::None => "an undistorted pinhole view (`model = \"none\"`)".to_string(),
        m => format!(
            "a {} lens (fx {}, fy {}, cx {}, cy {}, dist {:?})",
            if m == LensModel::Pinhole {
                "pinhole"
            } else {
                "fisheye"
            },
            l.fx,
            l.fy,
            l.cx,
            l.cy,
            l.dist
        ),
    };
    (!same).then(|| {
        format!(
            "{} was rendered through {}; the configuration's [lens] is {}: judged with the configuration's",
            scene.name,
            describe(rendered),
            describe(configured)
        )
    })
}

/// The verdicts as JSON lines.
pub fn write_verdicts(path: &Path, verdicts: &[Verdict]) -> Result<()> {
    let mut f = std::io::BufWriter::new(
        std::fs::File::create(path)
            .with_context(|| format!("{}: cannot create", path.display()))?,
    );
    for v in verdicts {
        writeln!(f, "{}", serde_json::to_string(v)?)?;
    }
    Ok(f.flush()?)
}

/// Verdict files of several shards, merged (a scene judged twice is refused).
pub fn merge(files: &[std::path::PathBuf]) -> Result<Vec<Verdict>> {
    let mut all: Vec<Verdict> = vec![];
    for file in files {
        let text = std::fs::read_to_string(file)
            .with_context(|| format!("{}: cannot read", file.display()))?;
        for (i, line) in text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty())
        {
            let v: Verdict = serde_json::from_str(line)
                .with_context(|| format!("{}:{}: not a verdict line", file.display(), i + 1))?;
            all.push(v);
        }
    }
    all.sort_by(|a, b| a.name.cmp(&b.name));
    if let Some(w) = all.windows(2).find(|w| w[0].name == w[1].name) {
        bail!(
            "scene {} is in more than one verdict file (overlapping shards?)",
            w[0].name
        );
    }
    Ok(all)
}

/// The table of the verdicts, and the wrong scenes by name.
pub fn report(verdicts: &[Verdict]) -> String {
    let mut out = rendered::table(&rendered::tally(verdicts));
    out += "\n";
    out += &rendered::contrast_table(verdicts);
    let wrong: Vec<String> = verdicts
        .iter()
        .filter(|v| !v.correct)
        .map(|v| match (&v.refused, v.found) {
            (Some(r), _) => format!("{} (refused: {r})", v.name),
            (None, Some((t, r))) => format!("{} (found θ {t:.1}°, ρ {r:.1} px)", v.name),
            (None, None) => format!("{} (no bar)", v.name),
        })
        .collect();
    if !wrong.is_empty() {
        out += &format!("\nwrong: {}\n", wrong.join(", "));
    }
    out
}
