//! The longest path between registers in cells, from yosys's JSON of the
//! mapped and flattened design: a speed proxy where yosys has no timing model
//! (Spartan-6 has no open one).
//!
//! Paths start at flip-flop, block-RAM and input-buffer outputs and end at
//! their inputs. Every cell on the path counts one: a LUT, a carry cell
//! (CARRY4, four bits of a carry chain), a wide multiplexer (MUXF7/8); only
//! inverters count none. (Counting LUTs alone missed the paths that matter:
//! on the chip of issue 16 it said 9 levels where the placed ECP5 path was
//! about 50 cells deep, mostly carry chains and multiplexers.) A distributed
//! RAM's read is a cell from its address inputs; its write side is clocked.

use anyhow::{bail, Context, Result};
use serde_json::Value;
use std::collections::HashMap;

/// How a cell takes part in combinational paths.
enum Kind {
    /// A path ends at its inputs and starts at its outputs.
    Boundary,
    /// Combinational: `levels` added from the inputs `through` to the outputs.
    Comb { levels: u64, address_only: bool },
}

fn kind(cell_type: &str) -> Kind {
    if cell_type.starts_with("LUT") {
        Kind::Comb {
            levels: 1,
            address_only: false,
        }
    } else if cell_type.starts_with("RAM32")
        || cell_type.starts_with("RAM64")
        || cell_type.starts_with("RAM128")
    {
        Kind::Comb {
            levels: 1,
            address_only: true,
        }
    } else if matches!(cell_type, "CARRY4" | "MUXF7" | "MUXF8" | "MUXCY" | "XORCY") {
        Kind::Comb {
            levels: 1,
            address_only: false,
        }
    } else if cell_type == "INV" {
        Kind::Comb {
            levels: 0,
            address_only: false,
        }
    } else {
        Kind::Boundary
    }
}

/// A distributed RAM's read address inputs (`A`, `A0`.., `ADDRA`.., `DPRA0`..).
fn is_address_port(port: &str) -> bool {
    port.starts_with('A') || port.starts_with("DPRA")
}

/// The block a flattened cell belongs to: `$flatten\\core.\\yaw.$abc$1..` → `core.yaw`.
pub fn block_of(cell: &str) -> String {
    let name = cell.trim_start_matches("$flatten");
    name.split('.')
        .take_while(|seg| !seg.starts_with('$'))
        .map(|seg| seg.trim_start_matches('\\'))
        .filter(|seg| !seg.is_empty())
        // One entry for all the instances of an array: `slices$17` → `slices[*]`.
        .map(|seg| match seg.split_once('$') {
            Some((base, n)) if n.chars().all(|c| c.is_ascii_digit()) => format!("{base}[*]"),
            _ => seg.to_string(),
        })
        .collect::<Vec<_>>()
        .join(".")
}

/// The paths of one design.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Paths {
    /// The longest register-to-register path, in LUT levels.
    pub levels: u64,
    /// Its LUTs, first to last (yosys's flattened cell names).
    pub cells: Vec<String>,
    /// The deepest path ending in each block, deepest first.
    pub per_block: Vec<(String, u64)>,
}

