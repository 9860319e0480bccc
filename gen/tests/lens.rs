//! The lens (issue 39) against OpenCV, from PyPI (the test script installs
//! it): perch's undistortion of pixels over the whole frame equals
//! `cv2.undistortPoints` iterated to convergence (pinhole) and `cv2.fisheye.undistortPoints`
//! within 0.05 px, and a lens one per cent off does not (the twin); the
//! positions the model votes from, interpolated on the lens's grid, are
//! measured against OpenCV too, and so is the renderer's lens
//! (`scripts/wide_lens.py`); `perch config --import-opencv` reads the
//! YAML `cv2.FileStorage` writes.

use crate::common;

use common::{perch, text};
use perch_hdl::{LensModel, LensParams, Params};
use perch_sim::lensed::wide_lenses as lenses;
use serde_json::{json, Value};
use std::io::Write;
use std::process::{Command, Stdio};

/// Runs `script` in python3 with `input` on its standard input; its JSON output.
fn python(script: &str, input: &Value) -> Value {
    let mut child = Command::new("python3")
        .args(["-c", script])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("python3 (the test script installs OpenCV for it)");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.to_string().as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{}", text(&out));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// OpenCV's undistortion of `points` through `lens`, into the pinhole view
/// with the same camera matrix (P = K), iterated to convergence.
const UNDISTORT: &str = r#"
import json, sys
import numpy as np
import cv2
q = json.load(sys.stdin)
K = np.array([[q["fx"], 0, q["cx"]], [0, q["fy"], q["cy"]], [0, 0, 1]], dtype=np.float64)
D = np.array(q["dist"], dtype=np.float64)
pts = np.array(q["points"], dtype=np.float64).reshape(-1, 1, 2)
crit = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 200, 1e-14)
if q["fisheye"]:
    out = cv2.fisheye.undistortPoints(pts, K, D, R=np.eye(3), P=K, criteria=crit)
else:
    # OpenCV 5's undistortPoints takes the criteria; 4's named it undistortPointsIter.
    iterate = getattr(cv2, "undistortPointsIter", None)
    if iterate is None:
        out = cv2.undistortPoints(pts, K, D, R=np.eye(3), P=K, criteria=crit)
    else:
        out = iterate(pts, K, D, np.eye(3), K, crit)
print(json.dumps(out.reshape(-1, 2).tolist()))
"#;

/// The frame's pixel centres every 7 px (every phase of a power-of-two
/// grid), and its last row and column.
fn frame_points(p: &Params) -> Vec<(f64, f64)> {
    let (w, h) = (p.frame.width as usize, p.frame.height as usize);
    let along = |n: usize| (0..n).step_by(7).chain([n - 1]).map(|v| v as f64);
    along(h)
        .flat_map(|v| along(w).map(move |u| (u, v)))
        .collect()
}

/// OpenCV's undistorted positions of `points`.
fn opencv(lens: &LensParams, points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let q = json!({
        "fx": lens.fx, "fy": lens.fy, "cx": lens.cx, "cy": lens.cy,
        "dist": lens.dist, "fisheye": lens.model == LensModel::Fisheye,
        "points": points.iter().map(|&(u, v)| [u, v]).collect::<Vec<_>>(),
    });
    python(UNDISTORT, &q)
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect()
}

/// perch's undistorted positions of `points`.
fn undistorted(lens: &LensParams, points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let undistortion = lens.undistortion();
    points
        .iter()
        .map(|&(u, v)| undistortion.px(u, v).unwrap())
        .collect()
}

/// The renderer's undistorted positions of `points` (`scripts/wide_lens.py`,
/// the lens the rendered scenes are warped through).
fn renderer(lens: &LensParams, points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    const SCRIPT: &str = r#"
import json, sys
import numpy as np
q = json.load(sys.stdin)
sys.path.insert(0, q["scripts"])
from wide_lens import Lens
lens = Lens(q["model"], q["fx"], q["fy"], q["cx"], q["cy"], q["dist"])
pts = np.array(q["points"], dtype=np.float64)
u, v = lens.undistort_px(pts[:, 0], pts[:, 1])
print(json.dumps(np.stack([u, v], 1).tolist()))
"#;
    let scripts = concat!(env!("CARGO_MANIFEST_DIR"), "/../scripts");
    let q = json!({
        "scripts": scripts, "model": lens.model, "fx": lens.fx, "fy": lens.fy,
        "cx": lens.cx, "cy": lens.cy, "dist": lens.dist,
        "points": points.iter().map(|&(u, v)| [u, v]).collect::<Vec<_>>(),
    });
    python(SCRIPT, &q)
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
        .collect()
}

