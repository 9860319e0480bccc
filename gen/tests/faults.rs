//! Camera faults at the pins (`perch sim --faults`, `perch testbench
//! --faults`): every kind injected into streams of frames through the
//! emitted Verilog in Verilator; each fault must be handled as the docs say
//! (`perch_sim::faults`) and every good frame must match the model.

use crate::common;
use common::{perch, rerun_in_verilator, scenes, small, text};
use perch_hdl::Params;
use perch_sim::faults::{plan, Effect, FaultKind};
use perch_sim::scene::SceneKind;
use std::path::{Path, PathBuf};

const KINDS: [SceneKind; 6] = [
    SceneKind::Clean,
    SceneKind::Clutter,
    SceneKind::NearVertical,
    SceneKind::Cables,
    SceneKind::ClutterOnly,
    SceneKind::TwoBars,
];

/// `n` synthesized frames of several kinds.
fn stream(p: &Params, dir: &Path, n: usize) -> Vec<PathBuf> {
    let list: Vec<(SceneKind, u64)> = (0..n)
        .map(|i| (KINDS[i % KINDS.len()], 100 + i as u64))
        .collect();
    scenes(p, dir, &list)
}

/// Run `perch sim --faults` and check its verdicts: exit 0, every good
/// frame a match, every fault handled the way its effect says, each kind
/// at least `per_kind` times.
fn campaign(config: Option<&Path>, images: &[PathBuf], faults: usize, seed: u64, per_kind: usize) {
    let (f, s) = (faults.to_string(), seed.to_string());
    let mut args = vec!["sim", "--board", "none", "--faults", &f, "--seed", &s];
    if let Some(c) = config {
        args.extend(["--config", c.to_str().unwrap()]);
    }
    args.extend(images.iter().map(|i| i.to_str().unwrap()));
    let out = perch(&args);
    let all = text(&out);
    println!("{all}");
    assert!(out.status.success(), "{all}");
    let good = images.len() - faults;
    assert!(
        all.contains(&format!(
            "verilator: {good} of {good} frames match, {faults} of {faults} faults handled"
        )),
        "{all}"
    );
    let how = |e: Effect| match e {
        Effect::Aborted => "frame aborted, banks cleared, yaw command kept, error LED on",
        Effect::Late => "the frame's result stands, error LED on",
        Effect::Swallowed => "merged into the frame before and dropped",
        Effect::Intact => "nothing lost",
        Effect::Reset => "the chip back to its power-up state",
    };
    let p = match config {
        Some(c) => Params::from_toml(&std::fs::read_to_string(c).unwrap()).unwrap(),
        None => Params::default(),
    };
    let planned = plan(&p, images.len(), faults, seed).unwrap();
    for kind in FaultKind::ALL {
        let lines: Vec<&str> = all
            .lines()
            .filter(|l| l.contains(&format!(": fault {} (", kind.name())))
            .collect();
        assert!(
            lines.len() >= per_kind,
            "{} {} times:\n{all}",
            kind.name(),
            lines.len()
        );
    }
    for (i, fault) in planned.iter().enumerate() {
        let line = all
            .lines()
            .find(|l| l.starts_with(&format!("frame {i} (")))
            .unwrap_or_else(|| panic!("no line for frame {i}:\n{all}"));
        match fault {
            None => assert!(line.ends_with(": match"), "{line}"),
            Some(f) => {
                let want = format!(": fault {} ({}): handled (", f.kind.name(), f.describe());
                assert!(line.contains(&want), "{line}");
                assert!(line.contains(how(f.effect(&p))), "{line}");
            }
        }
    }
}

/// The campaign: 100 frames of the small chip with 32 faults, every kind
/// four times (the kinds in turn, seeded).
#[test]
fn a_campaign_of_32_faults_in_100_frames_is_handled_in_verilator() {
    let dir = tempfile::tempdir().unwrap();
    let (p, cfg) = small(dir.path());
    let images = stream(&p, dir.path(), 100);
    campaign(Some(&cfg), &images, 32, 7, 4);
}

/// Four faults at full size (640x480, VGA timing), the seed chosen for the
/// kinds whose handling depends on the blanking: missing lines (seen at the
/// next VSYNC, the aborted pass in that frame's blanking), a missing VSYNC,
/// extra lines (seen during the post-frame work), a reset mid-frame.
#[test]
fn four_faults_are_handled_at_full_size_in_verilator() {
    let p = Params::default();
    let dir = tempfile::tempdir().unwrap();
    let images = stream(&p, dir.path(), 9);
    let kinds: Vec<FaultKind> = plan(&p, 9, 4, 205)
        .unwrap()
        .iter()
        .flatten()
        .map(|f| f.kind)
        .collect();
    for k in [
        FaultKind::MissingLines,
        FaultKind::MissingVsync,
        FaultKind::ExtraLines,
        FaultKind::ResetPulse,
    ] {
        assert!(
            kinds.contains(&k),
            "seed 205 no longer gives {}: {kinds:?}",
            k.name()
        );
    }
    campaign(None, &images, 4, 205, 0);
}

