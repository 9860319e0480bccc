//! The hierarchical names a testbench reads inside `perch_top`, made in one
//! place from the instance and signal names rust-hdl gives the blocks (the
//! field names of `perch_hdl`'s structs) and checked against the emitted
//! text, so a renamed field fails at generation, not in a simulator.
//!
//! rust-hdl's naming: a child's output as its parent sees it is
//! `child$signal`; a register (a `DFF` written inline by `perch gen`) is
//! `name$q`; an element of an array of blocks is `name$i`.

use super::wrapper::CORE_INSTANCE;
use std::collections::HashMap;

/// The testbench's instance of `perch_top`.
pub const DUT: &str = "dut";

/// A name inside the design: instances from the core down, then a net.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HierPath {
    pub instances: Vec<String>,
    pub net: String,
}

impl HierPath {
    fn new(instances: &[&str], net: String) -> HierPath {
        HierPath {
            instances: instances.iter().map(|s| s.to_string()).collect(),
            net,
        }
    }

    /// As Verilog writes it from the testbench: `dut.core.front.phase$q`.
    pub fn verilog(&self) -> String {
        let mut parts = vec![DUT.to_string(), CORE_INSTANCE.to_string()];
        parts.extend(self.instances.iter().cloned());
        parts.push(self.net.clone());
        parts.join(".")
    }
}

/// The front half's sequencer phase register.
pub fn front_phase() -> HierPath {
    HierPath::new(&["front"], "phase$q".into())
}

/// A register of the front half (`aborted`: the pass under way is void).
pub fn front_register(name: &str) -> HierPath {
    HierPath::new(&["front"], format!("{name}$q"))
}

/// A register of the core itself (`reset_sync2`: the synchronized reset).
pub fn core_register(name: &str) -> HierPath {
    HierPath::new(&[], format!("{name}$q"))
}

/// The largest combined vote of the frame (addition and suppression).
/// The threshold the last frame to end was binarized with.
pub fn otsu_used() -> HierPath {
    HierPath::new(&["front", "otsu"], "used_reg$q".into())
}

pub fn front_max_vote() -> HierPath {
    HierPath::new(&["front"], "global_max$q".into())
}

/// The memory of slice `slice`'s Hough bank (both angles, both areas).
pub fn bank_memory(slice: usize) -> HierPath {
    HierPath::new(
        &["front", &format!("slices${slice}"), "bank", "ram"],
        "mem".into(),
    )
}

/// An output of the core (`led_found`, ...).
pub fn core_output(name: &str) -> HierPath {
    HierPath::new(&[], name.to_string())
}

/// An output of the extractor (`done`, `found`, `index_q`, ...), in the core.
pub fn extractor(signal: &str) -> HierPath {
    HierPath::new(&[], format!("extractor${signal}"))
}

/// An output of the whole-shape check (`done`, `bar_like`), in the core.
pub fn shape(signal: &str) -> HierPath {
    HierPath::new(&[], format!("shape${signal}"))
}

/// An output of the yaw control (`done`, `outcome`, `command`, `pulse_us`), in the core.
pub fn yaw(signal: &str) -> HierPath {
    HierPath::new(&[], format!("yaw${signal}"))
}

/// A register of the yaw control's low-pass filter (`filled`, `next_slot`).
pub fn yaw_register(name: &str) -> HierPath {
    HierPath::new(&["yaw"], format!("{name}$q"))
}

/// Slot `i` of the low-pass filter's window.
pub fn filter_window(i: usize) -> HierPath {
    HierPath::new(&["yaw"], format!("window${i}$q"))
}

/// What the emitted text declares: per module, its instances (name → module)
/// and its nets (name → width in bits).
pub struct Netlist {
    modules: HashMap<String, (HashMap<String, String>, HashMap<String, usize>)>,
}

impl Netlist {
    pub fn read(verilog: &str) -> Netlist {
        let mut modules = HashMap::new();
        type Module = (String, HashMap<String, String>, HashMap<String, usize>);
        let mut current: Option<Module> = None;
        for raw in verilog.lines() {
            let line = &normalize(raw);
            if let Some(rest) = line.strip_prefix("module ") {
                let name = rest.split('(').next().unwrap_or(rest).trim().to_string();
                current = Some((name, HashMap::new(), HashMap::new()));
                continue;
            }
            let Some((_, instances, nets)) = current.as_mut() else {
                continue;
            };
            let t = line.trim();
            if t.starts_with("endmodule") {
                let (name, i, n) = current.take().expect("in a module");
                modules.insert(name, (i, n));
            } else if let Some((ty, inst)) = super::instance(line) {
                instances.insert(inst.to_string(), ty.to_string());
            } else if let Some((name, width)) = declared_net(t) {
                nets.insert(name, width);
            }
        }
        Netlist { modules }
    }

