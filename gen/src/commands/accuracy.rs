//! `perch accuracy`: the detector judged on painted scenes with ground
//! truth (the tuning seeds, or the judging split), or on rendered scenes
//! in shards (`bench::accuracy`).

use crate::bench::accuracy::{judge_dir, merge, report, write_verdicts, Shard};
use anyhow::Result;
use perch_hdl::{Params, ThresholdMode};
use perch_sim::accuracy;
use perch_sim::model::Mode;
use perch_sim::scene::SceneKind;
use std::ops::Range;
use std::path::PathBuf;

/// Which scenes `perch accuracy` judges.
#[derive(Clone, Debug)]
pub enum Scenes {
    /// Painted scenes of every kind, these seeds.
    Painted(Range<u64>),
    /// A folder of rendered scenes, one shard, each verdict also written
    /// as a JSON line to the file given.
    Rendered {
        dir: PathBuf,
        shard: Shard,
        verdicts: Option<PathBuf>,
    },
    /// The verdict files of shards, merged.
    Merged(Vec<PathBuf>),
}

/// `perch accuracy`: the table printed.
pub fn run(params: &Params, scenes: &Scenes) -> Result<()> {
    match scenes {
        Scenes::Merged(files) => print!("{}", report(&merge(files)?)),
        Scenes::Rendered {
            dir,
            shard,
            verdicts,
        } => {
            let v = judge_dir(params, dir, *shard)?;
            if let Some(path) = verdicts {
                write_verdicts(path, &v)?;
            }
            print!("{}", report(&v));
        }
        Scenes::Painted(seeds) if !params.lens.is_none() => {
            print!("{}", lens_table(params, seeds.clone()))
        }
        Scenes::Painted(seeds) => print!("{}", accuracy_table(params, seeds.clone())),
    }
    Ok(())
}

/// With `[lens]`: the painted scenes seen through the lens (the truth the
/// pinhole view's), judged the chip's way with the lens corrected at each
/// pixel's position, and without (the lens ignored: the broken twin). The
/// lighting change is left out (its frame before is another scene's).
pub fn lens_table(params: &Params, seeds: Range<u64>) -> String {
    use perch_sim::lensed::{score_through_lens, Correction};
    let kinds: Vec<SceneKind> = SceneKind::ALL
        .into_iter()
        .filter(|&k| k != SceneKind::LightingChange)
        .collect();
    let with = score_through_lens(params, seeds.clone(), &kinds, Correction::Positions);
    let without = score_through_lens(params, seeds, &kinds, Correction::None);
    accuracy::table(&[
        ("through the lens, with [lens] (the chip's way)", &with),
        ("the same without [lens]", &without),
    ])
}

/// The painted scenes' table: the configuration's detector judged the chip's way
/// (bold), the same on each image on its own, with the other threshold
/// mode, tip-only (no whole-shape check, raw votes: the paper's extraction)
/// and the whole-image comparison (static).
pub fn accuracy_table(params: &Params, seeds: Range<u64>) -> String {
    let with = |mode: ThresholdMode| {
        let mut p = params.clone();
        p.binarize.mode = mode;
        p
    };
    let (name, other, other_name) = match params.binarize.mode {
        ThresholdMode::Otsu => (
            "Otsu (this configuration)",
            ThresholdMode::Static,
            "static threshold",
        ),
        ThresholdMode::Static => ("static (this configuration)", ThresholdMode::Otsu, "Otsu"),
    };
    let mut tip_only = params.clone();
    tip_only.extract.shape_check = false;
    tip_only.extract.chord_normalize = false;
    let kinds = &SceneKind::ALL;
    use accuracy::Judging::ChipWay;
    use accuracy::Judging::Own;
    let chip_way =
        |p: &Params, mode: Mode| accuracy::score_seeds(p, seeds.clone(), mode, kinds, ChipWay);
    let this = chip_way(params, Mode::Split);
    let own = accuracy::score_seeds(params, seeds.clone(), Mode::Split, kinds, Own);
    let alt = chip_way(&with(other), Mode::Split);
    let tip = chip_way(&tip_only, Mode::Split);
    let whole = chip_way(&with(ThresholdMode::Static), Mode::Whole);
    accuracy::table(&[
        (name, &this),
        ("the same, each image on its own", &own),
        (other_name, &alt),
        ("tip-only, raw votes", &tip),
        ("whole image, static", &whole),
    ])
}
