//! nextpnr-ecp5's `--report` JSON read into the summary, its nets and cells
//! named as the design names them.

use crate::flows::summary::{ClockTiming, CriticalPath, Use};
use anyhow::{bail, Context, Result};

/// A clock net as nextpnr names it, as the design does: `$glbnet$sys_clk` →
/// `sys_clk`, `$glbnet$cam_pclk$TRELLIS_IO_IN` → `cam_pclk`.
pub fn clock_name(net: &str) -> String {
    let n = net
        .trim_start_matches("posedge ")
        .trim_start_matches("negedge ");
    let n = n.strip_prefix("$glbnet$").unwrap_or(n);
    n.split('$').next().unwrap_or(n).to_string()
}

/// A cell as the design names it: `core.front.slot$q_TRELLIS_FF_Q_2` →
/// `core.front.slot`, `core.extractor.line_buffer.mem.0.11$DPRAM_COMB0` →
/// `core.extractor.line_buffer.mem`: the instance path, then the register
/// or memory, without what synthesis appended.
pub fn design_name(cell: &str) -> String {
    let mut parts: Vec<String> = vec![];
    for seg in cell.split('.') {
        let (name, rest) = seg.split_once('$').unwrap_or((seg, ""));
        if name.is_empty() || name.chars().all(|c| c.is_ascii_digit()) {
            break;
        }
        // An element of an array of blocks: `slices$17`.
        if !rest.is_empty() && rest.chars().all(|c| c.is_ascii_digit()) {
            parts.push(format!("{name}[{rest}]"));
            continue;
        }
        parts.push(name.to_string());
        if !rest.is_empty() {
            break;
        }
    }
    if parts.is_empty() {
        cell.to_string()
    } else {
        parts.join(".")
    }
}

