//! Co-simulation of the emitted Verilog against the golden model: a
//! self-checking Verilog-2001 testbench (`perch_tb.v`) with the frames and the
//! model's results as `$readmemh` files, and runners for Verilator and Icarus.
//!
//! The testbench drives `perch_top`'s pins: the camera (DVP with blanking,
//! frame after frame), the receiver (trigger high: automatic yaw), the clocks
//! and reset. It compares, frame by frame:
//!   * the Hough RAMs (every word of every bank) when the scan begins: the
//!     inner and outer spaces the frame voted;
//!   * the same RAMs and the maximum when the Hough result is ready: the
//!     combined space addition and suppression wrote back;
//!   * the extraction result, when the extractor finishes;
//!   * the yaw control's outcome, command, pulse width and the low-pass
//!     filter's registers (window, next slot, filled), when it finishes;
//!   * every PWM pulse measured on the `pwm_yaw` pin in automatic mode,
//!     against the model's command in force when the pulse began.
//! It prints one line per frame (`FRAME f MATCH` or `FRAME f MISMATCH ...`,
//! the first difference), then `CYCLES n`, `PULSES n` and `PASS` or `FAIL`.
//!
//! The expectations come from the model; the testbench only compares. The
//! model never looks at the hardware.

use crate::frame::Frame;
use crate::model::extract::Extraction;
use crate::model::filter::FilterOutcome;
use crate::model::{Detector, Mode};
use perch_hdl::layout::{cell_address, SLICE_ADDR_BITS};
use perch_hdl::{Params, COUNT_BITS};
use std::fmt::Write as _;

/// Words of one bank (both angles, both areas).
pub const BANK_WORDS: usize = 1 << SLICE_ADDR_BITS;
/// Per-frame record words before the filter window.
const REC_FIXED: usize = 11;

/// Camera timing on the pins, in PCLK cycles (a pixel is two PCLK: Y and chroma).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CameraTiming {
    pub pclk_ps: u64,
    pub vsync_cycles: u64,
    pub back_porch_cycles: u64,
    pub h_blank_cycles: u64,
    pub v_blank_cycles: u64,
}

impl CameraTiming {
    /// OV7670-style timing for the configuration: at 640x480, 784 pixel
    /// times per line and 510 lines (30 fps at a 24 MHz PCLK); smaller frames
    /// keep the proportions, with the vertical blanking stretched to cover
    /// the post-frame work with room to spare. PCLK is 24 MHz, or less when
    /// the system clock is slow: the front half takes a pixel every other
    /// system clock, and a pixel is two PCLK.
    pub fn for_params(p: &Params) -> CameraTiming {
        let sys_hz = p.clock.system_hz as u64;
        let pclk_hz = 24_000_000u64.min(sys_hz * 4 / 5);
        let pclk_ps = 1_000_000_000_000 / pclk_hz;
        let w = p.frame.width as u64;
        let line_px = (w * 784).div_ceil(640).max(w + 16);
        let line_cycles = 2 * line_px;
        // Post-frame work, generously bounded: front half, extraction
        // (K + 6 passes of bins + 10 clocks), clear, yaw, in system clocks.
        let bins = p.rho_bins() as u64;
        let k = p.angles() as u64;
        let lengths = perch_hdl::front_half::PhaseLengths::new(p);
        let work = lengths.to_result() + (k + 6) * (bins + 10) + lengths.clear + 200;
        let work_pclk = (work * 3 / 2) * pclk_hz / sys_hz + 1;
        let blank_lines = (30 * p.frame.height as u64)
            .div_ceil(480)
            .max(work_pclk.div_ceil(line_cycles))
            .max(3);
        let h_blank = line_cycles - 2 * w;
        // Blanking: VSYNC 3 lines (or 1/10), back porch, front porch (after the last line).
        let vsync_lines = (blank_lines / 10).max(1);
        let back_lines = (blank_lines * 17 / 30).max(1);
        let front_lines = blank_lines - vsync_lines - back_lines;
        CameraTiming {
            pclk_ps,
            vsync_cycles: vsync_lines * line_cycles,
            back_porch_cycles: back_lines * line_cycles - h_blank,
            h_blank_cycles: h_blank,
            v_blank_cycles: front_lines * line_cycles,
        }
    }

