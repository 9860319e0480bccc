//! Video clips in and out: `perch detect --video` and `--overlay-video`,
//! `perch sim --video --frames`, `perch fly --video`, and after a flight
//! `perch telemetry LOG --plot` and `--replay CLIP`, on the small chip.

use crate::common;

use common::{args, perch, scenes, small, text};
use perch_sim::scene::SceneKind;
use perch_sim::video::{header_for, read_clip, Chroma, ClipReader, ClipWriter};
use perch_sim::Frame;
use serde_json::Value;
use std::path::{Path, PathBuf};

const SCENES: [(SceneKind, u64); 4] = [
    (SceneKind::Clean, 1),
    (SceneKind::Clean, 2),
    (SceneKind::EmptySky, 3),
    (SceneKind::Clean, 4),
];

/// The scenes' frames as an 8-bit mono clip perch writes, and as PNGs.
fn clip_of_scenes(dir: &Path) -> (perch_hdl::Params, PathBuf, PathBuf, Vec<PathBuf>) {
    let (p, cfg) = small(dir);
    let images = scenes(&p, dir, &SCENES);
    let clip = dir.join("clip.y4m");
    let file = std::fs::File::create(&clip).unwrap();
    let mut w = ClipWriter::new(file, header_for(&p, (30, 1), Chroma::Mono)).unwrap();
    for (kind, seed) in SCENES {
        // Y8, as a clip carries it: the PNGs hold the same levels (Y10 & !3).
        let mut f = perch_sim::scene::synthesize(&p, kind, seed).frame;
        f.y.iter_mut().for_each(|v| *v &= !3);
        w.write_frame(&f).unwrap();
    }
    w.finish().unwrap();
    // The PNGs at 8 bits, the levels the clip holds.
    let pngs: Vec<PathBuf> = images
        .iter()
        .map(|i| {
            let f = Frame::load(i, &p).unwrap();
            let out = i.with_extension("8.png");
            let bytes: Vec<u8> = f.y.iter().map(|&v| (v >> 2) as u8).collect();
            image::GrayImage::from_raw(f.width as u32, f.height as u32, bytes)
                .unwrap()
                .save(&out)
                .unwrap();
            out
        })
        .collect();
    (p, cfg, clip, pngs)
}

/// JSON lines without the keys that name the source.
fn results(out: &str) -> Vec<Value> {
    out.lines()
        .filter(|l| l.starts_with('{'))
        .map(|l| {
            let mut v: Value = serde_json::from_str(l).unwrap();
            let o = v.as_object_mut().unwrap();
            o.remove("file");
            o.remove("frame");
            v
        })
        .collect()
}

fn detect_json(cfg: &Path, rest: &[&str]) -> (bool, String) {
    let mut a = vec!["detect", "--config", cfg.to_str().unwrap(), "--json"];
    a.extend(rest);
    let o = perch(&a);
    (o.status.success(), text(&o))
}

