//! The gate-level netlist (`perch sim --netlist`): perch's RAMB16BWER model
//! against the RTL memory it replaces, and the synthesized chip against the
//! golden model.

use crate::common;
use perch::verify::cosim::{build_and_run, make_testbench, Simulator};
use perch::verify::netlist::{synthesize, write_models};
use perch::verify::testbench::{netlist_fields_line, Design, TopClock};
use perch_sim::stimulus::{Camera, RcScenario};
use std::time::Duration;

/// One of perch's memories as yosys maps it to `primitive`, against the RTL
/// memory: 20,000 clocks of random writes and reads (`verilog/ram_tb.v`),
/// every read compared; the number of reads that differ.
fn block_ram_against_rtl(rtl: &str, module: &str, primitive: &str, aw: u32, dw: u32) -> String {
    let gl = synthesize(rtl, module).unwrap();
    assert!(
        gl.contains(primitive),
        "{module} not mapped to a {primitive}:\n{gl}"
    );
    let decl = format!("module {module}(");
    let gl = gl.replace(&decl, "module ram_gl(");
    let rtl = rtl.replace(&decl, "module ram_rtl(");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("rtl.v"), &rtl).unwrap();
    std::fs::write(dir.path().join("gl.v"), &gl).unwrap();
    let models = write_models(dir.path()).unwrap();
    let tb = format!(
        "`define RAM_AW {aw}\n`define RAM_DW {dw}\n`define RAM_CLOCKS 20000\n{}",
        include_str!("verilog/ram_tb.v")
    );
    std::fs::write(dir.path().join("ram_tb.v"), tb).unwrap();
    let mut sources = vec!["ram_tb.v", "rtl.v", "gl.v"];
    sources.extend(models.iter().map(String::as_str));
    let (run, _) = build_and_run(
        Simulator::Icarus,
        dir.path(),
        "ram_tb",
        &sources,
        false,
        Duration::from_secs(300),
        |_| {},
    )
    .unwrap();
    println!("{}", run.text());
    run.stdout
}

/// The Hough bank's memory (one RAMB16BWER, 1024 x 12 in the 18-bit mode,
/// write on port A, read on port B) equals the RTL memory.
#[test]
fn the_ramb16bwer_model_equals_the_rtl_memory() {
    let rtl = perch::verilog::emit(&perch_sim::configs::chip_64x48());
    let out = block_ram_against_rtl(&rtl, "perch_ram_2", "RAMB16BWER", 10, 12);
    assert!(out.contains("READS 19999 MISMATCHES 0"), "{out}");
}

/// Otsu's histogram (one RAMB8BWER, 256 x 19 in the simple dual-port
/// 36-bit mode) equals the RTL memory.
#[test]
fn the_ramb8bwer_model_equals_the_rtl_memory() {
    let rtl = perch::verilog::emit(&perch_sim::configs::chip_otsu_64x48());
    let out = block_ram_against_rtl(&rtl, "perch_hist", "RAMB8BWER", 8, 19);
    assert!(out.contains("READS 19999 MISMATCHES 0"), "{out}");
}

/// The synthesized default design (yosys `synth_xilinx -family xc6s`: LUTs,
/// carry chains, flip-flops, DSP48A1, RAMB16BWER and Otsu's RAMB8BWER)
/// through its pins in Verilator on two frames of the small chip in Otsu
/// mode through the fisheye (8 px grid): a scene rendered through that
/// lens averaged down to its size (`common::rendered_scaled`), the frame
/// before on the static threshold and the judged one on the frame before's
/// Otsu split: every record field (none lost by name in synthesis), every
/// video pixel (the overlay through the lens), the LEDs and every PWM
/// pulse equal the model. One synthesis for Otsu's unit and both lens
/// units, for the suite's time. (Painted frames through the small Otsu
/// chip are judged at RTL level, `cosim.rs`, in both camera timings, and
/// both lenses in rust-hdl, Verilator and Icarus, `lens.rs`; at gate level
/// the rendered pair alone, from the fast camera.)
#[test]
fn the_netlist_of_the_small_otsu_chip_through_a_wide_lens_equals_the_model() {
    use common::rendered_scaled;
    use perch_sim::lensed::with_wide_lens;
    let dir = tempfile::tempdir().unwrap();
    let p = with_wide_lens(&perch_sim::configs::chip_otsu_64x48(), "fisheye", 8);
    let cfg = dir.path().join("otsu-fisheye.toml");
    std::fs::write(&cfg, p.to_toml()).unwrap();
    let images = rendered_scaled(&p, dir.path(), "rendered-fisheye", "steel-016");
    netlist_matches_in_every_field(&cfg, &images);
}

/// `perch sim --netlist` from the fast camera with configuration `cfg` on
/// `images` in Verilator: every frame equals the model, and every record
/// field is found by name in the netlist and compared.
fn netlist_matches_in_every_field(cfg: &std::path::Path, images: &[std::path::PathBuf]) {
    let mut args = vec![
        "sim",
        "--board",
        "none",
        "--netlist",
        "--camera",
        "fast",
        "--config",
        cfg.to_str().unwrap(),
    ];
    args.extend(images.iter().map(|i| i.to_str().unwrap()));
    let all = common::sim_matches(&args, "verilator", images.len());
    let fields = all
        .lines()
        .filter_map(|l| l.strip_prefix("perch sim: "))
        .find(|l| l.starts_with("the netlist's record fields: "))
        .unwrap_or_else(|| panic!("perch sim --netlist names its record fields:\n{all}"));
    assert_eq!(fields, netlist_fields_line(RECORD_FIELDS, &[]), "{all}");
}

/// The record fields a full testbench compares (every one, for RTL).
const RECORD_FIELDS: usize = 24;

/// The twin of the netlist's field check: the small Otsu chip's RTL given
/// as a netlist with the core's net of the extractor's `rows` renamed leaves that
/// one field uncompared, named, and the others compared.
#[test]
fn a_field_synthesis_renamed_is_named_and_left_uncompared() {
    let p = perch_sim::configs::chip_otsu_64x48();
    let rtl = perch::verilog::emit(&p);
    let frame = perch_sim::Frame::filled(p.frame.width as usize, p.frame.height as usize, 0);
    let build = |text: &str| {
        make_testbench(
            &p,
            Design::Netlist(text),
            &TopClock::direct(&p),
            std::slice::from_ref(&frame),
            Camera::Vga30,
            RcScenario::Auto,
            &[None],
            None,
            None,
        )
        .unwrap()
    };
    let whole = build(&rtl);
    assert_eq!((whole.compared, whole.uncompared.len()), (RECORD_FIELDS, 0));
    // The core's net of the extractor's `rows` declared under another name.
    let renamed = rtl.replacen("extractor$rows;", "extractor$rows_renamed;", 1);
    assert_ne!(renamed, rtl);
    let tb = build(&renamed);
    assert_eq!(tb.compared, RECORD_FIELDS - 1);
    assert_eq!(tb.uncompared.len(), 1, "{:?}", tb.uncompared);
    assert_eq!(tb.uncompared, ["extraction rows 0"]);
    assert_eq!(
        netlist_fields_line(tb.compared, &tb.uncompared),
        format!(
            "the netlist's record fields: {} of {RECORD_FIELDS} compared by name; not found by name: {}",
            RECORD_FIELDS - 1,
            tb.uncompared[0]
        )
    );
}
