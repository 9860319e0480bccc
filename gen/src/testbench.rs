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
    pwm_frames, record_fields, FaultExpectations, Field, FrameRecord, Stage, When, BANK_WORDS,
    OUTCOME_COMMAND,
};
use perch_sim::faults::{stream_end_ps, Fault, FaultKind, FAULT_WORD};
use perch_sim::stimulus::{
    reset_ps, system_clock_ps, tail_us, CameraTiming, RcTrain, Receiver, POST_FRAME_US,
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
    /// Record fields not compared (a netlist's registers that synthesis
    /// removed or renamed).
    pub uncompared: Vec<String>,
}

/// The camera process's registers for a slot's fault, unpacked from its
/// table word as `perch_sim::faults::FAULT_WORD` lays it out.
fn fault_fields() -> String {
    FAULT_WORD
        .iter()
        .map(|f| {
            let reg = match f.name {
                "kind" => "fk",
                "row" => "frow",
                "col" => "fcol",
                "amount" => "famt",
                other => unreachable!("no camera register for fault field `{other}`"),
            };
            format!("      {reg} = slot_tab[f]{};\n", f.slice())
        })
        .collect()
}

/// Where the hardware holds a record field.
fn field_path(f: Field) -> HierPath {
    match f {
        Field::YThreshold => paths::otsu_used(),
        Field::InnerObjects => paths::front_register("inner_objects_reg"),
        Field::Refusal => paths::front_register("refusal_reg"),
        Field::MaxVote => paths::front_max_vote(),
        Field::Found => paths::extractor("found"),
        Field::IndexQ => paths::extractor("index_q"),
        Field::RhoQ => paths::extractor("rho_q"),
        Field::Length => paths::extractor("length"),
        Field::Rows => paths::extractor("rows"),
        Field::BarLike => paths::shape("bar_like"),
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

/// One camera frame on the pins (inside a loop over `f`, with the
/// declarations of `camera_localparams`): VSYNC, back porch, `before_lines`
/// (statements), the lines (Y and chroma per pixel, Y from `pixel`, an
/// expression of `f`, `prow`, `pcol`), front porch. The frame's fault, if
/// any, is in `fk`, `frow`, `fcol`, `famt` (`perch_sim::faults`: kind, row,
/// column, amount; `fk` = 0 for none): it shapes the lines here, stops PCLK
/// or asks the reset process for a pulse. `open_slot` follows the frame
/// whose first pixel went out last.
pub(crate) fn camera_frame(pixel: &str, before_lines: &str) -> String {
    format!(
        "      first_px = 1'b1;
      if (fk != F_MISSING_VSYNC) cam_vsync = 1'b1;
      repeat (VSYNC_CYCLES) @(negedge cam_pclk);
      cam_vsync = 1'b0;
      repeat (BACK_PORCH) @(negedge cam_pclk);
{before_lines}      for (row = 0; row < H + (fk == F_EXTRA_LINES ? famt : 0); row = row + 1) begin
        if (fk != F_MISSING_LINES || row < frow || row >= frow + famt) begin
          line_px = W + (fk == F_LONG_LINE && row == frow ? famt : 0)
            - (fk == F_SHORT_LINE && row == frow ? famt : 0);
          for (col = 0; col < line_px; col = col + 1) begin
            if (row == frow && col == fcol && fk == F_PCLK_STOP) begin
              pclk_run = 1'b0;
              repeat (famt) #1000;
              pclk_run = 1'b1;
            end
            if (row == frow && col == fcol && fk == F_RESET_PULSE) reset_req = 1'b1;
            prow = row % H;
            pcol = col % W;
            cam_href = !(fk == F_HREF_GLITCH && row == frow && col >= fcol && col < fcol + famt);
            if (cam_href && first_px) begin
              open_slot = f;
              first_px = 1'b0;
            end
            cam_data = YUYV ? ({pixel} >> DROP) : CHROMA;
            @(negedge cam_pclk);
            cam_data = YUYV ? CHROMA : ({pixel} >> DROP);
            @(negedge cam_pclk);
          end
          cam_href = 1'b0;
          cam_data = 0;
          repeat (H_BLANK) @(negedge cam_pclk);
        end
      end
      repeat (V_BLANK) @(negedge cam_pclk);
"
    )
}

/// The localparams and variables `camera_frame` uses.
pub(crate) fn camera_localparams(p: &Params, timing: &CameraTiming) -> String {
    let mut kinds = String::new();
    for k in FaultKind::ALL {
        let _ = writeln!(
            kinds,
            "  localparam F_{} = {};",
            k.name().to_uppercase().replace('-', "_"),
            k.code()
        );
    }
    format!(
        "  localparam W = {};
  localparam H = {};
  localparam YUYV = {};
  // An 8-bit camera sends the top 8 bits of each 10-bit word.
  localparam DROP = {};
  localparam CHROMA = 512 >> DROP;
  localparam VSYNC_CYCLES = {};
  localparam BACK_PORCH = {};
  localparam H_BLANK = {};
  localparam V_BLANK = {};
{kinds}  integer fk = 0, frow = 0, fcol = 0, famt = 0, line_px, prow, pcol;
  // The frame whose first pixel was sent last: what the chip works on.
  integer open_slot = -1;
  reg first_px = 1'b0;
  reg reset_req = 1'b0;
",
        p.frame.width,
        p.frame.height,
        matches!(p.frame.yuv_order, perch_hdl::YuvOrder::Yuyv) as u32,
        10 - p.frame.data_bits,
        timing.vsync_cycles,
        timing.back_porch_cycles,
        timing.h_blank_cycles,
        timing.v_blank_cycles
    )
}

/// The two clocks, unrelated: the system clock and the camera's PCLK (which
/// a fault may stop: `pclk_run`); and the reset button, pressed for `famt`
/// µs when a frame's fault asks (`reset_req`).
pub(crate) fn clocks(p: &Params, timing: &CameraTiming) -> String {
    format!(
        "  reg pclk_run = 1'b1;
  always #{} clk = ~clk;
  always #{} if (pclk_run) cam_pclk = ~cam_pclk;
  always begin
    wait (reset_req);
    reset_req = 1'b0;
    reset_n = 1'b0;
    repeat (famt) #1000;
    reset_n = 1'b1;
  end
",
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
pub(crate) fn rc_train_process(net: &str, train: &RcTrain) -> String {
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

/// The checks of one stage: each field of the record table (`fields`) that
/// is `compared`, under its condition.
fn stage_checks(fields: &[Field], compared: &[Field], stage: Stage, fr: &str) -> String {
    let mut out = String::new();
    for (i, f) in fields
        .iter()
        .enumerate()
        .filter(|(_, f)| f.stage() == stage && compared.contains(f))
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

/// What the testbench drives: the emitted RTL, or yosys's gate-level
/// netlist of it (no memories to read word by word, and only the registers
/// synthesis kept by name).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Design<'a> {
    Rtl(&'a str),
    Netlist(&'a str),
}

impl Design<'_> {
    fn text(&self) -> &str {
        match self {
            Design::Rtl(t) | Design::Netlist(t) => t,
        }
    }
}

/// The testbench for a stream of `frames` through `design` (read to check
/// that every name the testbench reads is there), with `plan`'s faults (one
/// entry per frame) and the model's expectations of that stream
/// (`perch_sim::expect::fault_expectations`). For a netlist, the record
/// fields whose registers synthesis removed or renamed are not compared
/// (`Testbench::uncompared` names them), nor the Hough RAM words.
#[allow(clippy::too_many_arguments)]
pub fn testbench(
    p: &Params,
    design: Design,
    frames: &[Frame],
    plan: &[Option<Fault>],
    expect: &FaultExpectations,
    timing: &CameraTiming,
    receiver: &Receiver,
    auto_mode: Option<bool>,
    vcd: Option<&str>,
    limit_ms: Option<u64>,
) -> Result<Testbench, String> {
    if frames.is_empty() || frames.len() != plan.len() || expect.video.len() != frames.len() {
        return Err(
            "a testbench needs at least one frame, and a plan and an expectation per frame".into(),
        );
    }
    if expect.results.is_empty() {
        return Err("a testbench needs at least one frame with a result".into());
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
    let aborted = paths::front_register("aborted");
    let reset = paths::core_register("reset_sync2");
    let netlist = Netlist::read(design.text());
    let gate_level = matches!(design, Design::Netlist(_));
    let mut read = vec![
        paths::front_phase(),
        paths::extractor("done"),
        paths::yaw("done"),
        aborted.clone(),
        reset.clone(),
    ];
    if !gate_level {
        read.extend((0..half).map(paths::bank_memory));
        read.extend(fields.iter().map(|f| field_path(*f)));
    }
    netlist.check(&read)?;
    // A field is compared where its register and its condition's are there.
    let condition = |f: Field| match f.when() {
        When::Always => None,
        When::Found => Some(Field::Found),
        When::Command => Some(Field::Outcome),
    };
    let (compared, uncompared): (Vec<Field>, Vec<Field>) = fields.iter().partition(|f| {
        netlist.resolves(&field_path(**f))
            && condition(**f).is_none_or(|c| netlist.resolves(&field_path(c)))
    });

    let slots = frames.len();
    let n = expect.results.len();
    let sys_ps = system_clock_ps(p);
    let reset_ps = reset_ps(p);
    let pwm_ps = p.pwm.period_us as u64 * 1_000_000;
    // Time enough after the stream for two telemetry lines: the last
    // frame's line may begin as the stream ends, behind the one before it.
    let uart_line_ps =
        perch_hdl::telemetry::LINE_CHARS as u64 * 10 * 1_000_000_000_000 / p.telemetry.baud as u64;
    let stream_end = stream_end_ps(p, timing, plan);
    let camera_end = stream_end - tail_us(p) * 1_000_000;
    let lines_end = camera_end + POST_FRAME_US * 1_000_000 + 2 * uart_line_ps;
    // The run is done once the last frame's command is on the pin, the
    // bring-up's lines are out and a receiver that goes on longer is
    // through; these are time limits.
    let rc_end_ps = receiver.overrun_ps(p, stream_end).unwrap_or(0);
    let mut end_ps = stream_end.max(lines_end).max(rc_end_ps);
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
    let uart = perch_sim::telemetry::expected_bytes(p, plan, expect, auto_mode);
    let records: Vec<&FrameRecord> = expect.results.iter().map(|(_, r)| r).collect();
    let words: Vec<(Vec<u16>, Vec<u16>)> = records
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
        records
            .iter()
            .flat_map(|e| fields.iter().map(move |&f| e.get(f))),
        8,
    );
    let result_slots = hex_lines(expect.results.iter().map(|(s, _)| *s as u64), 4);
    // Per frame of the stream: video compared [49], a result expected [48], the fault [47:0].
    let has_result: Vec<bool> = (0..slots)
        .map(|s| expect.results.iter().any(|(r, _)| *r == s))
        .collect();
    let slot_words = hex_lines(
        (0..slots).map(|s| {
            ((expect.video[s].is_some() as u64) << 49)
                | ((has_result[s] as u64) << 48)
                | plan[s].map_or(0, |f| f.word())
        }),
        13,
    );
    let aborts = hex_lines(expect.aborts.iter().map(|&s| s as u64).chain([0]), 4);

    let bits = p.video.color_bits as usize;
    let blank = vec![[0u8; 3]; w * h];
    let video_hex = hex_lines(
        expect
            .video
            .iter()
            .flat_map(|v| v.as_ref().unwrap_or(&blank))
            .map(|&[r, g, b]| ((r as u64) << (2 * bits)) | ((g as u64) << bits) | b as u64),
        (3 * bits).div_ceil(4),
    );

    let mut bank_checks = String::new();
    for s in (0..half).filter(|_| !gate_level) {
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
// {slots} frame(s) of {w}x{h} through perch_top's pins ({faults} with a camera
// fault); the expected values are the golden model's. Verilog-2001: runs in
// Icarus, Verilator (--timing), ISim, XSim. Prints one line per frame (MATCH,
// or the first MISMATCH), then PASS or FAIL.
// Parameters hash {hash}.
module perch_tb;
  localparam SLOTS = {slots};
  localparam FRAMES = {n};
  localparam ABORTS = {n_aborts};
  localparam HALF = {half};
  localparam REC = {rec};
  localparam PWM_FRAMES = {pwm_frames};
  localparam PHASE_SCAN = {scan};
  localparam PHASE_HOLD = {hold};
{camera_params}
{dut}
  // The stream's frames (SLOTS); the frames with a result (FRAMES) and
  // their place in the stream; the frames aborted, in order.
  reg [9:0] pixels [0:SLOTS*W*H-1];
  reg [49:0] slot_tab [0:SLOTS-1];
  reg [15:0] exp_slot [0:FRAMES-1];
  reg [15:0] exp_abort [0:ABORTS];
  reg [{cb1}:0] exp_raw [0:FRAMES*HALF*{BANK_WORDS}-1];
  reg [{cb1}:0] exp_comb [0:FRAMES*HALF*{BANK_WORDS}-1];
  reg [31:0] exp_rec [0:FRAMES*REC-1];
  reg [{vb1}:0] exp_video [0:SLOTS*W*H-1];
  initial begin
    $readmemh("exp_video.hex", exp_video);
    $readmemh("pixels.hex", pixels);
    $readmemh("slots.hex", slot_tab);
    $readmemh("exp_slot.hex", exp_slot);
    $readmemh("exp_abort.hex", exp_abort);
    $readmemh("exp_raw.hex", exp_raw);
    $readmemh("exp_comb.hex", exp_comb);
    $readmemh("exp_rec.hex", exp_rec);
  end
{vcd_lines}
  // Clocks: the system clock and the camera's PCLK, unrelated.
{clocks}  integer cycles = 0;
  always @(posedge clk) cycles = cycles + 1;

  // The camera: VSYNC, back porch, lines (Y and chroma per pixel), front
  // porch; each frame shaped by its fault, if any.
  integer f, row, col;
  integer cam_slot = -1;
  reg camera_done = 1'b0;
  initial begin
    #{reset_ns} reset_n = 1'b1;
    repeat ({lead}) @(negedge cam_pclk);
    for (f = 0; f < SLOTS; f = f + 1) begin
      cam_slot = f;
{fault_fields}{camera_frame}    end
    fk = 0;
    cam_vsync = 1'b1;
    repeat (VSYNC_CYCLES) @(negedge cam_pclk);
    cam_vsync = 1'b0;
    camera_done = 1'b1;
  end

  // The receiver: the scenario's pulses on each channel.
{rc_trigger}{rc_yaw}
  // The checker. A mismatch is charged to a frame of the stream.
  reg [31:0] want_pulse = {stable};
  integer want_frame = -1, want_slot = -1;
  reg [31:0] pulse_want;
  integer pulse_frame, pulse_slot;
  reg pulse_auto = 1'b0;
  integer pulses = 0;
  time rise_ns = 0;
  integer width_us;
  integer mismatches = 0;
  integer bad [0:SLOTS-1];
  integer i;
  initial for (i = 0; i < SLOTS; i = i + 1) bad[i] = 0;
  task slot_mismatch;
    input integer s;
    begin
      mismatches = mismatches + 1;
      if (s >= 0 && s < SLOTS) bad[s] = 1;
    end
  endtask

  // The video output: every pixel of each frame against the model's overlay
  // (sampled between PCLK rising edges, a pixel every two PCLK while HREF is
  // high; a frame begins at VSYNC), where the frame's video is compared.
  integer vslot = -1, vpixel = 0, vphase = 0;
  integer vcount [0:SLOTS-1];
  integer vi;
  initial for (vi = 0; vi < SLOTS; vi = vi + 1) vcount[vi] = 0;
  reg last_vid_vsync = 1'b0;
  reg [{vb1}:0] vgot;
  wire vsync_on = vid_vsync ^ {v_low};
  always @(negedge cam_pclk) begin
    if (vsync_on && !last_vid_vsync) begin
      vslot = cam_slot;
      vpixel = 0;
    end
    last_vid_vsync = vsync_on;
    if (vid_de) begin
      if (vphase % 2 == 0 && vslot >= 0 && vslot < SLOTS && vpixel < W*H) begin
        if (slot_tab[vslot][49]) begin
          vgot = {{vid_r, vid_g, vid_b}};
          if (vgot !== exp_video[vslot*W*H + vpixel]) begin
            if (bad[vslot] == 0)
              $display("FRAME %0d MISMATCH video pixel (%0d, %0d): hardware %h, model %h",
                vslot, vpixel % W, vpixel / W, vgot, exp_video[vslot*W*H + vpixel]);
            slot_mismatch(vslot);
          end
        end
        vpixel = vpixel + 1;
        vcount[vslot] = vpixel;
      end
      vphase = vphase + 1;
    end else
      vphase = 0;
  end

{bringup}
  task bank_mismatch;
    input integer fr;
    input combined;
    input integer slice;
    input integer addr;
    input integer got;
    input integer want;
    begin
      if (bad[exp_slot[fr]] == 0)
        $display("FRAME %0d MISMATCH %0s angle %0d %0s bin %0d: hardware %0d, model %0d",
          exp_slot[fr], combined ? "combined space" : "Hough space", slice + HALF*addr[{upper_bit}],
          addr[{outer_bit}] ? "outer" : "inner", addr[{bin_hi}:0], got, want);
      slot_mismatch(exp_slot[fr]);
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
        if (bad[exp_slot[fr]] == 0)
          $display("FRAME %0d MISMATCH %0s %0d: hardware %0d, model %0d", exp_slot[fr], what, index, got, want);
        slot_mismatch(exp_slot[fr]);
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

  // A frame's stages: the scan and the Hough result of each pass that is
  // not aborted, the extraction, the yaw control. An abort and a result
  // are of the frame the chip has open (`open_slot`), which must be the
  // model's next abort or result.
  integer frame_scan = 0, frame_hold = 0, frame_ext = 0, frame_yaw = 0, aborts = 0;
  reg [2:0] last_phase = 3'd0;
  reg last_aborted = 1'b0;
  always @(negedge clk) begin
    if ({aborted} && !last_aborted) begin
      // The abort is of the frame the chip has open: the model's next
      // abort, or a frame the model keeps.
      while (aborts < ABORTS && exp_abort[aborts] < open_slot) begin
        $display("FRAME %0d MISMATCH never aborted", exp_abort[aborts]);
        slot_mismatch(exp_abort[aborts]);
        aborts = aborts + 1;
      end
      if (aborts < ABORTS && exp_abort[aborts] == open_slot)
        aborts = aborts + 1;
      else begin
        $display("FRAME %0d MISMATCH aborted where the model keeps it", open_slot);
        slot_mismatch(open_slot);
      end
    end
    last_aborted = {aborted};
    if ({reset}) begin
      want_pulse = {stable};
      want_slot = cam_slot;
    end
    if ({phase} == PHASE_SCAN && last_phase != PHASE_SCAN && !{aborted}) begin
      if (frame_scan < FRAMES) check_banks(frame_scan, 1'b0);
      frame_scan = frame_scan + 1;
    end
    if ({phase} == PHASE_HOLD && last_phase != PHASE_HOLD && !{aborted}) begin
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
      if (frame_yaw >= FRAMES) begin
        $display("FRAME %0d MISMATCH a result where the model has none", open_slot);
        slot_mismatch(open_slot);
      end else begin : yaw
        integer fr;
        fr = frame_yaw;
        if (open_slot != exp_slot[fr]) begin
          $display("FRAME %0d MISMATCH a result where the model has none (the model's next is frame %0d's)", open_slot, exp_slot[fr]);
          slot_mismatch(open_slot);
        end
{yaw_checks}        // Every stage of this frame must have been compared.
        if (frame_scan <= fr || frame_hold <= fr || frame_ext <= fr) begin
          if (bad[exp_slot[fr]] == 0)
            $display("FRAME %0d MISMATCH a stage went uncompared (scan %0d, Hough result %0d, extraction %0d frames so far)",
              exp_slot[fr], frame_scan, frame_hold, frame_ext);
          slot_mismatch(exp_slot[fr]);
        end
        want_pulse = exp_rec[fr*REC + {pulse_at}];
        want_frame = fr;
        want_slot = exp_slot[fr];
        if (bad[exp_slot[fr]] == 0) $display("FRAME %0d MATCH", exp_slot[fr]);
      end
      frame_yaw = frame_yaw + 1;
    end
  end

  // Every PWM pulse on the pin, one per PWM frame: its mode as the model
  // of the receiver says (exp_pwm), its width the command in force when it
  // began in automatic mode (T_stable before the first frame's command and
  // after a reset), the manual width in manual mode.
  reg [16:0] exp_pwm [0:PWM_FRAMES-1];
  initial $readmemh("exp_pwm.hex", exp_pwm);
  time last_rise_ns = 0;
  reg exp_auto;
  integer exp_width;
  // The pin as the system clock samples it (a gate-level netlist's pin,
  // a LUT output, may glitch within a time step); only 0 → 1 → 0: a
  // four-state simulator's edges from x at power-up are not pulses.
  reg pwm_s = 1'b0;
  always @(negedge clk) pwm_s <= pwm_yaw;
  reg rose = 1'b0;
  always @(posedge pwm_s) begin
    if (pwm_s === 1'b1) begin
      rose = 1'b1;
      last_rise_ns = rise_ns;
      rise_ns = $time;
      pulse_want = want_pulse;
      pulse_frame = want_frame;
      pulse_slot = want_slot;
      pulse_auto = led_auto;
    end
  end
  task pwm_mismatch;
    input [8*40-1:0] what;
    input integer got;
    input integer want;
    begin
      if (pulse_slot < 0) begin
        mismatches = mismatches + 1;
        $display("PWM MISMATCH before the first frame: pulse %0d at %0d ns: %0s: hardware %0d, model %0d", pulses, rise_ns, what, got, want);
      end else begin
        $display("FRAME %0d MISMATCH pwm pulse %0d at %0d ns: %0s: hardware %0d, model %0d", pulse_slot, pulses, rise_ns, what, got, want);
        slot_mismatch(pulse_slot);
      end
    end
  endtask
  always @(negedge pwm_s) if (rose && pwm_s === 1'b0) begin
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
    if (pulse_frame == FRAMES - 1 && $time >= {rc_end_ns} && {bringup_done}) finish_run;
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
    integer s;
    begin
    if (frame_yaw < FRAMES || frame_scan < FRAMES || frame_hold < FRAMES || frame_ext < FRAMES) begin
      mismatches = mismatches + 1;
      $display("INCOMPLETE of %0d frames with a result: scan began for %0d, Hough result for %0d, extraction for %0d, yaw control for %0d",
        FRAMES, frame_scan, frame_hold, frame_ext, frame_yaw);
    end
    for (s = aborts; s < ABORTS; s = s + 1) begin
      $display("FRAME %0d MISMATCH never aborted", exp_abort[s]);
      slot_mismatch(exp_abort[s]);
    end
    for (s = 0; s < SLOTS; s = s + 1) begin
      if (slot_tab[s][49] && vcount[s] != W*H) begin
        if (bad[s] == 0)
          $display("FRAME %0d MISMATCH video: hardware %0d pixels, model %0d", s, vcount[s], W*H);
        slot_mismatch(s);
      end
    end
    // The frames with a result said MATCH when it came; those without (a
    // fault the model drops, handled as it says) now.
    for (s = 0; s < SLOTS; s = s + 1)
      if (!slot_tab[s][48] && bad[s] == 0) $display("FRAME %0d MATCH", s);
    if (pulses == 0) begin
      mismatches = mismatches + 1;
      $display("NO PWM pulse measured");
    end
{bringup_summary}
    $display("CYCLES %0d", cycles);
    $display("PULSES %0d", pulses);
    if (mismatches == 0) $display("PASS");
    else $display("FAIL %0d mismatches", mismatches);
    end
  endtask
endmodule
"#,
        hash = p.hash_hex(),
        faults = plan.iter().flatten().count(),
        n_aborts = expect.aborts.len(),
        scan = Phase::Scan as u64,
        hold = Phase::Hold as u64,
        camera_params = camera_localparams(p, timing),
        fault_fields = fault_fields(),
        camera_frame = camera_frame("pixels[(f*H + prow)*W + pcol]", ""),
        clocks = clocks(p, timing),
        dut = testbench_dut(p),
        cb1 = COUNT_BITS - 1,
        reset_ns = ps_to_ns(reset_ps),
        lead = timing.lead_cycles,
        v_low = p.video.vsync_active_low as u8,
        bringup = crate::bringup_tb::processes(p, timing, uart.len()),
        bringup_done = crate::bringup_tb::done_condition(),
        bringup_summary = crate::bringup_tb::summary(),
        rc_trigger = rc_train_process("rc_trigger", &receiver.trigger),
        rc_yaw = rc_train_process("rc_yaw", &receiver.manual),
        pwm_ns = p.pwm.period_us as u64 * 1000,
        pwm_frames = pwm.len(),
        rc_end_ns = rc_end_ps / 1000,
        stable = p.pwm.stable_us,
        upper_bit = UPPER_BIT,
        outer_bit = OUTER_BIT,
        bin_hi = BIN_BITS - 1,
        hough_checks = stage_checks(&fields, &compared, Stage::HoughResult, "fr"),
        ext_checks = stage_checks(&fields, &compared, Stage::Extraction, "fr"),
        yaw_checks = stage_checks(&fields, &compared, Stage::YawControl, "fr"),
        pulse_at = fields
            .iter()
            .position(|f| *f == Field::PulseUs)
            .expect("the record has the pulse width"),
        end_ms = end_ps.div_ceil(1_000_000_000),
        vb1 = 3 * bits - 1,
        aborted = aborted.verilog(),
        reset = reset.verilog(),
    );
    let cycles = end_ps / sys_ps;
    Ok(Testbench {
        files: vec![
            ("perch_tb.v".into(), tb),
            ("pixels.hex".into(), pixels),
            ("slots.hex".into(), slot_words),
            ("exp_slot.hex".into(), result_slots),
            ("exp_abort.hex".into(), aborts),
            ("exp_raw.hex".into(), raw),
            ("exp_comb.hex".into(), comb),
            ("exp_rec.hex".into(), recs),
            ("exp_video.hex".into(), video_hex),
            ("exp_pwm.hex".into(), pwm_hex),
            ("exp_sccb.hex".into(), crate::bringup_tb::sccb_table(p)),
            ("exp_uart.hex".into(), crate::bringup_tb::uart_table(&uart)),
        ],
        frames: slots,
        cycles,
        uncompared: uncompared
            .iter()
            .map(|f| format!("{} {}", f.name(), f.index()))
            .collect(),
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
        } else if [
            "PWM ",
            "INCOMPLETE",
            "NO PWM",
            "SCCB ",
            "XCLK ",
            "UART ",
            "HSYNC ",
        ]
        .iter()
        .any(|p| line.starts_with(p))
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
