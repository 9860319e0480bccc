//! Video clips in YUV4MPEG2 (`.y4m`), the raw format ffmpeg reads and
//! writes: a header line (`YUV4MPEG2 W640 H480 F30:1 Ip A1:1 Cmono`), then
//! per frame a `FRAME` line and the planes, Y first. perch reads the Y
//! plane of 8-bit progressive clips (mono, 4:2:0, 4:2:2 or 4:4:4: the
//! chroma planes are skipped) as the camera's Y channel (Y10 = Y8 << 2, as
//! an 8-bit image), and writes Y alone (`Cmono`) or an RGB picture as
//! full-range BT.601 4:4:4 (`C444`, the overlay's colours unblurred).
//!
//! From a PNG sequence: `ffmpeg -i frame%03d.png -pix_fmt gray clip.y4m`;
//! to watch one: `ffplay clip.y4m`, or `ffmpeg -i clip.y4m clip.mp4`.

use crate::Frame;
use image::RgbImage;
use perch_hdl::Params;
use std::fmt;
use std::io::{BufRead, BufReader, Read, Write};
use std::path::Path;

/// How a clip's chroma planes follow its Y plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Chroma {
    Mono,
    C420,
    C422,
    C444,
}

impl Chroma {
    /// The bytes of a frame's chroma planes.
    fn chroma_bytes(self, width: usize, height: usize) -> usize {
        let (w2, h2) = (width.div_ceil(2), height.div_ceil(2));
        match self {
            Chroma::Mono => 0,
            Chroma::C420 => 2 * w2 * h2,
            Chroma::C422 => 2 * w2 * height,
            Chroma::C444 => 2 * width * height,
        }
    }

    fn tag(self) -> &'static str {
        match self {
            Chroma::Mono => "mono",
            Chroma::C420 => "420jpeg",
            Chroma::C422 => "422",
            Chroma::C444 => "444",
        }
    }
}

/// A clip's header: frame size, rate and chroma layout.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ClipHeader {
    pub width: usize,
    pub height: usize,
    /// Frames per second as a fraction.
    pub rate: (u32, u32),
    pub chroma: Chroma,
}

/// Why a clip could not be read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum VideoError {
    Io {
        file: String,
        message: String,
    },
    /// Not a YUV4MPEG2 stream, or a header perch does not read.
    Header {
        file: String,
        message: String,
    },
    /// The clip's frames are not the configuration's size.
    WrongSize {
        file: String,
        got: (usize, usize),
        want: (usize, usize),
    },
    /// The clip ends inside frame `frame` (0-based); `frame` whole frames came before it.
    Truncated {
        file: String,
        frame: usize,
        got: usize,
        want: usize,
    },
    /// A `FRAME` line is missing where a frame should begin.
    BadFrame {
        file: String,
        frame: usize,
    },
}

impl fmt::Display for VideoError {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            VideoError::Io { file, message } => write!(f, "{file}: {message}"),
            VideoError::Header { file, message } => write!(f, "{file}: {message}"),
            VideoError::WrongSize { file, got, want } => write!(
                f,
                "{file}: the clip's frames are {}x{}, the configuration's are {}x{} \
                 (scale it: ffmpeg -i IN -vf scale={}:{} -pix_fmt gray OUT.y4m)",
                got.0, got.1, want.0, want.1, want.0, want.1
            ),
            VideoError::Truncated {
                file,
                frame,
                got,
                want,
            } => {
                write!(
                    f,
                    "{file}: the clip is cut short in frame {frame} ({got} of {want} bytes); "
                )?;
                match frame {
                    0 => write!(f, "it has no whole frame"),
                    n => write!(f, "its last whole frame is frame {}", n - 1),
                }
            }
            VideoError::BadFrame { file, frame } => {
                write!(f, "{file}: frame {frame} does not begin with a FRAME line")
            }
        }
    }
}

impl std::error::Error for VideoError {}

