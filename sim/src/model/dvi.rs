//! A DVI link, as the model of the chip's GPDI output (issue 38): a
//! picture sent at the VESA 640x480 60 Hz timing, each pixel clock three
//! TMDS symbols (blue, green, red), HSYNC and VSYNC on blue's control bits
//! in the blanking, green's and red's control bits 0. `receive` is the
//! monitor's side: it finds the blanking by its control symbols and reads
//! the picture and the syncs back, refusing what no transmitter sends.

use super::tmds::{decode, Decoded, TmdsEncoder};

pub use perch_hdl::params::{VideoTiming, VGA_640X480_60};

/// One frame of `picture` (`h_active` x `v_active` pixels, row by row, as
/// [red, green, blue]) on the link: per pixel clock, the symbols of blue,
/// green and red, the encoders' disparities carried from the frame before.
pub fn frame_symbols(
    timing: &VideoTiming,
    picture: &[[u8; 3]],
    encoders: &mut [TmdsEncoder; 3],
) -> Vec<[u16; 3]> {
    assert_eq!(
        picture.len(),
        timing.h_active * timing.v_active,
        "the picture's size"
    );
    let mut out = Vec::with_capacity(timing.h_total() * timing.v_total());
    for y in 0..timing.v_total() {
        for x in 0..timing.h_total() {
            let (de, hsync, vsync) = timing.at(x, y);
            let px = if de {
                picture[y * timing.h_active + x]
            } else {
                [0; 3]
            };
            out.push([
                encoders[0].encode(de, (vsync, hsync), px[2]),
                encoders[1].encode(de, (false, false), px[1]),
                encoders[2].encode(de, (false, false), px[0]),
            ]);
        }
    }
    out
}

/// The symbols of `picture`'s active pixels, row by row, as the link sends
/// them ([blue, green, red]): each line starts from disparity 0, the
/// blanking before it having set it there, so a picture's symbols are the
/// same in every frame that shows it.
pub fn active_symbols(timing: &VideoTiming, picture: &[[u8; 3]]) -> Vec<[u16; 3]> {
    let mut encoders = [TmdsEncoder::default(); 3];
    let all = frame_symbols(timing, picture, &mut encoders);
    let mut out = Vec::with_capacity(picture.len());
    for y in 0..timing.v_active {
        let line = &all[y * timing.h_total()..];
        out.extend_from_slice(&line[..timing.h_active]);
    }
    out
}

/// What a monitor reads from one frame's symbols.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Received {
    /// The active pixels, row by row, as [red, green, blue].
    pub picture: Vec<[u8; 3]>,
    /// Pixel clocks per line, active pixels per line, active lines.
    pub h_total: usize,
    pub h_active: usize,
    pub v_active: usize,
    /// HSYNC pulses and their width (pixel clocks); VSYNC pulses, their
    /// width (pixel clocks), and how many of VSYNC's edges fall on HSYNC's
    /// leading edge; the pulse being the level opposite the idle one.
    pub hsync_pulses: usize,
    pub hsync_width: usize,
    pub vsync_pulses: usize,
    pub vsync_clocks: usize,
    pub vsync_edges_on_hsync: usize,
}

