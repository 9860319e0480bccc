//! `perch_xclk`: the camera's XCLK, made from the system clock by the
//! family's clock primitive and forwarded to the pin through a DDR output
//! register (a clock net never drives a pin directly): on Spartan-6 a
//! DCM_SP's CLKFX (M/D) on a BUFG into an ODDR2 (UG382, UG381); on
//! 7-series an MMCME2_BASE's CLKOUT0 on a BUFG into an ODDR (UG472, UG471).
//! On ECP5 the board's oscillator feeds an EHXPLLL that makes both the
//! system clock (CLKOP, also its feedback) and XCLK (CLKOS, into an
//! ODDRX1F) (FPGA-TN-02200 sysCLOCK, FPGA-TN-02035 sysIO).
//! `models()` are small behavioural models of those primitives for
//! simulation (frequency and lock only), written for perch: not the vendors'.

use crate::boards::board::Family;

/// How XCLK is made from the system clock.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum XclkPlan {
    /// DCM_SP: CLKFX = CLKIN x multiply / divide.
    Dcm { multiply: u32, divide: u32 },
    /// MMCME2_BASE: VCO = CLKIN x multiply / divide, CLKOUT0 = VCO / out_divide.
    Mmcm {
        multiply: u32,
        divide: u32,
        out_divide: u32,
    },
    /// EHXPLLL, fed back from CLKOP: CLKOP = CLKI x clkfb_div / clki_div
    /// (the system clock), VCO = CLKOP x clkop_div, CLKOS = VCO / clkos_div.
    Pll {
        clki_div: u32,
        clkfb_div: u32,
        clkop_div: u32,
        clkos_div: u32,
    },
}

// Spartan-6 DCM_SP frequency synthesis (DS162): M 2..=32, D 1..=32,
// CLKIN 0.5..=375 MHz, CLKFX 5..=375 MHz (speed grade -3; -2 reaches 333).
const DCM_FX_MIN_HZ: u64 = 5_000_000;
const DCM_FX_MAX_HZ: u64 = 333_000_000;
// 7-series MMCM (DS181, speed grade -1): VCO 600..=1200 MHz, PFD 10..=450 MHz,
// M 2..=64, D 1..=106, O 1..=128.
const VCO_MIN_HZ: u64 = 600_000_000;
const VCO_MAX_HZ: u64 = 1_200_000_000;
const PFD_MIN_HZ: u64 = 10_000_000;
const PFD_MAX_HZ: u64 = 450_000_000;

// ECP5 EHXPLLL (FPGA-DS-02012, sysCLOCK PLL timing): CLKI 8..=400 MHz,
// PFD 3.125..=400 MHz, VCO 400..=800 MHz, outputs 3.125..=400 MHz, every
// divider 1..=128.
const PLL_IN_MIN_HZ: u64 = 8_000_000;
const PLL_IN_MAX_HZ: u64 = 400_000_000;
const PLL_PFD_MIN_HZ: u64 = 3_125_000;
const PLL_VCO_MIN_HZ: u64 = 400_000_000;
const PLL_VCO_MAX_HZ: u64 = 800_000_000;
const PLL_OUT_MIN_HZ: u64 = 3_125_000;
const PLL_OUT_MAX_HZ: u64 = 400_000_000;

/// The frequencies an EHXPLLL output can run at (Hz).
pub const PLL_OUTPUT_HZ: std::ops::RangeInclusive<u64> = PLL_OUT_MIN_HZ..=PLL_OUT_MAX_HZ;
const PLL_DIV_MAX: u64 = 128;

pub use perch_hdl::params::dcm_ratio;

/// Whether the family's clock primitive makes the system clock too (from
/// the board's oscillator), not only XCLK from it.
pub fn makes_system_clock(family: Family) -> bool {
    family == Family::Ecp5
}

