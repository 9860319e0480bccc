//! Board bring-up through the emitted Verilog: XCLK (and on ECP5 the
//! system clock) from the families' clock primitives, the SCCB writes and timing, an 8-bit camera, the
//! telemetry UART decoded by `perch telemetry` against `perch detect`, and
//! the testbench's bring-up checks shown to fail on a broken chip.

use crate::common;

use common::{export_small_testbench, perch, rerun_in_verilator, scenes, sim_matches, small, text};
use perch::fpga::clocks::{self, XclkPlan};
use perch::verify::cosim::{build_and_run, Simulator};
use perch::verilog::xclk::{self, models};
use perch_sim::scene::SceneKind;
use std::path::Path;
use std::time::Duration;

/// `perch_xclk` for `plan`, fed `input_hz`, alone in Icarus: the period of
/// its output `net` (`xclk`, or `sys_clk` on ECP5) measured over 1000
/// cycles after lock, in ps.
fn measured_ps(plan: XclkPlan, input_hz: u32, net: &str) -> f64 {
    let dir = tempfile::tempdir().unwrap();
    let half_ps = 500_000_000_000u64 / input_hz as u64;
    let sys = if matches!(plan, XclkPlan::Pll { .. }) {
        ", .sys_clk(sys_clk)"
    } else {
        ""
    };
    let tb = format!(
        "`timescale 1ns/1ps\nmodule tb;\n  reg clk = 0;\n  wire xclk, sys_clk, locked;\n  always #{}.{:03} clk = ~clk;\n\
         \x20 perch_xclk dut(.clk(clk){sys}, .xclk(xclk), .locked(locked));\n  integer n = 0;\n  realtime t0 = 0;\n\
         \x20 always @(posedge {net}) begin\n    n = n + 1;\n    if (n == 100) t0 = $realtime;\n\
         \x20   if (n == 1100) begin $display(\"PERIOD %0.3f LOCKED %0d\", $realtime - t0, locked); $finish; end\n  end\n\
         \x20 initial begin #1000000; $display(\"NO XCLK\"); $finish; end\nendmodule\n",
        half_ps / 1000,
        half_ps % 1000
    );
    std::fs::write(dir.path().join("tb.v"), tb).unwrap();
    std::fs::write(dir.path().join("xclk.v"), xclk::module(plan, input_hz)).unwrap();
    std::fs::write(dir.path().join("models.v"), models(true)).unwrap();
    let (run, _) = build_and_run(
        Simulator::Icarus,
        dir.path(),
        "tb",
        &["tb.v", "xclk.v", "models.v"],
        false,
        Duration::from_secs(120),
        |_| {},
    )
    .unwrap();
    let line = run
        .stdout
        .lines()
        .find(|l| l.starts_with("PERIOD"))
        .unwrap_or_else(|| panic!("{}", run.text()));
    assert!(line.ends_with("LOCKED 1"), "{line}");
    line.split(' ').nth(1).unwrap().parse().unwrap()
}

#[test]
fn xclk_is_the_configured_frequency_from_every_familys_primitive() {
    use perch::fpga::family::Family;
    for family in [Family::Spartan6, Family::Artix7, Family::Ecp5] {
        for (sys, want) in [(100_000_000, 24_000_000), (100_000_000, 12_500_000)] {
            // ECP5: the ULX3S's 25 MHz oscillator into the PLL.
            let input = if family == Family::Ecp5 {
                25_000_000
            } else {
                sys
            };
            let plan = clocks::plan(family, input, sys, want).unwrap();
            let mut nets = vec![("xclk", want)];
            if family == Family::Ecp5 {
                nets.push(("sys_clk", sys));
            }
            for (net, hz) in nets {
                let ps = measured_ps(plan, input, net);
                let expected = 1e12 / hz as f64;
                assert!(
                    (ps - expected).abs() < expected * 1e-3,
                    "{family:?} {plan:?} {net}: {ps} ps, want {expected}"
                );
            }
        }
    }
}

