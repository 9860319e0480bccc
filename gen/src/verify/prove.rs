//! `perch prove`: safety properties of the emitted Verilog, proved by
//! yosys's SAT-based temporal induction (`sat -tempinduct`, unbounded), and
//! refuted by a trace from power-up that ABC's bounded model checker finds
//! (`bmc3`, as yosys ships it in `yosys-abc`).
//!
//! Each property is a formal wrapper (Verilog with `assert`) around a module
//! of the emitted text. The blocks upstream of what the property is about
//! are cut (`cutpoint`): their outputs become free at every clock, so a
//! proof holds for any frame result the extractor could ever hand over, any
//! receiver pulses and any reset, not just for simulated ones. The registers
//! the argument needs are made visible with `expose` (the design is not
//! changed), and the wrapper states the helper invariants that make the
//! property inductive next to the property itself.
//!
//! Verdicts: `PROVED` when the induction closes (the base case from the
//! power-up state and the step, at some depth up to `--depth`). Otherwise
//! yosys reduces the wrapper to an and-inverter graph (AIGER, the registers
//! at their power-up values); bmc3 searches for a trace from power-up to
//! `--search` clocks, then ABC's pdr (property-directed reachability) looks
//! for an invariant of its own for a minute: `PROVED` by pdr, `FAILED` with
//! the trace (ABC's witness, kept), or `NOT PROVED` when the step fails and
//! no trace is found (a weak invariant or a deep bug: not told apart).

use crate::base::ports::{range, Dir};
use crate::base::tools::{self, Tool};
use crate::verilog::reader;
use anyhow::{bail, Context, Result};
use perch_hdl::layout::{COUNT_BITS, PULSE_BITS, PWM_COUNT_BITS, SLICE_ADDR_BITS, TICK_BITS};
use perch_hdl::yaw_control::YawState;
use perch_hdl::Params;
use rust_hdl::prelude::Synth;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// How long one property's proof may take.
const PROOF_LIMIT: Duration = Duration::from_secs(900);

/// The module a property's wrapper instantiates, every port free.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Top {
    /// The chip's core (`perch_core`).
    Core,
    /// One Hough bank (`perch_bank`).
    Bank,
}

impl Top {
    fn module(self) -> &'static str {
        match self {
            Top::Core => "perch_core",
            Top::Bank => "perch_bank",
        }
    }
}

/// The core's blocks upstream of the yaw control, the PWM and the receiver,
/// and the video output beside them: cut, so that their outputs are arbitrary.
const CORE_CUT: [&str; 5] = ["capture", "front", "extractor", "shape", "video"];