/// Whether the plan's primitive makes the system clock (`sys_clk`).
pub fn makes_system_clock_plan(plan: XclkPlan) -> bool {
    matches!(plan, XclkPlan::Pll { .. })
}

/// EHXPLLL dividers making `system_hz` and `xclk_hz` exactly from `input_hz`.
fn pll_plan(input_hz: u64, system_hz: u64, xclk_hz: u64) -> Result<XclkPlan, String> {
    let out_range = PLL_OUT_MIN_HZ..=PLL_OUT_MAX_HZ;
    if !(PLL_IN_MIN_HZ..=PLL_IN_MAX_HZ).contains(&input_hz) {
        return Err(format!(
            "the oscillator ({input_hz} Hz) is outside an ECP5 EHXPLLL's input range ({PLL_IN_MIN_HZ}..={PLL_IN_MAX_HZ} Hz)"
        ));
    }
    for (name, hz) in [("clock.system_hz", system_hz), ("camera.xclk_hz", xclk_hz)] {
        if !out_range.contains(&hz) {
            return Err(format!(
                "{name} = {hz}: an ECP5 EHXPLLL's outputs run at {PLL_OUT_MIN_HZ}..={PLL_OUT_MAX_HZ} Hz"
            ));
        }
    }
    for clki_div in 1..=PLL_DIV_MAX {
        if input_hz < PLL_PFD_MIN_HZ * clki_div || (system_hz * clki_div) % input_hz != 0 {
            continue;
        }
        let clkfb_div = system_hz * clki_div / input_hz;
        if !(1..=PLL_DIV_MAX).contains(&clkfb_div) {
            continue;
        }
        // The highest VCO first (less jitter).
        for clkop_div in (1..=PLL_DIV_MAX).rev() {
            let vco = system_hz * clkop_div;
            if !(PLL_VCO_MIN_HZ..=PLL_VCO_MAX_HZ).contains(&vco) || vco % xclk_hz != 0 {
                continue;
            }
            let clkos_div = vco / xclk_hz;
            if (1..=PLL_DIV_MAX).contains(&clkos_div) {
                return Ok(XclkPlan::Pll {
                    clki_div: clki_div as u32,
                    clkfb_div: clkfb_div as u32,
                    clkop_div: clkop_div as u32,
                    clkos_div: clkos_div as u32,
                });
            }
        }
    }
    Err(format!(
        "no ECP5 EHXPLLL setting (integer dividers 1..=128, VCO {PLL_VCO_MIN_HZ}..={PLL_VCO_MAX_HZ} Hz) makes both clock.system_hz = {system_hz} and camera.xclk_hz = {xclk_hz} exactly from the {input_hz} Hz oscillator"
    ))
}

/// The plan for `family`, or why none exists (naming the value that cannot
/// be made). `input_hz` is the clock the primitive is fed: the system clock
/// itself on Spartan-6 and 7-series, the board's oscillator on ECP5.
pub fn plan(
    family: Family,
    input_hz: u32,
    system_hz: u32,
    xclk_hz: u32,
) -> Result<XclkPlan, String> {
    let (sys, want) = (system_hz as u64, xclk_hz as u64);
    match family {
        Family::Ecp5 => pll_plan(input_hz as u64, sys, want),
        Family::Spartan6 => {
            let Some((m, d)) = dcm_ratio(sys, want) else {
                return Err(format!(
                    "camera.xclk_hz = {xclk_hz}: no DCM_SP ratio M/D (M 2..=32, D 1..=32) makes it exactly from clock.system_hz = {system_hz}"
                ));
            };
            if !(DCM_FX_MIN_HZ..=DCM_FX_MAX_HZ).contains(&want) {
                return Err(format!(
                    "camera.xclk_hz = {xclk_hz}: a Spartan-6 DCM_SP's CLKFX runs at {DCM_FX_MIN_HZ}..={DCM_FX_MAX_HZ} Hz"
                ));
            }
            Ok(XclkPlan::Dcm {
                multiply: m,
                divide: d,
            })
        }
        Family::Artix7 => {
            for divide in 1..=106u64 {
                if !(PFD_MIN_HZ..=PFD_MAX_HZ).contains(&(sys / divide)) || sys % divide != 0 {
                    continue;
                }
                for multiply in 2..=64u64 {
                    let vco = sys * multiply / divide;
                    if !(VCO_MIN_HZ..=VCO_MAX_HZ).contains(&vco) || vco % want != 0 {
                        continue;
                    }
                    let out = vco / want;
                    if (1..=128).contains(&out) {
                        return Ok(XclkPlan::Mmcm {
                            multiply: multiply as u32,
                            divide: divide as u32,
                            out_divide: out as u32,
                        });
                    }
                }
            }
            Err(format!(
                "camera.xclk_hz = {xclk_hz}: no MMCME2_BASE setting (VCO 600..=1200 MHz, integer M, D, O) makes it exactly from clock.system_hz = {system_hz}"
            ))
        }
    }
}

