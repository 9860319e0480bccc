//! What a build measured, whichever tool measured it: utilisation against
//! the device, Fmax per clock against its constraint, each clock's critical
//! path, and the verdict. Each flow's report parser fills it.

use serde::Serialize;

/// One resource against the device.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Use {
    pub resource: String,
    pub used: u64,
    pub available: u64,
}

/// One clock domain's timing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClockTiming {
    /// The clock's net as the design names it (`sys_clk`, `cam_pclk`).
    pub clock: String,
    pub achieved_mhz: f64,
    pub constraint_mhz: f64,
}

impl ClockTiming {
    /// Setup slack of the worst path, ns (negative: failing).
    pub fn slack_ns(&self) -> f64 {
        1e3 / self.constraint_mhz - 1e3 / self.achieved_mhz
    }

    pub fn meets(&self) -> bool {
        self.achieved_mhz >= self.constraint_mhz
    }
}

/// A clock's critical path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CriticalPath {
    pub clock: String,
    /// The start and end cells, by instance path and register (`core.front.slot`).
    pub from: String,
    pub to: String,
    pub delay_ns: f64,
    pub logic_ns: f64,
    pub routing_ns: f64,
    /// Cells on the path (logic steps).
    pub cells: usize,
}

/// What a build measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub board: String,
    pub device: String,
    pub tool: String,
    pub seed: Option<u64>,
    pub utilisation: Vec<Use>,
    pub clocks: Vec<ClockTiming>,
    pub critical_paths: Vec<CriticalPath>,
}

impl Summary {
    /// The clocks that miss their constraint.
    pub fn failing(&self) -> Vec<&ClockTiming> {
        self.clocks.iter().filter(|c| !c.meets()).collect()
    }

    fn path_of(&self, clock: &str) -> Option<&CriticalPath> {
        self.critical_paths.iter().find(|p| p.clock == clock)
    }

    /// The verdict, one line per failing clock (empty when timing is met).
    pub fn timing_failures(&self) -> Vec<String> {
        self.failing()
            .iter()
            .map(|c| {
                let path = self.path_of(&c.clock).map_or(String::new(), |p| {
                    format!(
                        "; its critical path ({:.2} ns) runs from {} to {}",
                        p.delay_ns, p.from, p.to
                    )
                });
                format!(
                    "clock {} reaches {:.2} MHz against {:.2} MHz asked: slack {:.2} ns{path}",
                    c.clock,
                    c.achieved_mhz,
                    c.constraint_mhz,
                    c.slack_ns()
                )
            })
            .collect()
    }

    pub fn text(&self) -> String {
        let mut out = format!(
            "perch build: {} ({}), {}{}\n\nutilisation:\n",
            self.board,
            self.device,
            self.tool,
            self.seed
                .map_or(String::new(), |s| format!(", placer seed {s}"))
        );
        for u in &self.utilisation {
            out += &format!(
                "  {:<14} {:>7} of {:>7} ({:.1} %)\n",
                u.resource,
                u.used,
                u.available,
                100.0 * u.used as f64 / u.available.max(1) as f64
            );
        }
        out += "\nclocks:\n";
        for c in &self.clocks {
            out += &format!(
                "  {:<10} {:>8.2} MHz achieved, {:>7.2} MHz asked, slack {:>+7.2} ns  {}\n",
                c.clock,
                c.achieved_mhz,
                c.constraint_mhz,
                c.slack_ns(),
                if c.meets() { "met" } else { "FAILED" }
            );
        }
        for p in &self.critical_paths {
            out += &format!(
                "\ncritical path of {}: {:.2} ns ({:.2} ns logic, {:.2} ns routing, {} cells)\n  from {}\n  to   {}\n",
                p.clock, p.delay_ns, p.logic_ns, p.routing_ns, p.cells, p.from, p.to
            );
        }
        let failures = self.timing_failures();
        out += if failures.is_empty() {
            "\ntiming met on every clock\n".to_string()
        } else {
            format!("\ntiming FAILS:\n  {}\n", failures.join("\n  "))
        }
        .as_str();
        out
    }
}

/// The numbers after a label: `"  10,717 out of  54,576   19%"` → [10717, 54576, 19].
pub fn numbers(text: &str) -> Vec<f64> {
    text.split(|c: char| !(c.is_ascii_digit() || c == '.' || c == ',' || c == '-'))
        .filter_map(|w| w.replace(',', "").parse::<f64>().ok())
        .collect()
}