    /// PCLK cycles per frame, blanking included.
    pub fn frame_cycles(&self, p: &Params) -> u64 {
        let w = p.frame.width as u64;
        self.vsync_cycles
            + self.back_porch_cycles
            + p.frame.height as u64 * (2 * w + self.h_blank_cycles)
            + self.v_blank_cycles
    }
}

/// The receiver the runs drive: the trigger channel high (automatic yaw) and
/// the manual yaw channel, each pulse starting 100 µs into its period.
pub const TRIGGER_US: u32 = 1900;
pub const MANUAL_US: u32 = 1300;

/// The receiver's pulse period: 50 Hz, or faster with a short PWM frame
/// (reduced configurations), so that automatic mode is on early.
pub fn rc_period_us(p: &Params) -> u32 {
    20_000u32.min((4 * p.pwm.period_us).max(5_000))
}

/// How long a run may go on after the camera's last frame: two PWM frames
/// (the last command reaches the pin) and 4 ms for the post-frame work.
pub fn tail_us(p: &Params) -> u64 {
    2 * p.pwm.period_us as u64 + 4_000
}

/// What the model says about one frame, as the testbench compares it.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameExpect {
    /// Every bank's words when the scan begins (slice-major, `cell_address` order).
    pub raw: Vec<u16>,
    /// Every bank's words when the Hough result is ready.
    pub combined: Vec<u16>,
    pub max_vote: u32,
    pub extraction: Extraction,
    /// 0 no bar, 1 jump, 2 command (the hardware's encoding).
    pub outcome: u32,
    pub command: u32,
    pub pulse_us: u32,
    /// The low-pass filter after the frame.
    pub filled: bool,
    pub next_slot: u32,
    pub window: Vec<u32>,
}

/// The model's expectations for `frames` in order (the filter carries over).
pub fn expectations(p: &Params, frames: &[Frame]) -> Vec<FrameExpect> {
    let half = p.half_angles();
    let bins = p.rho_bins();
    let mut detector = Detector::new(p, Mode::Split);
    frames
        .iter()
        .map(|frame| {
            let step = detector.step(frame);
            let r = &step.frame;
            let mut raw = vec![0u16; half * BANK_WORDS];
            let mut combined = vec![0u16; half * BANK_WORDS];
            for n in 0..p.angles() {
                let (slice, upper) = (n % half, n >= half);
                for b in 0..bins {
                    let at = |outer| slice * BANK_WORDS + cell_address(upper, outer, b);
                    raw[at(false)] = r.spaces.inner.cells[n * bins + b];
                    raw[at(true)] = r.spaces.outer.cells[n * bins + b];
                    combined[at(false)] = r.combined.space.cells[n * bins + b] as u16;
                }
            }
            let (outcome, command) = match step.filter {
                FilterOutcome::NoBar => (0, 0),
                FilterOutcome::Jump => (1, 0),
                FilterOutcome::Command(a) => (2, a as u32),
            };
            let lp = &detector.filter;
            FrameExpect {
                raw,
                combined,
                max_vote: r.combined.max_vote,
                extraction: r.extraction,
                outcome,
                command,
                pulse_us: step.pulse_us,
                filled: lp.filled,
                next_slot: lp.next as u32,
                window: lp.window.iter().map(|&v| v as u32).collect(),
            }
        })
        .collect()
}

