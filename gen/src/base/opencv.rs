//! A camera calibration as OpenCV's `cv2.FileStorage` writes it in YAML
//! (`%YAML:1.0`, each matrix a `!!opencv-matrix` node with `rows`, `cols`,
//! `dt` and `data`), read into perch's `[lens]`: `camera_matrix` gives fx,
//! fy, cx, cy and `distortion_coefficients` the model's coefficients, as
//! OpenCV's calibration sample names them. Only what a calibration file
//! holds is read; anything else is named in the error.

use anyhow::{bail, Context, Result};
use perch_hdl::{LensModel, LensParams, Params};
use std::collections::BTreeMap;

/// One top-level node of the file: a matrix, or a scalar's text.
#[derive(Debug, Clone, PartialEq)]
enum Node {
    Matrix {
        rows: usize,
        cols: usize,
        data: Vec<f64>,
    },
    Scalar(String),
}

/// `key: value` of one line, the value trimmed.
fn key_value(line: &str) -> Option<(&str, &str)> {
    let (k, v) = line.split_once(':')?;
    Some((k.trim(), v.trim()))
}

/// The numbers of a `data: [ ... ]` list (which may run over lines).
fn numbers(list: &str, key: &str) -> Result<Vec<f64>> {
    let inner = list
        .trim()
        .strip_prefix('[')
        .and_then(|l| l.strip_suffix(']'))
        .with_context(|| format!("`{key}`: its data is not a [ ... ] list"))?;
    inner
        .split(',')
        .map(str::trim)
        .filter(|n| !n.is_empty())
        .map(|n| {
            n.parse::<f64>()
                .with_context(|| format!("`{key}`: `{n}` is not a number"))
        })
        .collect()
}

/// The top-level nodes of an OpenCV YAML file.
fn nodes(text: &str) -> Result<BTreeMap<String, Node>> {
    let mut out = BTreeMap::new();
    let mut lines = text.lines().peekable();
    match lines.next().map(str::trim) {
        Some(first) if first.starts_with("%YAML") => {}
        _ => bail!("not an OpenCV FileStorage YAML file: it does not begin with `%YAML:1.0`"),
    }
    while let Some(line) = lines.next() {
        if line.trim().is_empty() || line.trim() == "---" || line.starts_with('#') {
            continue;
        }
        let Some((key, value)) = key_value(line) else {
            bail!("cannot read the line `{line}`");
        };
        if !value.starts_with("!!opencv-matrix") {
            out.insert(key.to_string(), Node::Scalar(value.to_string()));
            // A scalar's nested lines (a sequence, a map) are skipped.
            while lines.peek().is_some_and(|l| l.starts_with(' ')) {
                lines.next();
            }
            continue;
        }
        let (mut rows, mut cols, mut data) = (None, None, None);
        while let Some(inner) = lines.next_if(|l| l.starts_with(' ')) {
            let Some((k, v)) = key_value(inner) else {
                bail!("`{key}`: cannot read the line `{}`", inner.trim());
            };
            match k {
                "rows" => rows = v.parse::<usize>().ok(),
                "cols" => cols = v.parse::<usize>().ok(),
                "dt" => {
                    if v != "d" && v != "f" {
                        bail!(
                            "`{key}`: element type `{v}` is not a floating-point matrix (d or f)"
                        );
                    }
                }
                "data" => {
                    let mut list = v.to_string();
                    while !list.trim_end().ends_with(']') {
                        let Some(more) = lines.next() else {
                            bail!("`{key}`: its data list never closes with `]`");
                        };
                        list.push(' ');
                        list.push_str(more.trim());
                    }
                    data = Some(numbers(&list, key)?);
                }
                other => bail!("`{key}`: unknown matrix field `{other}`"),
            }
        }
        let (Some(rows), Some(cols), Some(data)) = (rows, cols, data) else {
            bail!("`{key}`: a matrix needs rows, cols and data");
        };
        if data.len() != rows * cols {
            bail!(
                "`{key}`: {rows}x{cols} needs {} numbers, the data has {}",
                rows * cols,
                data.len()
            );
        }
        out.insert(key.to_string(), Node::Matrix { rows, cols, data });
    }
    Ok(out)
}

