//! Write the front half's Verilog at the default configuration to stdout
//! (a stop-gap until `perch gen` exists).
use perch_hdl::front_half::FrontHalf;
use perch_hdl::Params;
use rust_hdl::prelude::*;
fn main() {
    let mut uut = FrontHalf::new(&Params::default());
    uut.connect_all();
    print!("{}", generate_verilog(&uut));
}