/// A property: its name, what it claims, the wrapper's observers and
/// assertions over the module's ports and the exposed nets.
#[derive(Debug, Clone)]
pub struct Property {
    pub name: &'static str,
    pub claim: String,
    top: Top,
    cut: Vec<&'static str>,
    /// (net inside the flattened module, width, the wrapper's name for it).
    exposed: Vec<(String, usize, &'static str)>,
    /// Observers (`always @(posedge clock)`) and assertions (`always @(*)`).
    body: String,
}

/// `block.net` as yosys names a net of a flattened instance.
fn net(block: &str, name: &str) -> String {
    format!("{block}.{name}")
}

/// The properties for `p`.
pub fn properties(p: &Params) -> Vec<Property> {
    vec![
        pwm_width(p),
        pwm_period(p),
        hough_saturates(p),
        command_on_result(),
        bank_cells(p),
    ]
}

/// The PWM pulse's width in each mode, and the pin a register.
fn pwm_width(p: &Params) -> Property {
    let (c_minus, c_plus, stable) = (p.c_minus_us(), p.c_plus_us(), p.pwm.stable_us);
    let (rc_min, rc_max) = (p.rc.valid_min_us, p.rc.valid_max_us);
    let last_us = p.pwm.period_us - 1;
    Property {
        name: "pwm-width",
        claim: format!(
            "every PWM pulse begun in automatic mode is high {c_minus}..={c_plus} us (C- to C+); \
             every other pulse is T_stable ({stable} us) or a receiver width ({rc_min}..={rc_max} us)"
        ),
        top: Top::Core,
        cut: CORE_CUT.to_vec(),
        exposed: vec![
            (net("yaw", "pulse_us"), PULSE_BITS, "pulse"),
            (net("rc_manual", "width_us"), PULSE_BITS, "man_width"),
            (net("rc_manual", "valid"), 1, "man_valid"),
            (net("pwm", "us$q"), PWM_COUNT_BITS, "us"),
            (net("pwm", "latched$q"), PWM_COUNT_BITS, "latched"),
            (net("pwm", "frame_start"), 1, "frame_start"),
            (net("pwm", "high$d"), 1, "pin_next"),
            (net("us_tick", "tick"), 1, "tick"),
        ],
        body: format!(
            "  // Observer: the mode of the PWM frame under way (as it began) and
  // the microseconds in it so far for which the pin's register is set
  // (the pin follows it a clock later: asserted below).
  reg started = 1'b0, frame_auto = 1'b0, past = 1'b0, last_next = 1'b0;
  reg [{w}:0] high = 0;
  wire [{w}:0] high_now = high + (tick && pin_next);
  always @(posedge clock) begin
past <= 1'b1;
last_next <= pin_next;
if (frame_start) begin
  started <= 1'b1;
  frame_auto <= led_auto;
  high <= 0;
end else if (tick && pin_next)
  high <= high + 1;
  end
  always @(*) begin
// The pin is its register: a clock late, never a glitch.
if (past) assert(pwm_yaw == last_next);
// The property, at the end of every PWM frame.
if (frame_start && started) begin
  if (frame_auto) assert(high_now >= {c_minus} && high_now <= {c_plus});
  else assert(high_now == {stable} || (high_now >= {rc_min} && high_now <= {rc_max}));
end
// Helpers: the command and the receiver's width in range, the pin
// high while the frame's counter is below the latched width.
assert(pulse >= {c_minus} && pulse <= {c_plus});
assert(!man_valid || (man_width >= {rc_min} && man_width <= {rc_max}));
assert(us <= {last_us});
if (started) begin
  assert(high == (us < latched ? us : latched));
  if (frame_auto) assert(latched >= {c_minus} && latched <= {c_plus});
  else assert(latched == {stable} || (latched >= {rc_min} && latched <= {rc_max}));
end
  end
",
            w = PWM_COUNT_BITS - 1
        ),
    }
}

/// The PWM frame's length.
fn pwm_period(p: &Params) -> Property {
    let last_us = p.pwm.period_us - 1;
    let last_tick = p.clock.system_hz / 1_000_000 - 1;
    Property {
        name: "pwm-period",
        claim: format!(
            "a microsecond is {} clocks and a PWM frame {} microseconds, exactly",
            last_tick + 1,
            last_us + 1
        ),
        top: Top::Core,
        cut: CORE_CUT.to_vec(),
        exposed: vec![
            (net("pwm", "us$q"), PWM_COUNT_BITS, "us"),
            (net("pwm", "frame_start"), 1, "frame_start"),
            (net("us_tick", "tick"), 1, "tick"),
            (net("us_tick", "count$q"), TICK_BITS, "count"),
        ],
        body: format!(
            "  // Observer: clocks since the last microsecond tick, ticks since the
  // last PWM frame start.
  reg ticked = 1'b0, started = 1'b0;
  reg [{tw}:0] clocks = 0;
  reg [{pw}:0] ticks = 0;
  always @(posedge clock) begin
if (tick) begin
  ticked <= 1'b1;
  clocks <= 0;
end else
  clocks <= clocks + 1;
if (frame_start) begin
  started <= 1'b1;
  ticks <= 0;
end else if (tick)
  ticks <= ticks + 1;
  end
  always @(*) begin
// The property.
if (tick && ticked) assert(clocks == {last_tick});
if (frame_start && started) assert(ticks == {last_us});
assert(!frame_start || tick);
// Helpers: the observers follow the chip's counters.
assert(count <= {last_tick} && us <= {last_us});
if (ticked) assert(clocks == count);
if (started) assert(ticks == us);
  end
",
            tw = TICK_BITS - 1,
            pw = PWM_COUNT_BITS - 1
        ),
    }
}

/// A Hough vote saturates at the counter's top.
fn hough_saturates(p: &Params) -> Property {
    let vote_max = p.vote_max();
    Property {
        name: "hough-saturates",
        claim: format!(
            "a vote writes back to the cell it read that cell's value plus one, saturating at \
             {vote_max}: no Hough counter wraps (any RAM contents)"
        ),
        top: Top::Bank,
        cut: vec!["ram"],
        exposed: vec![
            ("ram$read_data".into(), COUNT_BITS, "rdata"),
            ("ram$write_data".into(), COUNT_BITS, "wdata"),
            ("ram$write_enable".into(), 1, "we"),
            ("ram$write_address".into(), SLICE_ADDR_BITS, "waddr"),
            ("ram$read_address".into(), SLICE_ADDR_BITS, "raddr"),
            ("read_reg$q".into(), COUNT_BITS, "read_reg"),
            ("c_valid$q".into(), 1, "c_valid"),
            ("c_forward$q".into(), 1, "c_forward"),
            ("written2$q".into(), COUNT_BITS, "written2"),
        ],
        body: format!(
            "  // Observer: the RAM's read data a clock before, the address read two
  // clocks before and whether the scan (not the votes) drove the read port
  // then, and the write two clocks before (the one a forwarded vote missed).
  reg [{aw}:0] raddr1 = 0, raddr2 = 0, waddr1 = 0, waddr2 = 0;
  reg [{cw}:0] rdata1 = 0, wdata1 = 0, wdata2 = 0;
  reg scan1 = 1'b1, scan2 = 1'b1, we1 = 1'b0, we2 = 1'b0, past = 1'b0;
  always @(posedge clock) begin
past <= 1'b1;
raddr1 <= raddr; raddr2 <= raddr1;
scan1 <= scan; scan2 <= scan1;
rdata1 <= rdata;
we1 <= we; we2 <= we1;
waddr1 <= waddr; waddr2 <= waddr1;
wdata1 <= wdata; wdata2 <= wdata1;
  end
  // The value the vote read: the RAM's, or the one written to its cell on
  // the clock its read was taken.
  wire [{cw}:0] value = c_forward ? written2 : read_reg;
  always @(*) begin
if (past) assert(read_reg == rdata1);
if (c_valid) begin
  assert(we);
  if (!scan2) assert(waddr == raddr2);
  if (c_forward) assert(we2 && waddr2 == waddr && written2 == wdata2);
  assert(wdata >= value);
  assert(wdata == (value < {vote_max} ? value + 1 : value));
end
  end
",
            aw = SLICE_ADDR_BITS - 1,
            cw = COUNT_BITS - 1
        ),
    }
}

/// The yaw command changes only on a frame result (or a reset).
fn command_on_result() -> Property {
    let state_bits = <YawState as Synth>::BITS;
    Property {
        name: "command-on-result",
        claim: "the yaw command changes only when the yaw control answers a frame result \
                (the extractor's done), or after a reset"
            .into(),
        top: Top::Core,
        cut: CORE_CUT.to_vec(),
        exposed: vec![
            (net("yaw", "pulse_us"), PULSE_BITS, "pulse"),
            (net("yaw", "done"), 1, "done"),
            (net("yaw", "update"), 1, "update"),
            (net("yaw", "reset"), 1, "reset"),
            (net("yaw", "state$q"), state_bits, "state"),
        ],
        body: format!(
            "  // Observer: the command a clock ago, reset a clock ago, and whether
  // a frame result has come since the yaw control's last answer.
  reg [{w}:0] last_pulse = 0;
  reg was_reset = 1'b0, pending = 1'b0, past = 1'b0;
  always @(posedge clock) begin
last_pulse <= pulse;
was_reset <= reset;
past <= 1'b1;
if (reset) pending <= 1'b0;
else if (update) pending <= 1'b1;
else if (done) pending <= 1'b0;
  end
  always @(*) begin
// The property.
if (past && pulse != last_pulse) assert(done || was_reset);
if (done) assert(pending);
// Helpers: busy means a result is pending.
if (state != 0) assert(pending);
  end
",
            w = PULSE_BITS - 1
        ),
    }
}

/// A vote writes only a cell of its own angle and area.
fn bank_cells(p: &Params) -> Property {
    let bins = p.rho_bins();
    Property {
        name: "bank-cells",
        claim: format!(
            "a vote writes only a cell of its own angle and area, one of the {bins} rho bins \
             (any FIHT2 value)"
        ),
        top: Top::Bank,
        cut: vec!["ram"],
        exposed: vec![
            ("ram$write_address".into(), SLICE_ADDR_BITS, "waddr"),
            ("c_valid$q".into(), 1, "c_valid"),
            ("second$q".into(), 1, "second"),
        ],
        body: format!(
            "  // Observer: the angle (the second of a pixel's two votes) and the area
  // (outer when not inner) of the vote taken three clocks before.
  reg [1:0] region1 = 0, region2 = 0, region3 = 0;
  always @(posedge clock) begin
region1 <= {{second, !vote_inner}};
region2 <= region1;
region3 <= region2;
  end
  always @(*) begin
if (c_valid) begin
  assert(waddr[{bin_bits}:0] < {bins});
  assert(waddr[{aw}:{area_bit}] == region3);
end
  end
",
            bin_bits = SLICE_ADDR_BITS - 3,
            area_bit = SLICE_ADDR_BITS - 2,
            aw = SLICE_ADDR_BITS - 1,
        ),
    }
}

/// The ports of `module` as the emitted text declares them, for the
/// wrapper to declare and connect.
fn module_ports(verilog: &str, module: &str) -> Result<Vec<(Dir, usize, String)>> {
    let ports = reader::ports(verilog, module)
        .with_context(|| format!("the Verilog has no module {module}"))?;
    if ports.is_empty() {
        bail!("module {module} declares no ports");
    }
    Ok(ports)
}

/// The formal wrapper of `prop`.
fn wrapper(ports: &[(Dir, usize, String)], prop: &Property) -> String {
    let inputs: Vec<String> = ports
        .iter()
        .filter(|(d, _, _)| *d == Dir::Input)
        .map(|(_, w, n)| format!("input wire {}{n}", range(*w)))
        .collect();
    let mut out = format!(
        "// perch prove: {}, generated; do not edit.\nmodule perch_props({});\n",
        prop.name,
        inputs.join(", ")
    );
    for (d, w, n) in ports {
        if *d == Dir::Output {
            let _ = writeln!(out, "  wire {}{n};", range(*w));
        }
    }
    for (_, w, local) in &prop.exposed {
        let _ = writeln!(out, "  wire {}{local};", range(*w));
    }
    let mut conns: Vec<String> = ports.iter().map(|(_, _, n)| format!(".{n}({n})")).collect();
    conns.extend(
        prop.exposed
            .iter()
            .map(|(name, _, local)| format!(".\\{name} ({local})")),
    );
    let _ = writeln!(out, "  {} dut({});", prop.top.module(), conns.join(", "));
    out + &prop.body + "endmodule\n"
}

/// The yosys script that proves `prop` by induction (design in `design.v`,
/// wrapper in `props.v`).
fn induction_script(prop: &Property, depth: usize) -> String {
    format!(
        "{}opt -fast\nsat -tempinduct -prove-asserts -set-init-zero -maxsteps {depth}\n",
        read_script(prop)
    )
}

/// The yosys script that reduces `prop`'s wrapper to `props.aig` (its map
/// `props.aim`): registers at their power-up values (`-zinit`).
fn aiger_script(prop: &Property) -> String {
    format!(
        "{}opt -fast\nasync2sync\ndffunmap\nmemory_map\nopt -fast\ntechmap\nopt -fast\ndffunmap\n\
         setundef -undriven -anyseq\naigmap\nopt_clean\nwrite_aiger -zinit -map props.aim props.aig\n",
        read_script(prop)
    )
}

/// The design with its cuts and exposed nets, and the wrapper around it.
fn read_script(prop: &Property) -> String {
    let m = prop.top.module();
    let cut: Vec<String> = prop.cut.iter().map(|c| format!("{m}/{c}")).collect();
    let exposed: Vec<String> = prop
        .exposed
        .iter()
        .map(|(name, _, _)| format!("{m}/w:{name}"))
        .collect();
    let cut = match cut.is_empty() {
        true => String::new(),
        false => format!("cutpoint {}\n", cut.join(" ")),
    };
    format!(
        "read_verilog design.v\nhierarchy -top {m}\n{cut}proc\nflatten\nexpose {}\n\
         read_verilog -formal props.v\nhierarchy -top perch_props\nproc\nflatten\n",
        exposed.join(" ")
    )
}

/// A proof's verdict.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// The induction closed at this depth.
    Proved { depth: usize },
    /// ABC's pdr found an inductive invariant of its own (the wrapper's
    /// helpers were not enough for k-induction).
    ProvedPdr,
    /// A trace from power-up that violates one of the property's
    /// assertions `depth` clocks after power-up: an AIGER witness (`.aiw`,
    /// its bits named by the `.aim` beside it).
    Reachable { depth: usize, witness: PathBuf },
    /// The induction step still fails at `depth` and bmc3 found no trace
    /// within `search` clocks of power-up.
    NotProved { depth: usize, search: usize },
}

