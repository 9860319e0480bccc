//! What the `perch` tests share: running the binary, scenes as image files,
//! the small chip configuration as a file.
#![allow(dead_code)] // each test file uses its part

use perch_hdl::Params;
use perch_sim::configs::chip_64x48;
use perch_sim::scene::{synthesize, SceneKind};
use perch_sim::Frame;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Run the `perch` binary.
pub fn perch(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_perch"))
        .args(args)
        .output()
        .expect("run perch")
}

/// Standard output and error of a run.
pub fn text(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned() + &String::from_utf8_lossy(&o.stderr)
}

/// The frame as a 16-bit PNG (Y10 << 6, which `Frame::load` reads back exactly).
pub fn save(frame: &Frame, path: &Path) {
    let px: Vec<u16> = frame.y.iter().map(|&v| v << 6).collect();
    image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_raw(
        frame.width as u32,
        frame.height as u32,
        px,
    )
    .unwrap()
    .save(path)
    .unwrap();
}

/// Synthesized scenes saved in `dir`, in order.
pub fn scenes(p: &Params, dir: &Path, list: &[(SceneKind, u64)]) -> Vec<PathBuf> {
    list.iter()
        .enumerate()
        .map(|(i, &(kind, seed))| {
            let path = dir.join(format!("{i:02}-{kind:?}.png"));
            save(&synthesize(p, kind, seed).frame, &path);
            path
        })
        .collect()
}

/// The small chip configuration, written where `perch` can read it.
pub fn small(dir: &Path) -> (Params, PathBuf) {
    let p = chip_64x48();
    let cfg = dir.join("small.toml");
    std::fs::write(&cfg, p.to_toml()).unwrap();
    (p, cfg)
}

/// The small chip with the 50 Hz PWM frame (the loop's timing needs the
/// post-frame work within a sixth of the PWM frame), and a plant with the bar
/// near enough to be a few pixels wide in a 64x48 image.
pub fn small_flight(dir: &Path) -> (Params, String, String) {
    let (mut p, _) = small(dir);
    p.pwm.period_us = 20_000;
    p.validate().unwrap();
    let cfg = dir.join("fly.toml");
    std::fs::write(&cfg, p.to_toml()).unwrap();
    let plant = dir.join("plant.toml");
    std::fs::write(
        &plant,
        "bar_height_m = 0.4\noffset_m = 0.01\njitter_m = 0.002\n",
    )
    .unwrap();
    let s = |q: &Path| q.to_str().unwrap().to_string();
    (p, s(&cfg), s(&plant))
}

/// `perch ARGS` (a `sim` run), printed; it must succeed with every one of
/// `frames` frames matching in `simulator`. What it printed.
pub fn sim_matches(args: &[&str], simulator: &str, frames: usize) -> String {
    let out = perch(args);
    let all = text(&out);
    println!("{all}");
    let verdict = format!("{simulator}: {frames} of {frames} frames match");
    assert!(
        out.status.success() && all.contains(&verdict),
        "want `{verdict}`:\n{all}"
    );
    all
}

/// Paths as arguments.
pub fn args(paths: &[PathBuf]) -> Vec<&str> {
    paths.iter().map(|p| p.to_str().unwrap()).collect()
}

/// The exported testbench in `dir` built once in Verilator; each call runs
/// it again (it reads its `$readmemh` files when it starts, so edited
/// expectations take effect) and returns what it printed.
pub fn rerun_in_verilator(dir: &Path) -> impl FnMut() -> String {
    let (mut sim, _, _) = perch::verify::cosim::build(
        perch::verify::cosim::Simulator::Verilator,
        dir,
        "perch_tb",
        &["perch_tb.v", "perch_top.v"],
        false,
    )
    .expect("build the testbench in Verilator");
    move || String::from_utf8_lossy(&sim.output().expect("run the testbench").stdout).into_owned()
}

