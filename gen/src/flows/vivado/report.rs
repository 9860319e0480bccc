//! Vivado's reports read into the summary: the `report_utilization` table
//! and `report_timing_summary` (Clock Summary, Intra Clock Table, the worst
//! path's Source and Destination). Tested on report text written here in
//! Vivado's documented formats, not on a real run.

use crate::flows::summary::{numbers, ClockTiming, CriticalPath, Use};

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

#[cfg(test)]
mod tests {
    use super::*;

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