/// The matrix `key` of `nodes` as (rows, cols, data).
fn matrix<'a>(nodes: &'a BTreeMap<String, Node>, key: &str) -> Result<(usize, usize, &'a [f64])> {
    match nodes.get(key) {
        Some(Node::Matrix { rows, cols, data }) => Ok((*rows, *cols, data)),
        Some(Node::Scalar(_)) => bail!("`{key}` is not an !!opencv-matrix"),
        None => bail!(
            "no `{key}` in the file (it has: {})",
            nodes.keys().cloned().collect::<Vec<_>>().join(", ")
        ),
    }
}

/// The `[lens]` a calibration file describes, `fisheye` or pinhole (the
/// file does not say which of OpenCV's calibrations wrote it), with the
/// frame size it was calibrated at checked against `params`'s when the
/// file records one (`image_width`, `image_height`).
pub fn lens_from_yaml(text: &str, fisheye: bool, params: &Params) -> Result<LensParams> {
    let nodes = nodes(text)?;
    let (rows, cols, k) = matrix(&nodes, "camera_matrix")?;
    if (rows, cols) != (3, 3) {
        bail!("`camera_matrix` is {rows}x{cols}, not 3x3");
    }
    if k[1] != 0.0 || k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0 {
        bail!(
            "`camera_matrix` must be [fx 0 cx; 0 fy cy; 0 0 1] (perch takes no skew), got {:?}",
            k
        );
    }
    let (rows, cols, dist) = matrix(&nodes, "distortion_coefficients")?;
    if rows != 1 && cols != 1 {
        bail!("`distortion_coefficients` is {rows}x{cols}, not a row or a column");
    }
    for (key, want) in [
        ("image_width", params.frame.width),
        ("image_height", params.frame.height),
    ] {
        if let Some(Node::Scalar(v)) = nodes.get(key) {
            if v.parse::<u32>().ok() != Some(want) {
                bail!(
                    "the file was calibrated at {key} {v}; the configuration's frame is {}x{} \
                     (calibrate at the frame size the chip sees)",
                    params.frame.width,
                    params.frame.height
                );
            }
        }
    }
    Ok(LensParams {
        model: if fisheye {
            LensModel::Fisheye
        } else {
            LensModel::Pinhole
        },
        fx: k[0],
        fy: k[4],
        cx: k[2],
        cy: k[5],
        dist: dist.to_vec(),
        grid_px: params.lens.grid_px,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n\
camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 4.2e+02, 0., 3.2e+02, 0.,\n       4.21e+02, 2.4e+02, 0., 0., 1. ]\n\
distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ -3.2e-01, 1.1e-01, 1.2e-03, -7.0e-04, -1.5e-02 ]\n\
avg_reprojection_error: 2.5e-01\n";

    #[test]
    fn a_calibration_file_reads_into_the_lens() {
        let lens = lens_from_yaml(FILE, false, &Params::default()).unwrap();
        assert_eq!(lens.model, LensModel::Pinhole);
        assert_eq!(
            (lens.fx, lens.fy, lens.cx, lens.cy),
            (420.0, 421.0, 320.0, 240.0)
        );
        assert_eq!(lens.dist, [-0.32, 0.11, 0.0012, -0.0007, -0.015]);
    }

    #[test]
    fn what_a_calibration_file_lacks_is_named() {
        let p = Params::default();
        let no_yaml = lens_from_yaml("camera_matrix: 1\n", false, &p).unwrap_err();
        assert!(no_yaml
            .to_string()
            .contains("does not begin with `%YAML:1.0`"));
        let without = FILE.replace("distortion_coefficients", "dist");
        let e = lens_from_yaml(&without, false, &p).unwrap_err().to_string();
        assert_eq!(
            e,
            "no `distortion_coefficients` in the file (it has: avg_reprojection_error, \
             camera_matrix, dist, image_height, image_width)"
        );
        let short = FILE.replace("1.1e-01, ", "");
        let e = lens_from_yaml(&short, false, &p).unwrap_err().to_string();
        assert_eq!(
            e,
            "`distortion_coefficients`: 1x5 needs 5 numbers, the data has 4"
        );
        let mut small = Params::default();
        small.frame.width = 320;
        let e = lens_from_yaml(FILE, false, &small).unwrap_err().to_string();
        assert!(
            e.starts_with("the file was calibrated at image_width 640"),
            "{e}"
        );
        let skew = FILE.replace("4.2e+02, 0.,", "4.2e+02, 0.5,");
        let e = lens_from_yaml(&skew, false, &p).unwrap_err().to_string();
        assert!(e.contains("perch takes no skew"), "{e}");
    }
}
