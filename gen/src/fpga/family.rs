//! The FPGA families perch writes files for, and what each one's pins and
//! synthesis are.

use serde::Deserialize;

/// The FPGA families perch writes files for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Family {
    /// Spartan-6: ISE.
    Spartan6,
    /// 7-series (Artix-7): Vivado.
    Artix7,
    /// Lattice ECP5: the open flow (yosys, nextpnr-ecp5, ecppack).
    Ecp5,
}

impl Family {
    /// Whether a pin of this function can drive a global clock buffer:
    /// Spartan-6 `GCLK` pins; on 7-series the P side of a clock-capable pair
    /// (`IO_L13P_T2_MRCC_15`); on ECP5 a primary clock pin (`PCLK`).
    pub fn clock_capable(self, function: &str) -> bool {
        match self {
            Family::Ecp5 => function
                .split(|c: char| !c.is_ascii_alphanumeric() && c != '_')
                .any(|w| w == "PCLK"),
            Family::Spartan6 => function.contains("GCLK"),
            Family::Artix7 => {
                let p_side = function.strip_prefix("IO_L").is_some_and(|rest| {
                    rest.trim_start_matches(|c: char| c.is_ascii_digit())
                        .starts_with('P')
                });
                p_side && (function.contains("MRCC") || function.contains("SRCC"))
            }
        }
    }

    /// The yosys synthesis command for the family, top module `top`.
    pub fn synth_command(self, top: &str) -> String {
        match self {
            Family::Spartan6 => format!("synth_xilinx -family xc6s -top {top}"),
            Family::Artix7 => format!("synth_xilinx -family xc7 -top {top}"),
            Family::Ecp5 => format!("synth_ecp5 -top {top}"),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Family::Spartan6 => "Spartan-6",
            Family::Artix7 => "7-series",
            Family::Ecp5 => "ECP5",
        }
    }
}