/// The Spartan-6 plan for a system clock slower than the oscillator, should
/// ISE's report show the chip failing at the oscillator's frequency (not
/// built: the Atlys's core runs from its oscillator): a DCM_SP's CLKFX
/// making the fastest clock at most `at_most_hz` from `oscillator_hz`, from
/// which XCLK's own DCM_SP still makes `xclk_hz` exactly. `(M, D, Hz)`.
pub fn dcm_system_clock_plan(
    oscillator_hz: u64,
    at_most_hz: u64,
    xclk_hz: u64,
) -> Option<(u32, u32, u64)> {
    (1..=32u32)
        .flat_map(|d| (2..=32u32).map(move |m| (m, d)))
        .filter(|&(m, d)| (oscillator_hz * m as u64) % d as u64 == 0)
        .map(|(m, d)| (m, d, oscillator_hz * m as u64 / d as u64))
        .filter(|&(_, _, hz)| {
            hz <= at_most_hz
                && (DCM_FX_MIN_HZ..=DCM_FX_MAX_HZ).contains(&hz)
                && dcm_ratio(hz, xclk_hz).is_some()
        })
        .max_by_key(|&(m, d, hz)| (hz, std::cmp::Reverse(d), std::cmp::Reverse(m)))
}

/// The clock input's period in ns, as the primitives' attribute wants it.
fn period_ns(system_hz: u32) -> String {
    format!("{:.3}", 1e9 / system_hz as f64)
}

