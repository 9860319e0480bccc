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

use crate::base::ports;
use crate::base::ports::{clock_port, testbench_dut, ClockKind};
use crate::verify::{bringup_tb, dvi_tb};
use crate::verilog::paths::{self, HierPath, Netlist};
use crate::verilog::wrapper::SYSTEM_CLOCK_NET;
use perch_hdl::front_half::Phase;
use perch_hdl::layout::{BIN_BITS, OUTER_BIT, UPPER_BIT};
use perch_hdl::{Params, COUNT_BITS};
use perch_sim::expect::{
    pwm_frames, record_fields, FaultExpectations, Field, FrameRecord, Stage, When, BANK_WORDS,
    OUTCOME_COMMAND,
};
use perch_sim::faults::{stream_end_ps, Fault, FaultKind, FAULT_WORD, FAULT_WORD_BITS};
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
    /// Record fields compared (every one for RTL; for a netlist those
    /// whose registers kept their names).
    pub compared: usize,
    /// Record fields not compared (a netlist's registers that synthesis
    /// removed or renamed).
    pub uncompared: Vec<String>,
}

/// How a testbench clocks `perch_top`: the frequency it drives on the
/// system clock's pin (the board's oscillator) and where the core's clock
/// is (that pin, or the PLL's output inside `perch_top`). The checks sample
/// on the core's clock (`core_clk`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopClock {
    pub pin_hz: u32,
    /// The core's clock as the testbench names it.
    pub core: String,
    /// The top carries the DVI output (its PLL makes the pixel clock).
    pub dvi: bool,
}

impl TopClock {
    /// The pin is the system clock (the clock primitive makes XCLK only).
    pub fn direct(p: &Params) -> TopClock {
        TopClock {
            pin_hz: p.clock.system_hz,
            core: clock_port(p, ClockKind::System).name.to_string(),
            dvi: false,
        }
    }

    /// A PLL in `perch_top` makes the system clock from an oscillator at
    /// `pin_hz` (and with `dvi` another the DVI output's clocks).
    pub fn from_pll(pin_hz: u32, dvi: bool) -> TopClock {
        TopClock {
            pin_hz,
            core: format!("dut.{SYSTEM_CLOCK_NET}"),
            dvi,
        }
    }

    /// The testbench's `core_clk` (after the DUT's nets).
    pub(crate) fn net(&self) -> String {
        format!(
            "  // The core's clock, which the checks sample on.\n  wire core_clk = {};\n",
            self.core
        )
    }
}

/// The task that sets the camera's fault registers from frame `f`'s slot
/// word, unpacked as `perch_sim::faults::FAULT_WORD` lays it out.
fn unpack_fault() -> String {
    let fields: String = FAULT_WORD
        .iter()
        .map(|f| {
            let reg = match f.name {
                "kind" => "fk",
                "row" => "frow",
                "col" => "fcol",
                "amount" => "famt",
                other => unreachable!("no camera register for fault field `{other}`"),
            };
            format!("      {reg} = slot_tab[slot]{};\n", f.slice())
        })
        .collect();
    format!(
        "  task unpack_fault;\n    input integer slot;\n    begin\n{fields}    end\n  endtask\n"
    )
}

