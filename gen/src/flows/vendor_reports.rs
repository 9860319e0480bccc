//! `perch build` for the vendor flows: run the generated script when the
//! vendor's tools are on PATH (ISE's `xst`, `vivado`), then read the
//! summary from their own reports: ISE's map report (`.mrp`, "Number of
//! ... out of ...") and timing report (`.twr`, per PERIOD constraint the
//! "Minimum period" and the worst path's "Slack", "Source" and
//! "Destination"); Vivado's `report_utilization` table and
//! `report_timing_summary` (Clock Summary, Intra Clock Table, the worst
//! path's Source and Destination). The parsers are tested on report text
//! written here in those documented formats, not on a real run: no vendor
//! tool runs on this project's machines.

use crate::base::tools;
use crate::boards::board::Board;
use crate::flows::build::{ClockTiming, CriticalPath, Summary, Use};
use crate::flows::Flow;
use anyhow::{bail, Context, Result};
use std::path::Path;
use std::process::Command;
use std::time::Duration;

/// A vendor build of the whole chip (hours on a slow machine).
const VENDOR_LIMIT: Duration = Duration::from_secs(6 * 3600);

/// The numbers after a label: `"  10,717 out of  54,576   19%"` → [10717, 54576, 19].
fn numbers(text: &str) -> Vec<f64> {
    text.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == ',' || c == '-'))
        .filter_map(|w| w.replace(',', "").parse::<f64>().ok())
        .collect()
}

/// ISE's map report: every "Number of X: used out of available" line.
pub fn parse_mrp(text: &str) -> Vec<Use> {
    text.lines()
        .filter_map(|l| {
            let l = l.trim();
            let rest = l.strip_prefix("Number of ")?;
            let (name, values) = rest.split_once(':')?;
            if !values.contains(" out of ") {
                return None;
            }
            let n = numbers(values);
            (n.len() >= 2).then(|| Use {
                resource: name.trim().to_string(),
                used: n[0] as u64,
                available: n[1] as u64,
            })
        })
        .collect()
}

/// ISE's timing report: each PERIOD constraint's clock, asked and reached
/// frequency, and its worst path.
pub fn parse_twr(text: &str) -> (Vec<ClockTiming>, Vec<CriticalPath>) {
    let mut clocks = vec![];
    let mut paths = vec![];
    for block in text.split("Timing constraint: ").skip(1) {
        let head = block.lines().next().unwrap_or("");
        let Some(period_at) = head.find("PERIOD") else {
            continue;
        };
        // `TS_clk = PERIOD TIMEGRP "clk" 10 ns HIGH 50%;`
        let clock = head[period_at..]
            .split('"')
            .nth(1)
            .unwrap_or("")
            .to_string();
        let period = numbers(head[period_at..].split('"').nth(2).unwrap_or(""))
            .first()
            .copied();
        let minimum = block
            .lines()
            .find_map(|l| l.trim().strip_prefix("Minimum period is"))
            .and_then(|r| numbers(r).first().copied());
        let (Some(period), Some(minimum)) = (period, minimum) else {
            continue;
        };
        clocks.push(ClockTiming {
            clock: clock.clone(),
            achieved_mhz: 1e3 / minimum,
            constraint_mhz: 1e3 / period,
        });
        let field = |name: &str| {
            block
                .lines()
                .find_map(|l| l.trim().strip_prefix(name))
                .map(|r| r.trim().to_string())
        };
        if let (Some(src), Some(dst)) = (field("Source:"), field("Destination:")) {
            let delay = field("Data Path Delay:")
                .and_then(|d| numbers(&d).first().copied())
                .unwrap_or(minimum);
            paths.push(CriticalPath {
                clock,
                from: src.split_whitespace().next().unwrap_or("").to_string(),
                to: dst.split_whitespace().next().unwrap_or("").to_string(),
                delay_ns: delay,
                logic_ns: 0.0,
                routing_ns: 0.0,
                cells: 0,
            });
        }
    }
    (clocks, paths)
}

/// Vivado's `report_utilization`: the rows `| Name | Used | Fixed | [Prohibited |] Available | Util% |`.
pub fn parse_vivado_utilization(text: &str) -> Vec<Use> {
    text.lines()
        .filter_map(|l| {
            let cols: Vec<&str> = l.split('|').map(str::trim).collect();
            // Leading and trailing empty columns around the cells.
            if cols.len() < 6 {
                return None;
            }
            let name = cols[1].trim_end_matches('*').trim();
            let used = cols[2].parse::<u64>().ok()?;
            let available = cols[cols.len() - 3].parse::<u64>().ok()?;
            let wanted = [
                "Slice LUTs",
                "Slice Registers",
                "Block RAM Tile",
                "DSPs",
                "Bonded IOB",
            ];
            wanted.contains(&name).then(|| Use {
                resource: name.to_string(),
                used,
                available,
            })
        })
        .collect()
}