/// Read nextpnr's `--report` JSON.
pub fn parse_nextpnr_report(json: &str) -> Result<(Vec<Use>, Vec<ClockTiming>, Vec<CriticalPath>)> {
    let v: serde_json::Value =
        serde_json::from_str(json).context("nextpnr's report is not JSON")?;
    let mut uses = vec![];
    if let Some(u) = v.get("utilization").and_then(|u| u.as_object()) {
        for (name, e) in u {
            let used = e.get("used").and_then(|x| x.as_u64()).unwrap_or(0);
            let available = e.get("available").and_then(|x| x.as_u64()).unwrap_or(0);
            if used > 0 {
                uses.push(Use {
                    resource: name.clone(),
                    used,
                    available,
                });
            }
        }
    }
    let mut clocks = vec![];
    let Some(fmax) = v.get("fmax").and_then(|f| f.as_object()) else {
        bail!("nextpnr's report has no `fmax`: it did not finish timing analysis");
    };
    for (net, e) in fmax {
        let (Some(achieved), Some(constraint)) = (
            e.get("achieved").and_then(|x| x.as_f64()),
            e.get("constraint").and_then(|x| x.as_f64()),
        ) else {
            bail!("nextpnr's report: clock {net} without achieved and constraint figures");
        };
        clocks.push(ClockTiming {
            clock: clock_name(net),
            achieved_mhz: achieved,
            constraint_mhz: constraint,
        });
    }
    let mut paths = vec![];
    for p in v
        .get("critical_paths")
        .and_then(|c| c.as_array())
        .into_iter()
        .flatten()
    {
        let (Some(from), Some(to)) = (
            p.get("from").and_then(|x| x.as_str()),
            p.get("to").and_then(|x| x.as_str()),
        ) else {
            continue;
        };
        // Register to register within one clock only.
        if from != to || from == "<async>" {
            continue;
        }
        let steps: Vec<&serde_json::Value> = p
            .get("path")
            .and_then(|x| x.as_array())
            .into_iter()
            .flatten()
            .collect();
        let delay_of = |kinds: &[&str]| -> f64 {
            steps
                .iter()
                .filter(|s| kinds.contains(&s.get("type").and_then(|t| t.as_str()).unwrap_or("")))
                .filter_map(|s| s.get("delay").and_then(|d| d.as_f64()))
                .sum()
        };
        let cell = |s: Option<&&serde_json::Value>, end: &str| {
            s.and_then(|s| s.get(end))
                .and_then(|e| e.get("cell"))
                .and_then(|c| c.as_str())
                .map(design_name)
                .unwrap_or_default()
        };
        let logic_ns = delay_of(&["clk-to-q", "logic", "setup"]);
        let routing_ns = delay_of(&["routing"]);
        paths.push(CriticalPath {
            clock: clock_name(from),
            from: cell(steps.first(), "from"),
            to: cell(steps.last(), "to"),
            delay_ns: logic_ns + routing_ns,
            logic_ns,
            routing_ns,
            cells: steps
                .iter()
                .filter(|s| s.get("type").and_then(|t| t.as_str()) == Some("logic"))
                .count(),
        });
    }
    Ok((uses, clocks, paths))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flows::summary::Summary;

    /// The shape of nextpnr-ecp5's `--report` (nextpnr 0.7 and later),
    /// trimmed: one clock failing, one met, a cross-domain path to ignore.
    const REPORT: &str = r#"{
      "utilization": {
        "DP16KD": {"available": 208, "used": 30},
        "MULT18X18D": {"available": 156, "used": 0},
        "TRELLIS_COMB": {"available": 83640, "used": 15557}
      },
      "fmax": {
        "$glbnet$cam_pclk$TRELLIS_IO_IN": {"achieved": 70.70, "constraint": 25},
        "$glbnet$sys_clk": {"achieved": 63.36, "constraint": 100}
      },
      "critical_paths": [
        {"from": "posedge $glbnet$sys_clk", "to": "posedge $glbnet$sys_clk", "path": [
          {"delay": 0.52, "type": "clk-to-q",
           "from": {"cell": "core.front.slot$q_TRELLIS_FF_Q_2", "port": "Q", "loc": [51, 19]},
           "to": {"cell": "core.front.slot$q_TRELLIS_FF_Q_2", "port": "Q", "loc": [51, 19]}},
          {"delay": 0.90, "type": "routing",
           "from": {"cell": "core.front.slot$q_TRELLIS_FF_Q_2", "port": "Q", "loc": [51, 19]},
           "to": {"cell": "core.front.x_LUT4", "port": "A", "loc": [52, 19]}},
          {"delay": 0.24, "type": "logic",
           "from": {"cell": "core.front.x_LUT4", "port": "A", "loc": [52, 19]},
           "to": {"cell": "core.front.x_LUT4", "port": "Z", "loc": [52, 19]}},
          {"delay": 0.0, "type": "setup",
           "from": {"cell": "core.extractor.line_buffer.mem.0.11$DPRAM_COMB0", "port": "WD", "loc": [97, 15]},
           "to": {"cell": "core.extractor.line_buffer.mem.0.11$DPRAM_COMB0", "port": "WD", "loc": [97, 15]}}
        ]},
        {"from": "posedge $glbnet$sys_clk", "to": "posedge $glbnet$cam_pclk$TRELLIS_IO_IN", "path": []}
      ]
    }"#;

    #[test]
    fn the_report_gives_use_fmax_and_the_named_path() {
        let (uses, clocks, paths) = parse_nextpnr_report(REPORT).unwrap();
        assert_eq!(uses.len(), 2, "unused resources left out: {uses:?}");
        assert_eq!(clocks.len(), 2);
        let sys = clocks.iter().find(|c| c.clock == "sys_clk").unwrap();
        assert!(!sys.meets());
        assert!((sys.slack_ns() - (10.0 - 1e3 / 63.36)).abs() < 1e-9);
        assert!(clocks.iter().any(|c| c.clock == "cam_pclk" && c.meets()));
        assert_eq!(paths.len(), 1, "the cross-domain path is not a clock's");
        let p = &paths[0];
        assert_eq!(p.from, "core.front.slot");
        assert_eq!(p.to, "core.extractor.line_buffer.mem");
        assert_eq!(p.cells, 1);
        assert!((p.logic_ns - 0.76).abs() < 1e-9 && (p.routing_ns - 0.90).abs() < 1e-9);
        let summary = Summary {
            board: "ulx3s".into(),
            device: "LFE5U-85F-6 CABGA381".into(),
            tool: "nextpnr-ecp5".into(),
            seed: Some(1),
            utilisation: uses,
            clocks,
            critical_paths: paths,
        };
        let failures = summary.timing_failures();
        assert_eq!(failures.len(), 1);
        assert!(
            failures[0].starts_with(
                "clock sys_clk reaches 63.36 MHz against 100.00 MHz asked: slack -5.78 ns"
            ) && failures[0].contains("from core.front.slot to core.extractor.line_buffer.mem"),
            "{}",
            failures[0]
        );
        assert!(
            summary
                .text()
                .contains("TRELLIS_COMB     15557 of   83640 (18.6 %)"),
            "{}",
            summary.text()
        );
    }

    #[test]
    fn a_report_without_timing_is_refused_by_name() {
        let e = parse_nextpnr_report(r#"{"utilization": {}}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("no `fmax`"), "{e}");
        assert!(parse_nextpnr_report("not json").is_err());
    }

    #[test]
    fn names_are_the_designs() {
        assert_eq!(clock_name("$glbnet$sys_clk"), "sys_clk");
        assert_eq!(
            clock_name("posedge $glbnet$cam_pclk$TRELLIS_IO_IN"),
            "cam_pclk"
        );
        assert_eq!(design_name("core.yaw.sum$q_TRELLIS_FF_Q"), "core.yaw.sum");
        assert_eq!(
            design_name("core.front.slices$17.bank.ram.mem.0.0"),
            "core.front.slices[17].bank.ram.mem"
        );
        assert_eq!(design_name("plain"), "plain");
    }
}
