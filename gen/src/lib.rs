//! `perch`: the generator and the tools around it, as a library the
//! command-line tool (`cli/`) and the tests share. `perch_hdl` is the
//! hardware in rust-hdl and its parameters; `perch_sim` the golden model,
//! the scenes, the stimulus and the expectations, plain Rust. This crate
//! owns every line of Verilog text and every external program perch runs.
//!
//! Its folders are floors, each using only those below it (the README's
//! table, kept by `gen/tests/layers.rs`): `base` (the one runner of
//! programs, the configuration file, the ports), `bench` (the model's
//! records, clips, telemetry, plots), `fpga` (family and part facts, clock
//! plans), `verilog` (the emitted chip, the one reader of it, the `.v`
//! models), `boards` (board data, a board's design), `flows` (a folder per
//! toolchain), `verify` (testbench, co-simulation, netlist, proofs),
//! `commands` (one file per subcommand).
//!
//! The rule for new code: Verilog that never varies is a `.v` file beside
//! the Rust that includes it, linted by the suite; Rust writes only what
//! varies, from the declaration it comes from. Anything that reads the
//! emitted Verilog goes through `verilog::reader`. A new simulator is a
//! backend of `verify::cosim`; a new external program a `Tool` of
//! `base::tools`; a new board a file in `constraints/` and an entry of
//! `boards::board`'s `BUILTIN`; a new part an entry of `fpga::parts` (its
//! capacity, and on ECP5 nextpnr's device flag); a hardware block a module
//! of `perch_hdl`, its model in `perch_sim::model`, and the test comparing
//! them in `sim/tests`.

pub mod base;
pub mod bench;
pub mod boards;
pub mod commands;
pub mod flows;
pub mod fpga;
pub mod verify;
pub mod verilog;
