//! Camera frames as the model sees them: the 10-bit Y channel, row-major.

use perch_hdl::{Params, YuvOrder};
use std::fmt;
use std::path::Path;

/// One frame of 10-bit luma (Y10), `y[row * width + col]`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Frame {
    pub width: usize,
    pub height: usize,
    pub y: Vec<u16>,
}

/// Why an image file could not become a frame.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FrameError {
    /// The file could not be read or decoded.
    Decode { file: String, message: String },
    /// The image decoded but is not the configured frame size.
    WrongSize {
        file: String,
        got: (u32, u32),
        want: (u32, u32),
    },
    /// A raw 4:2:2 stream of the wrong length.
    StreamLength { got: usize, want: usize },
}

impl fmt::Display for FrameError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FrameError::Decode { file, message } => write!(f, "{file}: cannot decode image: {message}"),
            FrameError::WrongSize { file, got, want } => write!(
                f,
                "{file}: image is {}x{}, the configured frame is {}x{} (set [frame] width/height or resize)",
                got.0, got.1, want.0, want.1
            ),
            FrameError::StreamLength { got, want } => {
                write!(f, "4:2:2 stream has {got} words, a frame needs {want}")
            }
        }
    }
}

impl std::error::Error for FrameError {}

impl Frame {
    pub fn new(width: usize, height: usize, y: Vec<u16>) -> Frame {
        assert_eq!(y.len(), width * height, "frame buffer size");
        Frame { width, height, y }
    }

    /// A frame filled with one Y10 value.
    pub fn filled(width: usize, height: usize, value: u16) -> Frame {
        Frame::new(width, height, vec![value; width * height])
    }

    /// Y10 of pixel (col, row).
    pub fn at(&self, col: usize, row: usize) -> u16 {
        self.y[row * self.width + col]
    }

    /// The frame averaged over blocks down to `width` x `height` (each
    /// output pixel the mean of its block, rounded down): a full-size frame
    /// as a reduced configuration's camera would see it. None unless both
    /// sizes divide this frame's.
    pub fn block_average(&self, width: usize, height: usize) -> Option<Frame> {
        if width == 0 || height == 0 || self.width % width != 0 || self.height % height != 0 {
            return None;
        }
        let (bx, by) = (self.width / width, self.height / height);
        let block_sum = |c: usize, r: usize| -> usize {
            (r * by..(r + 1) * by)
                .flat_map(|row| (c * bx..(c + 1) * bx).map(move |col| (col, row)))
                .map(|(col, row)| self.at(col, row) as usize)
                .sum()
        };
        let y = (0..width * height)
            .map(|i| (block_sum(i % width, i / width) / (bx * by)) as u16)
            .collect();
        Some(Frame::new(width, height, y))
    }

    /// Extract Y from the camera's 10-bit 4:2:2 word stream (two words a pixel).
    pub fn from_yuv422(
        width: usize,
        height: usize,
        words: &[u16],
        order: YuvOrder,
    ) -> Result<Frame, FrameError> {
        let want = 2 * width * height;
        if words.len() != want {
            return Err(FrameError::StreamLength {
                got: words.len(),
                want,
            });
        }
        let first_y = match order {
            YuvOrder::Yuyv => 0,
            YuvOrder::Uyvy => 1,
        };
        let y = words
            .iter()
            .skip(first_y)
            .step_by(2)
            .map(|w| w & 0x3ff)
            .collect();
        Ok(Frame::new(width, height, y))
    }

    /// The 4:2:2 stream a camera would send for this frame (neutral chroma 512).
    pub fn to_yuv422(&self, order: YuvOrder) -> Vec<u16> {
        let mut out = Vec::with_capacity(2 * self.y.len());
        for &y in &self.y {
            match order {
                YuvOrder::Yuyv => out.extend([y, 512]),
                YuvOrder::Uyvy => out.extend([512, y]),
            }
        }
        out
    }

    /// Decode an image file (PNG, PGM/PPM, BMP, JPEG). Colour becomes luma;
    /// 8-bit luma enters as Y10 = Y8 << 2, 16-bit as Y16 >> 6. The size is
    /// read from the header and checked before anything is decoded (a header
    /// claiming a huge image allocates nothing), and the decoder may not
    /// allocate more than a frame of the configured size needs.
    pub fn load(path: &Path, params: &Params) -> Result<Frame, FrameError> {
        let file = path.display().to_string();
        let decode = |e: &dyn fmt::Display| FrameError::Decode {
            file: file.clone(),
            message: e.to_string(),
        };
        let reader = || -> Result<_, FrameError> {
            image::ImageReader::open(path)
                .map_err(|e| decode(&e))?
                .with_guessed_format()
                .map_err(|e| decode(&e))
        };
        let want = (params.frame.width, params.frame.height);
        let got = reader()?.into_dimensions().map_err(|e| decode(&e))?;
        if got != want {
            return Err(FrameError::WrongSize { file, got, want });
        }
        let mut limits = image::Limits::default();
        limits.max_image_width = Some(want.0);
        limits.max_image_height = Some(want.1);
        // RGBA at 16 bits per channel, twice over for the conversion.
        limits.max_alloc = Some(16 * want.0 as u64 * want.1 as u64 + (1 << 20));
        let mut r = reader()?;
        r.limits(limits);
        let img = r.decode().map_err(|e| decode(&e))?;
        let got = (img.width(), img.height());
        if got != want {
            return Err(FrameError::WrongSize { file, got, want });
        }
        let (w, h) = (got.0 as usize, got.1 as usize);
        let sixteen = matches!(
            img.color(),
            image::ColorType::L16
                | image::ColorType::La16
                | image::ColorType::Rgb16
                | image::ColorType::Rgba16
        );
        let y = if sixteen {
            img.to_luma16()
                .into_raw()
                .into_iter()
                .map(|v| v >> 6)
                .collect()
        } else {
            img.to_luma8()
                .into_raw()
                .into_iter()
                .map(|v| (v as u16) << 2)
                .collect()
        };
        Ok(Frame::new(w, h, y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yuv422_round_trip_in_both_orders() {
        let f = Frame::new(4, 2, vec![0, 1, 2, 1023, 512, 7, 300, 299]);
        for order in [YuvOrder::Yuyv, YuvOrder::Uyvy] {
            let s = f.to_yuv422(order);
            assert_eq!(Frame::from_yuv422(4, 2, &s, order).unwrap(), f);
        }
        assert!(Frame::from_yuv422(4, 2, &[0; 15], YuvOrder::Yuyv).is_err());
    }

    #[test]
    fn block_average_is_each_blocks_mean_rounded_down() {
        let f = Frame::new(4, 2, vec![0, 1, 10, 10, 3, 3, 10, 11]);
        assert_eq!(f.block_average(2, 1), Some(Frame::new(2, 1, vec![1, 10])));
        assert_eq!(f.block_average(4, 2), Some(f.clone()));
        assert_eq!(f.block_average(3, 1), None);
        assert_eq!(f.block_average(0, 1), None);
    }
}