/// The `perch_xclk` module: `clk` in, `xclk` (the pin) and `locked` out,
/// and on ECP5 `sys_clk`, the system clock. `input_hz` is `clk`'s frequency.
pub fn module(plan: XclkPlan, input_hz: u32) -> String {
    let p = period_ns(input_hz);
    let body = match plan {
        XclkPlan::Pll {
            clki_div,
            clkfb_div,
            clkop_div,
            clkos_div,
        } => return pll_module(input_hz, clki_div, clkfb_div, clkop_div, clkos_div),
        XclkPlan::Dcm { multiply, divide } => format!(
            "    // DCM_SP frequency synthesis: CLKFX = clk x {multiply} / {divide}.\n\
             \x20   wire fx, fx_g;\n\
             \x20   DCM_SP #(.CLKFX_MULTIPLY({multiply}), .CLKFX_DIVIDE({divide}), .CLKIN_PERIOD({p}), .CLK_FEEDBACK(\"NONE\")) dcm (\n\
             \x20       .CLKIN(clk), .CLKFB(1'b0), .RST(1'b0), .PSEN(1'b0), .PSCLK(1'b0), .PSINCDEC(1'b0), .DSSEN(1'b0),\n\
             \x20       .CLKFX(fx), .LOCKED(locked));\n\
             \x20   BUFG fx_buf(.I(fx), .O(fx_g));\n\
             \x20   // Forwarded: 1 on the rising edge, 0 on the falling one.\n\
             \x20   ODDR2 #(.DDR_ALIGNMENT(\"NONE\"), .INIT(1'b0), .SRTYPE(\"SYNC\")) forward (\n\
             \x20       .Q(xclk), .C0(fx_g), .C1(~fx_g), .CE(1'b1), .D0(1'b1), .D1(1'b0), .R(1'b0), .S(1'b0));\n"
        ),
        XclkPlan::Mmcm {
            multiply,
            divide,
            out_divide,
        } => format!(
            "    // MMCM: VCO = clk x {multiply} / {divide}, CLKOUT0 = VCO / {out_divide}.\n\
             \x20   wire fb, out0, out0_g;\n\
             \x20   MMCME2_BASE #(.CLKIN1_PERIOD({p}), .CLKFBOUT_MULT_F({multiply}.0), .DIVCLK_DIVIDE({divide}), .CLKOUT0_DIVIDE_F({out_divide}.0)) mmcm (\n\
             \x20       .CLKIN1(clk), .CLKFBIN(fb), .CLKFBOUT(fb), .CLKOUT0(out0), .LOCKED(locked), .PWRDWN(1'b0), .RST(1'b0));\n\
             \x20   BUFG out_buf(.I(out0), .O(out0_g));\n\
             \x20   // Forwarded: 1 on the rising edge, 0 on the falling one.\n\
             \x20   ODDR #(.DDR_CLK_EDGE(\"OPPOSITE_EDGE\"), .INIT(1'b0), .SRTYPE(\"SYNC\")) forward (\n\
             \x20       .Q(xclk), .C(out0_g), .CE(1'b1), .D1(1'b1), .D2(1'b0), .R(1'b0), .S(1'b0));\n"
        ),
    };
    format!(
        "// The camera's XCLK from the system clock (the family's clock primitive).\n\
         module perch_xclk(\n    input wire clk,\n    output wire xclk,\n    output wire locked\n);\n{body}endmodule\n"
    )
}

