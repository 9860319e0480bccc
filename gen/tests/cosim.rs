//! Co-simulation of the emitted Verilog against the golden model (`perch sim`,
//! `perch testbench`): full-size frames in Verilator, the exported testbench
//! and corrupted expectations the checker must catch.

use crate::common;
use common::{
    export_small_testbench, perch, rerun_in_verilator, save, scenes, sim_matches, small, text,
};
use perch_hdl::Params;
use perch_sim::frame::Frame;
use perch_sim::model::{geometry, Detector, Mode};
use perch_sim::scene::{synthesize, SceneKind};

/// Rendered scenes of the committed sample (`sim/tests/data/rendered`), each
/// as the chip sees it: the frame before, then the judged frame.
const RENDERED: [&str; 3] = ["steel-016", "dusk-017", "empty-sky-016"];

#[test]
fn painted_and_rendered_full_size_frames_in_verilator_equal_the_model_at_every_stage() {
    let p = Params::default();
    let dir = tempfile::tempdir().unwrap();
    let mut images = scenes(
        &p,
        dir.path(),
        &[
            // Daylight, dusk and haze in turn: Otsu's threshold changes from
            // frame to frame (and is a compared field).
            (SceneKind::Clean, 1),
            (SceneKind::CrossingBars, 0),
            (SceneKind::Dusk, 2),
            (SceneKind::Dusk, 3),
            (SceneKind::Haze, 4),
            // A cable pair the whole-shape check refuses.
            (SceneKind::CloseCables, 2),
            (SceneKind::StrongSpecular, 7),
            (SceneKind::WashedOutTrap, 8),
            (SceneKind::CloudShadow, 2),
            (SceneKind::Cables, 10),
        ],
    );
    let sample =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../sim/tests/data/rendered");
    for name in RENDERED {
        images.push(sample.join(format!("{name}.prev.png")));
        images.push(sample.join(format!("{name}.png")));
    }
    // The frames exercise both issue-24 checks in the model: runs the shape
    // check refuses, and a crossing pair the chord-normalised votes decide.
    let run = |p: &Params| {
        let mut detector = Detector::new(p, Mode::Split);
        let steps: Vec<_> = images
            .iter()
            .map(|i| detector.step(&Frame::load(i, p).unwrap()).frame)
            .collect();
        steps
    };
    let steps = run(&p);
    let refused = steps
        .iter()
        .filter(|r| r.extraction.found && !r.bar_like)
        .count();
    assert!(refused >= 1, "shape-refused frames: {refused}");
    // The rendered frames take the three ways out: the steel bar found,
    // dusk refused on its threshold, the cloudy empty sky without a bar.
    let judged: Vec<_> = (0..RENDERED.len()).map(|i| &steps[11 + 2 * i]).collect();
    assert!(
        geometry(&p, &judged[0].reported()).is_some(),
        "steel: {:?}",
        judged[0].refusal
    );
    assert_eq!(judged[1].refusal.name(), Some("untrusted-threshold"));
    assert!(
        geometry(&p, &judged[2].reported()).is_none(),
        "the empty sky"
    );
    let crossing = synthesize(&p, SceneKind::CrossingBars, 0).truth.unwrap();
    let g = geometry(&p, &steps[1].reported()).expect("the crossing pair's nearer bar");
    assert!(crossing.matches(g.theta_deg, g.rho_px, 2.0, 4.0), "{g:?}");
    let mut raw = p.clone();
    raw.extract.chord_normalize = false;
    let thin = geometry(&raw, &run(&raw)[1].reported());
    let right = thin.map(|g| crossing.matches(g.theta_deg, g.rho_px, 2.0, 4.0));
    assert_ne!(
        right,
        Some(true),
        "raw votes choose the thinner bar here: {thin:?}"
    );

    // The fast camera (a pixel every 2.5 clocks, the blanking cut to the
    // post-frame work): the same frames in under a third of the cycles of
    // VGA timing, which the full-size fault campaign (`faults.rs`) runs.
    let mut args = vec!["sim", "--camera", "fast"];
    args.extend(images.iter().map(|i| i.to_str().unwrap()));
    let t = std::time::Instant::now();
    let out = perch(&args);
    let all = text(&out);
    println!("{all}\n({:?})", t.elapsed());
    assert!(out.status.success(), "{all}");
    let matches = all.lines().filter(|l| l.ends_with(": match")).count();
    assert_eq!(matches, 16, "{all}");
    assert!(all.contains("verilator: 16 of 16 frames match"), "{all}");
}

