//! Camera capture: Y extraction, flags, frame checks and resynchronization,
//! across the PCLK → system clock crossing.

use perch_hdl::{Params, YuvOrder};
use perch_sim::harness::camera_capture::{capture, Token};
use perch_sim::stimulus::{dvp_stream, CameraTiming};

const W: usize = 32;
const H: usize = 24;

fn params(order: YuvOrder) -> Params {
    let mut p = Params::default();
    p.frame.width = W as u32;
    p.frame.height = H as u32;
    p.frame.yuv_order = order;
    p.region.valid_radius = 4;
    p.region.bar_diameter_min = 2;
    p.region.bar_diameter_max = 8;
    p.validate().unwrap();
    p
}

/// Frame `f`'s lines of words: Y = distinct per pixel, chroma 512 + something.
fn lines(f: u16, order: YuvOrder, rows: usize) -> Vec<Vec<u16>> {
    (0..rows)
        .map(|r| {
            (0..W)
                .flat_map(|c| {
                    let y = (f * 97 + r as u16 * 31 + c as u16 * 7) % 1024;
                    let chroma = 512 + (c as u16 % 2);
                    match order {
                        YuvOrder::Yuyv => [y, chroma],
                        YuvOrder::Uyvy => [chroma, y],
                    }
                })
                .collect()
        })
        .collect()
}

/// The pixel tokens a well-formed frame gives, up to `rows` lines.
fn pixels(f: u16, order: YuvOrder, rows: usize) -> Vec<Token> {
    let y_at = if order == YuvOrder::Yuyv { 0 } else { 1 };
    let mut out = vec![];
    for (r, line) in lines(f, order, rows).iter().enumerate() {
        for c in 0..W {
            out.push(Token::Pixel {
                y: line[2 * c + y_at],
                sof: r == 0 && c == 0,
                sol: c == 0,
                eof: r == H - 1 && c == W - 1,
            });
        }
    }
    out
}

#[test]
fn good_frames_give_every_y_with_flags_and_an_ok_verdict_in_both_orders_and_clock_ratios() {
    for order in [YuvOrder::Yuyv, YuvOrder::Uyvy] {
        let p = params(order);
        let stream = dvp_stream(
            &[lines(0, order, H), lines(1, order, H)],
            &CameraTiming::short(42_000),
        );
        // Camera slower than the system (24 MHz vs 100 MHz), and a ratio near 1.
        for (pclk_ns, sys_ns) in [(42u64, 10u64), (12, 10)] {
            let mut want = pixels(0, order, H);
            want.push(Token::EndOk);
            want.extend(pixels(1, order, H));
            want.push(Token::EndOk);
            assert_eq!(
                capture(&p, &stream, pclk_ns * 1000, sys_ns * 1000),
                want,
                "{order:?} {pclk_ns}/{sys_ns} ns"
            );
        }
    }
}

#[test]
fn bad_lines_and_frames_are_flagged_dropped_and_capture_resynchronizes() {
    let order = YuvOrder::Yuyv;
    let p = params(order);
    let good = lines(9, order, H);
    let mut short_line = lines(2, order, H);
    short_line[5].truncate(2 * W - 2);
    let mut long_line = lines(3, order, H);
    long_line[7].extend([100, 512]);
    let extra_line = lines(4, order, H + 1);
    let missing_lines = lines(5, order, H - 3);
    let stream = dvp_stream(
        &[
            short_line,
            good.clone(),
            long_line,
            extra_line,
            missing_lines,
            good.clone(),
        ],
        &CameraTiming::short(42_000),
    );
    let mut want = vec![];
    // Short line 5: its pixels pass, the line end finds the count wrong.
    want.extend(pixels(2, order, 6).into_iter().take(5 * W + W - 1));
    want.push(Token::EndBad);
    want.extend(pixels(9, order, H));
    want.push(Token::EndOk);
    // Long line 7: the word after 2W is the error.
    want.extend(pixels(3, order, 8));
    want.push(Token::EndBad);
    // One line too many: the whole frame, then the verdict at the extra line.
    want.extend(pixels(4, order, H));
    want.push(Token::EndBad);
    // Too few lines: no end of frame; the next VSYNC says bad.
    want.extend(pixels(5, order, H - 3));
    want.push(Token::EndBad);
    want.extend(pixels(9, order, H));
    want.push(Token::EndOk);
    assert_eq!(capture(&p, &stream, 42_000, 10_000), want);
}
