//! `perch accuracy --rendered`: the model judged the chip's way on scenes a
//! renderer made (`scripts/render-scenes.sh`), in shards whose verdicts one
//! command merges.

use anyhow::{bail, Context, Result};
use perch_hdl::Params;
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
pub fn judge_dir(params: &Params, dir: &Path, shard: Shard) -> Result<Vec<Verdict>> {
    let mut verdicts = vec![];
    for name in rendered::names(dir)? {
        if rendered::seed_of(dir, &name)? % shard.n as u64 == shard.k as u64 - 1 {
            verdicts.push(rendered::judge(
                params,
                &rendered::load(params, dir, &name)?,
            ));
        }
    }
    Ok(verdicts)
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
