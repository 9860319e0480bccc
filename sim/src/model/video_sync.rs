//! The overlay video's sync pulses (`perch_hdl::video_sync`), PCLK by PCLK,
//! from data enable as the camera's lines make it.
//!
//! The rule, stated per stretch of data enable low (a line's blanking, the
//! vertical blanking, or the time before the first line): counting PCLK
//! from the stretch's first, `k`, HSYNC is on at the next PCLK when
//! `2·front ≤ k mod L < 2·(front + width)`, where `L` is the camera's line
//! period. So the pulse ends early when a line begins (the stretch ends) or
//! when the line period ends (in the vertical blanking the pulses repeat
//! every `L`). `L` is measured: PCLK between two rises of data enable where
//! the run after the first was a whole line (2·W PCLK high); until one is
//! measured the count runs on (saturating) without repeating. VSYNC is the
//! input itself. Polarities from `video.*_active_low`.

use perch_hdl::layout::LINE_COUNT_BITS;
use perch_hdl::Params;

/// HSYNC and VSYNC on the pins for each PCLK, given data enable and the
/// camera's VSYNC on each PCLK (the block's output register included:
/// HSYNC follows one PCLK after the PCLK it is decided on).
pub fn sync(p: &Params, de: &[bool], vsync: &[bool]) -> (Vec<bool>, Vec<bool>) {
    let v = &p.video;
    let (start, end) = (
        2 * v.hsync_front_px as u64,
        2 * (v.hsync_front_px + v.hsync_width_px) as u64,
    );
    let top = (1u64 << LINE_COUNT_BITS) - 1;
    let whole = 2 * p.frame.width as u64;
    let n = de.len();
    let mut pulse = vec![false; n];
    // The stretch of data enable low under way: its first PCLK (power-up
    // counts as one), the line period in force, the last rise and whether
    // the run after it was a whole line.
    let mut stretch_start = 0u64;
    let mut period = 0u64;
    let mut last_rise: Option<u64> = None;
    let mut run_whole = false;
    for t in 0..n {
        let now = t as u64;
        let rose = de[t] && (t == 0 || !de[t - 1]);
        let fell = !de[t] && t > 0 && de[t - 1];
        if rose {
            if let Some(r) = last_rise.filter(|_| run_whole) {
                period = (now - r).min(top);
            }
            last_rise = Some(now);
        }
        if fell {
            let run = now - last_rise.unwrap_or(0);
            run_whole = run == whole;
            stretch_start = now;
        }
        if !de[t] {
            let k = now - stretch_start;
            let k = match period {
                0 => k.min(top),
                l => k % l,
            };
            if t + 1 < n {
                pulse[t + 1] = (start..end).contains(&k);
            }
        }
    }
    let hsync = pulse.iter().map(|&on| on ^ v.hsync_active_low).collect();
    let vsync_out = vsync.iter().map(|&on| on ^ v.vsync_active_low).collect();
    (hsync, vsync_out)
}