/// How long pdr and bmc3 may search.
const PDR_LIMIT_S: u64 = 60;
const BMC_LIMIT_S: u64 = 600;

/// The depth at which yosys's induction closed, if it did.
fn induction_depth(log: &str) -> Option<usize> {
    let mut at = 0;
    for line in log.lines() {
        if let Some(rest) = line.strip_prefix("** Trying induction with length ") {
            at = rest.trim_end_matches(" **").trim().parse().unwrap_or(at);
        }
        if line.contains("Induction step proven: SUCCESS!") {
            return Some(at);
        }
    }
    None
}

/// The frame ABC says an output was asserted in (`Output 0 of miter "x"
/// was asserted in frame 62.`), if it said so.
fn asserted_frame(log: &str) -> Option<usize> {
    log.lines().find_map(|l| {
        let rest = l.split_once("was asserted in frame ")?.1;
        rest.split(|c: char| !c.is_ascii_digit())
            .next()?
            .parse()
            .ok()
    })
}

/// Run one ABC engine on `props.aig` in `dir`; writes `props.cex` when it
/// finds a trace. The log.
fn abc(dir: &Path, engine: &str) -> Result<String> {
    let cmd = format!("read_aiger props.aig; {engine}; write_cex -a props.cex");
    let run = tools::run(Tool::YosysAbc, &["-c", &cmd], dir, PROOF_LIMIT)?;
    let log = run.text();
    if !run.success() {
        bail!("yosys-abc failed ({engine}):\n{log}");
    }
    Ok(log)
}

