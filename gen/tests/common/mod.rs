//! Running the emitted Verilog in Icarus, shared by the tests that do.

use std::path::Path;
use std::process::Command;

/// Testbench lines declaring the top-level signals and instantiating `perch_top` as `dut`.
pub const DUT: &str = "  wire pwm, la, lf, le, vh, vv;
  wire [7:0] r, g, b;
  perch_top dut(.clk(clk), .reset_n(reset_n), .cam_pclk(pclk), .cam_href(href), .cam_vsync(vsync),
    .cam_data(d), .rc_yaw(rc_yaw), .rc_trigger(rc_trigger), .pwm_yaw(pwm), .led_auto(la),
    .led_found(lf), .led_error(le), .vid_r(r), .vid_g(g), .vid_b(b), .vid_href(vh), .vid_vsync(vv));
";

/// Compile `tb` with `dir/perch_top.v` and run it; returns what it printed.
pub fn icarus_run(dir: &Path, tb: &str) -> String {
    let tb_path = dir.join("tb.v");
    std::fs::write(&tb_path, tb).unwrap();
    let sim = dir.join("sim.out");
    let build = Command::new("iverilog")
        .args(["-g2001", "-o"])
        .arg(&sim)
        .arg(&tb_path)
        .arg(dir.join("perch_top.v"))
        .output()
        .expect("iverilog not found: ./scripts/test-all.sh installs it");
    assert!(
        build.status.success(),
        "{}",
        String::from_utf8_lossy(&build.stderr)
    );
    let run = Command::new("vvp").arg(&sim).output().expect("vvp");
    String::from_utf8_lossy(&run.stdout).into_owned()
}