/// `perch testbench` of the small chip on these scenes, into `dir/tb`;
/// its parameters, the folder (the run must succeed) and what it printed.
pub fn export_small_testbench(dir: &Path, list: &[(SceneKind, u64)]) -> (Params, PathBuf, String) {
    export_small_testbench_with(dir, list, "vga30")
}

/// `export_small_testbench` with the camera's timing `camera` (`fast`
/// for a run that only needs the chip's answer, in a slow simulator).
pub fn export_small_testbench_with(
    dir: &Path,
    list: &[(SceneKind, u64)],
    camera: &str,
) -> (Params, PathBuf, String) {
    let (p, cfg) = small(dir);
    let images = scenes(&p, dir, list);
    let tb = dir.join("tb");
    let mut a = vec![
        "testbench",
        "--board",
        "none",
        "--camera",
        camera,
        "--config",
        cfg.to_str().unwrap(),
        "--image",
    ];
    a.extend(args(&images));
    a.extend(["--out", tb.to_str().unwrap()]);
    let out = perch(&a);
    assert!(out.status.success(), "{}", text(&out));
    (p, tb, text(&out))
}

/// A rendered scene of a committed sample (`sim/tests/data/SAMPLE`:
/// `rendered`, the pinhole camera's, or `rendered-barrel`, `rendered-fisheye`)
/// as the small chip's camera would see it: the frame before and the judged
/// frame, each averaged over blocks down to `small`'s frame size
/// (`Frame::block_average`) and saved in `dir`, in that order.
pub fn rendered_scaled(small: &Params, dir: &Path, sample: &str, name: &str) -> Vec<PathBuf> {
    let sample = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../sim/tests/data")
        .join(sample);
    let (w, h) = (small.frame.width as usize, small.frame.height as usize);
    ["prev.png", "png"]
        .iter()
        .map(|ext| {
            let full = Frame::load(&sample.join(format!("{name}.{ext}")), &Params::default());
            let scaled = full
                .unwrap()
                .block_average(w, h)
                .expect("a divisor of 640x480");
            let path = dir.join(format!("{name}-{w}x{h}.{ext}"));
            save(&scaled, &path);
            path
        })
        .collect()
}

/// A folder holding an `openFPGALoader` that writes its arguments, one per
/// line, to `args.txt` beside it, prints `say` and exits with `code`.
pub fn stand_in(dir: &Path, say: &str, code: i32) -> std::path::PathBuf {
    let bin = dir.join("bin");
    std::fs::create_dir_all(&bin).unwrap();
    let script = format!(
        "#!/bin/sh\nprintf '%s\\n' \"$@\" > \"{}\"\necho \"{say}\"\nexit {code}\n",
        bin.join("args.txt").display()
    );
    let path = bin.join("openFPGALoader");
    std::fs::write(&path, script).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
    bin
}

/// `perch ARGS` with `path` first on PATH (or PATH without any loader).
pub fn perch_with_path(args: &[&str], path: &str) -> Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_perch"))
        .args(args)
        .env("PATH", path)
        .output()
        .unwrap()
}

/// The small chip with the clock left to the board (no `system_hz`), XCLK
/// at 24 MHz (every board's primitive makes it), and a telemetry line
/// short enough for the small frame at a board's clock (at 115,200 baud a
/// line outlasts a 64x48 frame at 100 MHz and the chip drops the next
/// result's line, which the model does not expect).
pub fn board_config(dir: &Path) -> (perch::base::config::Config, PathBuf) {
    let mut p = perch_sim::configs::chip_64x48();
    p.camera.xclk_hz = 24_000_000;
    p.telemetry.baud = 1_000_000;
    let cfg = dir.join("board.toml");
    std::fs::write(&cfg, board_toml(&p)).unwrap();
    let config = perch::base::config::load(Some(&cfg)).unwrap();
    assert!(!config.sets_system_hz);
    (config, cfg)
}

/// `p` as TOML without `clock.system_hz`, so that a board's clock is taken.
pub fn board_toml(p: &Params) -> String {
    p.to_toml()
        .lines()
        .filter(|l| !l.starts_with("system_hz"))
        .map(|l| format!("{l}\n"))
        .collect()
}
