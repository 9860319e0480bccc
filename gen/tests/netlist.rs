//! The gate-level netlist (`perch sim --netlist`): perch's RAMB16BWER model
//! against the RTL memory it replaces, and the synthesized chip against the
//! golden model.

mod common;
use perch::cosim::{build_and_run, Simulator};
use perch::netlist::{synthesize, write_models};
use std::time::Duration;

/// The Hough bank's memory as yosys maps it (one RAMB16BWER, 1024 x 12 in
/// the 18-bit mode, write on port A, read on port B) against the RTL
/// memory: 20,000 clocks of random writes and reads, every read compared.
#[test]
fn the_ramb16bwer_model_equals_the_rtl_memory() {
    let rtl = perch::verilog::emit(&perch_sim::configs::chip_64x48());
    let gl = synthesize(&rtl, "perch_ram_2").unwrap();
    assert!(
        gl.contains("RAMB16BWER"),
        "not mapped to a block RAM:\n{gl}"
    );
    let gl = gl.replace("module perch_ram_2(", "module perch_ram_2_gl(");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("rtl.v"), &rtl).unwrap();
    std::fs::write(dir.path().join("gl.v"), &gl).unwrap();
    let models = write_models(dir.path()).unwrap();
    let tb = r#"`timescale 1ns/1ps
module ram_tb;
  reg clk = 0;
  always #5 clk = ~clk;
  reg [9:0] ra = 0, wa = 0;
  reg [11:0] wd = 0;
  reg we = 0;
  wire [11:0] rtl_q, gl_q;
  perch_ram_2 rtl(.read_address(ra), .read_clock(clk), .read_data(rtl_q),
    .write_address(wa), .write_clock(clk), .write_data(wd), .write_enable(we));
  perch_ram_2_gl gl(.read_address(ra), .read_clock(clk), .read_data(gl_q),
    .write_address(wa), .write_clock(clk), .write_data(wd), .write_enable(we));
  integer i, bad = 0, reads = 0;
  initial begin
    // Fill every word first (the RTL memory starts at zero, the block RAM
    // at its INIT, which yosys leaves undefined for unused bits).
    for (i = 0; i < 1024; i = i + 1) begin
      @(negedge clk); we = 1; wa = i; wd = $random;
    end
    for (i = 0; i < 20000; i = i + 1) begin
      @(negedge clk);
      if (i > 0) begin
        reads = reads + 1;
        if (rtl_q !== gl_q) begin
          bad = bad + 1;
          if (bad < 5) $display("MISMATCH at %0d: address %0d, rtl %h, netlist %h", i, ra, rtl_q, gl_q);
        end
      end
      we = $random; wa = $random; wd = $random;
      // Often the address just written, or the one about to be.
      ra = ($random & 3) == 0 ? wa : $random;
    end
    $display("READS %0d MISMATCHES %0d", reads, bad);
    $finish;
  end
endmodule
"#;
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
    assert!(
        run.stdout.contains("READS 19999 MISMATCHES 0"),
        "{}",
        run.text()
    );
}

/// The synthesized chip (yosys `synth_xilinx -family xc6s`: LUTs, carry
/// chains, flip-flops, RAMB16BWER) through its pins in Verilator on two
/// frames of the small chip: every record field synthesis kept by name,
/// every video pixel, the LEDs and every PWM pulse equal the model.
#[test]
fn the_netlist_of_the_small_chip_equals_the_model() {
    use common::{perch, scenes, small, text};
    use perch_sim::scene::SceneKind;
    let dir = tempfile::tempdir().unwrap();
    let (p, cfg) = small(dir.path());
    let images = scenes(
        &p,
        dir.path(),
        &[(SceneKind::Clean, 1), (SceneKind::Cables, 3)],
    );
    let mut args = vec!["sim", "--netlist", "--config", cfg.to_str().unwrap()];
    args.extend(images.iter().map(|i| i.to_str().unwrap()));
    let out = perch(&args);
    let all = text(&out);
    println!("{all}");
    assert!(out.status.success(), "{all}");
    assert!(all.contains("verilator: 2 of 2 frames match"), "{all}");
    // What synthesis removed is named, and it is little.
    let skipped = all
        .lines()
        .find_map(|l| l.strip_prefix("perch sim: not in the netlist by name, so not compared: "))
        .map_or(0, |l| l.split(", ").count());
    assert!(skipped <= 4, "{all}");
    // Otsu's histogram maps to a primitive perch has no model of: refused, named.
    let otsu = dir.path().join("otsu.toml");
    std::fs::write(&otsu, perch_sim::configs::chip_otsu_64x48().to_toml()).unwrap();
    let mut args = vec!["sim", "--netlist", "--config", otsu.to_str().unwrap()];
    args.extend(images.iter().map(|i| i.to_str().unwrap()));
    let out = perch(&args);
    let all = text(&out);
    assert!(!out.status.success(), "{all}");
    assert!(all.contains("binarize.mode = \"static\""), "{all}");
}