/// The largest distance between perch's and OpenCV's positions of `points`.
fn worst(ours: &[(f64, f64)], theirs: &[(f64, f64)]) -> f64 {
    ours.iter()
        .zip(theirs)
        .map(|(a, b)| (a.0 - b.0).hypot(a.1 - b.1))
        .fold(0.0, f64::max)
}

#[test]
fn the_undistortion_equals_opencvs_over_the_frame_and_a_lens_one_per_cent_off_does_not() {
    for (name, p) in lenses() {
        let points = frame_points(&p);
        let theirs = opencv(&p.lens, &points);
        let ours = undistorted(&p.lens, &points);
        let err = worst(&ours, &theirs);
        println!(
            "{name}: {} points, worst {err:.2e} px from OpenCV",
            points.len()
        );
        assert!(err < 0.05, "{name}: {err} px");
        // The renderer's lens (its own code) is OpenCV's too.
        let rendered = worst(&renderer(&p.lens, &points), &theirs);
        println!("{name}: the renderer's lens, worst {rendered:.2e} px from OpenCV");
        assert!(
            rendered < 0.05,
            "{name}: the renderer's lens is {rendered} px off"
        );
        // The twin: k1 one per cent off moves the frame's edges by more.
        let mut off = p.clone();
        off.lens.dist[0] *= 1.01;
        let skewed = undistorted(&off.lens, &points);
        let twin = worst(&skewed, &theirs);
        println!("{name}, k1 1 % off: worst {twin:.3} px");
        assert!(twin > 0.05, "{name}: the twin is {twin} px off");
    }
}

#[test]
fn the_models_interpolated_positions_are_measured_against_opencv() {
    use perch_sim::model::lens::interpolate;
    for (name, lens) in lenses() {
        let points = frame_points(&lens);
        let theirs = opencv(&lens.lens, &points);
        // The default grid (16 px) and one twice as fine: the error falls
        // with the square of the step.
        for (grid_px, near_max, view_max) in [(16, 0.15, 1.0), (8, 0.04, 0.25)] {
            let mut p = lens.clone();
            p.lens.grid_px = grid_px;
            let grid = p.lens_grid().unwrap();
            let scale = (1u64 << (p.hough.frac_bits + 1)) as f64;
            let (cu, cv) = (319.5, 239.5);
            // Out to the inner circle's radius, and over the pinhole view.
            let (mut near, mut view) = (0f64, 0f64);
            for (&(u, v), &(tu, tv)) in points.iter().zip(&theirs) {
                let (x, y) = interpolate(&grid, u as usize, v as usize);
                let (iu, iv) = (x as f64 / scale + cu, y as f64 / scale + cv);
                let err = (iu - tu).hypot(iv - tv);
                if (tu - cu).hypot(tv - cv) <= p.inner_radius() as f64 {
                    near = near.max(err);
                }
                if (-0.5..639.5).contains(&tu) && (-0.5..479.5).contains(&tv) {
                    view = view.max(err);
                }
            }
            println!(
                "{name}: grid {grid_px} px: within the inner circle {near:.3} px, over the view {view:.3} px"
            );
            assert!(
                near < near_max && view < view_max,
                "{name} {grid_px}: {near} {view}"
            );
        }
    }
}

/// `cv2.FileStorage` writes a calibration (as OpenCV's calibration sample
/// names its nodes) for `perch config --import-opencv` to read.
const WRITE: &str = r#"
import json, sys
import numpy as np
import cv2
q = json.load(sys.stdin)
fs = cv2.FileStorage(q["path"], cv2.FILE_STORAGE_WRITE)
fs.write("image_width", 640)
fs.write("image_height", 480)
K = np.array([[q["fx"], 0, q["cx"]], [0, q["fy"], q["cy"]], [0, 0, 1]], dtype=np.float64)
fs.write("camera_matrix", K)
fs.write("distortion_coefficients", np.array(q["dist"], dtype=np.float64).reshape(1, -1))
fs.write("avg_reprojection_error", 0.21)
fs.release()
print(json.dumps({"version": cv2.__version__}))
"#;

