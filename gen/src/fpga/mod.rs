//! FPGA facts, the one home of each: the families (`family`), the parts
//! and their tools' names for them (`parts`), the clock primitives' limits
//! and plans (`clocks`). Nothing here knows a board or writes Verilog.

pub mod clocks;
pub mod family;
pub mod parts;
