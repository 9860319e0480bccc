//! `perch scene`: one painted scene as a PNG, and its ground truth.

use anyhow::{Context, Result};
use perch_hdl::Params;
use perch_sim::scene::{synthesize, SceneKind};
use std::path::Path;

/// `perch scene`: one synthesized scene as an 8-bit PNG; prints its ground truth.
pub fn scene(params: &Params, kind: SceneKind, seed: u64, out: &Path) -> Result<()> {
    let scene = synthesize(params, kind, seed);
    let f = &scene.frame;
    let bytes: Vec<u8> = f.y.iter().map(|&v| (v >> 2) as u8).collect();
    image::GrayImage::from_raw(f.width as u32, f.height as u32, bytes)
        .context("a scene has the configuration's size")?
        .save(out)
        .with_context(|| format!("cannot write {}", out.display()))?;
    match scene.truth {
        Some(b) => println!(
            "{}: {} seed {seed}: bar theta {:.2} deg, rho {:.2} px, diameter {:.1} px",
            out.display(),
            kind.name(),
            b.theta_deg,
            b.rho_px,
            b.diameter_px
        ),
        None => println!(
            "{}: {} seed {seed}: no bar to find",
            out.display(),
            kind.name()
        ),
    }
    Ok(())
}