#[test]
fn perch_config_imports_the_yaml_opencv_writes() {
    let dir = tempfile::tempdir().unwrap();
    for (name, p) in lenses() {
        let file = dir.path().join(format!("{name}.yml"));
        let l = &p.lens;
        python(
            WRITE,
            &json!({"path": file, "fx": l.fx, "fy": l.fy, "cx": l.cx, "cy": l.cy, "dist": l.dist}),
        );
        let mut args = vec!["config", "--import-opencv", file.to_str().unwrap()];
        if l.model == LensModel::Fisheye {
            args.push("--fisheye");
        }
        let out = perch(&args);
        assert!(out.status.success(), "{}", text(&out));
        let back = Params::from_toml(&String::from_utf8_lossy(&out.stdout)).unwrap();
        assert_eq!(back.lens, p.lens, "{name}");
        assert_eq!(back.frame, p.frame, "{name}: the rest as it was");
    }
    // The pinhole's file read as a fisheye's: five coefficients, refused
    // by name.
    let barrel = dir.path().join("barrel.yml");
    let out = perch(&[
        "config",
        "--import-opencv",
        barrel.to_str().unwrap(),
        "--fisheye",
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(
        text(&out).contains("the fisheye model takes k1, k2, k3, k4, got 5 coefficients"),
        "{}",
        text(&out)
    );
    // Not a calibration file at all.
    let toml = dir.path().join("perch.toml");
    std::fs::write(&toml, "[frame]\nwidth = 640\n").unwrap();
    let out = perch(&["config", "--import-opencv", toml.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out).contains("does not begin with `%YAML:1.0`"),
        "{}",
        text(&out)
    );
}

/// Scenes through the fisheye on the reduced chip: the emitted Verilog with
/// its lens units equals the model frame for frame (every record field and
/// video pixel), in Verilator (two frames). (Icarus runs a scene rendered
/// through the fisheye on it, `top_icarus.rs`; both lenses, at full size
/// and reduced, are compared in rust-hdl: `sim/tests/binarize.rs`,
/// `sim/tests/overlay.rs`.)
#[test]
fn the_small_chip_through_a_wide_lens_equals_the_model_in_verilator() {
    use perch_sim::lensed::{synthesize_through_lens, with_wide_lens};
    use perch_sim::scene::SceneKind;
    let dir = tempfile::tempdir().unwrap();
    let p = with_wide_lens(&perch_sim::configs::chip_64x48(), "fisheye", 8);
    let cfg = dir.path().join("fisheye.toml");
    std::fs::write(&cfg, p.to_toml()).unwrap();
    let images: Vec<String> = [(SceneKind::Clean, 1), (SceneKind::Clean, 2)]
        .iter()
        .map(|&(kind, seed)| {
            let path = dir.path().join(format!("fisheye-{seed}.png"));
            common::save(&synthesize_through_lens(&p, kind, seed).frame, &path);
            path.to_str().unwrap().to_string()
        })
        .collect();
    let mut args = vec![
        "sim",
        "--board",
        "none",
        "--camera",
        "fast",
        "--config",
        cfg.to_str().unwrap(),
        "--simulator",
        "verilator",
    ];
    args.extend(images.iter().map(String::as_str));
    common::sim_matches(&args, "verilator", images.len());
}

/// `perch accuracy` with `[lens]`: painted scenes of the judging split
/// (seeds 1000–1002, never used to choose a rule) seen through each wide
/// lens, judged the chip's way. With the matching `[lens]` at least 97 %
/// of the scenes are right; without it (the twin) fewer: 17 fewer through
/// the fisheye, 5 fewer through the barrel (its bend is small inside the
/// valid radius). Measured: 56 of 57 with each lens, 39 and 51 without.
#[test]
fn through_a_wide_lens_perch_accuracy_is_right_with_the_lens_and_worse_without() {
    let dir = tempfile::tempdir().unwrap();
    for ((name, p), fewer) in lenses().into_iter().zip([5, 17]) {
        let cfg = dir.path().join(format!("{name}.toml"));
        std::fs::write(&cfg, p.to_toml()).unwrap();
        let out = perch(&[
            "accuracy",
            "--config",
            cfg.to_str().unwrap(),
            "--per-kind",
            "3",
            "--judging",
        ]);
        let all = text(&out);
        println!("{name}:\n{all}");
        assert!(out.status.success(), "{all}");
        let last = all
            .lines()
            .find(|l| l.starts_with("| **all** |"))
            .expect("a total row");
        let counts: Vec<usize> = last
            .split('|')
            .skip(3)
            .filter_map(|c| {
                c.trim()
                    .trim_start_matches("**")
                    .split(' ')
                    .next()?
                    .parse()
                    .ok()
            })
            .collect();
        let [with, without] = counts[..] else {
            panic!("two columns: {last}");
        };
        assert!(last.contains("| 57 |"), "{last}");
        assert!(with * 100 >= 97 * 57, "{name}: {with} of 57 with the lens");
        assert!(
            without + fewer <= with,
            "{name}: {without} without against {with}"
        );
    }
}
