//! `perch gen`: the committed verilog-out/ is what the generator writes now,
//! and real tools accept it.

use std::path::Path;
use std::process::Command;

fn perch(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_perch"))
        .args(args)
        .output()
        .expect("run perch")
}

fn committed() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../verilog-out")
}

#[test]
fn verilog_out_is_what_perch_gen_writes_now() {
    let dir = tempfile::tempdir().unwrap();
    let out = perch(&["gen", "--out", dir.path().to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in [
        "perch_top.v",
        "perch_top.ucf",
        "perch_top.prj",
        "perch_top.xst",
        "build_ise.sh",
        "perch_top.tcl",
    ] {
        let fresh = std::fs::read(dir.path().join(f)).unwrap();
        let kept = std::fs::read(committed().join(f)).unwrap_or_else(|_| {
            panic!("verilog-out/{f} is missing: run `cargo run --release -p perch -- gen`")
        });
        assert!(
            fresh == kept,
            "verilog-out/{f} is stale: run `cargo run --release -p perch -- gen` and commit"
        );
    }
    // Deterministic: a second run writes the same bytes.
    let again = tempfile::tempdir().unwrap();
    assert!(perch(&["gen", "--out", again.path().to_str().unwrap()])
        .status
        .success());
    assert_eq!(
        std::fs::read(again.path().join("perch_top.v")).unwrap(),
        std::fs::read(dir.path().join("perch_top.v")).unwrap()
    );
}

#[test]
fn icarus_compiles_the_emitted_verilog() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new("iverilog")
        .args(["-g2001", "-o"])
        .arg(dir.path().join("a.out"))
        .arg(committed().join("perch_top.v"))
        .output()
        .expect("iverilog not found: ./scripts/test-all.sh installs it");
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn unknown_board_and_bad_config_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = perch(&[
        "gen",
        "--board",
        "nosuch",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("unknown board `nosuch`") && err.contains("atlys"),
        "{err}"
    );
    let cfg = dir.path().join("c.toml");
    std::fs::write(&cfg, "[video]\ncolor_bits = 4\n").unwrap();
    let out = perch(&[
        "gen",
        "--config",
        cfg.to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("`vid_r<7>`, which is not a port bit"));
}