/// The header line's fields (`W`, `H`, `F`, `I`, `C`; `A` and `X` ignored).
fn parse_header(file: &str, line: &str) -> Result<ClipHeader, VideoError> {
    let bad = |message: String| VideoError::Header {
        file: file.to_string(),
        message,
    };
    let mut fields = line.split_ascii_whitespace();
    if fields.next() != Some("YUV4MPEG2") {
        return Err(bad("not a YUV4MPEG2 clip (no YUV4MPEG2 header)".into()));
    }
    let (mut width, mut height) = (None, None);
    let mut rate = (30, 1);
    let mut chroma = Chroma::C420;
    for f in fields {
        let (tag, value) = f.split_at(1);
        match tag {
            "W" => width = value.parse().ok(),
            "H" => height = value.parse().ok(),
            "F" => {
                rate = value
                    .split_once(':')
                    .and_then(|(n, d)| Some((n.parse().ok()?, d.parse().ok()?)))
                    .filter(|&(n, d): &(u32, u32)| n > 0 && d > 0)
                    .ok_or_else(|| bad(format!("frame rate `{value}` is not N:D")))?
            }
            "I" => {
                if !matches!(value, "p" | "?") {
                    return Err(bad(format!(
                        "interlaced clips (I{value}) are not read: the camera sends whole \
                         frames (deinterlace: ffmpeg -i IN -vf yadif -pix_fmt gray OUT.y4m)"
                    )));
                }
            }
            "C" => {
                chroma = match value {
                    "mono" => Chroma::Mono,
                    "420" | "420jpeg" | "420paldv" | "420mpeg2" => Chroma::C420,
                    "422" => Chroma::C422,
                    "444" => Chroma::C444,
                    other => {
                        return Err(bad(format!(
                            "chroma format C{other} is not read: perch reads 8-bit mono, 420, \
                             422 or 444 (ffmpeg -i IN -pix_fmt gray OUT.y4m)"
                        )))
                    }
                }
            }
            _ => {}
        }
    }
    match (width, height) {
        (Some(width), Some(height)) if width > 0 && height > 0 => Ok(ClipHeader {
            width,
            height,
            rate,
            chroma,
        }),
        _ => Err(bad("the header has no frame size (W and H)".into())),
    }
}

/// A clip being read, frame by frame.
pub struct ClipReader {
    file: String,
    pub header: ClipHeader,
    input: BufReader<Box<dyn Read>>,
    /// Frames read so far.
    pub frames: usize,
}

impl ClipReader {
    /// Opens `path` and checks its header against the configuration.
    pub fn open(path: &Path, params: &Params) -> Result<ClipReader, VideoError> {
        let file = path.display().to_string();
        let f = std::fs::File::open(path).map_err(|e| VideoError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        ClipReader::new(&file, Box::new(f), params)
    }

    /// Reads a clip from `input` (named `file` in errors).
    pub fn new(
        file: &str,
        input: Box<dyn Read>,
        params: &Params,
    ) -> Result<ClipReader, VideoError> {
        let mut input = BufReader::new(input);
        let mut line = Vec::new();
        input
            .by_ref()
            .take(4096)
            .read_until(b'\n', &mut line)
            .map_err(|e| VideoError::Io {
                file: file.to_string(),
                message: e.to_string(),
            })?;
        let header = parse_header(file, &String::from_utf8_lossy(&line))?;
        let want = (params.frame.width as usize, params.frame.height as usize);
        if (header.width, header.height) != want {
            return Err(VideoError::WrongSize {
                file: file.to_string(),
                got: (header.width, header.height),
                want,
            });
        }
        Ok(ClipReader {
            file: file.to_string(),
            header,
            input,
            frames: 0,
        })
    }

    /// Reads as much of `buf` as the clip holds; how much it filled.
    fn fill(&mut self, buf: &mut [u8]) -> Result<usize, VideoError> {
        let mut got = 0;
        while got < buf.len() {
            match self.input.read(&mut buf[got..]) {
                Ok(0) => break,
                Ok(n) => got += n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => {
                    return Err(VideoError::Io {
                        file: self.file.clone(),
                        message: e.to_string(),
                    })
                }
            }
        }
        Ok(got)
    }

    /// The next frame, `None` at the clip's end.
    pub fn next_frame(&mut self) -> Option<Result<Frame, VideoError>> {
        let mut tag = Vec::new();
        match self.input.by_ref().take(1024).read_until(b'\n', &mut tag) {
            Ok(0) => return None,
            Ok(_) => {}
            Err(e) => {
                return Some(Err(VideoError::Io {
                    file: self.file.clone(),
                    message: e.to_string(),
                }))
            }
        }
        let (w, h) = (self.header.width, self.header.height);
        let want = w * h + self.header.chroma.chroma_bytes(w, h);
        if !tag.starts_with(b"FRAME") {
            return Some(Err(VideoError::BadFrame {
                file: self.file.clone(),
                frame: self.frames,
            }));
        }
        if !tag.ends_with(b"\n") {
            return Some(Err(self.truncated(0, want)));
        }
        let mut planes = vec![0u8; want];
        let got = match self.fill(&mut planes) {
            Ok(n) => n,
            Err(e) => return Some(Err(e)),
        };
        if got < want {
            return Some(Err(self.truncated(got, want)));
        }
        self.frames += 1;
        let y = planes[..w * h].iter().map(|&v| (v as u16) << 2).collect();
        Some(Ok(Frame::new(w, h, y)))
    }

    fn truncated(&self, got: usize, want: usize) -> VideoError {
        VideoError::Truncated {
            file: self.file.clone(),
            frame: self.frames,
            got,
            want,
        }
    }
}

/// Frames `range` of the clip at `path` (all of them with `None`); an error
/// names the problem, and for a cut-short clip its last whole frame.
pub fn read_clip(
    path: &Path,
    params: &Params,
    range: Option<std::ops::Range<usize>>,
) -> Result<Vec<Frame>, VideoError> {
    let mut clip = ClipReader::open(path, params)?;
    let range = range.unwrap_or(0..usize::MAX);
    let mut frames = vec![];
    while clip.frames < range.end {
        let at = clip.frames;
        match clip.next_frame() {
            None => break,
            Some(frame) => {
                let frame = frame?;
                if at >= range.start {
                    frames.push(frame);
                }
            }
        }
    }
    Ok(frames)
}

/// A clip being written.
pub struct ClipWriter<W: Write> {
    out: W,
    header: ClipHeader,
}

impl<W: Write> ClipWriter<W> {
    /// A clip of `width` x `height` at `rate` frames per second; mono for Y
    /// frames, 4:4:4 for RGB pictures.
    pub fn new(mut out: W, header: ClipHeader) -> std::io::Result<ClipWriter<W>> {
        writeln!(
            out,
            "YUV4MPEG2 W{} H{} F{}:{} Ip A1:1 C{} XCOLORRANGE=FULL",
            header.width,
            header.height,
            header.rate.0,
            header.rate.1,
            header.chroma.tag()
        )?;
        Ok(ClipWriter { out, header })
    }