/// The frame `symbols` (one frame, starting at its first active pixel), as
/// a receiver that knows the line length `h_total` reads it; an error names
/// the first symbol it cannot take (a data symbol where the channels
/// disagree on the blanking, a symbol no encoder sends).
pub fn receive(symbols: &[[u16; 3]], h_total: usize, sync_low: bool) -> Result<Received, String> {
    if h_total == 0 || symbols.len() % h_total != 0 {
        return Err(format!(
            "{} symbols are not whole lines of {h_total}",
            symbols.len()
        ));
    }
    let mut picture = vec![];
    let mut line_active = vec![];
    let (mut hsync_pulses, mut hsync_width) = (0, 0);
    let (mut vsync_pulses, mut vsync_clocks, mut vsync_edges_on_hsync) = (0, 0, 0);
    let (mut h_prev, mut v_prev) = (false, false);
    for (line, row) in symbols.chunks(h_total).enumerate() {
        let mut active = 0;
        for (x, s) in row.iter().enumerate() {
            let blank = decode(s[0], false);
            let where_ = || format!("line {line}, pixel clock {x}");
            match blank {
                Some(Decoded::Control(c1, c0)) => {
                    for (ch, &sym) in s.iter().enumerate().skip(1) {
                        if decode(sym, false) != Some(Decoded::Control(false, false)) {
                            return Err(format!(
                                "{}: channel {ch} sends {sym:#05x} in the blanking",
                                where_()
                            ));
                        }
                    }
                    let (h, v) = (c0 != sync_low, c1 != sync_low);
                    if h && !h_prev {
                        hsync_pulses += 1;
                    }
                    if h && line == 0 {
                        hsync_width += 1;
                    }
                    if v && !v_prev {
                        vsync_pulses += 1;
                    }
                    if v != v_prev && h && !h_prev {
                        vsync_edges_on_hsync += 1;
                    }
                    vsync_clocks += v as usize;
                    (h_prev, v_prev) = (h, v);
                }
                _ => {
                    let mut px = [0u8; 3];
                    for (ch, &sym) in s.iter().enumerate() {
                        match decode(sym, true) {
                            Some(Decoded::Data(d)) => px[2 - ch] = d,
                            _ => {
                                return Err(format!(
                                    "{}: channel {ch} sends {sym:#05x}, no data symbol",
                                    where_()
                                ))
                            }
                        }
                    }
                    picture.push(px);
                    active += 1;
                    h_prev = false;
                }
            }
        }
        line_active.push(active);
    }
    let h_active = line_active.iter().copied().max().unwrap_or(0);
    let v_active = line_active.iter().filter(|&&a| a > 0).count();
    if line_active.iter().any(|&a| a != 0 && a != h_active) {
        return Err(format!(
            "active lines of different lengths: {line_active:?}"
        ));
    }
    Ok(Received {
        picture,
        h_total,
        h_active,
        v_active,
        hsync_pulses,
        hsync_width,
        vsync_pulses,
        vsync_clocks,
        vsync_edges_on_hsync,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn picture(t: &VideoTiming, seed: u32) -> Vec<[u8; 3]> {
        (0..t.h_active * t.v_active)
            .map(|i| {
                let v = (i as u32 ^ seed).wrapping_mul(2_654_435_761);
                [(v >> 24) as u8, (v >> 16) as u8, (v >> 8) as u8]
            })
            .collect()
    }

    /// A picture sent at 640x480 60 Hz comes back pixel for pixel, with
    /// 525 HSYNC pulses of 96 pixel clocks and one VSYNC of 2 lines, both
    /// its edges on HSYNC's leading edge, for two frames in a row (the
    /// disparity carried over).
    #[test]
    fn a_frame_round_trips_with_the_vesa_syncs() {
        let t = VGA_640X480_60;
        assert_eq!((t.h_total(), t.v_total()), (800, 525));
        let mut enc = [TmdsEncoder::default(); 3];
        for seed in [1, 2] {
            let pic = picture(&t, seed);
            let symbols = frame_symbols(&t, &pic, &mut enc);
            assert_eq!(symbols.len(), 800 * 525);
            let r = receive(&symbols, t.h_total(), t.sync_low).unwrap();
            assert_eq!((r.h_active, r.v_active), (640, 480));
            assert!(r.picture == pic, "frame {seed}: the picture differs");
            assert_eq!((r.hsync_pulses, r.hsync_width), (525, 96));
            assert_eq!(
                (r.vsync_pulses, r.vsync_clocks, r.vsync_edges_on_hsync),
                (1, 2 * 800, 2)
            );
        }
    }

    /// The alignment's twin: VSYNC's pulse begun one pixel clock after
    /// HSYNC's leading edge (its first symbol sent idle) leaves one edge of
    /// two on HSYNC's.
    #[test]
    fn a_vsync_edge_off_hsyncs_is_counted() {
        let t = VGA_640X480_60;
        let mut symbols = frame_symbols(&t, &picture(&t, 4), &mut [TmdsEncoder::default(); 3]);
        let start = (t.v_active + t.v_front) * t.h_total() + t.h_active + t.h_front;
        assert_eq!(
            t.at(start % t.h_total(), start / t.h_total()),
            (false, false, false)
        );
        // HSYNC's pulse begins there; VSYNC still idle for one clock.
        symbols[start][0] = TmdsEncoder::default().encode(false, (true, false), 0);
        let r = receive(&symbols, t.h_total(), t.sync_low).unwrap();
        assert_eq!((r.vsync_pulses, r.vsync_edges_on_hsync), (1, 1));
    }

    /// The twins: one symbol changed in the picture is a pixel that differs
    /// (or a symbol refused), and a data symbol in green's blanking is named.
    #[test]
    fn a_wrong_symbol_is_seen() {
        let t = VGA_640X480_60;
        let pic = picture(&t, 3);
        let good = frame_symbols(&t, &pic, &mut [TmdsEncoder::default(); 3]);
        let mut bad = good.clone();
        bad[5 * 800 + 7][1] ^= 1;
        match receive(&bad, t.h_total(), t.sync_low) {
            Ok(r) => assert_ne!(r.picture[5 * 640 + 7], pic[5 * 640 + 7]),
            Err(e) => assert!(e.contains("line 5, pixel clock 7"), "{e}"),
        }
        let mut bad = good;
        bad[700][1] = TmdsEncoder::default().encode(true, (false, false), 0x5a);
        let e = receive(&bad, t.h_total(), t.sync_low).unwrap_err();
        assert!(
            e.starts_with("line 0, pixel clock 700: channel 1 sends"),
            "{e}"
        );
    }
}
