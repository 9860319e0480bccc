//! `perch calibrate` (issue 39) on chessboards rendered through the two
//! wide lenses (`perch_sim::chessboard`, the lens known): it recovers fx
//! within 0.5 % and k1 within 0.01 (the barrel's frames fitted with the
//! fisheye model do not: the twin), and refuses a frame whose board the
//! frame's edge cuts, too few frames and a malformed board size, by name.

use crate::common;

use common::{perch, save, text};
use perch_sim::chessboard::{poses_in_view, render, Board, Pose, Rays};
use perch_sim::lensed::wide_lenses;
use std::path::{Path, PathBuf};

const BOARD: Board = Board {
    cols: 9,
    rows: 6,
    square_mm: 25.0,
};

fn frames(dir: &Path, name: &str, rays: &Rays, poses: &[Pose]) -> Vec<PathBuf> {
    poses
        .iter()
        .enumerate()
        .map(|(i, pose)| {
            let path = dir.join(format!("{name}-{i:02}.png"));
            save(&render(rays, &BOARD, pose, i as u64), &path);
            path
        })
        .collect()
}

/// The `[lens]` section `perch calibrate` printed.
fn fitted(stdout: &str) -> toml::Value {
    let value: toml::Value = toml::from_str(stdout).expect("perch calibrate prints TOML");
    value["lens"].clone()
}

#[test]
fn calibrate_recovers_both_wide_lenses_from_rendered_chessboards() {
    let dir = tempfile::tempdir().unwrap();
    for (name, p) in wide_lenses() {
        let rays = Rays::of(&p);
        let poses = poses_in_view(&p, &BOARD, 16, 7);
        let images = frames(dir.path(), name, &rays, &poses);
        let mut args = vec!["calibrate", "--board-size", "9x6", "--square-mm", "25"];
        if name == "fisheye" {
            args.push("--fisheye");
        }
        args.extend(images.iter().map(|i| i.to_str().unwrap()));
        let out = perch(&args);
        let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
        println!("{name}:\n{}", text(&out));
        assert!(out.status.success(), "{name}: {}", text(&out));
        let lens = fitted(&stdout);
        let fx = lens["fx"].as_float().unwrap();
        let k1 = lens["dist"][0].as_float().unwrap();
        let fx_err = (fx - p.lens.fx).abs() / p.lens.fx;
        let k1_err = (k1 - p.lens.dist[0]).abs();
        println!(
            "{name}: fx {fx:.3} (true {:.3}, {:.3} %), k1 {k1:.5} (true {})",
            p.lens.fx,
            fx_err * 100.0,
            p.lens.dist[0]
        );
        assert!(fx_err < 0.005, "{name}: fx {fx} against {}", p.lens.fx);
        assert!(k1_err < 0.01, "{name}: k1 {k1} against {}", p.lens.dist[0]);
        let model = if name == "fisheye" {
            "fisheye"
        } else {
            "pinhole"
        };
        assert_eq!(lens["model"].as_str(), Some(model));
        assert!(stdout.contains("reprojection error"), "{stdout}");
        // The twin: the barrel's frames fitted with the fisheye model miss.
        if name == "barrel" {
            let mut twin = args.clone();
            twin.insert(1, "--fisheye");
            let out = perch(&twin);
            let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
            let lens = fitted(&stdout);
            let fx = lens["fx"].as_float().unwrap();
            let k1 = lens["dist"][0].as_float().unwrap();
            assert!(
                (fx - p.lens.fx).abs() / p.lens.fx > 0.005 || (k1 - p.lens.dist[0]).abs() > 0.01,
                "the fisheye model fits the barrel lens: fx {fx}, k1 {k1}"
            );
        }
    }
}

#[test]
fn calibrate_refuses_a_cut_board_too_few_frames_and_a_bad_size_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let (_, p) = wide_lenses().into_iter().next().unwrap();
    let rays = Rays::of(&p);
    let mut poses = poses_in_view(&p, &BOARD, 3, 7);
    // The last board's first corner moved to three quarters across: the
    // frame's right edge cuts the board.
    poses[2].translation[0] = 0.4 * poses[2].translation[2];
    let images = frames(dir.path(), "cut", &rays, &poses);
    let paths: Vec<&str> = images.iter().map(|i| i.to_str().unwrap()).collect();
    let run = |extra: &[&str]| {
        let mut args = vec!["calibrate"];
        args.extend_from_slice(extra);
        perch(&args)
    };
    let out = run(&paths);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(
        text(&out).contains("cut-02.png: no chessboard"),
        "{}",
        text(&out)
    );
    let out = run(&paths[..2]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(
        text(&out).contains("2 frame(s) given: calibration needs at least 3"),
        "{}",
        text(&out)
    );
    let mut bad = vec!["--board-size", "9by6"];
    bad.extend_from_slice(&paths[..2]);
    let out = run(&bad);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(
        text(&out).contains("--board-size wants the inner corners"),
        "{}",
        text(&out)
    );
}