/// ECP5: one EHXPLLL makes the system clock (CLKOP, fed back) and XCLK
/// (CLKOS, forwarded through an ODDRX1F). The phase settings are the
/// dividers less one, as Lattice's tools and `ecppll` write them.
fn pll_module(
    input_hz: u32,
    clki_div: u32,
    clkfb_div: u32,
    clkop_div: u32,
    clkos_div: u32,
) -> String {
    let mhz = |hz: f64| format!("{:.6}", hz / 1e6);
    let sys = input_hz as f64 * clkfb_div as f64 / clki_div as f64;
    let xclk = sys * clkop_div as f64 / clkos_div as f64;
    format!(
        "// The system clock and the camera's XCLK from the board's oscillator (ECP5 EHXPLLL).\n\
         module perch_xclk(\n    input wire clk,\n    output wire sys_clk,\n    output wire xclk,\n    output wire locked\n);\n\
         \x20   // CLKOP = clk x {clkfb_div} / {clki_div} = {sys_mhz} MHz (VCO {vco_mhz} MHz), CLKOS = VCO / {clkos_div} = {xclk_mhz} MHz.\n\
         \x20   wire xclk_pll;\n\
         \x20   (* FREQUENCY_PIN_CLKI=\"{in_mhz}\", FREQUENCY_PIN_CLKOP=\"{sys_mhz}\", FREQUENCY_PIN_CLKOS=\"{xclk_mhz}\", ICP_CURRENT=\"12\", LPF_RESISTOR=\"8\", MFG_ENABLE_FILTEROPAMP=\"1\", MFG_GMCREF_SEL=\"2\" *)\n\
         \x20   EHXPLLL #(.PLLRST_ENA(\"DISABLED\"), .INTFB_WAKE(\"DISABLED\"), .STDBY_ENABLE(\"DISABLED\"), .DPHASE_SOURCE(\"DISABLED\"),\n\
         \x20       .OUTDIVIDER_MUXA(\"DIVA\"), .OUTDIVIDER_MUXB(\"DIVB\"), .OUTDIVIDER_MUXC(\"DIVC\"), .OUTDIVIDER_MUXD(\"DIVD\"),\n\
         \x20       .CLKI_DIV({clki_div}), .CLKFB_DIV({clkfb_div}), .FEEDBK_PATH(\"CLKOP\"),\n\
         \x20       .CLKOP_ENABLE(\"ENABLED\"), .CLKOP_DIV({clkop_div}), .CLKOP_CPHASE({op_phase}), .CLKOP_FPHASE(0),\n\
         \x20       .CLKOS_ENABLE(\"ENABLED\"), .CLKOS_DIV({clkos_div}), .CLKOS_CPHASE({os_phase}), .CLKOS_FPHASE(0)) pll (\n\
         \x20       .RST(1'b0), .STDBY(1'b0), .CLKI(clk), .CLKFB(sys_clk), .CLKOP(sys_clk), .CLKOS(xclk_pll),\n\
         \x20       .PHASESEL0(1'b0), .PHASESEL1(1'b0), .PHASEDIR(1'b1), .PHASESTEP(1'b1), .PHASELOADREG(1'b1),\n\
         \x20       .PLLWAKESYNC(1'b0), .ENCLKOP(1'b0), .LOCK(locked));\n\
         \x20   // Forwarded: 1 on the rising edge, 0 on the falling one.\n\
         \x20   ODDRX1F forward(.SCLK(xclk_pll), .RST(1'b0), .D0(1'b1), .D1(1'b0), .Q(xclk));\n\
         endmodule\n",
        in_mhz = mhz(input_hz as f64),
        sys_mhz = mhz(sys),
        xclk_mhz = mhz(xclk),
        vco_mhz = mhz(sys * clkop_div as f64),
        op_phase = clkop_div - 1,
        os_phase = clkos_div - 1,
    )
}

/// The frequency of the clock a plan's primitive is fed: the system clock,
/// or on ECP5 the oscillator (CLKOP = CLKI x CLKFB_DIV / CLKI_DIV).
pub fn input_hz(plan: XclkPlan, system_hz: u32) -> u32 {
    match plan {
        XclkPlan::Pll {
            clki_div,
            clkfb_div,
            ..
        } => (system_hz as u64 * clki_div as u64 / clkfb_div as u64) as u32,
        _ => system_hz,
    }
}

/// The XCLK frequency a plan makes from its input (the system clock, or on
/// ECP5 the oscillator).
pub fn plan_hz(plan: XclkPlan, input_hz: u32) -> f64 {
    let sys = input_hz as f64;
    match plan {
        XclkPlan::Pll {
            clki_div,
            clkfb_div,
            clkop_div,
            clkos_div,
        } => sys * clkfb_div as f64 / clki_div as f64 * clkop_div as f64 / clkos_div as f64,
        XclkPlan::Dcm { multiply, divide } => sys * multiply as f64 / divide as f64,
        XclkPlan::Mmcm {
            multiply,
            divide,
            out_divide,
        } => sys * multiply as f64 / divide as f64 / out_divide as f64,
    }
}

/// Behavioural models of DCM_SP, MMCME2_BASE, ODDR2, ODDR, EHXPLLL, ODDRX1F and (with
/// `with_bufg`; yosys's cells_sim.v has its own) BUFG, for simulation only.
pub fn models(with_bufg: bool) -> String {
    let bufg = if with_bufg { BUFG_MODEL } else { "" };
    format!("{bufg}{XILINX_CLOCK_MODELS}\n{ECP5_MODELS}")
}

