//! `perch calibrate`: the lens fitted to a user's frames of a chessboard
//! (issue 39), for `[lens]`. perch finds the corners and fits OpenCV's
//! models itself (`corners`, `fit`) rather than through the `opencv` crate,
//! which needs OpenCV's C++ libraries and clang to build; the fit is
//! checked on chessboards rendered through known lenses
//! (`gen/tests/calibrate.rs`).

pub mod corners;
pub mod fit;

use anyhow::{bail, Context, Result};
use fit::{Fit, View};
use perch_hdl::{LensModel, Params};
use perch_sim::chessboard::Board;
use perch_sim::Frame;
use std::path::PathBuf;

/// The fewest frames whose corners perch fits a lens to (Zhang's method
/// needs three views of the plane; more pin the distortion down).
pub const MIN_FRAMES: usize = 3;

/// A board size written `COLSxROWS` (inner corners, as OpenCV counts them).
pub fn parse_board_size(s: &str) -> Result<(usize, usize)> {
    let parsed = s
        .split_once(['x', 'X'])
        .and_then(|(a, b)| Some((a.trim().parse().ok()?, b.trim().parse().ok()?)));
    match parsed {
        Some((c, r)) if c >= 3 && r >= 3 && c * r <= 1000 => Ok((c, r)),
        _ => bail!(
            "--board-size wants the inner corners across and down as COLSxROWS, each at least 3 \
             (a board of 10 x 7 squares is 9x6), got `{s}`"
        ),
    }
}

/// The lens fitted to the chessboards in `images` (each the frame's size).
/// A frame whose corners are not all found is refused, named, with why.
pub fn calibrate(
    params: &Params,
    images: &[PathBuf],
    board: &Board,
    model: LensModel,
) -> Result<Fit> {
    if images.len() < MIN_FRAMES {
        bail!(
            "{} frame(s) given: calibration needs at least {MIN_FRAMES} frames of the board in \
             different poses (10 to 20 is usual)",
            images.len()
        );
    }
    let (w, h) = (params.frame.width as usize, params.frame.height as usize);
    let mut views = Vec::new();
    for path in images {
        let frame =
            Frame::load(path, params).with_context(|| format!("reading {}", path.display()))?;
        let image = corners::Image {
            width: w,
            height: h,
            px: frame.y.iter().map(|&v| v as f64).collect(),
        };
        let grid = corners::find(&image, board.cols, board.rows)
            .with_context(|| format!("{}: no chessboard", path.display()))?;
        let mut view = View {
            board: Vec::new(),
            image: Vec::new(),
        };
        for (j, row) in grid.iter().enumerate() {
            for (i, &p) in row.iter().enumerate() {
                view.board.push(board.corner(i, j));
                view.image.push(p);
            }
        }
        views.push(view);
    }
    Ok(fit::fit(model, &views, w, h))
}