#[test]
fn a_clip_is_detected_as_its_frames_in_sequence_and_bad_clips_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let (p, cfg, clip, pngs) = clip_of_scenes(dir.path());
    let overlay = dir.path().join("overlay.y4m");
    let (ok, out) = detect_json(
        &cfg,
        &[
            "--video",
            clip.to_str().unwrap(),
            "--overlay-video",
            overlay.to_str().unwrap(),
        ],
    );
    assert!(ok, "{out}");
    let from_clip = results(&out);
    let mut seq = vec!["--sequence"];
    seq.extend(args(&pngs));
    let (ok, out_png) = detect_json(&cfg, &seq);
    assert!(ok, "{out_png}");
    assert_eq!(from_clip.len(), SCENES.len());
    assert_eq!(
        from_clip,
        results(&out_png),
        "the clip's frames are the images in sequence"
    );
    assert_eq!(from_clip.iter().filter(|r| r["found"] == true).count(), 3);
    assert!(out.contains("\"frame\":3"), "{out}");
    // The overlay clip: a 4:4:4 frame per frame, at the clip's rate.
    let mut o = ClipReader::open(&overlay, &p).unwrap();
    assert_eq!(o.header.chroma, Chroma::C444);
    assert_eq!(o.header.rate, (30, 1));
    let mut n = 0;
    while let Some(f) = o.next_frame() {
        f.unwrap();
        n += 1;
    }
    assert_eq!(n, SCENES.len());

    // Per-image overlays do not apply to a clip.
    let o = perch(&[
        "detect",
        "--config",
        cfg.to_str().unwrap(),
        "--video",
        clip.to_str().unwrap(),
        "--overlay",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o).contains("with --video use --overlay-video"),
        "{}",
        text(&o)
    );

    // Cut inside the last frame: the whole frames' lines, then the error.
    let bytes = std::fs::read(&clip).unwrap();
    let cut = dir.path().join("cut.y4m");
    std::fs::write(&cut, &bytes[..bytes.len() - 100]).unwrap();
    let o = perch(&[
        "detect",
        "--config",
        cfg.to_str().unwrap(),
        "--json",
        "--video",
        cut.to_str().unwrap(),
    ]);
    let out = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert_eq!(results(&out), from_clip[..3], "{out}");
    assert!(out.contains("its last whole frame is frame 2"), "{out}");
    // A clip of another size, and an interlaced one: refused, no line.
    let text = String::from_utf8_lossy(&bytes[..20]).into_owned();
    for (from, to, why) in [
        (
            "W64",
            "W80",
            "the clip's frames are 80x48, the configuration's are 64x48",
        ),
        ("Ip", "Ib", "interlaced clips (Ib)"),
    ] {
        assert!(text.contains(from) || from == "Ip", "{text}");
        let at = bytes
            .windows(from.len())
            .position(|w| w == from.as_bytes())
            .unwrap();
        let bad = dir.path().join("bad.y4m");
        std::fs::write(
            &bad,
            [&bytes[..at], to.as_bytes(), &bytes[at + from.len()..]].concat(),
        )
        .unwrap();
        let o = perch(&[
            "detect",
            "--config",
            cfg.to_str().unwrap(),
            "--video",
            bad.to_str().unwrap(),
        ]);
        let all = common::text(&o);
        assert_eq!(o.status.code(), Some(2), "{all}");
        assert!(all.contains(why), "{all}");
        assert!(!all.contains("bar at"), "{all}");
    }
}

