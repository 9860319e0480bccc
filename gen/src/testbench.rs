//! The self-checking Verilog-2001 testbench (`perch_tb.v`) with the frames
//! and the model's records as `$readmemh` files: `perch testbench` writes it,
//! `perch sim` runs it in Verilator or Icarus.
//!
//! It drives `perch_top`'s pins with the stimulus of `perch_sim::stimulus`
//! (the camera's timing, the receiver's pulses) and compares, frame by frame,
//! what `perch_sim::expect` declares: every word of every Hough bank when the
//! scan begins (the voted inner and outer spaces) and when the Hough result
//! is ready (the combined space), then each field of the record table at its
//! stage, every pixel of the video output, and every PWM pulse measured on
//! the pin (one per PWM frame; its mode as the model of the receiver says,
//! its width the command in force or the manual stick's). It
//! prints `FRAME f MATCH` or `FRAME f MISMATCH ...` (the first difference),
//! then `CYCLES n`, `PULSES n` and `PASS` or `FAIL`. The expectations come
//! from the model; the testbench only compares.

use crate::ports::testbench_dut;
use crate::verilog::paths::{self, HierPath, Netlist};
use perch_hdl::front_half::Phase;
use perch_hdl::layout::{BIN_BITS, OUTER_BIT, UPPER_BIT};
use perch_hdl::{Params, COUNT_BITS};
use perch_sim::expect::{
    pwm_frames, record_fields, video_expectations, Field, FrameRecord, Stage, When, BANK_WORDS,
    OUTCOME_COMMAND,
};
use perch_sim::stimulus::{
    reset_ps, run_end_ps, system_clock_ps, CameraTiming, RcPulses, RcTrain, Receiver, LEAD_CYCLES,
    RC_OFFSET_US,
};
use perch_sim::Frame;
use std::fmt::Write as _;

/// A testbench: `perch_tb.v` and its `$readmemh` files.
#[derive(Debug, Clone)]
pub struct Testbench {
    /// (file name, contents), `perch_tb.v` first.
    pub files: Vec<(String, String)>,
    pub frames: usize,
    /// System clock cycles the testbench runs at most.
    pub cycles: u64,
}

/// Where the hardware holds a record field.
fn field_path(f: Field) -> HierPath {
    match f {
        Field::MaxVote => paths::front_max_vote(),
        Field::Found => paths::extractor("found"),
        Field::IndexQ => paths::extractor("index_q"),
        Field::RhoQ => paths::extractor("rho_q"),
        Field::Length => paths::extractor("length"),
        Field::Rows => paths::extractor("rows"),
        Field::Outcome => paths::yaw("outcome"),
        Field::Command => paths::yaw("command"),
        Field::PulseUs => paths::yaw("pulse_us"),
        Field::Filled => paths::yaw_register("filled"),
        Field::NextSlot => paths::yaw_register("next_slot"),
        Field::Window(i) => paths::filter_window(i),
        Field::PrevError => paths::yaw_register("prev_error"),
        Field::PrevValid => paths::yaw_register("prev_valid"),
        Field::Integral => paths::yaw_register("integral"),
        Field::LedFound => paths::core_output("led_found"),
        Field::LedError => paths::core_output("led_error"),
    }
}

fn hex_lines<I: IntoIterator<Item = u64>>(values: I, digits: usize) -> String {
    let mut s = String::new();
    for v in values {
        let _ = writeln!(s, "{v:0digits$x}");
    }
    s
}

/// A delay in ns with the picoseconds kept (`timescale 1ns/1ps`).
pub(crate) fn ps_to_ns(ps: u64) -> String {
    if ps % 1000 == 0 {
        format!("{}", ps / 1000)
    } else {
        format!("{}.{:03}", ps / 1000, ps % 1000)
    }
}

/// One camera frame on the pins (inside a loop over `f`, with the localparams
/// of `camera_localparams`): VSYNC, back porch, `before_lines` (statements),
/// the lines (Y and chroma per pixel, Y from `pixel`, an expression of `f`,
/// `row`, `col`), front porch.
pub(crate) fn camera_frame(pixel: &str, before_lines: &str) -> String {
    format!(
        "      cam_vsync = 1'b1;
      repeat (VSYNC_CYCLES) @(negedge cam_pclk);
      cam_vsync = 1'b0;
      repeat (BACK_PORCH) @(negedge cam_pclk);
{before_lines}      for (row = 0; row < H; row = row + 1) begin
        for (col = 0; col < W; col = col + 1) begin
          cam_href = 1'b1;
          cam_data = YUYV ? {pixel} : 10'd512;
          @(negedge cam_pclk);
          cam_data = YUYV ? 10'd512 : {pixel};
          @(negedge cam_pclk);
        end
        cam_href = 1'b0;
        cam_data = 10'h0;
        repeat (H_BLANK) @(negedge cam_pclk);
      end
      repeat (V_BLANK) @(negedge cam_pclk);
"
    )
}

