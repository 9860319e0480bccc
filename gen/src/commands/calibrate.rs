//! `perch calibrate`: prints the `[lens]` section fitted to a chessboard's
//! frames, and its reprojection error.

use crate::bench::calibrate::{calibrate as fit_lens, parse_board_size};
use anyhow::{bail, Result};
use perch_hdl::{LensModel, Params};
use perch_sim::chessboard::Board;
use std::path::PathBuf;

#[derive(serde::Serialize)]
struct LensSection<'a> {
    lens: &'a perch_hdl::LensParams,
}

/// Fits the lens (`fisheye`: OpenCV's fisheye model, else its pinhole one)
/// and prints it; a fitted lens `[lens]` validation refuses is an error.
pub fn calibrate(
    params: &Params,
    images: &[PathBuf],
    board_size: &str,
    square_mm: f64,
    fisheye: bool,
) -> Result<()> {
    let (cols, rows) = parse_board_size(board_size)?;
    if !(square_mm.is_finite() && square_mm > 0.0) {
        bail!("--square-mm must be a positive length, got {square_mm}");
    }
    let board = Board {
        cols,
        rows,
        square_mm,
    };
    let model = if fisheye {
        LensModel::Fisheye
    } else {
        LensModel::Pinhole
    };
    let fit = fit_lens(params, images, &board, model)?;
    let mut lens = fit.lens.clone();
    lens.grid_px = params.lens.grid_px;
    let mut with = params.clone();
    with.lens = lens.clone();
    let section = toml::to_string(&LensSection { lens: &lens })?;
    println!(
        "# perch calibrate: {} frames, {} corners each ({cols}x{rows}, {square_mm} mm squares): \
         reprojection error {:.3} px RMS, {:.3} px at most",
        images.len(),
        cols * rows,
        fit.rms_px,
        fit.max_px
    );
    print!("{section}");
    if let Err(e) = with.validate() {
        bail!("the fitted lens is refused: {e}");
    }
    Ok(())
}
