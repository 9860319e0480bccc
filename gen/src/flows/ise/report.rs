//! ISE's reports read into the summary: the map report (`.mrp`, "Number
//! of ... out of ...") and the timing report (`.twr`, per PERIOD constraint
//! the "Minimum period" and the worst path's "Slack", "Source" and
//! "Destination"). Tested on report text written here in ISE 14.7's
//! documented formats, not on a real run: no vendor tool runs on this
//! project's machines.

use crate::flows::summary::{numbers, ClockTiming, CriticalPath, Use};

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
}