/// The localparams `camera_frame` uses.
pub(crate) fn camera_localparams(p: &Params, timing: &CameraTiming) -> String {
    format!(
        "  localparam W = {};
  localparam H = {};
  localparam YUYV = {};
  localparam VSYNC_CYCLES = {};
  localparam BACK_PORCH = {};
  localparam H_BLANK = {};
  localparam V_BLANK = {};
",
        p.frame.width,
        p.frame.height,
        matches!(p.frame.yuv_order, perch_hdl::YuvOrder::Yuyv) as u32,
        timing.vsync_cycles,
        timing.back_porch_cycles,
        timing.h_blank_cycles,
        timing.v_blank_cycles
    )
}

/// The two clocks, unrelated: the system clock and the camera's PCLK.
pub(crate) fn clocks(p: &Params, timing: &CameraTiming) -> String {
    format!(
        "  always #{} clk = ~clk;\n  always #{} cam_pclk = ~cam_pclk;\n",
        ps_to_ns(system_clock_ps(p) / 2),
        ps_to_ns(timing.pclk_ps / 2)
    )
}

/// A wait of `ps` as statements: whole milliseconds in a loop, then the
/// rest (Verilator keeps a delay in 32 bits of its 1 ps precision, so a
/// literal above 4.29 ms wraps).
pub(crate) fn wait(ps: u64) -> String {
    let ms = ps / 1_000_000_000;
    let rest = ps % 1_000_000_000;
    let mut out = String::new();
    if ms > 0 {
        out += &format!("repeat ({ms}) #1000000; ");
    }
    out + &format!("#{};", ps_to_ns(rest))
}

/// One receiver channel's pulses as a Verilog process.
fn rc_train_process(net: &str, train: &RcTrain) -> String {
    let mut out = String::from("  initial begin\n");
    let mut now = 0u64;
    for &(start, w) in &train.0 {
        let end = start + w as u64 * 1_000_000;
        let _ = writeln!(out, "    {} {net} = 1'b1;", wait(start - now));
        let _ = writeln!(out, "    {} {net} = 1'b0;", wait(end - start));
        now = end;
    }
    out + "  end\n"
}

/// One receiver channel as a Verilog process.
pub(crate) fn rc_process(net: &str, c: &RcPulses) -> String {
    if c.period_us == 0 {
        return format!("  // {net}: no signal\n");
    }
    let us = |v: u32| v as u64 * 1_000_000;
    format!(
        "  always begin\n    {} {net} = 1'b1;\n    {} {net} = 1'b0;\n    {}\n  end\n",
        wait(us(RC_OFFSET_US)),
        wait(us(c.width_us)),
        wait(us(c.period_us - RC_OFFSET_US - c.width_us))
    )
}

/// The checks of one stage: each field of the record table, under its condition.
fn stage_checks(p: &Params, stage: Stage, fr: &str) -> String {
    let fields = record_fields(p);
    let mut out = String::new();
    for (i, f) in fields
        .iter()
        .enumerate()
        .filter(|(_, f)| f.stage() == stage)
    {
        let check = format!(
            "field({fr}, \"{}\", {}, {}, exp_rec[{fr}*REC + {i}]);",
            f.name(),
            f.index(),
            field_path(*f).verilog()
        );
        let line = match f.when() {
            When::Always => check,
            When::Found => format!("if ({}) {check}", field_path(Field::Found).verilog()),
            When::Command => format!(
                "if ({} == {OUTCOME_COMMAND}) {check}",
                field_path(Field::Outcome).verilog()
            ),
        };
        let _ = writeln!(out, "        {line}");
    }
    out
}