#[test]
fn the_exported_testbench_passes_and_a_corrupted_expectation_is_caught() {
    let dir = tempfile::tempdir().unwrap();
    let (p, tb, _) =
        export_small_testbench(dir.path(), &[(SceneKind::Clean, 1), (SceneKind::Cables, 3)]);
    for f in [
        "perch_top.v",
        "perch_tb.v",
        "pixels.hex",
        "exp_raw.hex",
        "exp_comb.hex",
        "exp_rec.hex",
        "exp_video.hex",
    ] {
        assert!(tb.join(f).exists(), "{f} not written");
    }

    // As a user would run it (the command `perch testbench` prints): it
    // finishes by itself and says PASS. Built once in Verilator; it reads
    // its expectations when it starts, so each run below sees the edits.
    // (An exported testbench in Icarus is tests/fusesoc.rs's; a rendered
    // pair in Icarus, tests/top_icarus.rs.)
    let mut run_again = rerun_in_verilator(&tb);
    let printed = run_again();
    println!("{printed}");
    assert!(
        printed.contains("FRAME 0 MATCH") && printed.contains("FRAME 1 MATCH"),
        "{printed}"
    );
    assert!(printed.lines().any(|l| l == "PASS"), "{printed}");

    // One expected word off by one in frame 1's Hough space and one in frame
    // 0's combined space: the checker must name each frame, stage and cell.
    let corrupt = |file: &str, frame: usize| -> (String, u32) {
        let hex = tb.join(file);
        let mut words: Vec<String> = std::fs::read_to_string(&hex)
            .unwrap()
            .lines()
            .map(str::to_string)
            .collect();
        let per_frame = words.len() / 2;
        let at = (frame * per_frame..(frame + 1) * per_frame)
            .find(|&i| words[i] != "000")
            .expect("the frame votes somewhere");
        let v = u32::from_str_radix(&words[at], 16).unwrap();
        words[at] = format!("{:03x}", v + 1);
        std::fs::write(&hex, words.join("\n") + "\n").unwrap();
        let half = p.half_angles();
        let (slice, addr) = (
            (at - frame * per_frame) / 1024,
            (at - frame * per_frame) % 1024,
        );
        let angle = slice + half * (addr >> 9);
        let area = if addr & 256 != 0 { "outer" } else { "inner" };
        (format!("angle {angle} {area} bin {}", addr & 255), v)
    };
    let clean = dir.path().join("clean");
    std::fs::create_dir(&clean).unwrap();
    for f in ["exp_raw.hex", "exp_comb.hex"] {
        std::fs::copy(tb.join(f), clean.join(f)).unwrap();
    }
    let (raw_cell, raw_v) = corrupt("exp_raw.hex", 1);
    let (comb_cell, comb_v) = corrupt("exp_comb.hex", 0);
    let printed = run_again();
    println!("{printed}");
    for want in [
        format!(
            "FRAME 1 MISMATCH Hough space {raw_cell}: hardware {raw_v}, model {}",
            raw_v + 1
        ),
        format!(
            "FRAME 0 MISMATCH combined space {comb_cell}: hardware {comb_v}, model {}",
            comb_v + 1
        ),
    ] {
        assert!(printed.contains(&want), "expected `{want}` in:\n{printed}");
    }
    assert!(!printed.lines().any(|l| l.ends_with(" MATCH")), "{printed}");
    assert!(printed.lines().any(|l| l.starts_with("FAIL")), "{printed}");

    // The spaces restored, one pixel of frame 1's video changed: named with
    // its position and both values, frame 0 still matching.
    for f in ["exp_raw.hex", "exp_comb.hex"] {
        std::fs::copy(clean.join(f), tb.join(f)).unwrap();
    }
    let hex = tb.join("exp_video.hex");
    let mut words: Vec<String> = std::fs::read_to_string(&hex)
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect();
    let w = p.frame.width as usize;
    let at = words.len() / 2 + 5 * w + 7;
    let was = words[at].clone();
    words[at] = if was == "ffffff" {
        "000000".into()
    } else {
        "ffffff".into()
    };
    std::fs::write(&hex, words.join("\n") + "\n").unwrap();
    let printed = run_again();
    let want = format!(
        "FRAME 1 MISMATCH video pixel (7, 5): hardware {was}, model {}",
        words[at]
    );
    assert!(printed.contains(&want), "expected `{want}` in:\n{printed}");
    assert!(printed.contains("FRAME 0 MATCH"), "{printed}");

    // The video restored; frame 0's count of inner object pixels one more,
    // frame 1's refusal bits set where the model refuses nothing: both named.
    std::fs::write(&hex, {
        words[at] = was;
        words.join("\n") + "\n"
    })
    .unwrap();
    let fields = perch_sim::expect::record_fields(&p);
    let rec = fields.len();
    let pos = |f| fields.iter().position(|&g| g == f).unwrap();
    let hex = tb.join("exp_rec.hex");
    let mut words: Vec<String> = std::fs::read_to_string(&hex)
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect();
    assert_eq!(words.len(), 2 * rec);
    let count_at = pos(perch_sim::expect::Field::InnerObjects);
    let count = u32::from_str_radix(&words[count_at], 16).unwrap();
    words[count_at] = format!("{:08x}", count + 1);
    let refusal_at = rec + pos(perch_sim::expect::Field::Refusal);
    assert_eq!(u32::from_str_radix(&words[refusal_at], 16).unwrap(), 0);
    words[refusal_at] = format!("{:08x}", 1);
    std::fs::write(&hex, words.join("\n") + "\n").unwrap();
    let printed = run_again();
    for want in [
        format!(
            "FRAME 0 MISMATCH inner object pixels 0: hardware {count}, model {}",
            count + 1
        ),
        "FRAME 1 MISMATCH refusal 0: hardware 0, model 1".to_string(),
    ] {
        assert!(printed.contains(&want), "expected `{want}` in:\n{printed}");
    }
}