/// Vivado's `report_timing_summary`: per clock its period (Clock Summary)
/// and worst setup slack (Intra Clock Table); the first path's ends.
pub fn parse_vivado_timing(text: &str) -> (Vec<ClockTiming>, Vec<CriticalPath>) {
    let section = |title: &str| -> Vec<Vec<String>> {
        let Some(at) = text.find(title) else {
            return vec![];
        };
        text[at..]
            .lines()
            .skip(4) // title, underline, header, dashes
            .take_while(|l| !l.trim().is_empty())
            .map(|l| l.split_whitespace().map(str::to_string).collect())
            .collect()
    };
    let periods: Vec<(String, f64)> = section("Clock Summary")
        .into_iter()
        .filter_map(|row| {
            // `clk  {0.000 5.000}  10.000  100.000`
            let name = row.first()?.clone();
            let period = row.iter().rev().nth(1)?.parse::<f64>().ok()?;
            Some((name, period))
        })
        .collect();
    let mut clocks = vec![];
    for row in section("Intra Clock Table") {
        let (Some(name), Some(wns)) = (row.first(), row.get(1).and_then(|w| w.parse::<f64>().ok()))
        else {
            continue;
        };
        if let Some((_, period)) = periods.iter().find(|(n, _)| n == name) {
            clocks.push(ClockTiming {
                clock: name.clone(),
                achieved_mhz: 1e3 / (period - wns),
                constraint_mhz: 1e3 / period,
            });
        }
    }
    let mut paths = vec![];
    let field = |name: &str| {
        text.lines()
            .find_map(|l| l.trim().strip_prefix(name))
            .map(|r| r.trim().split_whitespace().next().unwrap_or("").to_string())
    };
    if let (Some(from), Some(to)) = (field("Source:"), field("Destination:")) {
        let clock = clocks.first().map_or(String::new(), |c| c.clock.clone());
        let delay = text
            .lines()
            .find_map(|l| l.trim().strip_prefix("Data Path Delay:"))
            .and_then(|r| numbers(r).first().copied())
            .unwrap_or(0.0);
        paths.push(CriticalPath {
            clock,
            from,
            to,
            delay_ns: delay,
            logic_ns: 0.0,
            routing_ns: 0.0,
            cells: 0,
        });
    }
    (clocks, paths)
}

