//! The gate-level netlist (`perch sim --netlist`): perch's RAMB16BWER model
//! against the RTL memory it replaces, and the synthesized chip against the
//! golden model.

mod common;
use perch::verify::cosim::{build_and_run, Simulator};
use perch::verify::netlist::{synthesize, write_models};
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
/// mode: a rendered scene averaged down to its size (`common::rendered_scaled`),
/// the frame before on the static threshold and the judged one on the frame
/// before's Otsu split: every record field (none lost by name in
/// synthesis), every video pixel, the LEDs and every PWM pulse equal the
/// model. (Painted frames through the small Otsu chip are judged at RTL
/// level, `cosim.rs`; at gate level the rendered pair alone, for the
/// suite's time.)
#[test]
fn the_netlist_of_the_small_otsu_chip_equals_the_model() {
    use common::{rendered_scaled, sim_matches};
    let dir = tempfile::tempdir().unwrap();
    let p = perch_sim::configs::chip_otsu_64x48();
    let cfg = dir.path().join("otsu.toml");
    std::fs::write(&cfg, p.to_toml()).unwrap();
    let images = rendered_scaled(&p, dir.path(), "steel-016");
    let mut args = vec![
        "sim",
        "--board",
        "none",
        "--netlist",
        "--config",
        cfg.to_str().unwrap(),
    ];
    args.extend(images.iter().map(|i| i.to_str().unwrap()));
    let all = sim_matches(&args, "verilator", 2);
    // What synthesis removed by name would be named here: nothing is.
    let skipped: Vec<&str> = all
        .lines()
        .find_map(|l| l.strip_prefix("perch sim: not in the netlist by name, so not compared: "))
        .map_or(vec![], |l| l.split(", ").collect());
    let named: Vec<String> = skipped
        .iter()
        .map(|s| s.rsplit_once(' ').map_or(*s, |(n, _)| n).to_string())
        .collect();
    assert_eq!(named, Vec::<String>::new(), "{all}");
}