#[test]
fn perch_sim_runs_each_simulator_and_refuses_bad_images() {
    let dir = tempfile::tempdir().unwrap();
    let (p, cfg) = small(dir.path());
    let images = scenes(
        &p,
        dir.path(),
        &[(SceneKind::Clean, 2), (SceneKind::NearVertical, 1)],
    );
    let cfg_s = cfg.to_str().unwrap();
    // Both simulators, judged the same way: Verilator in both camera
    // timings, rust-hdl (about 3,000 cycles a second) on the fast camera
    // only, for the suite's time.
    for (sim, cameras) in [
        ("verilator", &["vga30", "fast"][..]),
        ("rust-hdl", &["fast"][..]),
    ] {
        for &camera in cameras {
            let mut args = vec![
                "sim",
                "--board",
                "none",
                "--config",
                cfg_s,
                "--simulator",
                sim,
                "--camera",
                camera,
            ];
            args.extend(images.iter().map(|i| i.to_str().unwrap()));
            let out = perch(&args);
            let all = text(&out);
            assert!(out.status.success(), "{sim} {camera}: {all}");
            assert!(
                all.contains(&format!("{sim}: 2 of 2 frames match")),
                "{sim} {camera}: {all}"
            );
        }
    }
    // rust-hdl's waveform: a VCD of the chip's signals from the first millisecond.
    let vcd = dir.path().join("chip.vcd");
    let out = perch(&[
        "sim",
        "--board",
        "none",
        "--config",
        cfg_s,
        "--simulator",
        "rust-hdl",
        "--vcd",
        vcd.to_str().unwrap(),
        "--stop-after-ms",
        "1",
        images[0].to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "a frame not reached: {}",
        text(&out)
    );
    let waves = std::fs::read_to_string(&vcd).unwrap();
    assert!(
        waves.contains("$timescale") && waves.contains("pwm_yaw") && waves.contains("#999"),
        "{}",
        &waves[..waves.len().min(2000)]
    );
    // Icarus's waveform and its GTKWave save file: every trace it lists is
    // a variable of the VCD, grouped by block, none left out.
    let vcd = dir.path().join("icarus.vcd");
    let out = perch(&[
        "sim",
        "--board",
        "none",
        "--config",
        cfg_s,
        "--simulator",
        "icarus",
        "--vcd",
        vcd.to_str().unwrap(),
        "--stop-after-ms",
        "1",
        images[0].to_str().unwrap(),
    ]);
    let all = text(&out);
    assert!(!all.contains("not in the waveform"), "{all}");
    let gtkw = std::fs::read_to_string(dir.path().join("icarus.gtkw")).unwrap();
    let header: String = std::fs::read_to_string(&vcd)
        .unwrap()
        .lines()
        .take_while(|l| !l.contains("$enddefinitions"))
        .collect::<Vec<_>>()
        .join("\n");
    let traces: Vec<&str> = gtkw
        .lines()
        .filter(|l| l.starts_with("perch_tb.dut."))
        .collect();
    let groups = gtkw.lines().filter(|l| l.starts_with("@800200")).count();
    assert_eq!(groups, 9, "{gtkw}");
    assert!(traces.len() > 40, "{gtkw}");
    for t in &traces {
        // The variable's own name, as the VCD declares it (`$var wire 10 ! cam_data [9:0] $end`).
        let leaf = t.rsplit('.').next().unwrap().split('[').next().unwrap();
        assert!(header.contains(&format!(" {leaf} ")), "{t} not in the VCD");
    }
    assert!(
        gtkw.contains("perch_tb.dut.core.front.sequencer.\\phase_r$q[2:0]"),
        "{gtkw}"
    );
    assert!(
        gtkw.contains(&format!("[dumpfile] \"{}\"", vcd.display())),
        "{gtkw}"
    );
    // It opens on the first frame (VSYNC to the end of its blanking), in
    // the VCD's unit, at a zoom that shows that span, the window sized.
    let unit_ps = perch::verify::gtkw::timescale_ps(&header).unwrap();
    let timing = perch_sim::stimulus::Camera::Vga30.timing(&p);
    let start_ps = timing.lead_cycles * timing.pclk_ps;
    let end_ps = start_ps + timing.frame_cycles(&p) * timing.pclk_ps;
    let view =
        perch::verify::gtkw::view_lines(perch::verify::gtkw::View { start_ps, end_ps }, unit_ps);
    assert!(gtkw.contains(&view), "{view}\nnot in\n{gtkw}");
    assert!(
        gtkw.contains(&format!(
            "[timestart] {}\n",
            (start_ps as f64 / unit_ps).round()
        )),
        "{gtkw}"
    );
    assert!(gtkw.contains("[size] 1600 900\n"), "{gtkw}");
    // A span the user names, refused when it ends before it starts.
    let out = perch(&[
        "sim",
        "--vcd",
        "x.vcd",
        "--view",
        "5..2",
        images[0].to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(
        text(&out).contains("the view must end after it starts"),
        "{}",
        text(&out)
    );

    // A full-size image with the small configuration, and a file that is no image.
    let big = dir.path().join("big.png");
    save(
        &synthesize(&Params::default(), SceneKind::Clean, 1).frame,
        &big,
    );
    let out = perch(&[
        "sim",
        "--board",
        "none",
        "--config",
        cfg_s,
        big.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(
        text(&out).contains("640x480") && text(&out).contains("64x48"),
        "{}",
        text(&out)
    );
    let junk = dir.path().join("junk.png");
    std::fs::write(&junk, b"not a png").unwrap();
    let out = perch(&[
        "sim",
        "--board",
        "none",
        "--config",
        cfg_s,
        junk.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(text(&out).contains("junk.png"), "{}", text(&out));
}

/// PID at chip level (its D and P terms are PD's; PD alone is compared at
/// block level, sim/tests/yaw_control.rs): a bar turning a few degrees a
/// frame, through the emitted Verilog in Verilator, every register of the
/// controller compared each frame.
#[test]
fn pid_control_equals_the_model_at_chip_level() {
    use perch_hdl::Controller;
    use perch_sim::expect::expectations;
    use perch_sim::scene::{render_bar, Bar};
    let dir = tempfile::tempdir().unwrap();
    let (mut p, _) = small(dir.path());
    p.yaw.controller = Controller::Pid;
    p.yaw.integral_frames = 2.0;
    p.yaw.integral_limit_deg = 6.0;
    p.validate().unwrap();
    let cfg = dir.path().join("pid.toml");
    std::fs::write(&cfg, p.to_toml()).unwrap();
    let frames: Vec<_> = (0..6)
        .map(|i| {
            let bar = Bar {
                theta_deg: 60.0 + 4.0 * i as f64,
                rho_px: 2.0,
                diameter_px: 6.0,
            };
            render_bar(&p, bar, i)
        })
        .collect();
    // The terms are exercised: the error changes frame to frame, Σe is non-zero.
    let want = expectations(&p, &frames);
    let changes = want
        .windows(2)
        .filter(|w| w[0].prev_valid && w[1].prev_valid && w[0].prev_error != w[1].prev_error)
        .count();
    assert!(changes >= 3, "{want:?}");
    assert!(want.iter().any(|r| r.integral != 0), "{want:?}");
    let paths: Vec<_> = frames
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let path = dir.path().join(format!("pid-{i}.png"));
            save(f, &path);
            path
        })
        .collect();
    let mut args = vec!["sim", "--board", "none", "--config", cfg.to_str().unwrap()];
    args.extend(paths.iter().map(|p| p.to_str().unwrap()));
    sim_matches(&args, "verilator", 6);
}

/// The receiver scenarios through the emitted Verilog: the operator's
/// manual stick passing through, the trigger switched at awkward moments,
/// the receiver lost and malformed; every PWM pulse on the pin compared
/// (mode and width, one per PWM frame).
#[test]
fn receiver_scenarios_through_the_emitted_verilog_equal_the_model() {
    let dir = tempfile::tempdir().unwrap();
    let (p, cfg) = small(dir.path());
    let images = scenes(
        &p,
        dir.path(),
        &[
            (SceneKind::Clean, 1),
            (SceneKind::Clean, 2),
            (SceneKind::Cables, 3),
            (SceneKind::Clean, 4),
        ],
    );
    for rc in ["manual", "switching", "lost"] {
        let mut args = vec![
            "sim",
            "--board",
            "none",
            "--config",
            cfg.to_str().unwrap(),
            "--rc",
            rc,
        ];
        args.extend(images.iter().map(|i| i.to_str().unwrap()));
        let out = perch(&args);
        let all = text(&out);
        assert!(out.status.success(), "{rc}: {all}");
        assert!(
            all.contains("verilator: 4 of 4 frames match"),
            "{rc}: {all}"
        );
    }
}

/// The small chip with Otsu's threshold: its pass (about 20,000 clocks) is
/// longer than the small front half's post-frame work, so the chip takes no
/// pixel until it is done; dusk and daylight in turn change the threshold.
/// Refused frames among them: a dim sky under the first frame's configured
/// threshold and dusk under daylight's split (crowded), and frames after a
/// dusk frame and after a sky alone (untrusted: those splits failed, the
/// fallback in force); the counts and the refusal bits are compared fields. Verilator in both camera timings.
#[test]
fn the_small_chip_with_otsu_equals_the_model_in_both_camera_timings() {
    let dir = tempfile::tempdir().unwrap();
    let p = perch_sim::configs::chip_otsu_64x48();
    assert!(
        perch_hdl::otsu::pass_clocks(&p)
            > perch_hdl::front_half::PhaseLengths::new(&p).to_result() * 2,
        "the pass must outlast the front half's work here"
    );
    let cfg = dir.path().join("otsu.toml");
    std::fs::write(&cfg, p.to_toml()).unwrap();
    let images = scenes(
        &p,
        dir.path(),
        &[
            (SceneKind::DimEmptySky, 1),
            (SceneKind::Clean, 1),
            (SceneKind::Clean, 2),
            (SceneKind::Dusk, 2),
            (SceneKind::Dusk, 3),
            (SceneKind::EmptySky, 3),
            (SceneKind::Clean, 4),
            (SceneKind::Haze, 3),
        ],
    );
    // The model on the same sequence: which frames are refused, and why.
    let mut detector = perch_sim::model::Detector::new(&p, perch_sim::model::Mode::Split);
    let steps: Vec<_> = images
        .iter()
        .map(|i| detector.step(&perch_sim::Frame::load(i, &p).unwrap()).frame)
        .collect();
    // Bit 1 crowded: the dim sky under the configured threshold, and dusk
    // under daylight's split. Bit 0 untrusted: after the dim sky, after the
    // first dusk frame (its split fails the contrast floor) and after the
    // sky alone, the last with a bar extracted.
    let bits: Vec<u32> = steps.iter().map(|r| r.refusal.bits()).collect();
    assert_eq!(bits, [2, 1, 0, 2, 1, 0, 1, 0]);
    assert!(steps[6].extraction.found && !steps[6].found());
    assert_eq!(steps.iter().filter(|r| r.found()).count(), 1);
    for (sim, camera) in [("verilator", "vga30"), ("verilator", "fast")] {
        let mut args = vec![
            "sim",
            "--board",
            "none",
            "--config",
            cfg.to_str().unwrap(),
            "--simulator",
            sim,
            "--camera",
            camera,
        ];
        args.extend(images.iter().map(|i| i.to_str().unwrap()));
        let out = perch(&args);
        let all = text(&out);
        println!("{sim} {camera}: {all}");
        assert!(out.status.success(), "{sim} {camera}: {all}");
        assert!(
            all.contains(&format!("{sim}: 8 of 8 frames match")),
            "{sim} {camera}: {all}"
        );
    }
}
