//! `perch program` and `perch build --program` against a stand-in
//! openFPGALoader that records its arguments: the board's name, SRAM or
//! flash, the bitstream; the command line printed; a missing loader, a
//! board it cannot reach, a board perch cannot program and a missing
//! bitstream each refused with what to install, plug in or build.

use crate::common;
use common::{perch_with_path, stand_in, text};
use std::path::Path;

fn recorded(bin: &Path) -> Vec<String> {
    std::fs::read_to_string(bin.join("args.txt"))
        .unwrap_or_default()
        .lines()
        .map(str::to_string)
        .collect()
}

#[test]
fn perch_program_runs_openfpgaloader_with_the_boards_name_and_refuses_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let bit = dir.path().join("perch_top.bit");
    std::fs::write(&bit, b"bitstream").unwrap();
    let bit_s = bit.to_str().unwrap();
    let system = std::env::var("PATH").unwrap();
    let bin = stand_in(dir.path(), "done", 0);
    let path = format!("{}:{system}", bin.display());

    // SRAM by default, flash with --flash; the command line printed.
    let out = perch_with_path(&["program", "--board", "ulx3s", bit_s], &path);
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(recorded(&bin), ["-b", "ulx3s", bit_s]);
    assert!(
        text(&out).contains(&format!("perch program: openFPGALoader -b ulx3s {bit_s}")),
        "{}",
        text(&out)
    );
    let out = perch_with_path(&["program", "--board", "ulx3s", "--flash", bit_s], &path);
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(recorded(&bin), ["-b", "ulx3s", "-f", bit_s]);
    let out = perch_with_path(&["program", "--board", "nexys-a7", bit_s], &path);
    assert!(out.status.success(), "{}", text(&out));
    assert_eq!(recorded(&bin), ["-b", "nexys_a7_100", bit_s]);

    // A board perch has no openFPGALoader name for: refused, the loader not run.
    std::fs::remove_file(bin.join("args.txt")).unwrap();
    let out = perch_with_path(&["program", "--board", "atlys", bit_s], &path);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(
        text(&out).contains("board `atlys` has no openFPGALoader board name"),
        "{}",
        text(&out)
    );
    assert!(recorded(&bin).is_empty());
    // No bitstream: named, with the command that writes it.
    let missing = dir.path().join("none.bit");
    let out = perch_with_path(
        &["program", "--board", "ulx3s", missing.to_str().unwrap()],
        &path,
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out).contains("`perch build --board ulx3s` writes it"),
        "{}",
        text(&out)
    );
    // No loader on PATH: what to install.
    let out = perch_with_path(&["program", "--board", "ulx3s", bit_s], "/nonexistent");
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out).contains("apt-get install -y openfpgaloader"),
        "{}",
        text(&out)
    );
    // The board not there: the loader's own words, and what to check.
    let failing = tempfile::tempdir().unwrap();
    let bin = stand_in(
        failing.path(),
        "unable to open ftdi device: -3 (device not found)",
        1,
    );
    let path = format!("{}:{system}", bin.display());
    let out = perch_with_path(&["program", "--board", "ulx3s", bit_s], &path);
    assert_eq!(out.status.code(), Some(2));
    let all = text(&out);
    assert!(all.contains("is it plugged in by its USB port"), "{all}");
    assert!(all.contains("unable to open ftdi device"), "{all}");
}

#[test]
fn perch_build_program_checks_the_loader_and_the_board_before_building() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("b");
    let out_s = out_dir.to_str().unwrap();
    let none = "/nonexistent";
    // Without the loader, refused before any tool runs (no project written).
    let out = perch_with_path(
        &["build", "--board", "ulx3s", "--out", out_s, "--program"],
        none,
    );
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(
        text(&out).contains("--program: openFPGALoader is not on PATH"),
        "{}",
        text(&out)
    );
    assert!(!out_dir.exists());
    // A board perch cannot program: refused the same way.
    let bin = stand_in(dir.path(), "done", 0);
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap());
    let out = perch_with_path(
        &["build", "--board", "atlys", "--out", out_s, "--program"],
        &path,
    );
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(
        text(&out).contains("board `atlys` has no openFPGALoader board name"),
        "{}",
        text(&out)
    );
    assert!(!out_dir.exists());
    // --flash wants --program.
    let out = perch_with_path(&["build", "--board", "ulx3s", "--flash"], &path);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
}
