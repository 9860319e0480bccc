//! `perch sim --simulator rust-hdl`: placeholder until the rust-hdl runner is wired.
use anyhow::{bail, Result};
use perch_hdl::Params;
use perch_sim::Frame;
use std::path::PathBuf;

pub fn sim(_params: &Params, _images: &[PathBuf], _frames: &[Frame]) -> Result<bool> {
    bail!("--simulator rust-hdl is not available yet")
}