/// The small chip through `perch sim` with its telemetry captured; the
/// decoded records equal what `perch detect --json --sequence` prints, and
/// a damaged line is skipped and named.
#[test]
fn the_chips_telemetry_decodes_to_what_perch_detect_prints() {
    let dir = tempfile::tempdir().unwrap();
    let (p, cfg) = small(dir.path());
    let images = scenes(
        &p,
        dir.path(),
        &[
            (SceneKind::Clean, 1),
            (SceneKind::Cables, 3),
            (SceneKind::ClutterOnly, 2),
            (SceneKind::Clean, 4),
        ],
    );
    let log = dir.path().join("flight.log");
    let mut args = vec![
        "sim",
        "--board",
        "none",
        "--config",
        cfg.to_str().unwrap(),
        "--telemetry",
        log.to_str().unwrap(),
    ];
    args.extend(images.iter().map(|i| i.to_str().unwrap()));
    let all = sim_matches(&args, "verilator", 4);
    assert!(all.contains("SCCB 3 writes"), "{all}");
    assert!(all.contains("UART 148 bytes"), "{all}");

    let decoded = perch(&[
        "telemetry",
        "--config",
        cfg.to_str().unwrap(),
        log.to_str().unwrap(),
    ]);
    assert!(decoded.status.success(), "{}", text(&decoded));
    let mut detect = vec![
        "detect",
        "--config",
        cfg.to_str().unwrap(),
        "--json",
        "--sequence",
    ];
    detect.extend(images.iter().map(|i| i.to_str().unwrap()));
    let model = perch(&detect);
    let parse = |o: &std::process::Output| -> Vec<serde_json::Value> {
        String::from_utf8_lossy(&o.stdout)
            .lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .collect()
    };
    let (chip, model) = (parse(&decoded), parse(&model));
    assert_eq!(chip.len(), 4);
    for (i, (c, m)) in chip.iter().zip(&model).enumerate() {
        for key in [
            "found",
            "theta_deg",
            "rho_px",
            "diameter_px",
            "pwm_us",
            "filter",
        ] {
            assert_eq!(c[key], m[key], "frame {i} `{key}`: {c} vs {m}");
        }
        assert_eq!(c["frame"], i);
        assert_eq!(c["mode"], "auto");
    }

    // One byte damaged, garbage in front: that line is skipped, the rest decode.
    let mut bytes = std::fs::read(&log).unwrap();
    bytes[40] ^= 0x01;
    bytes.splice(0..0, b"\x00\xffnoise".iter().copied());
    let damaged = dir.path().join("damaged.log");
    std::fs::write(&damaged, &bytes).unwrap();
    let out = perch(&[
        "telemetry",
        "--config",
        cfg.to_str().unwrap(),
        damaged.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert_eq!(parse(&out).len(), 3, "{err}");
    assert!(err.contains("garbage before the first `$`"), "{err}");
    assert!(err.contains("checksum"), "{err}");
    assert!(err.contains("3 records, 2 lines skipped"), "{err}");

    // The same capture live, through a pseudo-terminal as the serial port.
    let capture = std::fs::read(&log).unwrap();
    live_port_unplugged(dir.path(), &cfg, &capture, &chip);
    live_port_ended_by_ctrl_c(dir.path(), &cfg, &capture);
    // A port that does not exist: named, exit non-zero.
    let out = perch(&["telemetry", "--port", "/dev/perch-no-such-port"]);
    assert!(!out.status.success());
    assert!(
        text(&out).contains("cannot open serial port /dev/perch-no-such-port"),
        "{}",
        text(&out)
    );
}

/// The chip's telemetry lines (37 bytes each) of a capture.
fn lines(capture: &[u8]) -> Vec<&[u8]> {
    capture.chunks(perch_hdl::telemetry::LINE_CHARS).collect()
}

/// `perch telemetry --port` on the far end of a new pseudo-terminal pair,
/// logging to `log`; the pair's near end and the running command.
fn live(
    cfg: &Path,
    log: &Path,
) -> (
    serialport::TTYPort,
    serialport::TTYPort,
    std::process::Child,
) {
    use serialport::SerialPort as _;
    use std::os::fd::AsRawFd as _;
    let (near, far) = serialport::TTYPort::pair().expect("a pseudo-terminal pair");
    // Not inherited by the command: closing the near end must hang it up.
    for fd in [near.as_raw_fd(), far.as_raw_fd()] {
        // SAFETY: fcntl(2) on a descriptor this process owns.
        assert_eq!(
            unsafe { libc::fcntl(fd, libc::F_SETFD, libc::FD_CLOEXEC) },
            0
        );
    }
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_perch"))
        .args(["telemetry", "--config", cfg.to_str().unwrap(), "--port"])
        .arg(far.name().expect("the far end's path"))
        .arg("--log")
        .arg(log)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run perch telemetry --port");
    // The command opens the port before bytes come.
    std::thread::sleep(Duration::from_millis(500));
    (near, far, child)
}

/// Garbage, two lines, a pause, a damaged line, the fourth, then the port
/// unplugged (the near end closed): a clear error, and the log keeps the
/// three records decoded, equal to the capture file's decoding.
fn live_port_unplugged(dir: &Path, cfg: &Path, capture: &[u8], chip: &[serde_json::Value]) {
    use std::io::Write as _;
    let log = dir.join("live.jsonl");
    let (mut near, far, child) = live(cfg, &log);
    let l = lines(capture);
    assert_eq!(l.len(), 4);
    near.write_all(b"\x00\xffnoise").unwrap();
    near.write_all(l[0]).unwrap();
    near.write_all(l[1]).unwrap();
    std::thread::sleep(Duration::from_millis(700));
    let mut damaged = l[2].to_vec();
    damaged[5] ^= 0x01;
    near.write_all(&damaged).unwrap();
    near.write_all(l[3]).unwrap();
    std::thread::sleep(Duration::from_millis(700));
    drop(near);
    drop(far);
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{err}");
    assert!(err.contains("stopped"), "{err}");
    assert!(err.contains("3 records decoded before are kept"), "{err}");
    assert!(err.contains("garbage before the first `$`"), "{err}");
    assert!(
        err.contains("3 records, 2 lines skipped (1 checksum errors)"),
        "{err}"
    );
    let logged: Vec<serde_json::Value> = std::fs::read_to_string(&log)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(logged, [chip[0].clone(), chip[1].clone(), chip[3].clone()]);
    // Standard output is not a terminal: the same JSON lines there.
    assert_eq!(
        String::from_utf8_lossy(&out.stdout),
        std::fs::read_to_string(&log).unwrap()
    );
}

/// The whole capture, then Ctrl-C: a summary, exit 0, every record logged.
fn live_port_ended_by_ctrl_c(dir: &Path, cfg: &Path, capture: &[u8]) {
    use std::io::Write as _;
    let log = dir.join("live-ctrl-c.jsonl");
    let (mut near, _far, child) = live(cfg, &log);
    near.write_all(capture).unwrap();
    std::thread::sleep(Duration::from_millis(700));
    // SAFETY: kill(2) on our own child's pid.
    assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGINT) }, 0);
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("4 records, 0 lines skipped (0 checksum errors), 0 dropped"),
        "{err}"
    );
    assert!(err.contains("frames 4 | found"), "{err}");
    assert_eq!(std::fs::read_to_string(&log).unwrap().lines().count(), 4);
}

