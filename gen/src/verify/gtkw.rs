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

/// The span the save file opens on (ps of simulated time).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct View {
    pub start_ps: u64,
    pub end_ps: u64,
}

/// The window the save file asks for, and the part of it the waves get
/// (the signal list and the hierarchy take the rest).
const WINDOW: (u32, u32) = (1600, 900);
const SIGNALS_WIDTH: u32 = 320;
const SST_WIDTH: u32 = 240;
const WAVE_PX: u32 = WINDOW.0 - SIGNALS_WIDTH - SST_WIDTH - 40;

/// The VCD's time unit in ps (`$timescale 1ps $end`, `1 ns`, `10ps`).
pub fn timescale_ps(header: &str) -> Option<f64> {
    let at = header.find("$timescale")? + "$timescale".len();
    let spec: String = header[at..]
        .split("$end")
        .next()?
        .split_whitespace()
        .collect();
    let digits: String = spec.chars().take_while(|c| c.is_ascii_digit()).collect();
    let unit = &spec[digits.len()..];
    let scale = match unit {
        "s" => 1e12,
        "ms" => 1e9,
        "us" => 1e6,
        "ns" => 1e3,
        "ps" => 1.0,
        "fs" => 1e-3,
        _ => return None,
    };
    Some(digits.parse::<f64>().ok()? * scale)
}

/// The view's lines: where the window starts, its size, and the zoom that
/// fits the span into the waves' width. GTKWave shows 2^-zoom time units
/// per pixel.
pub fn view_lines(view: View, unit_ps: f64) -> String {
    let start = (view.start_ps as f64 / unit_ps).round() as u64;
    let span = ((view.end_ps.saturating_sub(view.start_ps)) as f64 / unit_ps).max(1.0);
    let zoom = -(span / WAVE_PX as f64).log2();
    let markers = vec!["-1"; 26].join(" ");
    format!(
        "[timestart] {start}\n[size] {} {}\n[pos] -1 -1\n*{zoom:.6} {start} {markers}\n\
         [signals_width] {SIGNALS_WIDTH}\n[sst_width] {SST_WIDTH}\n[sst_expanded] 1\n",
        WINDOW.0, WINDOW.1
    )
}

/// The save file's text for `groups` against the VCD's variables, opening
/// on `view` (the VCD's time unit `unit_ps`), and the traces the VCD lacks
/// (named by the caller).
pub fn save_file(
    vcd: &Path,
    variables: &HashMap<String, VcdVar>,
    groups: &[TraceGroup],
    view: View,
    unit_ps: f64,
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
    out += &view_lines(view, unit_ps);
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

/// Write `VCD.gtkw` beside the waveform, opening on `view`; the traces it
/// lacks, named.
pub fn write_beside(
    params: &Params,
    verilog: &str,
    vcd: &Path,
    view: View,
) -> Result<(std::path::PathBuf, Vec<String>)> {
    let header = vcd_header(vcd)?;
    let variables = vcd_variables(&header);
    let unit_ps = timescale_ps(&header)
        .with_context(|| format!("{}: no $timescale perch can read", vcd.display()))?;
    let abs = std::path::absolute(vcd).unwrap_or_else(|_| vcd.to_path_buf());
    let (text, missing) = save_file(&abs, &variables, &groups(params, verilog), view, unit_ps);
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
        let view = View {
            start_ps: 0,
            end_ps: 1_000_000,
        };
        let (text, missing) = save_file(Path::new("/w/x.vcd"), &vars, &groups, view, 1.0);
        assert_eq!(missing, ["cam_href (camera pins)"]);
        assert!(
            text.contains("@28\nperch_tb.dut.cam_pclk\n@22\nperch_tb.dut.cam_data[9:0]\n"),
            "{text}"
        );
        assert!(!text.contains("cam_href"), "{text}");
    }

    #[test]
    fn the_view_opens_on_the_span_at_a_zoom_that_fits_it() {
        assert_eq!(timescale_ps("$timescale 1ps $end"), Some(1.0));
        assert_eq!(timescale_ps("$timescale\n  1 ns\n$end"), Some(1e3));
        assert_eq!(timescale_ps("$timescale 10ps $end"), Some(10.0));
        assert_eq!(timescale_ps("$timescale 1 parsec $end"), None);
        // A 44 ms frame from 2 ms on, in ps: 2^-zoom ps per pixel, the
        // span over the waves' width.
        let view = View {
            start_ps: 2_000_000_000,
            end_ps: 46_000_000_000,
        };
        let lines = view_lines(view, 1.0);
        assert!(
            lines.starts_with("[timestart] 2000000000\n[size] 1600 900\n"),
            "{lines}"
        );
        let zoom: f64 = lines
            .lines()
            .find_map(|l| l.strip_prefix('*'))
            .and_then(|l| l.split(' ').next())
            .unwrap()
            .parse()
            .unwrap();
        let shown_ps = 2f64.powf(-zoom) * WAVE_PX as f64;
        assert!((shown_ps / 44e9 - 1.0).abs() < 1e-6, "{shown_ps}");
        // The same span in ns units: the same picture.
        let ns = view_lines(view, 1e3);
        assert!(ns.starts_with("[timestart] 2000000\n"), "{ns}");
    }
}
