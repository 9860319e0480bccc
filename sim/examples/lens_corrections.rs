//! Where to correct a wide lens (issue 39): painted scenes seen through a
//! strong barrel lens and a 120° fisheye, judged the chip's way with the
//! distortion not corrected, corrected at each pixel's position before it
//! votes (perch's), on the extracted line afterwards, and on a remapped
//! frame. `cargo run --release -p perch-sim --example lens_corrections -- N FIRST`
//! (N scenes of each kind from seed FIRST).
use perch_hdl::{LensModel, LensParams, Params};
use perch_sim::lensed::{judge_through_lens, Correction};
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
    let mut barrel = Params::default();
    barrel.lens = LensParams {
        model: LensModel::Pinhole,
        fx: 400.0,
        fy: 402.0,
        cx: 322.5,
        cy: 236.0,
        dist: vec![-0.28, 0.07, 0.0012, -0.0009, -0.006],
        grid_px: 16,
    };
    let mut fisheye = Params::default();
    let f = 320.0 / std::f64::consts::FRAC_PI_3;
    fisheye.lens = LensParams {
        model: LensModel::Fisheye,
        fx: f,
        fy: f,
        cx: 319.0,
        cy: 241.5,
        dist: vec![0.02, -0.004, 0.0008, -0.0001],
        grid_px: 16,
    };
    let kinds: Vec<SceneKind> = SceneKind::ALL
        .into_iter()
        .filter(|k| *k != SceneKind::LightingChange)
        .collect();
    for (name, p) in [("barrel", &barrel), ("fisheye", &fisheye)] {
        p.validate().unwrap();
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