#[test]
fn a_clip_through_the_chip_and_the_flight_log_replayed_beside_it() {
    let dir = tempfile::tempdir().unwrap();
    let (p, cfg, clip, _) = clip_of_scenes(dir.path());
    let c = cfg.to_str().unwrap();
    // Frames 1..4 of the clip through the emitted Verilog, the telemetry captured.
    let cap = dir.path().join("uart.bin");
    common::sim_matches(
        &[
            "sim",
            "--board",
            "none",
            "--config",
            c,
            "--video",
            clip.to_str().unwrap(),
            "--frames",
            "1..4",
            "--telemetry",
            cap.to_str().unwrap(),
        ],
        "verilator",
        3,
    );
    // The flight's clip from the log's first record on: frames 1..4, as perch writes them.
    let tail = dir.path().join("tail.y4m");
    let mut w = ClipWriter::new(
        std::fs::File::create(&tail).unwrap(),
        header_for(&p, (30, 1), Chroma::Mono),
    )
    .unwrap();
    for f in read_clip(&clip, &p, Some(1..4)).unwrap() {
        w.write_frame(&f).unwrap();
    }
    w.finish().unwrap();
    let v = tail.to_str().unwrap();
    let cap_s = cap.to_str().unwrap();
    let o = perch(&["telemetry", "--config", c, cap_s, "--replay", v]);
    let all = text(&o);
    assert!(o.status.success(), "{all}");
    assert!(all.contains("3 of 3 frames agree with the model"), "{all}");
    // The same log as JSON lines, one pulse corrupted: the replay names it.
    let o = perch(&["telemetry", "--config", c, cap_s]);
    let lines: Vec<String> = String::from_utf8_lossy(&o.stdout)
        .lines()
        .map(String::from)
        .collect();
    assert_eq!(lines.len(), 3);
    let mut second: Value = serde_json::from_str(&lines[1]).unwrap();
    let pulse = second["pwm_us"].as_u64().unwrap();
    second["pwm_us"] = (pulse + 7).into();
    let frame = second["frame"].as_u64().unwrap();
    let log = dir.path().join("log.jsonl");
    // A damaged line as well: named and skipped, the rest kept.
    let corrupted = [
        lines[0].clone(),
        second.to_string(),
        "{\"frame\": 7, \"fou".into(),
        lines[2].clone(),
    ];
    std::fs::write(&log, corrupted.join("\n") + "\n").unwrap();
    let o = perch(&[
        "telemetry",
        "--config",
        c,
        log.to_str().unwrap(),
        "--replay",
        v,
    ]);
    let all = text(&o);
    assert_eq!(o.status.code(), Some(1), "{all}");
    let want = format!(
        "first disagreement: clip frame 1 (telemetry frame {frame}): pwm_us: chip {}, model {pulse}",
        pulse + 7
    );
    assert!(all.contains(&want), "want `{want}`:\n{all}");
    assert!(all.contains("2 of 3 frames agree"), "{all}");
    assert!(
        all.contains("line 3: skipped (not a telemetry record)"),
        "{all}"
    );
    // The log drawn.
    let png = dir.path().join("log.png");
    let o = perch(&[
        "telemetry",
        "--config",
        c,
        log.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let img = image::open(&png).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (1000, 600));
    let blue = img.pixels().filter(|p| p.0 == [0, 0, 255]).count();
    assert!(blue > 10, "the found frames' dots: {blue} blue pixels");
    // A log with nothing in it.
    let empty = dir.path().join("empty.bin");
    std::fs::write(&empty, b"garbage\r\n").unwrap();
    let o = perch(&[
        "telemetry",
        "--config",
        c,
        empty.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o).contains("no telemetry record in it"),
        "{}",
        text(&o)
    );
}

#[test]
fn clips_ffmpeg_makes_from_a_png_sequence_are_read_as_the_pngs() {
    let dir = tempfile::tempdir().unwrap();
    let (_, cfg, _, pngs) = clip_of_scenes(dir.path());
    let mut seq = vec!["--sequence"];
    seq.extend(args(&pngs));
    let (ok, want) = detect_json(&cfg, &seq);
    assert!(ok, "{want}");
    // frame%d.png in order, as a user's grabber frames would be.
    for (i, png) in pngs.iter().enumerate() {
        std::fs::copy(png, dir.path().join(format!("frame{i}.png"))).unwrap();
    }
    let pattern = dir.path().join("frame%d.png");
    let mut checked = 0;
    for pix_fmt in ["gray", "yuvj420p", "yuvj444p"] {
        let clip = dir.path().join(format!("{pix_fmt}.y4m"));
        let o = std::process::Command::new("ffmpeg")
            .args(["-loglevel", "error", "-y", "-i"])
            .arg(&pattern)
            .args(["-pix_fmt", pix_fmt, "-strict", "-1"])
            .arg(&clip)
            .output()
            .expect("ffmpeg (the test script installs it)");
        assert!(o.status.success(), "{}", text(&o));
        let (ok, out) = detect_json(&cfg, &["--video", clip.to_str().unwrap()]);
        assert!(ok, "{pix_fmt}: {out}");
        assert_eq!(results(&out), results(&want), "{pix_fmt}");
        checked += 1;
    }
    assert_eq!(checked, 3);
}

#[test]
fn a_flight_is_recorded_as_the_cameras_view_with_the_overlay() {
    let dir = tempfile::tempdir().unwrap();
    let (p, cfg, plant) = common::small_flight(dir.path());
    let out = dir.path().join("flight.y4m");
    let o = perch(&[
        "fly",
        "--config",
        &cfg,
        "--plant",
        &plant,
        "--seconds",
        "2",
        "--video",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let mut clip = ClipReader::open(&out, &p).unwrap();
    assert_eq!(clip.header.chroma, Chroma::C444);
    let fps = clip.header.rate.0 as f64 / clip.header.rate.1 as f64;
    let mut frames = 0;
    while let Some(f) = clip.next_frame() {
        f.unwrap();
        frames += 1;
    }
    // Two seconds at the flight's frame rate.
    assert!((fps - 30.0).abs() < 3.0, "{fps} fps");
    assert!(
        (frames as f64 - 2.0 * fps).abs() <= 2.0,
        "{frames} frames at {fps} fps"
    );
    // A sweep flies several: refused.
    let o = perch(&[
        "fly",
        "--config",
        &cfg,
        "--scenario",
        "gain-sweep",
        "--video",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o).contains("--video records one flight"),
        "{}",
        text(&o)
    );
}
