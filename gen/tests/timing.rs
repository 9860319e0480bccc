//! `perch timing`: each block whose paths have set the system clock, placed
//! and routed alone through the open ECP5 flow at the chip's clocks with
//! 15 % margin (115 MHz for the default 100 MHz chip), in a couple of
//! minutes; a twin with a long unregistered chain fails by name.

use crate::common;
use common::{perch, text};
use perch::flows::trellis::blocks::BLOCKS;

/// Blocks that do not yet close alone at the margin, each with the Fmax it
/// reached when this list was written (the best of seeds 1 and 2): none
/// since issue 36's pipelining; a block that falls short again goes here,
/// with its figure, only while it is being mended.
const NOT_YET: [(&str, f64); 0] = [];

/// nextpnr's placement moves with any change to the emitted names: the
/// best of two seeds of the yaw control read 112.8 and then 101.9 MHz
/// between two commits that changed other blocks only, so each block is
/// held to this share of its figure: 115 MHz, or its entry in `NOT_YET`.
/// A block slowed by more than that fails.
const NOISE: f64 = 0.90;

/// The table's line for `block` on `clock`: (Fmax, asked, verdict).
fn line<'a>(table: &'a str, block: &str, clock: &str) -> Option<(f64, f64, &'a str)> {
    table.lines().find_map(|l| {
        let rest = l.strip_prefix(block)?;
        let cols: Vec<&str> = rest.split_whitespace().collect();
        // module, clock, Fmax, asked, slack, LUT4, FF, verdict...
        if cols.get(1) != Some(&clock) {
            return None;
        }
        Some((
            cols[2].parse().ok()?,
            cols[3].parse().ok()?,
            l.rsplit("  ").next()?,
        ))
    })
}

#[test]
fn every_block_alone_keeps_its_clock_and_a_slow_twin_fails_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("timing");
    // One placement a block (`--seeds 1`: the suite's time; every block's
    // seed 1 has had 13 % or more above the floor); the best of two seeds
    // is checked on the shape check below.
    let run = perch(&["timing", "--seeds", "1", "--out", out.to_str().unwrap()]);
    let all = text(&run);
    println!("{all}");
    let table = std::fs::read_to_string(out.join("timing.txt")).unwrap();
    assert!(table.contains("the system clock asked at 115.00 MHz, the camera's at 27.60 MHz"));
    let mut short = 0;
    for b in BLOCKS {
        let (fmax, asked, verdict) = line(&table, b.name, "clock")
            .unwrap_or_else(|| panic!("no line for {}:\n{table}", b.name));
        assert_eq!(asked, 115.0, "{}", b.name);
        let figure = NOT_YET
            .iter()
            .find(|(n, _)| *n == b.name)
            .map_or(115.0, |(_, f)| *f);
        assert!(
            fmax >= figure * NOISE,
            "{} slowed: {fmax} MHz, its figure {figure}",
            b.name
        );
        // The verdict is against the asked 115 MHz, and a short block is named.
        assert_eq!(
            verdict,
            if fmax >= 115.0 { "met" } else { "TOO SLOW" },
            "{}",
            b.name
        );
        if fmax < 115.0 {
            short += 1;
            let named = format!("{} (perch_", b.name);
            let failing = all.split("too slow: ").nth(1).unwrap_or_default();
            assert!(failing.contains(&named), "{all}");
        }
        if let Some(port) = b.camera_clock {
            let (_, asked, verdict) = line(&table, b.name, port).expect("the camera clock's line");
            assert_eq!((asked, verdict), (27.6, "met"), "{}", b.name);
        }
    }
    // The answer is no while a block is short, naming each one.
    assert_eq!(
        run.status.code(),
        Some(if short > 0 { 1 } else { 0 }),
        "{all}"
    );
    assert_eq!(
        all.matches("against 115.00 MHz asked").count(),
        short,
        "{all}"
    );
    // The Fmax printed is nextpnr's own, the better of its two placements
    // (the default seeds, 1 and 2), read back from their reports.
    let out = dir.path().join("shape");
    let shape = perch(&[
        "timing",
        "--block",
        "shape check",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(shape.status.success(), "{}", text(&shape));
    let table = std::fs::read_to_string(out.join("timing.txt")).unwrap();
    let achieved = [1, 2]
        .iter()
        .map(|seed| {
            let file = out.join(format!("perch_shape.seed{seed}.report.json"));
            let report: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
            report["fmax"]["$glbnet$clock$TRELLIS_IO_IN"]["achieved"]
                .as_f64()
                .unwrap()
        })
        .fold(0.0, f64::max);
    let (fmax, _, _) = line(&table, "shape check", "clock").unwrap();
    assert!((fmax - achieved).abs() < 0.006, "{fmax} vs {achieved}");

    // The twin: a block whose product and sum run unregistered from one
    // register to the next fails by its module's name.
    let twin = dir.path().join("slow.v");
    std::fs::write(
        &twin,
        "module slow_chain(input wire clock, input wire [31:0] a_in, b_in, output reg [63:0] p);\n\
         reg [31:0] a, b;\n\
         always @(posedge clock) begin a <= a_in; b <= b_in; p <= a * b + {a, b}; end\n\
         endmodule\n",
    )
    .unwrap();
    let out2 = dir.path().join("twin");
    let run = perch(&[
        "timing",
        "--verilog",
        twin.to_str().unwrap(),
        "--module",
        "slow_chain",
        "--out",
        out2.to_str().unwrap(),
    ]);
    let said = text(&run);
    assert_eq!(run.status.code(), Some(1), "{said}");
    assert!(
        said.contains("too slow: slow_chain (slow_chain): clock clock reaches")
            && said.contains("against 115.00 MHz asked, slack -"),
        "{said}"
    );
    // A block name that is not one is refused, naming those that are.
    let bad = perch(&["timing", "--block", "yaw", "--out", out2.to_str().unwrap()]);
    assert_ne!(bad.status.code(), Some(0));
    assert!(
        text(&bad).contains("--block `yaw`: the blocks are yaw control, extractor"),
        "{}",
        text(&bad)
    );
}
