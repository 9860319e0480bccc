//! `perch report`: yosys `synth_xilinx` on the emitted Verilog, resources
//! against the part's capacity (yosys has no Spartan-6 timing model, so no
//! timing analysis here), and `estimate`, the synthesis-free estimate `perch
//! gen` checks before writing anything.

use crate::base::tools::{self, Tool};
use crate::flows::lut_levels;
use crate::fpga::family::Family;
use crate::fpga::parts::Capacity;
use anyhow::{bail, Context, Result};
use perch_hdl::Params;
use std::collections::BTreeMap;
use std::path::Path;
use std::time::Duration;

/// How long yosys may take on the whole chip (about 40 s at the default).
const YOSYS_LIMIT: Duration = Duration::from_secs(900);

/// ECP5 logic cells per LUT6 of `estimate`: 37,079 TRELLIS_COMB (nextpnr,
/// the default chip on the ULX3S) against 19,431 LUT6 (`synth_xilinx
/// -family xc6s`), measured once (issue 23).
const LUT4_PER_LUT6: f64 = 1.91;
/// ECP5 flip-flops per Spartan-6 flip-flop for the same chip (19,741
/// against about 16,600).
const ECP5_FFS_PER_XC6S: f64 = 1.19;

/// `estimate` in the part's own LUTs (LUT4 on ECP5).
pub fn estimate_for(p: &Params, cap: &Capacity) -> Resources {
    let mut r = estimate(p);
    if cap.is_ecp5() {
        r.luts = (r.luts as f64 * LUT4_PER_LUT6).round() as u64;
        r.ffs = (r.ffs as f64 * ECP5_FFS_PER_XC6S).round() as u64;
    }
    r
}

