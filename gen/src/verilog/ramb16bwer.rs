//! A behavioural simulation model of Spartan-6's RAMB16BWER block RAM, for
//! co-simulating yosys's `synth_xilinx -family xc6s` netlist: yosys 0.23
//! ships simulation models of the 7-series block RAMs but only a black box
//! of this one (`cells_xtra.v`). Written from the port and attribute
//! descriptions of Xilinx's Spartan-6 Libraries Guide for HDL Designs
//! (UG615) and the block RAM user guide (UG383). It is a model, not
//! Xilinx's: it covers the modes a design uses when yosys maps memories to
//! it, and says so when asked for another.
//!
//! Covered: both ports, data widths 1, 2, 4, 9, 18 and 36 (parity bits with
//! 9, 18 and 36), byte-lane write enables, WRITE_FIRST / READ_FIRST /
//! NO_CHANGE, the optional output register (DO_REG, REGCE), synchronous
//! output reset to SRVAL (EN_RSTRAM), the initial contents (INIT_00..3F,
//! INITP_00..07) and the output latches' INIT_A/INIT_B. Not covered:
//! RSTTYPE = "ASYNC" is treated as synchronous, the reset priority is
//! always the reset's, INIT_FILE is ignored, and a read on one port of the
//! address the other port writes on the same clock edge returns the old data
//! (the hardware's result is undefined there): such a collision is counted
//! and reported once.

/// The model's Verilog-2001 text (`ramb16bwer.v`).
pub const MODEL: &str = include_str!("ramb16bwer.v");
