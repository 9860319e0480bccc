//! A GTKWave save file beside `perch sim --vcd`'s waveform: the signals
//! that matter, grouped by block (camera pins, capture, front half and
//! Hough phase, extractor, shape check, filter and yaw, PWM and receiver,
//! status and telemetry, bring-up), named from the declarations the
//! testbench's paths come from (`verilog::paths`, `ports`), each checked
//! against the VCD's own declarations: a signal the waveform lacks is named
//! and left out, never written as a blank trace.

use crate::base::ports;
use crate::base::ports::{ports, Dir, Group};
use crate::verilog::paths::{self, HierPath, Netlist};
use anyhow::{Context, Result};
use perch_hdl::Params;
use std::collections::HashMap;
use std::path::Path;

/// One signal of a group: its name below the testbench's `dut` instance
/// (`cam_data`, `core.front.sequencer.phase_r$q`) and its width.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Trace {
    pub name: String,
    pub width: usize,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TraceGroup {
    pub name: &'static str,
    pub traces: Vec<Trace>,
}

/// Below `dut`: the path a HierPath names from the testbench, minus `dut.`.
fn below_dut(p: &HierPath) -> String {
    let v = p.verilog();
    v.split_once('.')
        .map_or(v.clone(), |(_, rest)| rest.to_string())
}

/// The groups for this configuration's emitted Verilog.
pub fn groups(params: &Params, verilog: &str) -> Vec<TraceGroup> {
    let net = Netlist::read(verilog);
    let pins = ports(params);
    let pin_group = |keep: &dyn Fn(&ports::Port) -> bool| -> Vec<Trace> {
        pins.iter()
            .filter(|p| keep(p))
            .map(|p| Trace {
                name: p.name.to_string(),
                width: p.width,
            })
            .collect()
    };
    let inner = |list: Vec<HierPath>| -> Vec<Trace> {
        list.iter()
            .filter_map(|p| {
                net.width(p).map(|width| Trace {
                    name: below_dut(p),
                    width,
                })
            })
            .collect()
    };
    let camera_in = |p: &ports::Port| p.group == Group::Camera && p.dir == Dir::Input;
    let camera_out = |p: &ports::Port| p.group == Group::Camera && p.dir == Dir::Output;
    let window = params.filter.window as usize;
    vec![
        TraceGroup {
            name: "camera pins",
            traces: pin_group(&camera_in),
        },
        TraceGroup {
            name: "capture",
            traces: inner(
                ["valid", "kind", "y", "sof", "sol", "eof"]
                    .map(paths::capture)
                    .into(),
            ),
        },
        TraceGroup {
            name: "front half and Hough phase",
            traces: inner(vec![
                paths::front_phase(),
                paths::front_aborted(),
                paths::front_max_vote(),
                paths::inner_objects(),
                paths::refusal(),
                paths::otsu_used(),
            ]),
        },
        TraceGroup {
            name: "extractor",
            traces: inner(
                ["done", "found", "index_q", "rho_q", "length", "rows"]
                    .map(paths::extractor)
                    .into(),
            ),
        },
        TraceGroup {
            name: "shape check",
            traces: inner(["done", "bar_like"].map(paths::shape).into()),
        },
        TraceGroup {
            name: "filter and yaw",
            traces: inner(
                ["done", "outcome", "command", "pulse_us"]
                    .map(paths::yaw)
                    .into_iter()
                    .chain(["filled_r", "next_slot"].map(paths::filter_register))
                    .chain((0..window).map(paths::filter_window))
                    .collect(),
            ),
        },
        TraceGroup {
            name: "PWM and receiver",
            traces: pin_group(&|p| p.group == Group::FlightLink),
        },
        TraceGroup {
            name: "status and telemetry",
            traces: pin_group(&|p| matches!(p.group, Group::Status | Group::Telemetry)),
        },
        TraceGroup {
            name: "bring-up",
            traces: pin_group(&camera_out),
        },
    ]
}

/// A variable the VCD declares: its width and its full name as the VCD
/// writes it (Icarus escapes a name with `$` in it: `\yaw$done`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VcdVar {
    pub width: usize,
    pub written: String,
}

/// The variables a VCD declares, by full dotted name (unescaped).
pub fn vcd_variables(header: &str) -> HashMap<String, VcdVar> {
    let mut scopes: Vec<&str> = vec![];
    let mut vars = HashMap::new();
    let mut words = header.split_whitespace();
    while let Some(w) = words.next() {
        match w {
            "$scope" => {
                let _kind = words.next();
                if let Some(name) = words.next() {
                    scopes.push(name);
                }
            }
            "$upscope" => {
                scopes.pop();
            }
            "$var" => {
                let _kind = words.next();
                let width = words.next().and_then(|n| n.parse().ok()).unwrap_or(1);
                let _id = words.next();
                if let Some(name) = words.next() {
                    let scope = scopes.join(".");
                    let plain = name.strip_prefix('\\').unwrap_or(name);
                    vars.insert(
                        format!("{scope}.{plain}"),
                        VcdVar {
                            width,
                            written: format!("{scope}.{name}"),
                        },
                    );
                }
            }
            "$enddefinitions" => break,
            _ => {}
        }
    }
    vars
}