/// Where the hardware holds a record field.
fn field_path(f: Field) -> HierPath {
    match f {
        Field::YThreshold => paths::otsu_used(),
        Field::InnerObjects => paths::inner_objects(),
        Field::Refusal => paths::refusal(),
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
        Field::Filled => paths::filter_register("filled_r"),
        Field::NextSlot => paths::filter_register("next_slot"),
        Field::Window(i) => paths::filter_window(i),
        Field::PrevError => paths::controller_register("prev_error"),
        Field::PrevValid => paths::controller_register("prev_valid"),
        Field::Integral => paths::controller_register("integral"),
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

/// The camera's part of a testbench (`camera.v`): its variables, the two
/// clocks, the reset button and the task that sends one frame.
pub(crate) const CAMERA_V: &str = include_str!("camera.v");
/// perch_tb's fixed part (`checker.v`).
const CHECKER_V: &str = include_str!("checker.v");

/// The lint waivers of perch's testbenches, at the head of each: testbench
/// style, not hardware.
pub(crate) const LINT_WAIVERS: &str = "\
// Lint (Verilator -Wall), waived for the whole testbench: blocking
// assignments in clocked processes (a checker samples, it is not hardware),
// integers assigned from and compared with narrower vectors (Verilog's
// widening is what is meant), integers indexing tables that need fewer
// bits and DUT outputs no check reads, and SIOD watched by edge and by level.
/* verilator lint_off BLKSEQ */
/* verilator lint_off UNUSEDSIGNAL */
/* verilator lint_off WIDTH */
/* verilator lint_off SYNCASYNCNET */
";

/// `  localparam NAME = value;` for each pair.
pub(crate) fn localparams(list: &[(&str, u64)]) -> String {
    list.iter()
        .map(|(name, v)| format!("  localparam {name} = {v};\n"))
        .collect()
}

/// The localparams `camera.v` reads: the frame, the camera's timing, the
/// fault kinds' codes and the half periods of the clock pin and PCLK.
pub(crate) fn camera_localparams(p: &Params, timing: &CameraTiming, clock: &TopClock) -> String {
    let mut out = localparams(&[
        ("W", p.frame.width as u64),
        ("H", p.frame.height as u64),
        (
            "YUYV",
            matches!(p.frame.yuv_order, perch_hdl::YuvOrder::Yuyv) as u64,
        ),
        // An 8-bit camera sends the top 8 bits of each 10-bit word.
        ("DROP", 10 - p.frame.data_bits as u64),
        ("VSYNC_CYCLES", timing.vsync_cycles),
        ("BACK_PORCH", timing.back_porch_cycles),
        ("H_BLANK", timing.h_blank_cycles),
        ("V_BLANK", timing.v_blank_cycles),
    ]);
    out += "  localparam CHROMA = 512 >> DROP;\n";
    for k in FaultKind::ALL {
        let name = format!("F_{}", k.name().to_uppercase().replace('-', "_"));
        out += &localparams(&[(&name, k.code())]);
    }
    let _ = writeln!(
        out,
        "  localparam real CLK_HALF_NS = {};\n  localparam real PCLK_HALF_NS = {};",
        ps_to_ns(1_000_000_000_000 / clock.pin_hz as u64 / 2),
        ps_to_ns(timing.pclk_ps / 2)
    );
    out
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

/// A slot word (`slots.hex`), per frame of the stream: the fault
/// (`FAULT_WORD`), then whether a result is expected, then whether the
/// video is compared.
const SLOT_RESULT_BIT: usize = FAULT_WORD_BITS;
const SLOT_VIDEO_BIT: usize = FAULT_WORD_BITS + 1;
const SLOT_BITS: usize = FAULT_WORD_BITS + 2;
/// A PWM word (`exp_pwm.hex`): the manual width in µs below this bit,
/// automatic mode at it.
const PWM_AUTO_BIT: usize = 16;

/// Nets a testbench reads from inside the DUT, as wires named `name`, of
/// the width `netlist` declares (each path checked there before).
pub(crate) fn probes(netlist: &Netlist, list: &[(&str, HierPath)]) -> String {
    list.iter()
        .map(|(name, path)| {
            let width = netlist.width(path).unwrap_or(1);
            format!(
                "  wire {}{name} = {};\n",
                ports::range(width),
                path.verilog()
            )
        })
        .collect()
}

/// The task `check_banks(fr, combined)`: every word of every bank against
/// the model (nothing for a netlist, whose memories are gates).
fn check_banks(half: usize, gate_level: bool) -> String {
    let mut out = String::from(
        "  task check_banks;\n    input integer fr;\n    input combined;\n    integer a;\n    \
         reg [31:0] got, want;\n    begin\n",
    );
    for s in (0..half).filter(|_| !gate_level) {
        let _ = write!(
            out,
            "      for (a = 0; a < BANK_WORDS; a = a + 1) begin\n\
             \x20       got = {mem}[a];\n\
             \x20       want = combined ? exp_comb[(fr*HALF + {s})*BANK_WORDS + a] : exp_raw[(fr*HALF + {s})*BANK_WORDS + a];\n\
             \x20       if (got !== want) bank_mismatch(fr, combined, {s}, a, got, want);\n\
             \x20     end\n",
            mem = paths::bank_memory(s).verilog()
        );
    }
    out + "    end\n  endtask\n"
}

/// The task `name(fr)` of one stage's checks: each field of the record
/// table (`fields`) that is `compared`, under its condition, for the
/// frame with a result `fr`.
fn stage_checks(name: &str, fields: &[Field], compared: &[Field], stage: Stage) -> String {
    let fr = "fr";
    let mut out = format!("  task {name};\n    input integer fr;\n    begin\n");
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
        let _ = writeln!(out, "      {line}");
    }
    out + "    end\n  endtask\n"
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
    clock: &TopClock,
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
    let aborted = paths::front_aborted();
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
    let (end_ps, rc_end_ps) = time_limits(p, timing, plan, receiver, limit_ms);
    let pwm = pwm_frames(p, receiver, reset_ps, (end_ps / pwm_ps) as usize + 1);
    let pwm_hex = hex_lines(
        pwm.iter()
            .map(|f| ((f.auto as u64) << PWM_AUTO_BIT) | f.manual_us as u64),
        (PWM_AUTO_BIT + 1).div_ceil(4),
    );

    let modes = perch_sim::telemetry::result_modes(p, timing, plan, expect, receiver, auto_mode);
    let uart = perch_sim::telemetry::expected_bytes(p, plan, expect, &modes);
    let mem = memory_files(p, frames, plan, expect, &fields)?;
    let bits = p.video.color_bits as usize;

    let pulse_at = fields
        .iter()
        .position(|f| *f == Field::PulseUs)
        .expect("the record has the pulse width");
    let mut tb = format!(
        "`timescale 1ns/1ps
// perch self-checking testbench, generated by `perch testbench`; do not edit.
// {slots} frame(s) of {w}x{h} through perch_top's pins ({faults} with a camera
// fault); the expected values are the golden model's. Verilog-2001: runs in
// Icarus, Verilator (--timing), ISim, XSim. Prints one line per frame (MATCH,
// or the first MISMATCH), then PASS or FAIL.
// Parameters hash {hash}.
{LINT_WAIVERS}module perch_tb;
",
        faults = plan.iter().flatten().count(),
        hash = p.hash_hex(),
    );
    tb += &localparams(&[
        ("SLOTS", slots as u64),
        ("FRAMES", n as u64),
        ("ABORTS", expect.aborts.len() as u64),
        ("HALF", half as u64),
        ("REC", rec as u64),
        ("PULSE_AT", pulse_at as u64),
        ("BANK_WORDS", BANK_WORDS as u64),
        ("COUNT_BITS", COUNT_BITS as u64),
        ("UPPER_BIT", UPPER_BIT as u64),
        ("OUTER_BIT", OUTER_BIT as u64),
        ("BIN_BITS", BIN_BITS as u64),
        ("PHASE_SCAN", Phase::Scan as u64),
        ("PHASE_HOLD", Phase::Hold as u64),
        ("SLOT_BITS", SLOT_BITS as u64),
        ("SLOT_RESULT_BIT", SLOT_RESULT_BIT as u64),
        ("SLOT_VIDEO_BIT", SLOT_VIDEO_BIT as u64),
        ("VIDEO_BITS", 3 * bits as u64),
        ("VSYNC_LOW", p.video.vsync_active_low as u64),
        ("PWM_FRAMES", pwm.len() as u64),
        ("PWM_AUTO_BIT", PWM_AUTO_BIT as u64),
        ("PWM_NS", p.pwm.period_us as u64 * 1000),
        ("STABLE_US", p.pwm.stable_us as u64),
        ("LEAD", timing.lead_cycles),
        ("RC_END_NS", rc_end_ps / 1000),
        ("END_MS", end_ps.div_ceil(1_000_000_000)),
    ]);
    let _ = writeln!(tb, "  localparam real RESET_NS = {};", ps_to_ns(reset_ps));
    tb += &camera_localparams(p, timing, clock);
    tb += &bringup_tb::localparams(p, timing, uart.len());
    tb += &testbench_dut(p);
    tb += &clock.net();
    tb += &probes(
        &netlist,
        &[
            ("front_phase", paths::front_phase()),
            ("front_aborted", aborted),
            ("core_reset", reset),
            ("extractor_done", paths::extractor("done")),
            ("yaw_done", paths::yaw("done")),
        ],
    );
    if let Some(file) = vcd {
        let _ = writeln!(
            tb,
            "  initial begin\n    $dumpfile(\"{file}\");\n    $dumpvars(0, perch_tb);\n  end"
        );
    }
    tb += "  // The receiver: the scenario's pulses on each channel.\n";
    tb += &rc_train_process("rc_trigger", &receiver.trigger);
    tb += &rc_train_process("rc_yaw", &receiver.manual);
    tb += &unpack_fault();
    tb += &check_banks(half, gate_level);
    tb += &stage_checks("hough_checks", &fields, &compared, Stage::HoughResult);
    tb += &stage_checks("extraction_checks", &fields, &compared, Stage::Extraction);
    tb += &stage_checks("yaw_checks", &fields, &compared, Stage::YawControl);
    for part in [CAMERA_V, CHECKER_V, bringup_tb::CHECKS_V] {
        tb += "\n";
        tb += part;
    }
    let pictures = dvi_tb::pictures(p, &expect.dvi);
    tb += "\n";
    tb += &dvi_tb::check(p, clock.dvi, pictures.len());
    tb += "endmodule\n";
    let cycles = end_ps / sys_ps;
    Ok(Testbench {
        files: vec![
            ("perch_tb.v".into(), tb),
            ("pixels.hex".into(), mem.pixels),
            ("slots.hex".into(), mem.slots),
            ("exp_slot.hex".into(), mem.results),
            ("exp_abort.hex".into(), mem.aborts),
            ("exp_raw.hex".into(), mem.raw),
            ("exp_comb.hex".into(), mem.comb),
            ("exp_rec.hex".into(), mem.recs),
            ("exp_video.hex".into(), mem.video),
            ("exp_pwm.hex".into(), pwm_hex),
            ("exp_sccb.hex".into(), bringup_tb::sccb_table(p)),
            ("exp_uart.hex".into(), bringup_tb::uart_table(&uart)),
        ]
        .into_iter()
        .chain(
            clock
                .dvi
                .then(|| ("exp_dvi.hex".into(), dvi_tb::symbols_table(p, &pictures))),
        )
        .collect(),
        frames: slots,
        cycles,
        compared: compared.len(),
        uncompared: uncompared
            .iter()
            .map(|f| format!("{} {}", f.name(), f.index()))
            .collect(),
    })
}

/// The netlist's record fields as `perch sim --netlist` reports them:
/// how many were found by name and compared, and which were not.
pub fn netlist_fields_line(compared: usize, uncompared: &[String]) -> String {
    let not = if uncompared.is_empty() {
        "none".to_string()
    } else {
        uncompared.join(", ")
    };
    format!(
        "the netlist's record fields: {compared} of {} compared by name; not found by name: {not}",
        compared + uncompared.len()
    )
}

/// When the run ends (ps from the start): once the last frame's command is
/// on the pin, the bring-up's lines are out and a receiver that goes on
/// longer is through, or at `limit_ms`; and when the receiver's pulses end.
pub(crate) fn time_limits(
    p: &Params,
    timing: &CameraTiming,
    plan: &[Option<Fault>],
    receiver: &Receiver,
    limit_ms: Option<u64>,
) -> (u64, u64) {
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
    (end_ps, rc_end_ps)
}

/// The `$readmemh` files of the stimulus and the expectations: the pixels,
/// each slot's word (fault, result, video), the result slots, the aborts,
/// the Hough words before and after addition and suppression, the records
/// and the video.
struct MemoryFiles {
    pixels: String,
    slots: String,
    results: String,
    aborts: String,
    raw: String,
    comb: String,
    recs: String,
    video: String,
}

fn memory_files(
    p: &Params,
    frames: &[Frame],
    plan: &[Option<Fault>],
    expect: &FaultExpectations,
    fields: &[Field],
) -> Result<MemoryFiles, String> {
    let slots = frames.len();
    let pixels = hex_lines(frames.iter().flat_map(|f| f.y.iter().map(|&v| v as u64)), 3);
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
    let has_result: Vec<bool> = (0..slots)
        .map(|s| expect.results.iter().any(|(r, _)| *r == s))
        .collect();
    let slot_words = hex_lines(
        (0..slots).map(|s| {
            ((expect.video[s].is_some() as u64) << SLOT_VIDEO_BIT)
                | ((has_result[s] as u64) << SLOT_RESULT_BIT)
                | plan[s].map_or(0, |f| f.word())
        }),
        SLOT_BITS.div_ceil(4),
    );
    let aborts = hex_lines(expect.aborts.iter().map(|&s| s as u64).chain([0]), 4);

    let bits = p.video.color_bits as usize;
    let (w, h) = (p.frame.width as usize, p.frame.height as usize);
    let blank = vec![[0u8; 3]; w * h];
    let video_hex = hex_lines(
        expect
            .video
            .iter()
            .flat_map(|v| v.as_ref().unwrap_or(&blank))
            .map(|&[r, g, b]| ((r as u64) << (2 * bits)) | ((g as u64) << bits) | b as u64),
        (3 * bits).div_ceil(4),
    );

    Ok(MemoryFiles {
        pixels,
        slots: slot_words,
        results: result_slots,
        aborts,
        raw,
        comb,
        recs,
        video: video_hex,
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

/// What a run said (the testbench's printout read, or a rust-hdl run judged).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TbReport {
    /// One per frame of the stream.
    pub frames: Vec<Verdict>,
    /// Lines about the run as a whole (PWM before the first frame, the
    /// bring-up's summaries, an incomplete run).
    pub other: Vec<String>,
    pub cycles: u64,
    /// PWM pulses compared.
    pub pulses: u64,
    /// The run's own verdict on the whole (every frame matching included).
    pub pass: bool,
}

/// A verdict line of the testbench (`FRAME n MATCH`, `FRAME n MISMATCH
/// ...`): the frame and what follows its number.
fn frame_line(line: &str) -> Option<(usize, &str)> {
    let rest = line.trim().strip_prefix("FRAME ")?;
    let (num, what) = rest.split_once(' ').unwrap_or((rest, ""));
    Some((num.parse().ok()?, what))
}

/// The frame a line of the testbench's printout gives a verdict on.
pub fn judged_frame(line: &str) -> Option<usize> {
    frame_line(line).map(|(frame, _)| frame)
}

/// Read the testbench's printout (`frames`: how many it was given).
pub fn parse_output(text: &str, frames: usize) -> TbReport {
    let mut verdicts = vec![Verdict::Missing; frames];
    let mut other = vec![];
    let (mut cycles, mut pulses, mut pass) = (0, 0, false);
    for line in text.lines().map(str::trim) {
        if line.starts_with("FRAME ") {
            let Some((i, what)) = frame_line(line) else {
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
            "SYSCLK ",
            "UART ",
            "HSYNC ",
            "DVI ",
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
