//! Where to correct a wide lens (issue 39): painted scenes seen through a
//! strong barrel lens and a 120° fisheye, judged the chip's way with the
//! distortion not corrected, corrected at each pixel's position before it
//! votes (perch's), on the extracted line afterwards, and on a remapped
//! frame. `cargo run --release -p perch-sim --example lens_corrections -- N FIRST`
//! (N scenes of each kind from seed FIRST).
use perch_sim::lensed::{judge_through_lens, wide_lenses, Correction};
use perch_sim::scene::SceneKind;

fn main() {
    let args: Vec<u64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    let (n, first) = (
        args.first().copied().unwrap_or(3),
        args.get(1).copied().unwrap_or(1),
    );
    let kinds: Vec<SceneKind> = SceneKind::ALL
        .into_iter()
        .filter(|k| *k != SceneKind::LightingChange)
        .collect();
    for (name, p) in &wide_lenses() {
        for c in Correction::ALL {
            let mut right = 0;
            let mut wrong = vec![];
            for &k in &kinds {
                for seed in first..first + n {
                    if judge_through_lens(p, k, seed, c) {
                        right += 1;
                    } else {
                        wrong.push(format!("{}:{seed}", k.cli_name()));
                    }
                }
            }
            let total = kinds.len() as u64 * n;
            println!("{name}: {}: {right}/{total} wrong {:?}", c.name(), wrong);
        }
    }
}
