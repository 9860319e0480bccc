//! Harnesses that drive the rust-hdl hardware cycle by cycle and collect what
//! it computed in the model's data structures, so tests can compare the two.
//! They never call the model: the comparison is the test's business.

pub mod camera_capture;
pub mod dvi;
pub mod extract;
pub mod front_half;
pub mod otsu;
pub mod overlay;
pub mod top;
pub mod yaw_control;

use perch_hdl::FIHT2_BITS;
use rust_hdl::prelude::*;

/// One clock: rising edge, settle, falling edge, settle. Inputs set before the
/// call are sampled at the rising edge; signals read after it show the new cycle.
pub fn tick<B: Block>(uut: &mut B, clock: impl Fn(&mut B) -> &mut Signal<In, Clock>) {
    clock(uut).next = Clock::from(true);
    assert!(simulate(uut, 1000), "logic did not settle");
    clock(uut).next = Clock::from(false);
    assert!(simulate(uut, 1000), "logic did not settle");
}

/// A FIHT2 register value as the hardware's two's complement bits.
pub fn fiht2_bits(v: i32) -> Bits<FIHT2_BITS> {
    ((v as i64 as u64) & ((1 << FIHT2_BITS) - 1)).to_bits()
}

/// A FIHT2 register's bits as a signed value.
pub fn fiht2_value(b: Bits<FIHT2_BITS>) -> i32 {
    let v = b.index() as i64;
    (if v >= 1 << (FIHT2_BITS - 1) {
        v - (1 << FIHT2_BITS)
    } else {
        v
    }) as i32
}