/// Prove every property of `p` on `verilog` (the emitted text, or a variant
/// of it): induction to `depth`, else a trace searched to `search` clocks;
/// traces go into `out`.
pub fn prove(
    p: &Params,
    verilog: &str,
    depth: usize,
    search: usize,
    out: &Path,
) -> Result<Vec<(Property, Outcome)>> {
    let mut results = vec![];
    for prop in properties(p) {
        let verdict = check(&prop, verilog, depth, search, out)?;
        results.push((prop, verdict));
    }
    Ok(results)
}

/// One property's verdict: induction to `depth`, else a trace searched to
/// `search` clocks.
pub fn check(
    prop: &Property,
    verilog: &str,
    depth: usize,
    search: usize,
    out: &Path,
) -> Result<Outcome> {
    let dir = tempfile::tempdir()?;
    std::fs::write(dir.path().join("design.v"), verilog)?;
    let ports = module_ports(verilog, prop.top.module())?;
    let wrapper = wrapper(&ports, prop);
    std::fs::write(dir.path().join("props.v"), &wrapper)?;
    let yosys = |script: &str| -> Result<String> {
        let run = tools::run(Tool::Yosys, &["-p", script], dir.path(), PROOF_LIMIT)?;
        match run.success() {
            true => Ok(run.text()),
            false => bail!("yosys failed on {}:\n{}", prop.name, run.text()),
        }
    };
    let log = yosys(&induction_script(prop, depth))?;
    if let Some(at) = induction_depth(&log) {
        return Ok(Outcome::Proved { depth: at });
    }
    // Not k-inductive with the wrapper's helpers: bmc3 searches for a
    // trace, then pdr for an invariant of its own (or a deeper trace).
    yosys(&aiger_script(prop))?;
    let log = abc(dir.path(), &format!("bmc3 -F {search} -T {BMC_LIMIT_S}"))?;
    let mut frame = asserted_frame(&log);
    if frame.is_none() {
        let log = abc(dir.path(), &format!("pdr -T {PDR_LIMIT_S}"))?;
        if log.contains("Property proved") {
            return Ok(Outcome::ProvedPdr);
        }
        frame = asserted_frame(&log);
    }
    let Some(frame) = frame else {
        return Ok(Outcome::NotProved { depth, search });
    };
    // Keep the trace: ABC's witness (the power-up state, then the inputs of
    // each clock, one line each) and the map that names its bits.
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let witness = out.join(format!("{}.aiw", prop.name));
    let cex =
        std::fs::read_to_string(dir.path().join("props.cex")).context("reading ABC's trace")?;
    std::fs::write(&witness, format!("1\nb0\n{cex}.\n"))
        .with_context(|| format!("writing {}", witness.display()))?;
    std::fs::copy(dir.path().join("props.aim"), witness.with_extension("aim"))?;
    Ok(Outcome::Reachable {
        depth: frame,
        witness,
    })
}

/// `perch prove`'s options.
/// Print the verdicts; true when all are proved.
pub fn report(results: &[(Property, Outcome)]) -> bool {
    for (prop, o) in results {
        match o {
            Outcome::Proved { depth } => println!(
                "PROVED {}: {} (unbounded: induction closes at depth {depth})",
                prop.name, prop.claim
            ),
            Outcome::ProvedPdr => println!(
                "PROVED {}: {} (unbounded: pdr found an inductive invariant)",
                prop.name, prop.claim
            ),
            Outcome::Reachable { depth, witness } => println!(
                "FAILED {}: {}: violated {depth} clocks after power-up (the trace: {})",
                prop.name,
                prop.claim,
                witness.display()
            ),
            Outcome::NotProved { depth, search } => println!(
                "NOT PROVED {}: {}: the induction step still fails at depth {depth}, and no trace \
                 violates it within {search} clocks of power-up",
                prop.name, prop.claim
            ),
        }
    }
    results
        .iter()
        .all(|(_, o)| matches!(o, Outcome::Proved { .. } | Outcome::ProvedPdr))
}
