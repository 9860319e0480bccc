//! `perch`: the generator and the tools around it, as a library the
//! command-line tool (`main.rs`) and the tests share.
//!
//! Where things live: this crate owns every line of Verilog text and every
//! external program perch runs (`tools`). `perch_hdl` is the hardware in
//! rust-hdl and its parameters; `perch_sim` is the golden model, the scenes,
//! the stimulus and the expectations, plain Rust.
//!
//! In this crate:
//! - `verilog`: the emitted chip (`emit`), its post-processing, the wrapper,
//!   XCLK, the hierarchical paths a testbench reads (`paths`), and `reader`,
//!   the one reader of the emitted text; primitive models as `.v` files.
//! - `testbench`: the self-checking testbench (fixed parts in
//!   `testbench/*.v`, Rust writing only localparams, probes and the
//!   per-field tasks), with `bringup_tb` and `fly_chip` (the closed loop's).
//! - `cosim`: `perch sim` and `perch testbench`, one `Stimulus` run by a
//!   backend (`verilog_sim`: Verilator, Icarus, the netlist; `rust_hdl`)
//!   into one `Verdicts`, one printer.
//! - `generate` (`BoardDesign::resolve`: board + configuration → the chip),
//!   `board`, `ports`, `flows`, `report`, `build`, `netlist`, `prove`: the
//!   boards, the vendor and open flows, resources, timing, proofs;
//!   `block_timing`: each block placed and routed alone (`perch timing`).
//! - `golden`, `plot`, `params_doc`, `config`: the model's commands;
//!   `telemetry`: the chip's telemetry from a capture or the serial port.
//! - `main.rs` and `args.rs`: the command line only, mapping its arguments
//!   onto the library's types.
//!
//! The rule for new code: Verilog that never varies is a `.v` file beside
//! the Rust that includes it, linted by the suite; Rust writes only what
//! varies, from the declaration it comes from. Anything that reads the
//! emitted Verilog goes through `verilog::reader`. A new simulator is a
//! backend of `cosim`; a new external program an entry of `tools`; a new
//! board a file in `constraints/`; a hardware block a module of
//! `perch_hdl`, its model in `perch_sim::model`, and the test comparing them
//! in `sim/tests`.

pub mod base;
pub mod bench;
pub mod boards;
pub mod commands;
pub mod flows;
pub mod fpga;
pub mod verify;
pub mod verilog;
