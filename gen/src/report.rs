//! `perch report`: yosys `synth_xilinx -family xc6s` on the emitted Verilog,
//! resources against the XC6SLX45's capacity, and the longest register-to-
//! register path in LUT levels (yosys has no Spartan-6 timing model, so this
//! is a speed proxy, not a timing analysis).

use anyhow::{bail, Context, Result};
use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

/// XC6SLX45 capacity (DS160): LUT6, flip-flops, 18 Kb block RAMs (each
/// splits into two 9 Kb RAMB8BWER), DSP48A1 slices.
pub const XC6SLX45: Capacity = Capacity {
    luts: 27_288,
    ffs: 54_576,
    ramb16: 116,
    dsp: 58,
};

#[derive(Debug, Clone, Copy)]
pub struct Capacity {
    pub luts: u64,
    pub ffs: u64,
    pub ramb16: u64,
    pub dsp: u64,
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct Resources {
    pub luts: u64,
    pub ffs: u64,
    pub ramb16: u64,
    pub ramb8: u64,
    pub dsp: u64,
    /// Longest path between registers, in LUT levels (None when not measured).
    pub lut_levels: Option<u64>,
    pub cells: BTreeMap<String, u64>,
}

impl Resources {
    /// Block RAM in RAMB16 equivalents (two RAMB8 share one RAMB16 site).
    pub fn ramb16_equivalents(&self) -> f64 {
        self.ramb16 as f64 + self.ramb8 as f64 / 2.0
    }

    /// Problems that keep the design from fitting with the margins:
    /// 20 % of LUTs and flip-flops free, block RAM and DSP within the part.
    pub fn fit_problems(&self, cap: &Capacity) -> Vec<String> {
        let mut out = vec![];
        if self.luts * 5 > cap.luts * 4 {
            out.push(format!(
                "{} LUTs exceed 80 % of the {} available",
                self.luts, cap.luts
            ));
        }
        if self.ffs * 5 > cap.ffs * 4 {
            out.push(format!(
                "{} flip-flops exceed 80 % of the {} available",
                self.ffs, cap.ffs
            ));
        }
        if self.ramb16_equivalents() > cap.ramb16 as f64 {
            out.push(format!(
                "{} RAMB16 equivalents exceed the {} available",
                self.ramb16_equivalents(),
                cap.ramb16
            ));
        }
        if self.dsp > cap.dsp {
            out.push(format!(
                "{} DSP48A1 exceed the {} available",
                self.dsp, cap.dsp
            ));
        }
        out
    }
}

/// Cell counts from the last `stat` block of a yosys log (the whole design).
pub fn parse_stat(log: &str) -> Resources {
    let tail = log.rsplit("=== design hierarchy ===").next().unwrap_or(log);
    let mut cells: BTreeMap<String, u64> = BTreeMap::new();
    for line in tail.lines() {
        let mut parts = line.split_whitespace();
        if let (Some(name), Some(count), None) = (parts.next(), parts.next(), parts.next()) {
            if let Ok(n) = count.parse::<u64>() {
                if name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                    && name.chars().next().is_some_and(|c| c.is_ascii_uppercase())
                {
                    *cells.entry(name.to_string()).or_default() = n;
                }
            }
        }
    }
    let sum = |pred: &dyn Fn(&str) -> bool| {
        cells
            .iter()
            .filter(|(k, _)| pred(k))
            .map(|(_, v)| v)
            .sum::<u64>()
    };
    Resources {
        luts: sum(&|k| k.starts_with("LUT")),
        ffs: sum(&|k| k.starts_with("FD")),
        ramb16: sum(&|k| k == "RAMB16BWER"),
        ramb8: sum(&|k| k == "RAMB8BWER"),
        dsp: sum(&|k| k.starts_with("DSP48")),
        lut_levels: None,
        cells,
    }
}

/// Run yosys on `verilog` (top `perch_top`).
pub fn synthesize(verilog: &Path) -> Result<(Resources, String)> {
    let script = format!(
        "read_verilog {}; synth_xilinx -family xc6s -top perch_top; stat -top perch_top; check -assert",
        verilog.display()
    );
    let out = Command::new("yosys")
        .arg("-q")
        .arg("-p")
        .arg(&script)
        .arg("-l")
        .arg(verilog.with_extension("yosys.log"))
        .output()
        .context(
            "cannot run yosys: install it (apt-get install -y yosys; ./scripts/test-all.sh does)",
        )?;
    let log = std::fs::read_to_string(verilog.with_extension("yosys.log")).unwrap_or_default();
    if !out.status.success() {
        bail!(
            "yosys failed:\n{}{}",
            String::from_utf8_lossy(&out.stderr),
            log.lines().rev().take(20).collect::<Vec<_>>().join("\n")
        );
    }
    if log.contains("Latch inferred") || log.contains("$dlatch") {
        bail!(
            "yosys inferred a latch: see {}",
            verilog.with_extension("yosys.log").display()
        );
    }
    Ok((parse_stat(&log), log))
}

pub fn table(r: &Resources, cap: &Capacity) -> String {
    let pct = |used: f64, have: u64| 100.0 * used / have as f64;
    let mut out = String::from("| resource | used | XC6SLX45 | % |\n|---|---:|---:|---:|\n");
    out += &format!(
        "| LUTs (LUT1..LUT6) | {} | {} | {:.1} |\n",
        r.luts,
        cap.luts,
        pct(r.luts as f64, cap.luts)
    );
    out += &format!(
        "| flip-flops | {} | {} | {:.1} |\n",
        r.ffs,
        cap.ffs,
        pct(r.ffs as f64, cap.ffs)
    );
    out += &format!("| RAMB16BWER | {} | {} | |\n", r.ramb16, cap.ramb16);
    out += &format!("| RAMB8BWER | {} | {} | |\n", r.ramb8, 2 * cap.ramb16);
    out += &format!(
        "| block RAM (RAMB16 equivalents) | {} | {} | {:.1} |\n",
        r.ramb16_equivalents(),
        cap.ramb16,
        pct(r.ramb16_equivalents(), cap.ramb16)
    );
    out += &format!(
        "| DSP48A1 | {} | {} | {:.1} |\n",
        r.dsp,
        cap.dsp,
        pct(r.dsp as f64, cap.dsp)
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stat_totals_are_read_from_the_hierarchy_section() {
        let log = "=== perch_bank ===\n     LUT6   9\n=== design hierarchy ===\n   perch_top 1\n   Number of cells: 10\n     FDRE 120\n     FDSE 3\n     LUT2 10\n     LUT6 40\n     RAMB8BWER 202\n     RAMB16BWER 2\n     DSP48A1 1\n";
        let r = parse_stat(log);
        assert_eq!(
            (r.luts, r.ffs, r.ramb8, r.ramb16, r.dsp),
            (50, 123, 202, 2, 1)
        );
        assert_eq!(r.ramb16_equivalents(), 103.0);
        assert!(r.fit_problems(&XC6SLX45).is_empty());
        let big = Resources {
            luts: 25_000,
            ramb8: 240,
            ..r
        };
        let problems = big.fit_problems(&XC6SLX45).join("\n");
        assert!(
            problems.contains("LUTs exceed 80 %") && problems.contains("RAMB16 equivalents exceed"),
            "{problems}"
        );
    }
}