/// A self-checking testbench: `perch_tb.v` and its `$readmemh` files.
#[derive(Debug, Clone)]
pub struct Testbench {
    /// (file name, contents), `perch_tb.v` first.
    pub files: Vec<(String, String)>,
    pub frames: usize,
    /// System clock cycles the testbench runs at most.
    pub cycles: u64,
}

/// Phase numbers of the front half's sequencer, read from the emitted Verilog.
fn phase_value(verilog: &str, name: &str) -> Result<u64, String> {
    let key = format!("localparam Phase${name} = ");
    verilog
        .lines()
        .find_map(|l| l.trim().strip_prefix(&key))
        .and_then(|v| v.trim_end_matches(';').trim().parse().ok())
        .ok_or_else(|| format!("the Verilog has no `{key}...`: not perch's front half"))
}

fn hex_lines<I: IntoIterator<Item = u64>>(values: I, digits: usize) -> String {
    let mut s = String::new();
    for v in values {
        let _ = writeln!(s, "{v:0digits$x}");
    }
    s
}

/// The testbench for `frames` through the emitted `verilog` (only read for
/// the sequencer's phase numbers), with the model's `expect`ations.
pub fn testbench(
    p: &Params,
    verilog: &str,
    frames: &[Frame],
    expect: &[FrameExpect],
    timing: &CameraTiming,
    vcd: Option<&str>,
    limit_ms: Option<u64>,
) -> Result<Testbench, String> {
    if frames.is_empty() || frames.len() != expect.len() {
        return Err("a testbench needs at least one frame and one expectation per frame".into());
    }
    let (w, h) = (p.frame.width as usize, p.frame.height as usize);
    for (i, f) in frames.iter().enumerate() {
        if (f.width, f.height) != (w, h) {
            return Err(format!(
                "frame {i} is {}x{}, the configuration {w}x{h}",
                f.width, f.height
            ));
        }
    }
    let scan = phase_value(verilog, "Scan")?;
    let hold = phase_value(verilog, "Hold")?;
    let half = p.half_angles();
    let window = p.filter.window as usize;
    let rec = REC_FIXED + window;
    let n = frames.len();
    let sys_ps = 1_000_000_000_000 / p.clock.system_hz as u64;
    let frame_ps = timing.frame_cycles(p) * timing.pclk_ps;
    // Until the last frame's result is on the pin: two PWM frames after the camera.
    let tail_ps = tail_us(p) * 1_000_000;
    let reset_ps = 20 * sys_ps;
    let mut end_ps = reset_ps + (n as u64 + 1) * frame_ps + tail_ps;
    if let Some(ms) = limit_ms {
        end_ps = end_ps.min(ms * 1_000_000_000);
    }
    let c = p.video.color_bits;

    let pixels = hex_lines(frames.iter().flat_map(|f| f.y.iter().map(|&v| v as u64)), 3);
    let raw = hex_lines(
        expect.iter().flat_map(|e| e.raw.iter().map(|&v| v as u64)),
        3,
    );
    let comb = hex_lines(
        expect
            .iter()
            .flat_map(|e| e.combined.iter().map(|&v| v as u64)),
        3,
    );
    let recs = hex_lines(
        expect.iter().flat_map(|e| {
            let x = &e.extraction;
            let mut r = vec![
                e.max_vote as u64,
                x.found as u64,
                x.index_q as u64,
                (x.rho_q as u16) as u64,
                x.length as u64,
                x.rows as u64,
                e.outcome as u64,
                e.command as u64,
                e.pulse_us as u64,
                e.filled as u64,
                e.next_slot as u64,
            ];
            r.extend(e.window.iter().map(|&v| v as u64));
            r
        }),
        8,
    );

    let mut bank_checks = String::new();
    for s in 0..half {
        let _ = write!(
            bank_checks,
            "      for (a = 0; a < {BANK_WORDS}; a = a + 1) begin\n\
             \x20       got = dut.core.front.slices${s}.bank.ram.mem[a];\n\
             \x20       want = combined ? exp_comb[({fr}*HALF + {s})*{BANK_WORDS} + a] : exp_raw[({fr}*HALF + {s})*{BANK_WORDS} + a];\n\
             \x20       if (got !== want) bank_mismatch(fr, combined, {s}, a, got, want);\n\
             \x20     end\n",
            fr = "fr"
        );
    }
    let mut window_checks = String::new();
    for i in 0..window {
        let _ = writeln!(
            window_checks,
            "      field(fr, \"filter window\", {i}, dut.core.yaw.window${i}$q, exp_rec[fr*REC + {}]);",
            REC_FIXED + i
        );
    }
    let vcd_lines = match vcd {
        Some(file) => format!(
            "  initial begin\n    $dumpfile(\"{file}\");\n    $dumpvars(0, perch_tb);\n  end\n"
        ),
        None => String::new(),
    };
    let yuyv = matches!(p.frame.yuv_order, perch_hdl::YuvOrder::Yuyv) as u32;

    let tb = format!(
        r#"`timescale 1ns/1ps
// perch self-checking testbench, generated by `perch testbench`; do not edit.
// {n} frame(s) of {w}x{h} through perch_top's pins; the expected values are the
// golden model's. Verilog-2001: runs in Icarus, Verilator (--timing), ISim, XSim.
// Prints one line per frame (MATCH, or the first MISMATCH), then PASS or FAIL.
// Parameters hash {hash}.
module perch_tb;
  localparam FRAMES = {n};
  localparam W = {w};
  localparam H = {h};
  localparam HALF = {half};
  localparam REC = {rec};
  localparam WINDOW = {window};
  localparam PHASE_SCAN = {scan};
  localparam PHASE_HOLD = {hold};
  localparam YUYV = {yuyv};
  localparam VSYNC_CYCLES = {vsync};
  localparam BACK_PORCH = {back};
  localparam H_BLANK = {hblank};
  localparam V_BLANK = {vblank};

  reg clk = 1'b0, pclk = 1'b0, reset_n = 1'b0, rc_yaw = 1'b0, rc_trigger = 1'b0;
  reg href = 1'b0, vsync = 1'b0;
  reg [9:0] d = 10'h0;
  wire pwm, led_auto, led_found, led_error, vid_href, vid_vsync;
  wire [{cm1}:0] vid_r, vid_g, vid_b;
  perch_top dut(.clk(clk), .reset_n(reset_n), .cam_pclk(pclk), .cam_href(href),
    .cam_vsync(vsync), .cam_data(d), .rc_yaw(rc_yaw), .rc_trigger(rc_trigger),
    .pwm_yaw(pwm), .led_auto(led_auto), .led_found(led_found), .led_error(led_error),
    .vid_r(vid_r), .vid_g(vid_g), .vid_b(vid_b), .vid_href(vid_href), .vid_vsync(vid_vsync));

  reg [9:0] pixels [0:FRAMES*W*H-1];
  reg [{cb1}:0] exp_raw [0:FRAMES*HALF*{BANK_WORDS}-1];
  reg [{cb1}:0] exp_comb [0:FRAMES*HALF*{BANK_WORDS}-1];
  reg [31:0] exp_rec [0:FRAMES*REC-1];
  initial begin
    $readmemh("pixels.hex", pixels);
    $readmemh("exp_raw.hex", exp_raw);
    $readmemh("exp_comb.hex", exp_comb);
    $readmemh("exp_rec.hex", exp_rec);
  end
{vcd_lines}
  // Clocks: the system clock and the camera's PCLK, unrelated.
  always #{sys_half} clk = ~clk;
  always #{pclk_half} pclk = ~pclk;
  integer cycles = 0;
  always @(posedge clk) cycles = cycles + 1;

  // The camera: VSYNC, back porch, lines (Y and chroma per pixel), front porch.
  integer f, row, col;
  reg camera_done = 1'b0;
  initial begin
    #{reset_ns} reset_n = 1'b1;
    repeat (8) @(negedge pclk);
    for (f = 0; f < FRAMES; f = f + 1) begin
      vsync = 1'b1;
      repeat (VSYNC_CYCLES) @(negedge pclk);
      vsync = 1'b0;
      repeat (BACK_PORCH) @(negedge pclk);
      for (row = 0; row < H; row = row + 1) begin
        for (col = 0; col < W; col = col + 1) begin
          href = 1'b1;
          d = YUYV ? pixels[(f*H + row)*W + col] : 10'd512;
          @(negedge pclk);
          d = YUYV ? 10'd512 : pixels[(f*H + row)*W + col];
          @(negedge pclk);
        end
        href = 1'b0;
        d = 10'h0;
        repeat (H_BLANK) @(negedge pclk);
      end
      repeat (V_BLANK) @(negedge pclk);
    end
    vsync = 1'b1;
    repeat (VSYNC_CYCLES) @(negedge pclk);
    vsync = 1'b0;
    camera_done = 1'b1;
  end

  // The receiver: the trigger channel high (automatic yaw), manual yaw {manual} us.
  always begin
    #100000 rc_trigger = 1'b1; rc_yaw = 1'b1;
    #{manual_ns} rc_yaw = 1'b0;
    #{trigger_rest_ns} rc_trigger = 1'b0;
    #{rc_rest};
  end

  // The checker.
  reg [31:0] want_pulse = {stable};
  integer want_frame = -1;
  reg [31:0] pulse_want;
  integer pulse_frame;
  reg pulse_auto = 1'b0;
  integer pulses = 0;
  time rise_ns = 0;
  integer width_us;
  integer mismatches = 0;
  integer bad [0:FRAMES-1];
  integer i;
  initial for (i = 0; i < FRAMES; i = i + 1) bad[i] = 0;

  task bank_mismatch;
    input integer fr;
    input combined;
    input integer slice;
    input integer addr;
    input integer got;
    input integer want;
    begin
      mismatches = mismatches + 1;
      if (bad[fr] == 0) begin
        bad[fr] = 1;
        $display("FRAME %0d MISMATCH %0s angle %0d %0s bin %0d: hardware %0d, model %0d",
          fr, combined ? "combined space" : "Hough space", slice + HALF*addr[9],
          addr[8] ? "outer" : "inner", addr[7:0], got, want);
      end
    end
  endtask

  task field;
    input integer fr;
    input [8*24-1:0] what;
    input integer index;
    input [31:0] got;
    input [31:0] want;
    begin
      if (got !== want) begin
        mismatches = mismatches + 1;
        if (bad[fr] == 0) begin
          bad[fr] = 1;
          $display("FRAME %0d MISMATCH %0s %0d: hardware %0d, model %0d", fr, what, index, got, want);
        end
      end
    end
  endtask

  // Every word of every bank against the model.
  task check_banks;
    input integer fr;
    input combined;
    integer a;
    reg [31:0] got, want;
    begin
{bank_checks}    end
  endtask

  integer frame_scan = 0, frame_hold = 0, frame_ext = 0, frame_yaw = 0;
  reg [2:0] last_phase = 3'd0;
  always @(negedge clk) begin
    if (dut.core.front.phase$q == PHASE_SCAN && last_phase != PHASE_SCAN) begin
      if (frame_scan < FRAMES) check_banks(frame_scan, 1'b0);
      frame_scan = frame_scan + 1;
    end
    if (dut.core.front.phase$q == PHASE_HOLD && last_phase != PHASE_HOLD) begin
      if (frame_hold < FRAMES) begin
        check_banks(frame_hold, 1'b1);
        field(frame_hold, "maximum vote", 0, dut.core.front.global_max$q, exp_rec[frame_hold*REC + 0]);
      end
      frame_hold = frame_hold + 1;
    end
    last_phase = dut.core.front.phase$q;
    if (dut.core.extractor$done) begin
      if (frame_ext < FRAMES) begin : ext
        integer fr;
        fr = frame_ext;
        field(fr, "extraction found", 0, dut.core.extractor$found, exp_rec[fr*REC + 1]);
        if (dut.core.extractor$found) begin
          field(fr, "extraction index_q", 0, dut.core.extractor$index_q, exp_rec[fr*REC + 2]);
          field(fr, "extraction rho_q", 0, dut.core.extractor$rho_q, exp_rec[fr*REC + 3]);
          field(fr, "extraction length", 0, dut.core.extractor$length, exp_rec[fr*REC + 4]);
          field(fr, "extraction rows", 0, dut.core.extractor$rows, exp_rec[fr*REC + 5]);
        end
      end
      frame_ext = frame_ext + 1;
    end
    if (dut.core.yaw$done) begin
      if (frame_yaw < FRAMES) begin : yaw
        integer fr;
        fr = frame_yaw;
        field(fr, "filter outcome", 0, dut.core.yaw$outcome, exp_rec[fr*REC + 6]);
        if (dut.core.yaw$outcome == 2'd2)
          field(fr, "filter command", 0, dut.core.yaw$command, exp_rec[fr*REC + 7]);
        field(fr, "yaw pulse us", 0, dut.core.yaw$pulse_us, exp_rec[fr*REC + 8]);
        field(fr, "filter filled", 0, dut.core.yaw.filled$q, exp_rec[fr*REC + 9]);
        field(fr, "filter next slot", 0, dut.core.yaw.next_slot$q, exp_rec[fr*REC + 10]);
{window_checks}        // Every stage of this frame must have been compared.
        if (frame_scan <= fr || frame_hold <= fr || frame_ext <= fr) begin
          mismatches = mismatches + 1;
          if (bad[fr] == 0)
            $display("FRAME %0d MISMATCH a stage went uncompared (scan %0d, Hough result %0d, extraction %0d frames so far)",
              fr, frame_scan, frame_hold, frame_ext);
          bad[fr] = 1;
        end
        want_pulse = exp_rec[fr*REC + 8];
        want_frame = fr;
        if (bad[fr] == 0) $display("FRAME %0d MATCH", fr);
      end
      frame_yaw = frame_yaw + 1;
    end
  end

  // PWM pulses on the pin, in automatic mode: the width in force when the
  // pulse began (T_stable before the first frame's command).
  always @(posedge pwm) begin
    rise_ns = $time;
    pulse_want = want_pulse;
    pulse_frame = want_frame;
    pulse_auto = led_auto;
  end
  always @(negedge pwm) begin
    if (pulse_auto) begin
      width_us = ($time - rise_ns + 500) / 1000;
      pulses = pulses + 1;
      if (width_us != pulse_want) begin
        mismatches = mismatches + 1;
        if (pulse_frame < 0)
          $display("PWM MISMATCH before the first frame: pulse at %0t is %0d us, model %0d us", rise_ns, width_us, pulse_want);
        else begin
          $display("FRAME %0d MISMATCH pwm pulse at %0d ns: hardware %0d us, model %0d us", pulse_frame, rise_ns, width_us, pulse_want);
          bad[pulse_frame] = 1;
        end
      end
      // Done once the last frame's command has been measured on the pin.
      if (pulse_frame == FRAMES - 1) finish_run;
    end
  end

  // Or when the time is up (a frame that never completes).
  initial begin
    repeat ({end_ms}) #1000000;
    finish_run;
  end

  reg finished = 1'b0;
  task finish_run;
    begin
      if (!finished) begin
        finished = 1'b1;
        summary;
        $finish;
      end
    end
  endtask

  task summary;
    begin
    if (frame_yaw < FRAMES || frame_scan < FRAMES || frame_hold < FRAMES || frame_ext < FRAMES) begin
      mismatches = mismatches + 1;
      $display("INCOMPLETE of %0d frames: scan began for %0d, Hough result for %0d, extraction for %0d, yaw control for %0d",
        FRAMES, frame_scan, frame_hold, frame_ext, frame_yaw);
    end
    if (pulses == 0) begin
      mismatches = mismatches + 1;
      $display("NO PWM pulse measured in automatic mode");
    end
    $display("CYCLES %0d", cycles);
    $display("PULSES %0d", pulses);
    if (mismatches == 0) $display("PASS");
    else $display("FAIL %0d mismatches", mismatches);
    end
  endtask
endmodule
"#,
        hash = p.hash_hex(),
        vsync = timing.vsync_cycles,
        back = timing.back_porch_cycles,
        hblank = timing.h_blank_cycles,
        vblank = timing.v_blank_cycles,
        cm1 = c - 1,
        cb1 = COUNT_BITS - 1,
        sys_half = ps_to_ns(sys_ps / 2),
        pclk_half = ps_to_ns(timing.pclk_ps / 2),
        reset_ns = ps_to_ns(reset_ps),
        manual = MANUAL_US,
        manual_ns = MANUAL_US as u64 * 1000,
        trigger_rest_ns = (TRIGGER_US - MANUAL_US) as u64 * 1000,
        rc_rest = (rc_period_us(p) - 100 - TRIGGER_US) as u64 * 1000,
        end_ms = end_ps.div_ceil(1_000_000_000),
        stable = p.pwm.stable_us,
    );
    let cycles = end_ps / sys_ps;
    Ok(Testbench {
        files: vec![
            ("perch_tb.v".into(), tb),
            ("pixels.hex".into(), pixels),
            ("exp_raw.hex".into(), raw),
            ("exp_comb.hex".into(), comb),
            ("exp_rec.hex".into(), recs),
        ],
        frames: n,
        cycles,
    })
}

/// A delay in ns with the picoseconds kept (`timescale 1ns/1ps`).
fn ps_to_ns(ps: u64) -> String {
    if ps % 1000 == 0 {
        format!("{}", ps / 1000)
    } else {
        format!("{}.{:03}", ps / 1000, ps % 1000)
    }
}

/// One frame's verdict, read from the testbench's output.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Verdict {
    Match,
    /// The first difference the testbench reported for the frame.
    Mismatch(String),
    /// The frame never reached the yaw control.
    Missing,
}

/// What a testbench run said.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TbReport {
    pub frames: Vec<Verdict>,
    /// Lines about the run as a whole (PWM before the first frame, incomplete run).
    pub other: Vec<String>,
    pub cycles: u64,
    pub pulses: u64,
    pub pass: bool,
}

/// Read the testbench's printout (`frames`: how many it was given).
pub fn parse_output(text: &str, frames: usize) -> TbReport {
    let mut verdicts = vec![Verdict::Missing; frames];
    let mut other = vec![];
    let (mut cycles, mut pulses, mut pass) = (0, 0, false);
    for line in text.lines().map(str::trim) {
        if let Some(rest) = line.strip_prefix("FRAME ") {
            let (num, what) = rest.split_once(' ').unwrap_or((rest, ""));
            let Ok(i) = num.parse::<usize>() else {
                continue;
            };
            if i >= frames {
                continue;
            }
            if let Some(m) = what.strip_prefix("MISMATCH ") {
                if !matches!(verdicts[i], Verdict::Mismatch(_)) {
                    verdicts[i] = Verdict::Mismatch(m.to_string());
                }
            } else if what == "MATCH" && verdicts[i] == Verdict::Missing {
                verdicts[i] = Verdict::Match;
            }
        } else if let Some(v) = line.strip_prefix("CYCLES ") {
            cycles = v.trim().parse().unwrap_or(0);
        } else if let Some(v) = line.strip_prefix("PULSES ") {
            pulses = v.trim().parse().unwrap_or(0);
        } else if line == "PASS" {
            pass = true;
        } else if line.starts_with("PWM ")
            || line.starts_with("INCOMPLETE")
            || line.starts_with("NO PWM")
        {
            other.push(line.to_string());
        }
    }
    let all = verdicts.iter().all(|v| *v == Verdict::Match);
    TbReport {
        frames: verdicts,
        other,
        cycles,
        pulses,
        pass: pass && all,
    }
}

/// The simulators that run the emitted Verilog.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Simulator {
    Verilator,
    Icarus,
}

