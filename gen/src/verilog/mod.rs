//! The chip's Verilog: rust-hdl's netlist of `PerchTop`, with identical
//! modules merged, readable module names, and a `perch_top` wrapper whose
//! ports are the board's (video channels `video.color_bits` wide).

pub mod paths;
pub mod ramb16bwer;
pub(crate) mod reader;
pub mod widths;
pub mod wrapper;
pub use wrapper::{SYSTEM_CLOCK_NET, XCLK_INSTANCE};
pub mod xclk;

use crate::fpga::clocks;
use perch_hdl::top::PerchTop;
use perch_hdl::Params;
use reader::{declaration, dff_initial_value, instance, is_dff, Kind, Module};
use rust_hdl::prelude::*;
use std::collections::{BTreeMap, HashMap, HashSet};

/// The module type of an instantiation line of rust-hdl's netlist.
fn instance_type(line: &str) -> Option<&str> {
    instance(line)
        .map(|(ty, _)| ty)
        .filter(|ty| ty.contains('$'))
}

/// The line with its instance's module type renamed, when `rename` knows it.
fn rename_instance<'a>(line: &str, rename: impl Fn(&str) -> Option<&'a String>) -> String {
    match instance_type(line).and_then(|ty| rename(ty).map(|to| (ty, to))) {
        Some((ty, to)) => line.replacen(ty, to, 1),
        None => line.to_string(),
    }
}

/// Write every flip-flop in the block that owns it: rust-hdl puts each `DFF`
/// in a module of its own, so a register with an enable becomes a multiplexer
/// in the parent plus a bare flop, which a synthesizer keeping the hierarchy
/// cannot fold into the flop's clock enable. Inlined, it can.
fn inline_dffs(modules: Vec<Module>) -> Vec<Module> {
    let dffs: HashMap<String, String> = modules
        .iter()
        .filter_map(|m| dff_initial_value(m).map(|v| (m.name.clone(), v)))
        .collect();
    let mut out = vec![];
    for m in modules {
        if dffs.contains_key(&m.name) {
            continue;
        }
        let lines: Vec<&str> = m.text.lines().collect();
        let mut body: Vec<String> = vec![];
        let mut regs: HashSet<String> = HashSet::new();
        let mut i = 0;
        while i < lines.len() {
            let port = |k: usize, name: &str| {
                lines
                    .get(i + k)
                    .and_then(|l| reader::connection(l))
                    .filter(|(port, _)| *port == name)
                    .map(|(_, net)| net.to_string())
            };
            let value = instance_type(lines[i]).and_then(|ty| dffs.get(ty));
            if let (Some(value), Some(d), Some(q), Some(clock), Some(");")) = (
                value,
                port(1, "d"),
                port(2, "q"),
                port(3, "clock"),
                lines.get(i + 4).map(|l| l.trim()),
            ) {
                body.push(format!("    initial {q} = {value};"));
                body.push(format!("    always @(posedge {clock}) {q} <= {d};"));
                regs.insert(q);
                i += 5;
                continue;
            }
            body.push(lines[i].to_string());
            i += 1;
        }
        // The flops' outputs were wires driven by the instances; now they are regs.
        for line in body.iter_mut() {
            let flop =
                declaration(line).is_some_and(|d| d.kind == Kind::Wire && regs.contains(&d.name));
            if flop {
                *line = line.replacen("wire", "reg", 1);
            }
        }
        out.push(Module {
            name: m.name,
            text: body.join("\n") + "\n",
        });
    }
    out
}

/// Merge modules whose bodies are identical, bottom-up, until none are.
fn merge_identical(mut modules: Vec<Module>) -> Vec<Module> {
    loop {
        let mut first_with_body: HashMap<String, String> = HashMap::new();
        let mut rename: HashMap<String, String> = HashMap::new();
        for m in &modules {
            let body = m.text.replacen(&m.name, "@", 1);
            match first_with_body.get(&body) {
                Some(canonical) => {
                    rename.insert(m.name.clone(), canonical.clone());
                }
                None => {
                    first_with_body.insert(body, m.name.clone());
                }
            }
        }
        if rename.is_empty() {
            return modules;
        }
        modules.retain(|m| !rename.contains_key(&m.name));
        for m in &mut modules {
            m.text = m
                .text
                .lines()
                .map(|line| rename_instance(line, |ty| rename.get(ty)))
                .collect::<Vec<_>>()
                .join("\n")
                + "\n";
        }
    }
}

/// `top$slices$0$bank_p` → `perch_bank_p` (numbered when two differ).
fn readable_names(modules: &mut [Module]) {
    let mut taken: HashSet<String> = HashSet::new();
    let mut rename: BTreeMap<String, String> = BTreeMap::new();
    for m in modules.iter() {
        let base = if m.name == "top" {
            "perch_core".to_string()
        } else if is_dff(m) {
            // rust-hdl's DFF, one module per width
            "perch_dff".to_string()
        } else {
            let last = m
                .name
                .split('$')
                .rev()
                .find(|c| !c.chars().all(|ch| ch.is_ascii_digit()))
                .unwrap_or("m");
            format!("perch_{last}")
        };
        let mut name = base.clone();
        let mut n = 2;
        while taken.contains(&name) {
            name = format!("{base}_{n}");
            n += 1;
        }
        taken.insert(name.clone());
        rename.insert(m.name.clone(), name);
    }
    for m in modules.iter_mut() {
        m.text = m
            .text
            .lines()
            .map(|line| {
                if reader::module_head(line).is_some() {
                    return line.replacen(&m.name, &rename[&m.name], 1);
                }
                rename_instance(line, |ty| rename.get(ty))
            })
            .collect::<Vec<_>>()
            .join("\n")
            + "\n";
        m.name = rename[&m.name].clone();
    }
}

