//! The emitted Verilog of a reduced configuration, run in Icarus on
//! synthesized frames through the camera pins in automatic mode: the PWM
//! pulse widths measured on the pin follow the golden model frame by frame.
//! (rust-hdl's own simulation of the same chip is `sim/tests/chip.rs`.)

use perch_sim::configs::chip_64x48;
use perch_sim::harness::camera_capture::{dvp_stream, DvpTiming};
use perch_sim::model::{Detector, Mode};
use perch_sim::scene::{synthesize, SceneKind};
use std::fmt::Write as _;
use std::process::Command;

mod common;

#[test]
fn icarus_chip_pwm_follows_the_model() {
    let p = chip_64x48();
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("small.toml");
    std::fs::write(&cfg, p.to_toml()).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_perch"))
        .args([
            "gen",
            "--config",
            cfg.to_str().unwrap(),
            "--out",
            dir.path().to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    let scenes = [
        (SceneKind::Clean, 1),
        (SceneKind::Cables, 3),
        (SceneKind::Clean, 2),
        (SceneKind::NearVertical, 1),
    ];
    let frames: Vec<_> = scenes
        .iter()
        .map(|&(k, s)| synthesize(&p, k, s).frame)
        .collect();
    let lines: Vec<Vec<Vec<u16>>> = frames
        .iter()
        .map(|f| {
            f.to_yuv422(p.frame.yuv_order)
                .chunks(2 * f.width)
                .map(|l| l.to_vec())
                .collect()
        })
        .collect();
    let timing = DvpTiming {
        vsync_cycles: 20,
        back_porch_cycles: 40,
        h_blank_cycles: 10,
        v_blank_cycles: 6000,
    };
    let stream = dvp_stream(&lines, &timing);
    let mut hex = String::new();
    for c in &stream {
        writeln!(
            hex,
            "{:03x}",
            (c.vsync as u16) << 11 | (c.href as u16) << 10 | c.data
        )
        .unwrap();
    }
    std::fs::write(dir.path().join("dvp.hex"), hex).unwrap();
    let n = stream.len();
    let tb = format!(
        r#"`timescale 1ns/1ps
module tb;
  reg clk = 0, reset_n = 0, pclk = 0, rc_yaw = 0, rc_trigger = 0;
  reg href = 0, vsync = 0;
  reg [9:0] d = 0;
  reg [11:0] dvp [0:{last}];
{dut}  always #250 clk = ~clk;
  always #300 pclk = ~pclk;
  integer i = 0;
  always @(negedge pclk) begin
    if (i <= {last}) begin {{vsync, href, d}} = dvp[i]; end else begin vsync = 0; href = 0; end
    i = i + 1;
  end
  // Receiver: trigger 1900 us and manual 1300 us, every 5 ms, from 100 us on.
  always begin #100000 rc_trigger = 1; rc_yaw = 1; #1300000 rc_yaw = 0; #600000 rc_trigger = 0; #3000000; end
  integer rise = -1;
  always @(posedge pwm) rise = $time;
  always @(negedge pwm) if (rise >= 0) $display("PULSE %0d", ($time - rise) / 1000);
  initial begin
    $readmemh("{hex}", dvp);
    #2000 reset_n = 1;
    #{end_ns} $finish;
  end
endmodule
"#,
        last = n - 1,
        hex = dir.path().join("dvp.hex").display(),
        end_ns = n as u64 * 600 + 8_000_000,
        dut = common::DUT
    );
    let t = std::time::Instant::now();
    let text = common::icarus_run(dir.path(), &tb);
    println!("Icarus: {:?} for {} camera cycles", t.elapsed(), n);
    let measured: Vec<u32> = text
        .lines()
        .filter_map(|l| l.strip_prefix("PULSE "))
        .map(|v| v.trim().parse().unwrap())
        .collect();

    // The model's pulse after each frame, after the neutral pulses before the first result.
    let mut model = Detector::new(&p, Mode::Split);
    let mut want = vec![p.pwm.stable_us];
    for f in &frames {
        want.push(model.step(f).pulse_us);
    }
    let dedup = |v: &[u32]| {
        let mut out: Vec<u32> = v.to_vec();
        out.dedup();
        out
    };
    println!("measured {measured:?}\nmodel {want:?}");
    assert_eq!(
        dedup(&measured),
        dedup(&want),
        "pulses on the pin vs the model's commands"
    );
    assert!(
        dedup(&want).len() >= 4,
        "the frames must change the command: {want:?}"
    );
}
