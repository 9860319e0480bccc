//! `perch`: the generator and the tools around it, as a library the
//! command-line tool (`main.rs`) and the tests share.
//!
//! Where things live: this crate owns every line of Verilog text and every
//! external program perch runs (`tools`). `perch_hdl` is the hardware in
//! rust-hdl and its parameters; `perch_sim` is the golden model, the scenes,
//! the stimulus and the expectations, plain Rust.

pub mod board;
pub mod bringup_tb;
pub mod build;
pub mod config;
pub mod cosim;
pub mod flows;
pub mod fly_chip;
pub mod generate;
pub mod golden;
pub mod lut_levels;
pub mod netlist;
pub mod params_doc;
pub mod plot;
pub mod ports;
pub mod prove;
pub mod report;
pub mod testbench;
pub mod tools;
pub mod vendor_reports;
pub mod verilog;