/// Run the vendor script in `dir` (when the tool is there) and read its reports.
pub fn run_vendor(dir: &Path, board: &Board) -> Result<Summary> {
    let flow = Flow::of(board.family);
    let (tool, script) = match flow {
        Flow::Ise => ("xst", "build_ise.sh"),
        _ => ("vivado", "build_vivado.sh"),
    };
    if crate::flows::build::program_for(tool).is_none() && std::env::var_os("XILINX").is_none() {
        bail!(
            "board `{}` builds with {}, which is not on PATH here: perch gen wrote its files and \
             {script} in {}; run it where the tool is installed (perch build does, and reads its reports)",
            board.name,
            if flow == Flow::Ise { "ISE 14.7" } else { "Vivado" },
            dir.display()
        );
    }
    let mut cmd = Command::new("bash");
    cmd.arg(script).current_dir(dir);
    let done = tools::run_streaming(&mut cmd, script, None, VENDOR_LIMIT, |l| eprintln!("{l}"))
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    if !done.success() {
        bail!("{script} failed ({}):\n{}", done.status, done.stderr);
    }
    let read = |name: &str| {
        std::fs::read_to_string(dir.join(name)).with_context(|| format!("{script} wrote no {name}"))
    };
    let (utilisation, (clocks, critical_paths)) = match flow {
        Flow::Ise => (
            parse_mrp(&read("perch_top_map.mrp")?),
            parse_twr(&read("perch_top.twr")?),
        ),
        _ => (
            parse_vivado_utilization(&read("perch_top_utilization.rpt")?),
            parse_vivado_timing(&read("perch_top_timing.rpt")?),
        ),
    };
    if clocks.is_empty() {
        bail!(
            "no clock's timing found in the {tool} reports in {}",
            dir.display()
        );
    }
    Ok(Summary {
        board: board.name.clone(),
        device: format!("{}{} {}", board.part, board.speed, board.package),
        tool: tool.to_string(),
        seed: None,
        utilisation,
        clocks,
        critical_paths,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Written in the format of ISE 14.7's map report (MAP's Design Summary).
    const MRP: &str = "Design Summary
--------------
Number of errors:      0
Slice Logic Utilization:
  Number of Slice Registers:                10,717 out of  54,576   19%
  Number of Slice LUTs:                     17,507 out of  27,288   64%
  Number of RAMB16BWERs:                       101 out of     116   87%
  Number of DSP48A1s:                            0 out of      58    0%
";

    /// Written in the format of ISE 14.7's trce verbose report.
    const TWR: &str =
        "================================================================================
Timing constraint: TS_clk = PERIOD TIMEGRP \"clk\" 10 ns HIGH 50%;
For more information, see Period Analysis in the Timing Closure User Guide (UG612).

 123456 paths analyzed, 23456 endpoints analyzed, 3 failing endpoints
 3 timing errors detected. (3 setup errors, 0 hold errors, 0 component switching limit errors)
 Minimum period is  11.250ns.
--------------------------------------------------------------------------------

Paths for end point core/yaw/sum_31 (SLICE_X20Y40.CIN), 12 paths
--------------------------------------------------------------------------------
Slack (setup path):     -1.250ns (requirement - (data path - clock path skew + uncertainty))
  Source:               core/yaw/state_FSM_FFd2 (FF)
  Destination:          core/yaw/sum_31 (FF)
  Requirement:          10.000ns
  Data Path Delay:      11.200ns (Levels of Logic = 9)
================================================================================
Timing constraint: TS_cam_pclk = PERIOD TIMEGRP \"cam_pclk\" 40 ns HIGH 50%;

 2000 paths analyzed, 300 endpoints analyzed, 0 failing endpoints
 0 timing errors detected. (0 setup errors, 0 hold errors, 0 component switching limit errors)
 Minimum period is   8.100ns.
--------------------------------------------------------------------------------
";

    #[test]
    fn ise_reports_give_use_clocks_and_the_worst_path() {
        let uses = parse_mrp(MRP);
        assert_eq!(uses.len(), 4);
        assert_eq!(uses[1].resource, "Slice LUTs");
        assert_eq!((uses[1].used, uses[1].available), (17_507, 27_288));
        let (clocks, paths) = parse_twr(TWR);
        assert_eq!(clocks.len(), 2);
        assert_eq!(clocks[0].clock, "clk");
        assert!((clocks[0].achieved_mhz - 1e3 / 11.25).abs() < 1e-9);
        assert!(!clocks[0].meets() && clocks[1].meets());
        assert_eq!(paths.len(), 1);
        assert_eq!(paths[0].from, "core/yaw/state_FSM_FFd2");
        assert_eq!(paths[0].to, "core/yaw/sum_31");
        assert!((paths[0].delay_ns - 11.2).abs() < 1e-9);
    }

    /// Written in the format of Vivado 2023's report_utilization and
    /// report_timing_summary.
    const UTIL: &str = "1. Slice Logic
--------------
+----------------------------+-------+-------+------------+-----------+-------+
|          Site Type         |  Used | Fixed | Prohibited | Available | Util% |
+----------------------------+-------+-------+------------+-----------+-------+
| Slice LUTs*                | 17507 |     0 |          0 |     63400 | 27.61 |
| Slice Registers            | 10717 |     0 |          0 |    126800 |  8.45 |
+----------------------------+-------+-------+------------+-----------+-------+
";
    const TIMING: &str = "Clock Summary
-------------
Clock       Waveform(ns)         Period(ns)      Frequency(MHz)
-----       ------------         ----------      --------------
clk         {0.000 5.000}        10.000          100.000
cam_pclk    {0.000 20.000}       40.000          25.000

Intra Clock Table
-----------------
Clock             WNS(ns)      TNS(ns)  TNS Failing Endpoints  TNS Total Endpoints
-----             -------      -------  ---------------------  -------------------
clk                 0.512        0.000                      0                12345
cam_pclk           30.100        0.000                      0                 2000

Max Delay Paths
--------------------------------------------------------------------------------------
Slack (MET) :             0.512ns  (required time - arrival time)
  Source:                 core/front/slot_reg[2]/C
  Destination:            core/extractor/line_buffer_reg/D
  Data Path Delay:        9.300ns  (logic 2.100ns (22.581%)  route 7.200ns (77.419%))
";

    #[test]
    fn vivado_reports_give_use_clocks_and_the_worst_path() {
        let uses = parse_vivado_utilization(UTIL);
        assert_eq!(uses.len(), 2);
        assert_eq!((uses[0].used, uses[0].available), (17_507, 63_400));
        let (clocks, paths) = parse_vivado_timing(TIMING);
        assert_eq!(clocks.len(), 2);
        assert!((clocks[0].achieved_mhz - 1e3 / 9.488).abs() < 1e-9);
        assert!(clocks.iter().all(|c| c.meets()));
        assert_eq!(paths[0].from, "core/front/slot_reg[2]/C");
        assert!((paths[0].delay_ns - 9.3).abs() < 1e-9);
    }
}