    /// A frame of Y10 (written as Y8 = Y10 >> 2; mono clips only).
    pub fn write_frame(&mut self, frame: &Frame) -> std::io::Result<()> {
        assert_eq!(
            self.header.chroma,
            Chroma::Mono,
            "a Y frame goes into a mono clip"
        );
        assert_eq!(
            (frame.width, frame.height),
            (self.header.width, self.header.height)
        );
        self.out.write_all(b"FRAME\n")?;
        let y: Vec<u8> = frame.y.iter().map(|&v| (v >> 2).min(255) as u8).collect();
        self.out.write_all(&y)
    }

    /// An RGB picture as full-range BT.601 Y, Cb, Cr planes (4:4:4 clips only).
    pub fn write_rgb(&mut self, picture: &RgbImage) -> std::io::Result<()> {
        assert_eq!(
            self.header.chroma,
            Chroma::C444,
            "an RGB picture goes into a 4:4:4 clip"
        );
        let (w, h) = (picture.width() as usize, picture.height() as usize);
        assert_eq!((w, h), (self.header.width, self.header.height));
        let mut planes = vec![0u8; 3 * w * h];
        for (i, p) in picture.pixels().enumerate() {
            let (y, cb, cr) = ycbcr(p.0);
            planes[i] = y;
            planes[w * h + i] = cb;
            planes[2 * w * h + i] = cr;
        }
        self.out.write_all(b"FRAME\n")?;
        self.out.write_all(&planes)
    }