/// The exported testbench with faults passes, and the checker sees what a
/// fault must do: an error LED that stayed dark, a frame that went on to a
/// result where it should have been dropped, an abort that never came.
#[test]
fn the_fault_checks_catch_a_chip_that_ignores_a_fault() {
    let dir = tempfile::tempdir().unwrap();
    let (p, cfg) = small(dir.path());
    let images = stream(&p, dir.path(), 12);
    let (faults, seed) = (5, 11);
    let tb = dir.path().join("tb");
    let mut args = vec![
        "testbench",
        "--board",
        "none",
        "--config",
        cfg.to_str().unwrap(),
        "--faults",
        "5",
        "--seed",
        "11",
        "--out",
        tb.to_str().unwrap(),
        "--image",
    ];
    args.extend(images.iter().map(|i| i.to_str().unwrap()));
    let out = perch(&args);
    assert!(out.status.success(), "{}", text(&out));
    let mut go = rerun_in_verilator(&tb);
    let printed = go();
    assert!(printed.lines().any(|l| l == "PASS"), "{printed}");

    let planned = plan(&p, images.len(), faults, seed).unwrap();
    let aborted = planned
        .iter()
        .position(|f| f.is_some_and(|f| f.effect(&p) == Effect::Aborted))
        .expect("an aborting fault in the plan");
    let edit = |file: &str, f: &dyn Fn(&mut Vec<String>)| {
        let path = tb.join(file);
        let mut lines: Vec<String> = std::fs::read_to_string(&path)
            .unwrap()
            .lines()
            .map(str::to_string)
            .collect();
        f(&mut lines);
        std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    };
    let keep = |file: &str| std::fs::read_to_string(tb.join(file)).unwrap();
    let (rec0, slots0) = (keep("exp_rec.hex"), keep("slots.hex"));

    // The model says the error LED is dark after the aborted frame.
    let fields = perch_sim::expect::record_fields(&p);
    let led = fields
        .iter()
        .position(|f| *f == perch_sim::expect::Field::LedError)
        .unwrap();
    let result_slots: Vec<usize> = keep("exp_slot.hex")
        .lines()
        .map(|l| usize::from_str_radix(l, 16).unwrap())
        .collect();
    let after = result_slots.iter().position(|&s| s == aborted + 1).unwrap();
    edit("exp_rec.hex", &|l| {
        l[after * fields.len() + led] = format!("{:08x}", 0)
    });
    let printed = go();
    let want = format!(
        "FRAME {} MISMATCH led error 0: hardware 1, model 0",
        aborted + 1
    );
    assert!(printed.contains(&want), "expected `{want}` in:\n{printed}");
    std::fs::write(tb.join("exp_rec.hex"), &rec0).unwrap();

    // The camera sends the faulty frame whole (its fault cleared): it goes
    // on to a result and is never aborted.
    edit("slots.hex", &|l| {
        let v = u64::from_str_radix(&l[aborted], 16).unwrap() & !((1u64 << 48) - 1);
        l[aborted] = format!("{v:013x}");
    });
    let printed = go();
    for want in [
        format!("FRAME {aborted} MISMATCH a result where the model has none"),
        format!("FRAME {aborted} MISMATCH never aborted"),
    ] {
        assert!(printed.contains(&want), "expected `{want}` in:\n{printed}");
    }
    assert!(printed.lines().any(|l| l.starts_with("FAIL")), "{printed}");
    std::fs::write(tb.join("slots.hex"), &slots0).unwrap();
}

/// Bad fault options are named and refused before anything is built.
#[test]
fn bad_fault_options_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (p, cfg) = small(dir.path());
    let images = stream(&p, dir.path(), 4);
    let c = cfg.to_str().unwrap();
    let imgs: Vec<&str> = images.iter().map(|i| i.to_str().unwrap()).collect();
    for (extra, want) in [
        (
            vec!["--faults", "2"],
            "--faults: 2 faults need at least 5 frames",
        ),
        (
            vec!["--faults", "1", "--camera", "fast"],
            "--faults needs --camera vga30",
        ),
        (
            vec!["--faults", "1", "--simulator", "rust-hdl"],
            "--faults runs in the Verilog testbench",
        ),
        (vec!["--faults", "x"], "invalid value 'x'"),
    ] {
        let mut args = vec!["sim", "--board", "none", "--config", c];
        args.extend(extra.iter());
        args.extend(imgs.iter());
        let out = perch(&args);
        let all = text(&out);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {all}");
        assert!(all.contains(want), "{extra:?}: expected `{want}` in {all}");
    }
}