/// The resources of a configuration without synthesis: straight lines in
/// K/2 (the number of pipeline slices, one 18 Kb RAM each) fitted by least
/// squares to `perch report` (yosys synth_xilinx -family xc6s) at ε = 2^-4,
/// 2^-5, 2^-6 (K/2 = 26, 51, 101): 6,291 / 9,261 / 15,274 LUTs and 3,769 /
/// 5,394 / 8,644 flip-flops, which the lines meet within 0.3 %. The other
/// parameters change only a few register widths. On 7-series parts the same
/// numbers stand in (LUT6 fabric too). The bring-up blocks (camera setup,
/// telemetry, video syncs), which do not grow with K, add 855 LUTs and 291
/// flip-flops (measured at the default on the Atlys when they came: 16,129
/// and 8,935; after the sync's whole-line check 15,869 and 8,949, yosys's
/// mapping varying by a few hundred LUTs). Otsu's unit adds 1,500 LUTs,
/// 1,694 flip-flops and a RAMB8BWER (the default on the Atlys: 17,507 and
/// 10,717 against 15,995 and 9,023 with `binarize.mode = "static"`, where
/// synthesis removes the unit); its second best split and contrast guard
/// (issue 35's hybrid threshold) 795 LUTs and 920 flip-flops more (21,080
/// and 18,025 at the default against 20,285 and 17,105). Issue 23's
/// pipeline registers (the banks' registered read data, forwarding and
/// write stages, chiefly) add 21 LUTs
/// and 59 flip-flops per slice: 18,242 LUTs and 14,925 flip-flops for the
/// PID chip in static mode, 19,431 LUTs at the default, against 16,140,
/// 8,935 and 17,640 before. `gen/tests/report.rs` holds the estimate to
/// within 5 % of yosys at the default configuration. A lens (issue 39)
/// adds two lens units, the binarizer's and the overlay's, and the
/// overlay's marks: 3,138 LUTs, 2,173 flip-flops, each unit's table of
/// steps in RAMB8BWERs of 9 Kb, the marks' line buffer in a RAMB16BWER and
/// their four products in DSP48A1s (the barrel lens of `perch_sim::lensed`
/// on a 16 px grid, `perch report`'s table of the lens's share: 24,304
/// LUTs and 20,781 flip-flops against 21,166 and 18,608, nine RAMB8BWER a
/// unit for 1,230 words of 64 bits; the
/// binarizer's unit alone was 1,461 LUTs and 1,106 flip-flops).
pub fn estimate(p: &Params) -> Resources {
    let h = p.half_angles() as u64;
    // Otsu's unit (issue 16): its multipliers and registers, the histogram.
    let otsu = p.binarize.mode == perch_hdl::ThresholdMode::Otsu;
    let lens = !p.lens.is_none();
    let (cols, rows) = p.lens_grid_size();
    let steps_bits = ((rows - 1) * cols * 2 * perch_hdl::LENS_R_BITS) as u64;
    Resources {
        luts: 3_165
            + 855
            + (120 + 21) * h
            + if otsu { 1_500 + 795 } else { 0 }
            + 3_138 * lens as u64,
        ffs: 2_079 + 291 + (65 + 59) * h + if otsu { 1_694 + 920 } else { 0 } + 2_173 * lens as u64,
        ramb16: h + lens as u64,
        ramb8: otsu as u64
            + if lens {
                2 * steps_bits.div_ceil(9 * 1024)
            } else {
                0
            },
        dsp: 4 * lens as u64,
        ..Default::default()
    }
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
    /// The LUTs of that path, first to last (yosys's flattened cell names).
    pub lut_path: Vec<String>,
    /// The deepest path ending in each block, deepest first.
    pub block_levels: Vec<(String, u64)>,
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
                "{} LUTs exceed 80 % ({}) of the {} available",
                self.luts,
                cap.luts * 4 / 5,
                cap.luts
            ));
        }
        if self.ffs * 5 > cap.ffs * 4 {
            out.push(format!(
                "{} flip-flops exceed 80 % ({}) of the {} available",
                self.ffs,
                cap.ffs * 4 / 5,
                cap.ffs
            ));
        }
        if self.ramb16_equivalents() > cap.ramb16 as f64 {
            out.push(format!(
                "{} 18 Kb block RAMs exceed the {} available",
                self.ramb16_equivalents(),
                cap.ramb16
            ));
        }
        if self.dsp > cap.dsp {
            out.push(format!(
                "{} {} exceed the {} available",
                self.dsp, cap.dsp_cell, cap.dsp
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
        // ECP5: a carry cell (CCU2C) is two LUT4s.
        luts: sum(&|k| k.starts_with("LUT")) + 2 * sum(&|k| k == "CCU2C"),
        ffs: sum(&|k| k.starts_with("FD") || k == "TRELLIS_FF"),
        ramb16: sum(&|k| k == "RAMB16BWER" || k == "RAMB18E1" || k == "DP16KD")
            + 2 * sum(&|k| k == "RAMB36E1"),
        ramb8: sum(&|k| k == "RAMB8BWER"),
        dsp: sum(&|k| k.starts_with("DSP48") || k == "MULT18X18D"),
        lut_levels: None,
        lut_path: vec![],
        block_levels: vec![],
        cells,
    }
}

/// The cells yosys maps one module to (`verilog`'s module `top`) for a
/// family, from its `stat`.
pub fn synthesize_block(verilog: &str, top: &str, family: Family) -> Result<Resources> {
    let dir = tempfile::tempdir()?;
    let file = dir.path().join("block.v");
    std::fs::write(&file, verilog)?;
    let script = format!(
        "read_verilog {}; {}; stat",
        file.display(),
        family.synth_command(top)
    );
    let out = tools::run(Tool::Yosys, &["-p", &script], dir.path(), YOSYS_LIMIT)?;
    if !out.success() {
        bail!("yosys failed:\n{}", out.text());
    }
    Ok(parse_stat(&out.stdout))
}

/// Run yosys on `verilog` (top `perch_top`) for `cap`'s family: resources,
/// the longest register-to-register path in LUT levels, and the log.
pub fn synthesize(verilog: &Path, cap: &Capacity) -> Result<(Resources, String)> {
    let log_path = verilog.with_extension("yosys.log");
    let json_path = verilog.with_extension("json");
    // `flatten` after mapping (cheap, unlike flattening before synthesis) so
    // that paths can be followed across module boundaries.
    let script = format!(
        "read_verilog {}; {}; stat -top perch_top; check -assert; flatten; write_json {}",
        verilog.display(),
        cap.family.synth_command("perch_top"),
        json_path.display()
    );
    let out = tools::run(
        Tool::Yosys,
        &["-q", "-p", &script, "-l", &log_path.display().to_string()],
        Path::new("."),
        YOSYS_LIMIT,
    )?;
    let log = std::fs::read_to_string(&log_path).unwrap_or_default();
    if !out.success() {
        bail!(
            "yosys failed:\n{}{}",
            out.stderr,
            log.lines().rev().take(20).collect::<Vec<_>>().join("\n")
        );
    }
    if log.contains("Latch inferred") || log.contains("$dlatch") {
        bail!("yosys inferred a latch: see {}", log_path.display());
    }
    let mut res = parse_stat(&log);
    let json = std::fs::read_to_string(&json_path)
        .with_context(|| format!("cannot read {}", json_path.display()))?;
    if cap.is_ecp5() {
        // The placed timing is nextpnr's (`perch build`); no proxy here.
        return Ok((res, log));
    }
    let paths = lut_levels::paths(&json, "perch_top")?;
    res.lut_levels = Some(paths.levels);
    res.lut_path = paths.cells;
    res.block_levels = paths.per_block;
    Ok((res, log))
}

pub fn table(r: &Resources, cap: &Capacity) -> String {
    let pct = |used: f64, have: u64| 100.0 * used / have as f64;
    let mut out = format!(
        "| resource | used | {} | % |\n|---|---:|---:|---:|\n",
        cap.device
    );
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
    out += &format!(
        "| {} | {} | {} | |\n",
        cap.bram18_cell, r.ramb16, cap.ramb16
    );
    if cap.family == Family::Spartan6 {
        out += &format!("| RAMB8BWER | {} | {} | |\n", r.ramb8, 2 * cap.ramb16);
    }
    out += &format!(
        "| block RAM (18 Kb equivalents) | {} | {} | {:.1} |\n",
        r.ramb16_equivalents(),
        cap.ramb16,
        pct(r.ramb16_equivalents(), cap.ramb16)
    );
    out += &format!(
        "| {} | {} | {} | {:.1} |\n",
        cap.dsp_cell,
        r.dsp,
        cap.dsp,
        pct(r.dsp as f64, cap.dsp)
    );
    if let Some(levels) = r.lut_levels {
        out += &format!(
            "\nLongest register-to-register path: {levels} cells deep (LUTs, carry and \
             wide-multiplexer cells; a speed proxy: yosys has no {} timing model, the \
             vendor's timing report decides).\n",
            cap.device
        );
        if let (Some(first), Some(last)) = (r.lut_path.first(), r.lut_path.last()) {
            out += &format!(
                "It runs from block {} to block {}. Deepest path into each block:\n",
                lut_levels::block_of(first),
                lut_levels::block_of(last)
            );
            for (block, levels) in r.block_levels.iter().take(8) {
                out += &format!("  {levels:>3}  {block}\n");
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fpga::parts::XC6SLX45;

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
        // The estimate meets the synthesized default within 1 %: see gen/tests/report.rs.
        let e = estimate(&Params::default());
        assert_eq!((e.ramb16, e.dsp), (101, 0));
        // A lens: two units, each with its table of 1,230 steps, and the
        // overlay's marks (a line buffer, four products).
        let lensed = estimate(&perch_sim::lensed::wide_lenses()[0].1);
        assert_eq!(
            (lensed.dsp, lensed.ramb8 - e.ramb8, lensed.ramb16 - e.ramb16),
            (4, 18, 1)
        );
        assert_eq!((lensed.luts - e.luts, lensed.ffs - e.ffs), (3_138, 2_173));
        let big = Resources {
            luts: 25_000,
            ramb8: 240,
            ..r
        };
        let problems = big.fit_problems(&XC6SLX45).join("\n");
        assert!(
            problems.contains("25000 LUTs exceed 80 % (21830) of the 27288 available")
                && problems.contains("122 18 Kb block RAMs exceed the 116 available"),
            "{problems}"
        );
    }
}