/// A finished run: the testbench's verdicts and the wall times.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    pub report: TbReport,
    pub build: std::time::Duration,
    pub run: std::time::Duration,
    /// Everything the simulation printed.
    pub text: String,
}

/// Write `verilog` (as `perch_top.v`) and the testbench into `dir`, build it
/// with `sim` and run it there; `on_line` sees each line the run prints.
pub fn run_testbench(
    tb: &Testbench,
    verilog: &str,
    sim: Simulator,
    dir: &std::path::Path,
    trace: bool,
    mut on_line: impl FnMut(&str),
) -> Result<RunOutcome, String> {
    use std::io::BufRead;
    use std::process::{Command, Stdio};
    let write = |name: &str, text: &str| {
        std::fs::write(dir.join(name), text)
            .map_err(|e| format!("cannot write {}: {e}", dir.join(name).display()))
    };
    write("perch_top.v", verilog)?;
    for (name, text) in &tb.files {
        write(name, text)?;
    }
    let t = std::time::Instant::now();
    let (mut build, mut runner) = match sim {
        Simulator::Verilator => {
            let mut b = Command::new("verilator");
            b.args([
                "--binary",
                "-j",
                "0",
                "-Wno-fatal",
                "-Wno-lint",
                "-Wno-style",
                "--timescale",
                "1ns/1ps",
                "--top-module",
                "perch_tb",
                "--Mdir",
                "obj_dir",
                "-o",
                "perch_tb",
            ]);
            if trace {
                b.arg("--trace");
            }
            b.args(["perch_tb.v", "perch_top.v"]);
            (b, Command::new(dir.join("obj_dir").join("perch_tb")))
        }
        Simulator::Icarus => {
            let mut b = Command::new("iverilog");
            b.args(["-g2001", "-o", "perch_tb.vvp", "perch_tb.v", "perch_top.v"]);
            let mut r = Command::new("vvp");
            r.args(["-n", "perch_tb.vvp"]);
            (b, r)
        }
    };
    let name = match sim {
        Simulator::Verilator => "verilator",
        Simulator::Icarus => "iverilog",
    };
    let out = build.current_dir(dir).output().map_err(|e| {
        format!("cannot run {name} ({e}): install it (apt-get install -y verilator iverilog; ./scripts/test-all.sh does)")
    })?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        let tail: Vec<&str> = err
            .lines()
            .filter(|l| l.contains("rror"))
            .take(20)
            .collect();
        return Err(format!(
            "{name} could not build the testbench:\n{}",
            tail.join("\n")
        ));
    }
    let build_time = t.elapsed();
    let t = std::time::Instant::now();
    let mut child = runner
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start the simulation: {e}"))?;
    let mut text = String::new();
    if let Some(stdout) = child.stdout.take() {
        for line in std::io::BufReader::new(stdout)
            .lines()
            .map_while(Result::ok)
        {
            on_line(&line);
            text.push_str(&line);
            text.push('\n');
        }
    }
    let status = child.wait().map_err(|e| format!("simulation: {e}"))?;
    let run_time = t.elapsed();
    if !status.success() && !text.contains("CYCLES") {
        return Err(format!("the simulation stopped ({status}):\n{text}"));
    }
    Ok(RunOutcome {
        report: parse_output(&text, tb.frames),
        build: build_time,
        run: run_time,
        text,
    })
}
