//! Proof that the emitted Verilog computes what the model computes: the
//! self-checking testbench (`testbench`, `bringup_tb`, `fly_chip`), the
//! simulated top (`sim_top`), co-simulation in every simulator (`cosim`),
//! the gate-level netlist (`netlist`), the proofs (`prove`) and the wave
//! files (`gtkw`).

pub mod bringup_tb;
pub mod cocotb;
pub mod cosim;
pub mod dvi_tb;
pub mod fly_chip;
pub mod gtkw;
pub mod netlist;
pub mod prove;
pub mod sim_top;
pub mod testbench;