/// An 8-bit camera: the pins carry Y8, the chip sees Y10 = Y8 << 2, and
/// equals the model given the same.
#[test]
fn an_8_bit_camera_equals_the_model_through_the_pins() {
    let dir = tempfile::tempdir().unwrap();
    let (mut p, _) = small(dir.path());
    p.frame.data_bits = 8;
    let cfg = dir.path().join("eight.toml");
    std::fs::write(&cfg, p.to_toml()).unwrap();
    let images = scenes(
        &p,
        dir.path(),
        &[(SceneKind::Noisy, 1), (SceneKind::Clean, 2)],
    );
    let mut args = vec!["sim", "--board", "none", "--config", cfg.to_str().unwrap()];
    args.extend(images.iter().map(|i| i.to_str().unwrap()));
    sim_matches(&args, "verilator", 2);
    let v = std::fs::read_to_string(dir.path().join("eight.toml")).unwrap();
    assert!(v.contains("data_bits = 8"));
}

/// The exported testbench's bring-up checks fail on a broken chip or
/// broken expectations: a SCCB value, a telemetry byte, a SIOC faster
/// than 100 kHz, a stuck HSYNC, a clock primitive multiplying one more and
/// a UART bit a fifth too long are each named.
#[test]
fn the_bring_up_checks_catch_a_wrong_write_a_wrong_byte_and_a_fast_sioc() {
    let dir = tempfile::tempdir().unwrap();
    let (p, tb, _) = export_small_testbench(dir.path(), &[(SceneKind::Clean, 1)]);
    let mut run = rerun_in_verilator(&tb);
    let good = run();
    assert!(good.lines().any(|l| l == "PASS"), "{good}");

    let edit = |file: &str, line: usize, f: &dyn Fn(&str) -> String| {
        let path = tb.join(file);
        let text = std::fs::read_to_string(&path).unwrap();
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        lines[line] = f(&lines[line]);
        std::fs::write(&path, lines.join("\n") + "\n").unwrap();
        text
    };
    // The second write's value expected one higher.
    let sccb = edit("exp_sccb.hex", 1, &|l| {
        let v = u64::from_str_radix(l, 16).unwrap() + (1 << 24);
        format!("{v:012x}")
    });
    let out = run();
    assert!(
        out.contains("SCCB MISMATCH write 1: value: bus 64, want 65"),
        "{out}"
    );
    std::fs::write(tb.join("exp_sccb.hex"), sccb).unwrap();
    // A telemetry byte (the frame counter's last digit) expected different.
    let uart = edit("exp_uart.hex", 4, &|_| "131".to_string());
    let out = run();
    assert!(
        out.contains("UART MISMATCH byte 4 (line 0): hardware 30, model 31"),
        "{out}"
    );
    std::fs::write(tb.join("exp_uart.hex"), uart).unwrap();

    // A chip whose SIOC runs at twice the rate: rebuilt from edited Verilog.
    let top = std::fs::read_to_string(tb.join("perch_top.v")).unwrap();
    let quarter = p.sccb_quarter_clocks() as u64;
    let from = format!("localparam  quarter_last = 16'h{:x};", quarter - 1);
    assert!(top.contains(&from), "the setup's quarter constant");
    let to = format!("localparam  quarter_last = 16'h{:x};", quarter / 2 - 1);
    std::fs::write(tb.join("perch_top.v"), top.replace(&from, &to)).unwrap();
    let out = rerun_in_verilator(&tb)();
    assert!(
        out.contains("SCCB MISMATCH write 0: SIOC period (ns)"),
        "{out}"
    );

    // One chip with three faults, one per output, each named by its own
    // check (one Verilator build, for the suite's time): HSYNC stuck
    // inactive (every frame is named), the clock primitive multiplying one
    // more (XCLK's period), and a UART bit a fifth too long (a PC's
    // receiver, sampling at the nominal baud from each start bit, reads
    // wrong bytes).
    let stuck = "hsync_out = pulse$q ^ h_low;";
    assert_eq!(top.matches(stuck).count(), 1, "the sync block's output");
    let mut wrong = top.replace(stuck, "hsync_out = h_low;");
    let at = wrong
        .find(".CLKFX_MULTIPLY(")
        .expect("the DCM's multiplier")
        + ".CLKFX_MULTIPLY(".len();
    let digits: String = wrong[at..]
        .chars()
        .take_while(char::is_ascii_digit)
        .collect();
    wrong = format!(
        "{}{}{}",
        &wrong[..at],
        digits.parse::<u32>().unwrap() + 1,
        &wrong[at + digits.len()..]
    );
    let bit = p.uart_clocks_per_bit() as u64;
    let from = format!("localparam  baud_last = 16'h{:x};", bit - 1);
    assert_eq!(wrong.matches(&from).count(), 1, "the UART's bit constant");
    let to = format!("localparam  baud_last = 16'h{:x};", bit * 6 / 5 - 1);
    std::fs::write(tb.join("perch_top.v"), wrong.replace(&from, &to)).unwrap();
    let out = rerun_in_verilator(&tb)();
    assert!(
        out.contains("FRAME 0 MISMATCH no HSYNC pulse in the frame")
            && out.contains("HSYNC 0 pulses"),
        "{out}"
    );
    assert!(out.contains("XCLK MISMATCH period"), "{out}");
    assert!(out.contains("UART MISMATCH byte"), "{out}");
    assert!(!out.lines().any(|l| l == "PASS"), "{out}");
}