/// Every combinational `reg` (all but the flip-flops' `$q` and memories)
/// marked `isolate_assignments`: Verilator then schedules the statements
/// that assign it as a process of their own. rust-hdl puts a block's whole
/// combinational logic in one `always @(*)`, which drives child inputs and
/// reads child outputs; as one process that looks circular (UNOPTFLAT) and
/// Verilator re-evaluates it until it settles. Isolated, it is ordered
/// statically (measured in docs/figures.md, "Co-simulation speed").
fn isolate_assignments(text: &str) -> String {
    text.lines()
        .map(|line| {
            let combinational = line.ends_with(';')
                && declaration(line).is_some_and(|d| {
                    matches!(d.kind, Kind::Reg | Kind::Output)
                        && d.reg
                        && !d.memory
                        && !d.name.ends_with("$q")
                });
            if combinational {
                format!(
                    "{} /*verilator isolate_assignments*/;",
                    &line[..line.len() - 1]
                )
            } else {
                line.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

/// The emitted design and what the width rewriter could not rewrite.
pub struct Emitted {
    pub text: String,
    /// Statements left as rust-hdl wrote them (`module: statement`); zero
    /// for every configuration the suite generates.
    pub unrewritten: Vec<String>,
}

/// The DVI output's serializer (ECP5 DDR output cells), fixed Verilog.
pub const DVI_PHY: &str = include_str!("dvi_phy.v");

/// The whole design as one Verilog-2001 file, deterministic for the same
/// parameters, with XCLK from a Spartan-6 DCM_SP (the default board's).
pub fn emit(params: &Params) -> String {
    emit_checked(params).text
}

/// XCLK on the default board's family: a DCM_SP at the ratio every valid
/// configuration has.
pub fn default_xclk(params: &Params) -> clocks::XclkPlan {
    let (multiply, divide) =
        clocks::dcm_ratio(params.clock.system_hz as u64, params.camera.xclk_hz as u64)
            .expect("Params::validate checks the XCLK ratio");
    clocks::XclkPlan::Dcm { multiply, divide }
}

/// `emit`, with the statements the width rewriter left as they were.
pub fn emit_checked(params: &Params) -> Emitted {
    emit_with(params, default_xclk(params))
}

/// `emit_checked` with XCLK made as `plan` says (the board's family).
pub fn emit_with(params: &Params, plan: clocks::XclkPlan) -> Emitted {
    let mut uut = PerchTop::new(params);
    uut.connect_all();
    let netlist = generate_verilog(&uut);
    let mut modules = inline_dffs(reader::modules(&netlist));
    let mut unrewritten = vec![];
    for m in modules.iter_mut() {
        let (text, left) = widths::normalize_module(&widths::drop_unused_localparams(&m.text));
        unrewritten.extend(left.into_iter().map(|l| format!("{}: {l}", m.name)));
        m.text = widths::mark_unread_outputs(&text);
    }
    let mut modules = merge_identical(modules);
    readable_names(&mut modules);
    for m in modules.iter_mut() {
        m.text = isolate_assignments(&m.text);
    }
    let mut out = format!(
        "// perch {} — generated by `perch gen`; do not edit.\n\
         // Parameters hash {} (perch config prints them).\n\
         // {} modules after merging identical ones.\n\
         //\n\
         // Lint waiver for -Wall (docs/design.md, \"Lint\"): the design is one file by\n\
         // design (DECLFILENAME). rust-hdl writes each block's logic as one\n\
         // always @(*) process; every combinational reg is marked\n\
         // isolate_assignments so that Verilator schedules its assignments\n\
         // on their own instead of seeing a loop through a child block.\n\
         // verilator lint_off DECLFILENAME\n\n",
        env!("CARGO_PKG_VERSION"),
        params.hash_hex(),
        modules.len() + 1
    );
    out.push_str(&wrapper::wrapper(params, plan));
    out.push('\n');
    let input_hz = clocks::input_hz(plan, params.clock.system_hz);
    out.push_str(&xclk::module(plan, input_hz));
    if wrapper::has_dvi(params, plan) {
        let dvi = clocks::dvi_plan(input_hz).expect("the board's validation checks the DVI PLL");
        out.push('\n');
        out.push_str(&xclk::dvi_clock_module(dvi, input_hz));
        out.push('\n');
        out.push_str(DVI_PHY);
    }
    for m in &modules {
        out.push('\n');
        out.push_str(&m.text);
    }
    Emitted {
        text: out,
        unrewritten,
    }
}
