//! perch hardware, described in rust-hdl, and the parameters it is built from.

pub mod params;

pub use params::{ConfigError, Params, YuvOrder, DEG_FRAC, IDX_FRAC, WRAP_ROWS};