/// BUFG as a wire (the clock buffer has no behaviour to model).
const BUFG_MODEL: &str = "// verilator lint_off DECLFILENAME\n\
    module BUFG(input wire I, output wire O);\n    assign O = I;\nendmodule\n\
    // verilator lint_on DECLFILENAME\n\n";

/// The Xilinx primitives' simulation models (DCM_SP, MMCME2_BASE, ODDR2, ODDR).
pub const XILINX_CLOCK_MODELS: &str = include_str!("xilinx_clocks.v");

/// The ECP5 primitives' simulation models (EHXPLLL, ODDRX1F).
pub const ECP5_MODELS: &str = include_str!("ecp5_models.v");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_slower_atlys_clock_is_planned_from_its_oscillator() {
        // ISE at 87 MHz: 100 MHz x 21/25 = 84 MHz, from which XCLK's DCM
        // makes 24 MHz (M/D = 2/7); 85 and 86 MHz are not such ratios.
        assert_eq!(
            dcm_system_clock_plan(100_000_000, 87_000_000, 24_000_000),
            Some((21, 25, 84_000_000))
        );
        assert_eq!(
            dcm_system_clock_plan(100_000_000, 80_000_000, 24_000_000),
            Some((4, 5, 80_000_000))
        );
        assert_eq!(
            dcm_system_clock_plan(100_000_000, 4_000_000, 24_000_000),
            None
        );
    }

    #[test]
    fn the_default_xclk_is_exact_on_both_families() {
        let s6 = plan(Family::Spartan6, 100_000_000, 100_000_000, 24_000_000).unwrap();
        assert_eq!(
            s6,
            XclkPlan::Dcm {
                multiply: 6,
                divide: 25
            }
        );
        assert_eq!(plan_hz(s6, 100_000_000), 24e6);
        let a7 = plan(Family::Artix7, 100_000_000, 100_000_000, 24_000_000).unwrap();
        assert_eq!(plan_hz(a7, 100_000_000), 24e6);
        // ECP5: both clocks from the ULX3S's 25 MHz oscillator, VCO 600 MHz.
        let ecp5 = plan(Family::Ecp5, 25_000_000, 100_000_000, 24_000_000).unwrap();
        assert_eq!(
            ecp5,
            XclkPlan::Pll {
                clki_div: 1,
                clkfb_div: 4,
                clkop_div: 6,
                clkos_div: 25
            }
        );
        assert_eq!(plan_hz(ecp5, 25_000_000), 24e6);
        let at75 = plan(Family::Ecp5, 25_000_000, 75_000_000, 24_000_000).unwrap();
        assert_eq!(plan_hz(at75, 25_000_000), 24e6);
    }

    #[test]
    fn an_unreachable_xclk_is_named() {
        let e = plan(Family::Spartan6, 100_000_000, 100_000_000, 23_456_789).unwrap_err();
        assert!(e.starts_with("camera.xclk_hz = 23456789"), "{e}");
        let e = plan(Family::Spartan6, 2_000_000, 2_000_000, 1_000_000).unwrap_err();
        assert!(e.contains("CLKFX runs at"), "{e}");
        assert!(plan(Family::Artix7, 100_000_000, 100_000_000, 23_456_789).is_err());
        // ECP5: both values named, and the ranges.
        let e = plan(Family::Ecp5, 25_000_000, 100_000_000, 23_456_789).unwrap_err();
        assert!(
            e.contains("clock.system_hz = 100000000") && e.contains("camera.xclk_hz = 23456789"),
            "{e}"
        );
        let e = plan(Family::Ecp5, 25_000_000, 500_000_000, 24_000_000).unwrap_err();
        assert!(
            e.contains("clock.system_hz = 500000000: an ECP5 EHXPLLL's outputs run at"),
            "{e}"
        );
        let e = plan(Family::Ecp5, 1_000_000, 100_000_000, 24_000_000).unwrap_err();
        assert!(e.contains("outside an ECP5 EHXPLLL's input range"), "{e}");
    }
}