    /// Whether `path` names a net of the design below `perch_top`.
    pub fn resolves(&self, path: &HierPath) -> bool {
        self.width(path).is_some()
    }

    /// The width of the net `path` names, if it is there.
    pub fn width(&self, path: &HierPath) -> Option<usize> {
        let mut module = "perch_top".to_string();
        for inst in std::iter::once(CORE_INSTANCE).chain(path.instances.iter().map(String::as_str))
        {
            match self.modules.get(&module).and_then(|(i, _)| i.get(inst)) {
                Some(ty) => module = ty.clone(),
                None => return None,
            }
        }
        self.modules.get(&module)?.1.get(&path.net).copied()
    }

    /// An error naming every path that does not resolve.
    pub fn check(&self, paths: &[HierPath]) -> Result<(), String> {
        let missing: Vec<String> = paths
            .iter()
            .filter(|p| !self.resolves(p))
            .map(HierPath::verilog)
            .collect();
        if missing.is_empty() {
            Ok(())
        } else {
            Err(format!(
                "the emitted Verilog has no {}: the testbench's paths and the design disagree",
                missing.join(", ")
            ))
        }
    }
}

/// A line of yosys's netlist in rust-hdl's spelling: escaped identifiers
/// (`\\phase$q `) unescaped, `name (` as `name(`.
fn normalize(line: &str) -> String {
    let mut out = line.replace('\\', "");
    while out.contains(" (") && !out.trim_start().starts_with('.') {
        let before = out.clone();
        out = out.replace(" (", "(");
        if out == before {
            break;
        }
    }
    out
}

/// The net a declaration line declares and its width (`reg [3:0] x$q;`,
/// `reg[11:0] mem[1023:0];`: a memory's word width).
fn declared_net(t: &str) -> Option<(String, usize)> {
    let t = t.split("/*").next().unwrap_or(t).trim_end();
    let rest = [
        "input wire",
        "output reg",
        "output wire",
        "input",
        "output",
        "reg",
        "wire",
    ]
    .iter()
    .find_map(|k| t.strip_prefix(k).filter(|r| r.starts_with([' ', '['])))?;
    let rest = rest.trim().trim_end_matches(';').trim_end();
    let (width, rest) = match rest.strip_prefix('[') {
        Some(r) => {
            let (range, rest) = r.split_once(']')?;
            let (hi, lo) = range.split_once(':')?;
            let (hi, lo): (usize, usize) = (hi.trim().parse().ok()?, lo.trim().parse().ok()?);
            (hi.abs_diff(lo) + 1, rest)
        }
        None => (1, rest),
    };
    let name = rest.trim().split('[').next()?.trim();
    (!name.is_empty() && !name.contains([' ', ',', '='])).then(|| (name.to_string(), width))
}

#[cfg(test)]
mod tests {
    use super::*;
    use perch_hdl::front_half::Phase;
    use perch_hdl::Params;

    #[test]
    fn every_path_the_testbench_reads_is_in_the_emitted_verilog() {
        let mut p = Params::default();
        p.hough.shift = 4;
        let v = crate::verilog::emit(&p);
        let net = Netlist::read(&v);
        let mut all = vec![front_phase(), front_max_vote(), bank_memory(0)];
        all.extend(["done", "found", "index_q", "rho_q", "length", "rows"].map(extractor));
        all.extend(["done", "outcome", "command", "pulse_us"].map(yaw));
        all.extend(
            [
                "filled",
                "next_slot",
                "prev_error",
                "prev_valid",
                "integral",
            ]
            .map(yaw_register),
        );
        all.push(filter_window(p.filter.window as usize - 1));
        net.check(&all).unwrap();
        assert!(!net.resolves(&bank_memory(p.half_angles())));
        assert!(!net.resolves(&yaw_register("no_such_register")));
        assert_eq!(net.width(&extractor("index_q")), Some(16));
        assert_eq!(net.width(&extractor("found")), Some(1));
        assert_eq!(net.width(&bank_memory(0)), Some(perch_hdl::COUNT_BITS));
        // The sequencer's phase numbers are the enum's order.
        for (name, value) in [("Scan", Phase::Scan as u64), ("Hold", Phase::Hold as u64)] {
            assert!(
                v.contains(&format!("localparam Phase${name} = {value};")),
                "Phase${name}"
            );
        }
    }
}
