//! The emitted Verilog of a reduced configuration in Icarus, two frames
//! through the pins in automatic mode: every stage of every frame and every
//! PWM pulse on the pin equal the golden model (`perch sim --simulator
//! icarus`, the self-checking testbench). rust-hdl's simulation of the same
//! chip is `sim/tests/top.rs`.

mod common;
use common::{args, scenes, sim_matches, small};
use perch_sim::scene::SceneKind;

#[test]
fn icarus_runs_two_frames_of_the_small_chip_equal_to_the_model() {
    let dir = tempfile::tempdir().unwrap();
    let (p, cfg) = small(dir.path());
    let images = scenes(
        &p,
        dir.path(),
        &[(SceneKind::Clean, 1), (SceneKind::NearVertical, 1)],
    );
    let mut a = vec![
        "sim",
        "--simulator",
        "icarus",
        "--config",
        cfg.to_str().unwrap(),
    ];
    a.extend(args(&images));
    let all = sim_matches(&a, "icarus", 2);
    let pulses: u32 = all
        .split("PWM pulses compared")
        .next()
        .and_then(|s| s.rsplit("; ").next())
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or_else(|| panic!("no pulse count in:\n{all}"));
    assert!(pulses >= 6, "{pulses} pulses compared");
}