    pub fn finish(mut self) -> std::io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

/// Full-range BT.601 (JPEG) Y, Cb, Cr of an RGB pixel.
pub fn ycbcr([r, g, b]: [u8; 3]) -> (u8, u8, u8) {
    let (r, g, b) = (r as f64, g as f64, b as f64);
    let y = 0.299 * r + 0.587 * g + 0.114 * b;
    let cb = 128.0 - 0.168736 * r - 0.331264 * g + 0.5 * b;
    let cr = 128.0 + 0.5 * r - 0.418688 * g - 0.081312 * b;
    let q = |v: f64| v.round().clamp(0.0, 255.0) as u8;
    (q(y), q(cb), q(cr))
}

/// The clip header for frames of the configuration at `rate` frames per second.
pub fn header_for(params: &Params, rate: (u32, u32), chroma: Chroma) -> ClipHeader {
    ClipHeader {
        width: params.frame.width as usize,
        height: params.frame.height as usize,
        rate,
        chroma,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Only the frame size matters to a clip.
    fn small() -> Params {
        let mut p = Params::default();
        p.frame.width = 16;
        p.frame.height = 12;
        p
    }

    fn clip(p: &Params, frames: usize, chroma: Chroma) -> Vec<u8> {
        let mut w = ClipWriter::new(Vec::new(), header_for(p, (30, 1), Chroma::Mono)).unwrap();
        for k in 0..frames {
            let y = (0..p.frame.width as usize * p.frame.height as usize)
                .map(|i| (((i + 7 * k) % 256) as u16) << 2)
                .collect();
            w.write_frame(&Frame::new(
                p.frame.width as usize,
                p.frame.height as usize,
                y,
            ))
            .unwrap();
        }
        let bytes = w.finish().unwrap();
        if chroma == Chroma::Mono {
            return bytes;
        }
        // The same Y planes with chroma planes after each.
        let text =
            String::from_utf8_lossy(&bytes[..bytes.iter().position(|&b| b == b'\n').unwrap()])
                .replace("Cmono", &format!("C{}", chroma.tag()));
        let (w, h) = (p.frame.width as usize, p.frame.height as usize);
        let mut out = format!("{text}\n").into_bytes();
        let start = bytes.iter().position(|&b| b == b'\n').unwrap() + 1;
        for k in 0..frames {
            let at = start + k * (6 + w * h);
            out.extend_from_slice(&bytes[at..at + 6 + w * h]);
            out.extend(std::iter::repeat(128u8).take(chroma.chroma_bytes(w, h)));
        }
        out
    }

    fn read(p: &Params, bytes: Vec<u8>) -> Result<Vec<Frame>, VideoError> {
        let mut r = ClipReader::new("clip.y4m", Box::new(std::io::Cursor::new(bytes)), p)?;
        let mut frames = vec![];
        while let Some(f) = r.next_frame() {
            frames.push(f?);
        }
        Ok(frames)
    }

    #[test]
    fn every_chroma_layout_gives_the_same_y_frames() {
        let p = small();
        let mono = read(&p, clip(&p, 3, Chroma::Mono)).unwrap();
        assert_eq!(mono.len(), 3);
        assert_eq!(mono[1].y[0], 7 << 2);
        for chroma in [Chroma::C420, Chroma::C422, Chroma::C444] {
            assert_eq!(read(&p, clip(&p, 3, chroma)).unwrap(), mono, "{chroma:?}");
        }
    }

    #[test]
    fn bad_clips_are_named() {
        let p = small();
        let whole = clip(&p, 3, Chroma::C420);
        // Cut inside the third frame: two whole frames before it.
        let cut = whole[..whole.len() - 10].to_vec();
        let e = read(&p, cut).unwrap_err();
        assert!(matches!(e, VideoError::Truncated { frame: 2, .. }), "{e}");
        assert!(
            e.to_string().contains("its last whole frame is frame 1"),
            "{e}"
        );
        let retag = |from: &str, to: &str| {
            let at = whole
                .windows(from.len())
                .position(|w| w == from.as_bytes())
                .expect("in the clip");
            let bytes = [&whole[..at], to.as_bytes(), &whole[at + from.len()..]].concat();
            read(&p, bytes).unwrap_err().to_string()
        };
        assert!(retag("W16", "W32").contains("are 32x12, the configuration's are 16x12"));
        assert!(retag("Ip", "It").contains("interlaced clips (It)"));
        assert!(retag("C420jpeg", "C420p10").contains("chroma format C420p10"));
        assert!(retag("YUV4MPEG2", "YUV4MPEG3").contains("not a YUV4MPEG2 clip"));
        assert!(retag("FRAME", "FRAMX").contains("frame 0 does not begin with a FRAME line"));
    }

    #[test]
    fn rgb_pictures_are_full_range_bt601() {
        assert_eq!(ycbcr([0, 0, 0]), (0, 128, 128));
        assert_eq!(ycbcr([255, 255, 255]), (255, 128, 128));
        assert_eq!(ycbcr([255, 0, 0]), (76, 85, 255));
        assert_eq!(ycbcr([0, 255, 0]), (150, 44, 21));
    }
}