/// The testbench for `frames` through the emitted `verilog` (read to check
/// that every name the testbench reads is there), with the model's records.
pub fn testbench(
    p: &Params,
    verilog: &str,
    frames: &[Frame],
    expect: &[FrameRecord],
    timing: &CameraTiming,
    receiver: &Receiver,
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
    let half = p.half_angles();
    let fields = record_fields(p);
    let rec = fields.len();
    let mut read = vec![
        paths::front_phase(),
        paths::extractor("done"),
        paths::yaw("done"),
    ];
    read.extend((0..half).map(paths::bank_memory));
    read.extend(fields.iter().map(|f| field_path(*f)));
    Netlist::read(verilog).check(&read)?;

    let n = frames.len();
    let sys_ps = system_clock_ps(p);
    let reset_ps = reset_ps(p);
    // Until the last frame's result is on the pin, and the receiver's last
    // pulse has passed through a PWM frame.
    let pwm_ps = p.pwm.period_us as u64 * 1_000_000;
    let rc_end_ps = receiver.end_ps() + pwm_ps;
    let mut end_ps = run_end_ps(p, timing, n).max(rc_end_ps + 2 * pwm_ps);
    if let Some(ms) = limit_ms {
        end_ps = end_ps.min(ms * 1_000_000_000);
    }
    let pwm = pwm_frames(p, receiver, reset_ps, (end_ps / pwm_ps) as usize + 1);
    let pwm_hex = hex_lines(
        pwm.iter()
            .map(|f| ((f.auto as u64) << 16) | f.manual_us as u64),
        5,
    );

    let pixels = hex_lines(frames.iter().flat_map(|f| f.y.iter().map(|&v| v as u64)), 3);
    let words: Vec<(Vec<u16>, Vec<u16>)> = expect
        .iter()
        .map(|e| {
            e.bank_words(p)
                .ok_or("an expectation without its Hough spaces".to_string())
        })
        .collect::<Result<_, _>>()?;
    let raw = hex_lines(
        words.iter().flat_map(|(r, _)| r.iter().map(|&v| v as u64)),
        3,
    );
    let comb = hex_lines(
        words.iter().flat_map(|(_, c)| c.iter().map(|&v| v as u64)),
        3,
    );
    let recs = hex_lines(
        expect
            .iter()
            .flat_map(|e| fields.iter().map(move |&f| e.get(f))),
        8,
    );

    let bits = p.video.color_bits as usize;
    let video = video_expectations(p, frames, expect);
    let video_hex = hex_lines(
        video
            .iter()
            .flatten()
            .map(|&[r, g, b]| ((r as u64) << (2 * bits)) | ((g as u64) << bits) | b as u64),
        (3 * bits).div_ceil(4),
    );

    let mut bank_checks = String::new();
    for s in 0..half {
        let _ = write!(
            bank_checks,
            "      for (a = 0; a < {BANK_WORDS}; a = a + 1) begin\n\
             \x20       got = {mem}[a];\n\
             \x20       want = combined ? exp_comb[(fr*HALF + {s})*{BANK_WORDS} + a] : exp_raw[(fr*HALF + {s})*{BANK_WORDS} + a];\n\
             \x20       if (got !== want) bank_mismatch(fr, combined, {s}, a, got, want);\n\
             \x20     end\n",
            mem = paths::bank_memory(s).verilog()
        );
    }
    let vcd_lines = match vcd {
        Some(file) => format!(
            "  initial begin\n    $dumpfile(\"{file}\");\n    $dumpvars(0, perch_tb);\n  end\n"
        ),
        None => String::new(),
    };
    let phase = paths::front_phase().verilog();
    let ext_done = paths::extractor("done").verilog();
    let yaw_done = paths::yaw("done").verilog();

    let tb = format!(
        r#"`timescale 1ns/1ps
// perch self-checking testbench, generated by `perch testbench`; do not edit.
// {n} frame(s) of {w}x{h} through perch_top's pins; the expected values are the
// golden model's. Verilog-2001: runs in Icarus, Verilator (--timing), ISim, XSim.
// Prints one line per frame (MATCH, or the first MISMATCH), then PASS or FAIL.
// Parameters hash {hash}.
module perch_tb;
  localparam FRAMES = {n};
  localparam HALF = {half};
  localparam REC = {rec};
  localparam PWM_FRAMES = {pwm_frames};
  localparam PHASE_SCAN = {scan};
  localparam PHASE_HOLD = {hold};
{camera_params}
{dut}
  reg [9:0] pixels [0:FRAMES*W*H-1];
  reg [{cb1}:0] exp_raw [0:FRAMES*HALF*{BANK_WORDS}-1];
  reg [{cb1}:0] exp_comb [0:FRAMES*HALF*{BANK_WORDS}-1];
  reg [31:0] exp_rec [0:FRAMES*REC-1];
  reg [{vb1}:0] exp_video [0:FRAMES*W*H-1];
  initial begin
    $readmemh("exp_video.hex", exp_video);
    $readmemh("pixels.hex", pixels);
    $readmemh("exp_raw.hex", exp_raw);
    $readmemh("exp_comb.hex", exp_comb);
    $readmemh("exp_rec.hex", exp_rec);
  end
{vcd_lines}
  // Clocks: the system clock and the camera's PCLK, unrelated.
{clocks}  integer cycles = 0;
  always @(posedge clk) cycles = cycles + 1;

  // The camera: VSYNC, back porch, lines (Y and chroma per pixel), front porch.
  integer f, row, col;
  reg camera_done = 1'b0;
  initial begin
    #{reset_ns} reset_n = 1'b1;
    repeat ({lead}) @(negedge cam_pclk);
    for (f = 0; f < FRAMES; f = f + 1) begin
{camera_frame}    end
    cam_vsync = 1'b1;
    repeat (VSYNC_CYCLES) @(negedge cam_pclk);
    cam_vsync = 1'b0;
    camera_done = 1'b1;
  end

  // The receiver: the trigger channel high (automatic yaw), manual yaw off centre.
  // The receiver: the scenario's pulses on each channel.
{rc_trigger}{rc_yaw}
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

  // The video output: every pixel of each frame against the model's overlay
  // (sampled between PCLK rising edges, a pixel every two PCLK while HREF is
  // high; a frame begins at VSYNC).
  integer vframe = -1, vpixel = 0, vphase = 0;
  integer vcount [0:FRAMES-1];
  integer vi;
  initial for (vi = 0; vi < FRAMES; vi = vi + 1) vcount[vi] = 0;
  reg last_vid_vsync = 1'b0;
  reg [{vb1}:0] vgot;
  always @(negedge cam_pclk) begin
    if (vid_vsync && !last_vid_vsync) begin
      vframe = vframe + 1;
      vpixel = 0;
    end
    last_vid_vsync = vid_vsync;
    if (vid_href) begin
      if (vphase % 2 == 0 && vframe >= 0 && vframe < FRAMES) begin
        vgot = {{vid_r, vid_g, vid_b}};
        if (vpixel < W*H && vgot !== exp_video[vframe*W*H + vpixel]) begin
          mismatches = mismatches + 1;
          if (bad[vframe] == 0) begin
            bad[vframe] = 1;
            $display("FRAME %0d MISMATCH video pixel (%0d, %0d): hardware %h, model %h",
              vframe, vpixel % W, vpixel / W, vgot, exp_video[vframe*W*H + vpixel]);
          end
        end
        vpixel = vpixel + 1;
        vcount[vframe] = vpixel;
      end
      vphase = vphase + 1;
    end else
      vphase = 0;
  end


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
          fr, combined ? "combined space" : "Hough space", slice + HALF*addr[{upper_bit}],
          addr[{outer_bit}] ? "outer" : "inner", addr[{bin_hi}:0], got, want);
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
    if ({phase} == PHASE_SCAN && last_phase != PHASE_SCAN) begin
      if (frame_scan < FRAMES) check_banks(frame_scan, 1'b0);
      frame_scan = frame_scan + 1;
    end
    if ({phase} == PHASE_HOLD && last_phase != PHASE_HOLD) begin
      if (frame_hold < FRAMES) begin : hough_result
        integer fr;
        fr = frame_hold;
        check_banks(fr, 1'b1);
{hough_checks}      end
      frame_hold = frame_hold + 1;
    end
    last_phase = {phase};
    if ({ext_done}) begin
      if (frame_ext < FRAMES) begin : ext
        integer fr;
        fr = frame_ext;
{ext_checks}      end
      frame_ext = frame_ext + 1;
    end
    if ({yaw_done}) begin
      if (frame_yaw < FRAMES) begin : yaw
        integer fr;
        fr = frame_yaw;
{yaw_checks}        if (vcount[fr] != W*H) begin
          mismatches = mismatches + 1;
          if (bad[fr] == 0)
            $display("FRAME %0d MISMATCH video: hardware %0d pixels, model %0d", fr, vcount[fr], W*H);
          bad[fr] = 1;
        end
        // Every stage of this frame must have been compared.
        if (frame_scan <= fr || frame_hold <= fr || frame_ext <= fr) begin
          mismatches = mismatches + 1;
          if (bad[fr] == 0)
            $display("FRAME %0d MISMATCH a stage went uncompared (scan %0d, Hough result %0d, extraction %0d frames so far)",
              fr, frame_scan, frame_hold, frame_ext);
          bad[fr] = 1;
        end
        want_pulse = exp_rec[fr*REC + {pulse_at}];
        want_frame = fr;
        if (bad[fr] == 0) $display("FRAME %0d MATCH", fr);
      end
      frame_yaw = frame_yaw + 1;
    end
  end

  // Every PWM pulse on the pin, one per PWM frame: its mode as the model
  // of the receiver says (exp_pwm), its width the command in force when it
  // began in automatic mode (T_stable before the first frame's command),
  // the manual width in manual mode.
  reg [16:0] exp_pwm [0:PWM_FRAMES-1];
  initial $readmemh("exp_pwm.hex", exp_pwm);
  time last_rise_ns = 0;
  reg exp_auto;
  integer exp_width;
  // (Only 0 → 1 → 0: a four-state simulator's edges from x at power-up are
  // not pulses.)
  reg rose = 1'b0;
  always @(posedge pwm_yaw) begin
    if (pwm_yaw === 1'b1) begin
      rose = 1'b1;
      last_rise_ns = rise_ns;
      rise_ns = $time;
      pulse_want = want_pulse;
      pulse_frame = want_frame;
      pulse_auto = led_auto;
    end
  end
  task pwm_mismatch;
    input [8*40-1:0] what;
    input integer got;
    input integer want;
    begin
      mismatches = mismatches + 1;
      if (pulse_frame < 0)
        $display("PWM MISMATCH before the first frame: pulse %0d at %0d ns: %0s: hardware %0d, model %0d", pulses, rise_ns, what, got, want);
      else begin
        $display("FRAME %0d MISMATCH pwm pulse %0d at %0d ns: %0s: hardware %0d, model %0d", pulse_frame, pulses, rise_ns, what, got, want);
        bad[pulse_frame] = 1;
      end
    end
  endtask
  always @(negedge pwm_yaw) if (rose && pwm_yaw === 1'b0) begin
    rose = 1'b0;
    width_us = ($time - rise_ns + 500) / 1000;
    if (pulses < PWM_FRAMES) begin
      exp_auto = exp_pwm[pulses][16];
      exp_width = exp_auto ? pulse_want : exp_pwm[pulses][15:0];
      if (pulses > 0 && rise_ns - last_rise_ns != {pwm_ns})
        pwm_mismatch("ns since the pulse before", rise_ns - last_rise_ns, {pwm_ns});
      else if (pulse_auto != exp_auto)
        pwm_mismatch("automatic mode", pulse_auto, exp_auto);
      else if (width_us != exp_width)
        pwm_mismatch("us", width_us, exp_width);
    end
    pulses = pulses + 1;
    // Done once the last frame's command and the receiver's last pulse are through.
    if (pulse_frame == FRAMES - 1 && $time >= {rc_end_ns}) finish_run;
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
      $display("NO PWM pulse measured");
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
        scan = Phase::Scan as u64,
        hold = Phase::Hold as u64,
        camera_params = camera_localparams(p, timing),
        camera_frame = camera_frame("pixels[(f*H + row)*W + col]", ""),
        clocks = clocks(p, timing),
        dut = testbench_dut(p),
        cb1 = COUNT_BITS - 1,
        reset_ns = ps_to_ns(reset_ps),
        lead = LEAD_CYCLES,
        rc_trigger = rc_train_process("rc_trigger", &receiver.trigger),
        rc_yaw = rc_train_process("rc_yaw", &receiver.manual),
        pwm_ns = p.pwm.period_us as u64 * 1000,
        pwm_frames = pwm.len(),
        rc_end_ns = rc_end_ps / 1000,
        stable = p.pwm.stable_us,
        upper_bit = UPPER_BIT,
        outer_bit = OUTER_BIT,
        bin_hi = BIN_BITS - 1,
        hough_checks = stage_checks(p, Stage::HoughResult, "fr"),
        ext_checks = stage_checks(p, Stage::Extraction, "fr"),
        yaw_checks = stage_checks(p, Stage::YawControl, "fr"),
        pulse_at = fields
            .iter()
            .position(|f| *f == Field::PulseUs)
            .expect("the record has the pulse width"),
        end_ms = end_ps.div_ceil(1_000_000_000),
        vb1 = 3 * bits - 1,
    );
    let cycles = end_ps / sys_ps;
    Ok(Testbench {
        files: vec![
            ("perch_tb.v".into(), tb),
            ("pixels.hex".into(), pixels),
            ("exp_raw.hex".into(), raw),
            ("exp_comb.hex".into(), comb),
            ("exp_rec.hex".into(), recs),
            ("exp_video.hex".into(), video_hex),
            ("exp_pwm.hex".into(), pwm_hex),
        ],
        frames: n,
        cycles,
    })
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