/// The register-to-register paths of module `top` in yosys's JSON.
pub fn paths(json: &str, top: &str) -> Result<Paths> {
    let doc: Value = serde_json::from_str(json).context("yosys JSON")?;
    let module = doc
        .get("modules")
        .and_then(|m| m.get(top))
        .with_context(|| format!("no module {top} in the yosys JSON"))?;
    let cells = module
        .get("cells")
        .and_then(Value::as_object)
        .context("no cells in the yosys JSON")?;

    // Net bit → the combinational cell driving it; per comb cell, its input bits.
    struct Comb {
        name: String,
        levels: u64,
        inputs: Vec<u64>,
    }
    let mut combs: Vec<Comb> = vec![];
    let mut driver: HashMap<u64, usize> = HashMap::new();
    let mut path_ends: Vec<u64> = vec![];
    for (name, cell) in cells {
        let ty = cell.get("type").and_then(Value::as_str).unwrap_or("");
        let dirs = cell.get("port_directions").and_then(Value::as_object);
        let conns = cell.get("connections").and_then(Value::as_object);
        let (Some(dirs), Some(conns)) = (dirs, conns) else {
            continue;
        };
        let bits = |port: &str| -> Vec<u64> {
            conns
                .get(port)
                .and_then(Value::as_array)
                .map(|a| a.iter().filter_map(Value::as_u64).collect())
                .unwrap_or_default()
        };
        let mut inputs = vec![];
        let mut outputs = vec![];
        let kind = kind(ty);
        for (port, dir) in dirs {
            match dir.as_str() {
                Some("output") => outputs.extend(bits(port)),
                Some("input") => match kind {
                    Kind::Comb {
                        address_only: true, ..
                    } if !is_address_port(port) => path_ends.extend(bits(port)),
                    _ => inputs.extend(bits(port)),
                },
                _ => {}
            }
        }
        match kind {
            Kind::Boundary => path_ends.extend(inputs),
            Kind::Comb { levels, .. } => {
                for &o in &outputs {
                    driver.insert(o, combs.len());
                }
                combs.push(Comb {
                    name: name.clone(),
                    levels,
                    inputs,
                });
            }
        }
    }
    // Output ports end paths too.
    if let Some(ports) = module.get("ports").and_then(Value::as_object) {
        for p in ports.values() {
            if p.get("direction").and_then(Value::as_str) == Some("output") {
                if let Some(bits) = p.get("bits").and_then(Value::as_array) {
                    path_ends.extend(bits.iter().filter_map(Value::as_u64));
                }
            }
        }
    }

    // Depth of each comb cell's outputs, memoized, iteratively (deep chains).
    const UNSEEN: u64 = u64::MAX;
    const ON_STACK: u64 = u64::MAX - 1;
    let mut depth = vec![UNSEEN; combs.len()];
    let mut stack: Vec<(usize, usize)> = vec![];
    let mut deepest = 0;
    for start in 0..combs.len() {
        if depth[start] != UNSEEN {
            continue;
        }
        depth[start] = ON_STACK;
        stack.push((start, 0));
        while let Some(&mut (c, ref mut next)) = stack.last_mut() {
            if let Some(&bit) = combs[c].inputs.get(*next) {
                *next += 1;
                if let Some(&d) = driver.get(&bit) {
                    match depth[d] {
                        UNSEEN => {
                            depth[d] = ON_STACK;
                            stack.push((d, 0));
                        }
                        ON_STACK => bail!("combinational loop through the netlist"),
                        _ => {}
                    }
                }
                continue;
            }
            let below = combs[c]
                .inputs
                .iter()
                .filter_map(|b| driver.get(b).map(|&d| depth[d]))
                .max()
                .unwrap_or(0);
            depth[c] = below + combs[c].levels;
            stack.pop();
        }
    }
    let mut end = None;
    let mut blocks: HashMap<String, u64> = HashMap::new();
    for bit in path_ends {
        if let Some(&d) = driver.get(&bit) {
            let b = blocks.entry(block_of(&combs[d].name)).or_default();
            *b = (*b).max(depth[d]);
            if depth[d] > deepest || end.is_none() {
                deepest = deepest.max(depth[d]);
                end = Some(d);
            }
        }
    }
    // Walk back along the deepest inputs.
    let mut path = vec![];
    let mut at = end;
    while let Some(c) = at {
        if combs[c].levels > 0 {
            path.push(combs[c].name.clone());
        }
        at = combs[c]
            .inputs
            .iter()
            .filter_map(|b| driver.get(b).copied())
            .max_by_key(|&d| depth[d]);
    }
    path.reverse();
    let mut per_block: Vec<(String, u64)> = blocks.into_iter().collect();
    per_block.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    Ok(Paths {
        levels: deepest,
        cells: path,
        per_block,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// FF → LUT → CARRY4 → LUT → FF, and a LUT chain of three into an output port.
    #[test]
    fn counts_every_cell_between_registers_carry_included() {
        let json = r#"{"modules":{"t":{
          "ports":{"o":{"direction":"output","bits":[9]}},
          "cells":{
            "ff1":{"type":"FDRE","port_directions":{"D":"input","Q":"output"},"connections":{"D":[5],"Q":[2]}},
            "l1":{"type":"LUT2","port_directions":{"I0":"input","I1":"input","O":"output"},"connections":{"I0":[2],"I1":["0"],"O":[3]}},
            "c":{"type":"CARRY4","port_directions":{"S":"input","O":"output"},"connections":{"S":[3,3,3,3],"O":[4,10,11,12]}},
            "l2":{"type":"LUT1","port_directions":{"I0":"input","O":"output"},"connections":{"I0":[4],"O":[5]}},
            "a":{"type":"LUT1","port_directions":{"I0":"input","O":"output"},"connections":{"I0":[2],"O":[6]}},
            "b":{"type":"LUT1","port_directions":{"I0":"input","O":"output"},"connections":{"I0":[6],"O":[7]}},
            "d":{"type":"LUT1","port_directions":{"I0":"input","O":"output"},"connections":{"I0":[7],"O":[9]}}
          }}}}"#;
        // ff1 → l1 → carry → l2 → ff1 and ff1 → a → b → d → o: three cells each.
        assert_eq!(paths(json, "t").unwrap().levels, 3);
        // Without the output, the carry path alone: its CARRY4 counts.
        let carry = json.replace(r#""O":[9]"#, r#""O":[13]"#);
        let p = paths(&carry, "t").unwrap();
        assert_eq!(p.levels, 3);
        assert!(p.cells.contains(&"c".to_string()), "{:?}", p.cells);
    }

    #[test]
    fn blocks_are_named_by_their_hierarchy() {
        assert_eq!(
            block_of("$flatten\\core.\\yaw.$abc$67087$auto$x.lut1"),
            "core.yaw"
        );
        assert_eq!(
            block_of("$flatten\\core.\\front.\\lane_lo.$abc$1"),
            "core.front.lane_lo"
        );
        assert_eq!(
            block_of("$flatten\\core.\\front.\\slices$17.\\bank.$abc$1"),
            "core.front.slices[*].bank"
        );
    }

    #[test]
    fn a_combinational_loop_is_an_error() {
        let json = r#"{"modules":{"t":{"cells":{
            "a":{"type":"LUT1","port_directions":{"I0":"input","O":"output"},"connections":{"I0":[3],"O":[2]}},
            "b":{"type":"LUT1","port_directions":{"I0":"input","O":"output"},"connections":{"I0":[2],"O":[3]}}
          }}}}"#;
        assert!(paths(json, "t").is_err());
    }
}
