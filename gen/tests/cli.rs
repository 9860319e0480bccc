//! The `perch` command line: detect, config, errors.

use crate::common;
use common::perch;
use serde_json::Value;
use std::path::Path;

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn scene(dir: &Path, kind: &str, seed: u64) -> String {
    let path = dir.join(format!("{kind}-{seed}.png")).display().to_string();
    let out = perch(&[
        "scene",
        "--kind",
        kind,
        "--seed",
        &seed.to_string(),
        "--out",
        &path,
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    path
}

#[test]
fn detect_json_reports_bars_in_input_order_and_writes_overlays() {
    let dir = tempfile::tempdir().unwrap();
    let clean = scene(dir.path(), "clean", 7);
    let neg = scene(dir.path(), "cables", 2);
    let ov = dir.path().join("ov");
    let out = perch(&[
        "detect",
        "--json",
        "--overlay",
        ov.to_str().unwrap(),
        &clean,
        &neg,
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let lines: Vec<Value> = text(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[0]["file"], clean.as_str());
    assert_eq!(lines[0]["found"], true);
    let theta = lines[0]["theta_deg"].as_f64().unwrap();
    assert!((0.0..180.0).contains(&theta));
    assert!(lines[0]["pwm_us"].as_u64().unwrap() >= 1275);
    assert_eq!(lines[1]["file"], neg.as_str());
    assert_eq!(lines[1]["found"], false);
    assert_eq!(lines[1]["pwm_us"], 1500);
    for f in [
        "clean-7.overlay.png",
        "clean-7.hough.png",
        "cables-2.overlay.png",
    ] {
        assert!(ov.join(f).exists(), "{f}");
    }
}

#[test]
fn a_horizontal_bar_gives_theta_90_and_the_neutral_pulse() {
    // A dark horizontal band through the centre: its normal is vertical.
    // Written as PGM, colour BMP and JPEG: every format decodes to the same answer.
    let dir = tempfile::tempdir().unwrap();
    let grey = image::GrayImage::from_fn(640, 480, |_, row| {
        image::Luma([if (230..250).contains(&row) { 30 } else { 200 }])
    });
    let colour = image::DynamicImage::ImageLuma8(grey.clone()).to_rgb8();
    let paths = [
        dir.path().join("h.pgm"),
        dir.path().join("h.bmp"),
        dir.path().join("h.jpg"),
    ];
    grey.save(&paths[0]).unwrap();
    colour.save(&paths[1]).unwrap();
    grey.save(&paths[2]).unwrap();
    let args: Vec<&str> = ["detect", "--json"]
        .into_iter()
        .chain(paths.iter().map(|p| p.to_str().unwrap()))
        .collect();
    let out = perch(&args);
    assert!(out.status.success(), "{}", text(&out.stderr));
    for line in text(&out.stdout).lines() {
        let v: Value = serde_json::from_str(line).unwrap();
        assert_eq!(v["found"], true, "{v}");
        assert!((v["theta_deg"].as_f64().unwrap() - 90.0).abs() < 0.5, "{v}");
        assert!(v["rho_px"].as_f64().unwrap().abs() < 1.0, "{v}");
        assert!(
            (v["diameter_px"].as_f64().unwrap() - 20.0).abs() <= 1.5,
            "{v}"
        );
        assert_eq!(v["pwm_us"], 1500);
    }
}

#[test]
fn wrong_size_and_corrupt_images_are_named_and_the_rest_still_processed() {
    let dir = tempfile::tempdir().unwrap();
    let good = scene(dir.path(), "clean", 1);
    let small = dir.path().join("small.png");
    image::GrayImage::new(320, 240).save(&small).unwrap();
    let corrupt = dir.path().join("corrupt.jpg");
    std::fs::write(&corrupt, b"\xff\xd8\xff\xe0 not really a jpeg").unwrap();
    let missing = dir.path().join("missing.png");
    // A PNG whose header claims 200000 x 200000 pixels (160 GB as RGBA16):
    // refused from the header, before anything is allocated.
    let huge = dir.path().join("huge.png");
    let mut ihdr = b"IHDR".to_vec();
    ihdr.extend(200_000u32.to_be_bytes());
    ihdr.extend(200_000u32.to_be_bytes());
    ihdr.extend([16, 6, 0, 0, 0]);
    let mut png = b"\x89PNG\r\n\x1a\n".to_vec();
    png.extend(13u32.to_be_bytes());
    png.extend(&ihdr);
    png.extend(crc32(&ihdr).to_be_bytes());
    for chunk in [&b"IDAT"[..], b"IEND"] {
        png.extend(0u32.to_be_bytes());
        png.extend(chunk);
        png.extend(crc32(chunk).to_be_bytes());
    }
    std::fs::write(&huge, &png).unwrap();
    // The good file cut in half.
    let truncated = dir.path().join("truncated.png");
    let bytes = std::fs::read(&good).unwrap();
    std::fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
    let t = std::time::Instant::now();
    let out = perch(&[
        "detect",
        "--json",
        small.to_str().unwrap(),
        corrupt.to_str().unwrap(),
        &good,
        missing.to_str().unwrap(),
        huge.to_str().unwrap(),
        truncated.to_str().unwrap(),
    ]);
    println!("{:?}", t.elapsed());
    assert_eq!(out.status.code(), Some(1));
    let err = text(&out.stderr);
    assert!(
        err.contains(&format!(
            "{}: image is 320x240, the configured frame is 640x480",
            small.display()
        )),
        "{err}"
    );
    assert!(
        err.contains(&format!("{}: cannot decode image", corrupt.display())),
        "{err}"
    );
    assert!(
        err.contains(&format!("{}: cannot decode image", missing.display())),
        "{err}"
    );
    assert!(
        err.contains(&format!(
            "{}: image is 200000x200000, the configured frame is 640x480",
            huge.display()
        )),
        "{err}"
    );
    assert!(
        err.contains(&format!("{}: cannot decode image", truncated.display())),
        "{err}"
    );
    let stdout = text(&out.stdout);
    assert_eq!(stdout.lines().count(), 1, "{stdout}");
    assert!(stdout.contains(&good));
}

/// CRC-32 (IEEE) of a PNG chunk's type and data.
fn crc32(bytes: &[u8]) -> u32 {
    let mut c = !0u32;
    for &b in bytes {
        c ^= b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

#[test]
fn bad_config_key_and_value_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let img = scene(dir.path(), "clean", 1);
    let cfg = dir.path().join("bad.toml");
    std::fs::write(&cfg, "[binarize]\ny_treshold = 300\n").unwrap();
    let out = perch(&["detect", "--config", cfg.to_str().unwrap(), &img]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("unknown field `y_treshold`"),
        "{}",
        text(&out.stderr)
    );

    std::fs::write(&cfg, "[binarize]\ny_threshold = 2000\n").unwrap();
    let out = perch(&["config", "--config", cfg.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr)
            .contains("config key `binarize.y_threshold`: must be in 1..=1023, got 2000"),
        "{}",
        text(&out.stderr)
    );
    // `--config` is global: before the subcommand it is the same option.
    let before = perch(&["--config", cfg.to_str().unwrap(), "config"]);
    assert_eq!(before.status.code(), Some(2));
    assert_eq!(text(&before.stderr), text(&out.stderr));
}

#[test]
fn config_prints_defaults_that_load_back() {
    let out = perch(&["config"]);
    assert!(out.status.success());
    let toml_text = text(&out.stdout);
    assert!(toml_text.contains("y_threshold = 320"));
    assert!(toml_text.contains("angles K = 202"));
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("defaults.toml");
    std::fs::write(&cfg, &toml_text).unwrap();
    let again = perch(&["config", "--config", cfg.to_str().unwrap()]);
    assert_eq!(text(&again.stdout), toml_text);
}

/// docs/parameters.md is what `perch config --markdown` writes now; with a
/// configuration its values are the configuration's.
#[test]
fn the_parameter_reference_is_current_and_follows_the_configuration() {
    let out = perch(&["config", "--markdown"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let doc = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/parameters.md");
    let committed = std::fs::read_to_string(&doc).unwrap();
    assert!(
        text(&out.stdout) == committed,
        "docs/parameters.md is stale: run `perch config --markdown > docs/parameters.md`"
    );
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("c.toml");
    std::fs::write(&cfg, "[filter]\nwindow = 8\n").unwrap();
    let mine = text(&perch(&["config", "--markdown", "--config", cfg.to_str().unwrap()]).stdout);
    assert_ne!(mine, committed);
    assert!(mine.contains("| `filter.window` | 8 |"), "{mine}");
    assert!(committed.contains("| `filter.window` | 4 |"));
}

/// Frames are processed on all cores, yet the lines come in input order and
/// `--sequence` runs the low-pass filter over them in order: the same pulses
/// as the model taking the frames one by one. Twelve frames span more than
/// one batch of work on a 2-core machine; a bad file in the middle is named
/// and the rest still processed.
#[test]
fn detect_on_all_cores_keeps_input_order_and_the_filter_sequence() {
    use perch_sim::model::{Detector, Mode};
    use perch_sim::scene::{synthesize, SceneKind};
    let dir = tempfile::tempdir().unwrap();
    let p = perch_hdl::Params::default();
    let mut paths = vec![];
    let mut model = Detector::new(&p, Mode::Split);
    let mut want = vec![];
    for i in 0..12u64 {
        // Mostly the same bar with small changes, so the filter has a history.
        let kind = if i % 5 == 4 {
            SceneKind::Cables
        } else {
            SceneKind::Clean
        };
        let frame = synthesize(&p, kind, i / 3).frame;
        let path = dir.path().join(format!("{i:02}.png"));
        common::save(&frame, &path);
        want.push(model.step(&frame).pulse_us);
        paths.push(path.display().to_string());
        if i == 6 {
            let junk = dir.path().join("junk.png");
            std::fs::write(&junk, b"not a png").unwrap();
            paths.push(junk.display().to_string());
        }
    }
    let mut args = vec!["detect", "--json", "--sequence"];
    args.extend(paths.iter().map(String::as_str));
    let out = perch(&args);
    assert_eq!(out.status.code(), Some(1), "the junk file is an error");
    assert!(
        text(&out.stderr).contains("junk.png"),
        "{}",
        text(&out.stderr)
    );
    let lines: Vec<Value> = text(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let files: Vec<&str> = lines.iter().map(|l| l["file"].as_str().unwrap()).collect();
    let expected: Vec<&str> = paths
        .iter()
        .map(String::as_str)
        .filter(|f| !f.ends_with("junk.png"))
        .collect();
    assert_eq!(files, expected);
    let pulses: Vec<u32> = lines
        .iter()
        .map(|l| l["pwm_us"].as_u64().unwrap() as u32)
        .collect();
    assert_eq!(pulses, want);
    assert!(
        lines.iter().any(|l| l["filter"] == "command"),
        "the sequence must reach a filtered command"
    );
}

/// Otsu mode (the default): a single image is binarized with its own Otsu
/// threshold; with `--sequence` each with the threshold the frame before
/// left, the static one first, as the chip does. `--json` reports both.
#[test]
fn detect_in_otsu_mode_reports_the_threshold_it_used() {
    use perch_sim::model::next_threshold;
    use perch_sim::scene::{synthesize, SceneKind};
    let dir = tempfile::tempdir().unwrap();
    let p = perch_hdl::Params::default();
    assert_eq!(p.binarize.mode, perch_hdl::ThresholdMode::Otsu);
    let frames: Vec<_> = [
        (SceneKind::Clean, 1),
        (SceneKind::Dusk, 2),
        (SceneKind::Haze, 3),
    ]
    .iter()
    .map(|&(k, s)| synthesize(&p, k, s).frame)
    .collect();
    let paths: Vec<String> = frames
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let path = dir.path().join(format!("{i}.png"));
            common::save(f, &path);
            path.display().to_string()
        })
        .collect();
    // Frames go through the 8-bit PNG: the model sees what perch reads.
    let own: Vec<u32> = paths
        .iter()
        .map(|f| {
            next_threshold(
                &p,
                &perch_sim::Frame::load(std::path::Path::new(f), &p).unwrap(),
            )
            .value
        })
        .collect();
    assert!(own.iter().all(|&t| t != p.binarize.y_threshold), "{own:?}");
    let run = |sequence: bool| -> Vec<(u64, u64)> {
        let mut args = vec!["detect", "--json"];
        if sequence {
            args.push("--sequence");
        }
        args.extend(paths.iter().map(String::as_str));
        let out = perch(&args);
        assert!(out.status.success(), "{}", text(&out.stderr));
        text(&out.stdout)
            .lines()
            .map(|l| {
                let v: Value = serde_json::from_str(l).unwrap();
                (
                    v["y_threshold"].as_u64().unwrap(),
                    v["next_y_threshold"].as_u64().unwrap(),
                )
            })
            .collect()
    };
    let single = run(false);
    let seq = run(true);
    for i in 0..3 {
        assert_eq!(single[i], (own[i] as u64, own[i] as u64), "image {i} alone");
        let before = if i == 0 {
            p.binarize.y_threshold
        } else {
            own[i - 1]
        };
        assert_eq!(
            seq[i],
            (before as u64, own[i] as u64),
            "frame {i} of the sequence"
        );
    }
}

#[test]
fn scene_help_names_every_kind_and_a_dim_sky_is_refused_by_name() {
    let help = text(&perch(&["scene", "--help"]).stdout).replace("\n", " ");
    let help = help.split_whitespace().collect::<Vec<_>>().join(" ");
    use perch_sim::scene::SceneKind;
    for k in SceneKind::ALL {
        assert!(
            help.contains(k.cli_name()),
            "{} missing from: {help}",
            k.cli_name()
        );
    }
    // A dim sky as a single image: Otsu's split of it fails, so it is
    // binarized with its fallback and refused.
    let dir = tempfile::tempdir().unwrap();
    let sky = scene(dir.path(), "dim-empty-sky", 1);
    let out = perch(&["detect", "--json", &sky]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let v: Value = serde_json::from_str(text(&out.stdout).lines().next().unwrap()).unwrap();
    assert_eq!(v["found"], false);
    assert_eq!(v["refused"], "untrusted-threshold");
    assert_eq!(v["threshold_trusted"], false);
    let out = perch(&["detect", &sky]);
    assert!(text(&out.stdout).contains("no bar (refused: untrusted-threshold)"));
    // Two close cables: extracted as one hollow run, which the whole-shape
    // check refuses (its gap bins are empty).
    let cables = scene(dir.path(), "close-cables", 3);
    let out = perch(&["detect", "--json", &cables]);
    let v: Value = serde_json::from_str(text(&out.stdout).lines().next().unwrap()).unwrap();
    assert_eq!(v["found"], false, "{v}");
    assert_eq!(v["bar_like"], false, "{v}");
    assert!(
        v["length_bins"].is_u64() && v["band_bins"][0].as_u64().unwrap() > 0,
        "{v}"
    );
    let out = perch(&["detect", &cables]);
    assert!(
        text(&out.stdout).contains("(not bar-like: the band"),
        "{}",
        text(&out.stdout)
    );
}

/// `perch accuracy --rendered` on the committed rendered sample, in two
/// shards whose merged verdicts give the whole folder's table; overlapping
/// shards and a bad shard are refused by name.
#[test]
fn rendered_accuracy_in_shards_merges_to_the_whole() {
    let sample = Path::new(env!("CARGO_MANIFEST_DIR")).join("../sim/tests/data/rendered");
    let sample = sample.to_str().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let whole = perch(&["accuracy", "--rendered", sample]);
    assert!(whole.status.success(), "{}", text(&whole.stderr));
    let mut files = vec![];
    for k in 1..=2 {
        let f = dir.path().join(format!("v{k}.jsonl"));
        let out = perch(&[
            "accuracy",
            "--rendered",
            sample,
            "--shard",
            &format!("{k}/2"),
            "--verdicts",
            f.to_str().unwrap(),
        ]);
        assert!(out.status.success(), "{}", text(&out.stderr));
        files.push(f.to_str().unwrap().to_string());
    }
    let lines = |f: &str| std::fs::read_to_string(f).unwrap().lines().count();
    assert_eq!(lines(&files[0]) + lines(&files[1]), 32);
    // The sample's seeds are 16 and 17: shard 1 of 2 holds the even one.
    assert_eq!(lines(&files[0]), 16);
    let merged = perch(&["accuracy", "--merge", &files[0], &files[1]]);
    assert!(merged.status.success(), "{}", text(&merged.stderr));
    assert_eq!(text(&merged.stdout), text(&whole.stdout));
    assert!(text(&whole.stdout).contains("| **all** |"));
    // The same shard twice: a scene judged twice is refused.
    let twice = perch(&["accuracy", "--merge", &files[0], &files[0]]);
    assert_eq!(twice.status.code(), Some(2), "{}", text(&twice.stdout));
    assert!(text(&twice.stderr).contains("more than one verdict file"));
    let bad = perch(&["accuracy", "--rendered", sample, "--shard", "3/2"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(text(&bad.stderr).contains("K/N"), "{}", text(&bad.stderr));
    let empty = perch(&["accuracy", "--rendered", dir.path().to_str().unwrap()]);
    assert_eq!(empty.status.code(), Some(2));
    assert!(
        text(&empty.stderr).contains("no rendered scenes"),
        "{}",
        text(&empty.stderr)
    );
}

/// Rendered scenes through the fisheye (`sim/tests/data/rendered-fisheye`):
/// judged without `[lens]` with a note naming the lens they were rendered
/// through, with the matching `[lens]` without one; a description whose lens
/// validation refuses is refused with the reason.
#[test]
fn rendered_accuracy_through_a_lens_notes_a_configuration_without_it() {
    let sample = Path::new(env!("CARGO_MANIFEST_DIR")).join("../sim/tests/data/rendered-fisheye");
    let dir = tempfile::tempdir().unwrap();
    let without = perch(&["accuracy", "--rendered", sample.to_str().unwrap()]);
    assert!(without.status.success(), "{}", text(&without.stderr));
    let note = text(&without.stderr);
    assert!(
        note.contains("was rendered through a fisheye lens"),
        "{note}"
    );
    assert!(note.contains(r#"`model = "none"`"#), "{note}");
    assert_eq!(note.matches("note:").count(), 1, "{note}");
    let (_, fisheye) = perch_sim::lensed::wide_lenses()
        .into_iter()
        .find(|(n, _)| *n == "fisheye")
        .unwrap();
    let cfg = dir.path().join("fisheye.toml");
    std::fs::write(&cfg, fisheye.to_toml()).unwrap();
    let with = perch(&[
        "--config",
        cfg.to_str().unwrap(),
        "accuracy",
        "--rendered",
        sample.to_str().unwrap(),
    ]);
    assert!(with.status.success(), "{}", text(&with.stderr));
    assert!(
        !text(&with.stderr).contains("note:"),
        "{}",
        text(&with.stderr)
    );
    // One scene whose lens has a fifth coefficient: refused by name.
    let bad = dir.path().join("bad");
    std::fs::create_dir(&bad).unwrap();
    for ext in ["png", "prev.png", "json"] {
        let name = format!("steel-016.{ext}");
        std::fs::copy(sample.join(&name), bad.join(&name)).unwrap();
    }
    let json = bad.join("steel-016.json");
    let mut d: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    d["lens"]["dist"].as_array_mut().unwrap().push(0.0.into());
    std::fs::write(&json, d.to_string()).unwrap();
    let out = perch(&["accuracy", "--rendered", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stdout));
    let err = text(&out.stderr);
    assert!(
        err.contains("steel-016.json: not a rendered scene's description: its lens:"),
        "{err}"
    );
}

/// `perch gen --flow` and `perch sim --simulator` list every value the
/// library has, each with its help (trellis with the vendor flows), and
/// refuse another by listing them.
#[test]
fn gen_and_sim_help_list_every_flow_and_simulator() {
    use perch::flows::Flow;
    use perch::verify::cosim::Simulator;
    let flat = |args: &[&str]| {
        let out = perch(args);
        text(&out.stdout)
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
    };
    let gen = flat(&["gen", "--help"]);
    for f in Flow::ALL {
        let about = f.about().split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(
            gen.contains(&format!("- {}: {about}", f.name())),
            "{}: {gen}",
            f.name()
        );
    }
    let sim = flat(&["sim", "--help"]);
    for s in Simulator::ALL {
        assert!(
            sim.contains(&format!("- {}: {}", s.name(), s.about())),
            "{}: {sim}",
            s.name()
        );
    }
    let out = perch(&["gen", "--flow", "quartus"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("[possible values: ise, vivado, trellis]"),
        "{}",
        text(&out.stderr)
    );
}
