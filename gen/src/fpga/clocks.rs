//! The families' clock primitives as numbers: each one's limits from its
//! data sheet, and the plan (its dividers) that makes XCLK, and on ECP5
//! the system clock, exactly; or why none does.

use crate::fpga::family::Family;
use perch_hdl::params::{DVI_PIXEL_HZ, DVI_SERIAL_HZ};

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

/// The DVI output's EHXPLLL (`video.dvi`, ECP5 only), fed by the board's
/// oscillator: CLKOP the serializer's `DVI_SERIAL_HZ` (fed back), CLKOS the
/// pixel clock `DVI_PIXEL_HZ`.
pub fn dvi_plan(input_hz: u32) -> Result<XclkPlan, String> {
    pll_plan(input_hz as u64, DVI_SERIAL_HZ as u64, DVI_PIXEL_HZ as u64).map_err(|_| {
        format!(
            "video.dvi: no ECP5 EHXPLLL setting makes the DVI output's {DVI_SERIAL_HZ} Hz serial \
             clock and {DVI_PIXEL_HZ} Hz pixel clock exactly from the {input_hz} Hz oscillator"
        )
    })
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