/// The VCD's header (up to `$enddefinitions`), read without the rest.
fn vcd_header(vcd: &Path) -> Result<String> {
    use std::io::{BufRead, BufReader};
    let file =
        std::fs::File::open(vcd).with_context(|| format!("cannot read {}", vcd.display()))?;
    let mut header = String::new();
    for line in BufReader::new(file).lines() {
        let line = line.with_context(|| format!("reading {}", vcd.display()))?;
        let end = line.contains("$enddefinitions");
        header.push_str(&line);
        header.push('\n');
        if end {
            break;
        }
    }
    Ok(header)
}

/// The save file's text for `groups` against the VCD's variables, and the
/// traces the VCD lacks (named by the caller).
pub fn save_file(
    vcd: &Path,
    variables: &HashMap<String, VcdVar>,
    groups: &[TraceGroup],
) -> (String, Vec<String>) {
    // The testbench's scope: the one holding `dut`.
    let prefix = variables
        .keys()
        .filter_map(|k| k.split_once(".dut.").map(|(p, _)| p.to_string()))
        .min_by_key(|p| p.len())
        .unwrap_or_else(|| "perch_tb".to_string());
    let mut out = format!(
        "[*] perch sim: the signals that matter, grouped by block\n[dumpfile] \"{}\"\n",
        vcd.display()
    );
    let mut missing = vec![];
    for g in groups {
        let present: Vec<(&Trace, &VcdVar)> = g
            .traces
            .iter()
            .filter_map(|t| {
                let v = variables.get(&format!("{prefix}.dut.{}", t.name));
                if v.is_none() {
                    missing.push(format!("{} ({})", t.name, g.name));
                }
                v.map(|v| (t, v))
            })
            .collect();
        if present.is_empty() {
            continue;
        }
        out.push_str(&format!("@800200\n-{}\n", g.name));
        for (t, v) in present {
            match t.width {
                1 => out.push_str(&format!("@28\n{}\n", v.written)),
                w => out.push_str(&format!("@22\n{}[{}:0]\n", v.written, w - 1)),
            }
        }
        out.push_str(&format!("@1000200\n-{}\n", g.name));
    }
    (out, missing)
}

/// Write `VCD.gtkw` beside the waveform; the traces it lacks, named.
pub fn write_beside(
    params: &Params,
    verilog: &str,
    vcd: &Path,
) -> Result<(std::path::PathBuf, Vec<String>)> {
    let variables = vcd_variables(&vcd_header(vcd)?);
    let abs = std::path::absolute(vcd).unwrap_or_else(|_| vcd.to_path_buf());
    let (text, missing) = save_file(&abs, &variables, &groups(params, verilog));
    let out = vcd.with_extension("gtkw");
    std::fs::write(&out, text).with_context(|| format!("cannot write {}", out.display()))?;
    Ok((out, missing))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_trace_of_every_group_is_in_the_emitted_verilog() {
        let p = Params::default();
        let v = crate::verilog::emit(&p);
        let g = groups(&p, &v);
        assert_eq!(g.len(), 9);
        let counts: Vec<usize> = g.iter().map(|g| g.traces.len()).collect();
        // camera pins 4, capture 6, front half 6, extractor 6, shape 2,
        // yaw 4 + 2 + the window, PWM and receiver 3, status and telemetry
        // 5, bring-up 5.
        let window = p.filter.window as usize;
        assert_eq!(counts, [4, 6, 6, 6, 2, 6 + window, 3, 5, 5]);
    }

    #[test]
    fn a_trace_the_waveform_lacks_is_named_and_left_out() {
        let header = "$scope module perch_tb $end\n$scope module dut $end\n\
                      $var wire 10 ! cam_data [9:0] $end\n$var wire 1 \" cam_pclk $end\n\
                      $var wire 1 # \\yaw$done $end\n\
                      $upscope $end\n$upscope $end\n$enddefinitions $end\n";
        let vars = vcd_variables(header);
        assert_eq!(vars["perch_tb.dut.cam_data"].width, 10);
        assert_eq!(
            vars["perch_tb.dut.yaw$done"].written,
            "perch_tb.dut.\\yaw$done"
        );
        let groups = [TraceGroup {
            name: "camera pins",
            traces: vec![
                Trace {
                    name: "cam_pclk".into(),
                    width: 1,
                },
                Trace {
                    name: "cam_data".into(),
                    width: 10,
                },
                Trace {
                    name: "cam_href".into(),
                    width: 1,
                },
            ],
        }];
        let (text, missing) = save_file(Path::new("/w/x.vcd"), &vars, &groups);
        assert_eq!(missing, ["cam_href (camera pins)"]);
        assert!(
            text.contains("@28\nperch_tb.dut.cam_pclk\n@22\nperch_tb.dut.cam_data[9:0]\n"),
            "{text}"
        );
        assert!(!text.contains("cam_href"), "{text}");
    }
}
