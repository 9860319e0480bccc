//! Otsu's threshold (the paper's §5 proposal for changing light): the Y
//! histogram of a frame, and the threshold that maximises the between-class
//! variance, searched within `binarize.otsu_min..=otsu_max`. The chip collects
//! the histogram during a frame and searches it in the blanking; the next frame
//! is binarized with the result.
//!
//! Exact integer arithmetic, as the hardware's: with N pixels, S = Σ i·h(i),
//! and for a split after bin t the pixels w0 = Σ_{i≤t} h(i) and their sum
//! s0 = Σ_{i≤t} i·h(i), the between-class variance is
//!   σ²_B(t) = d(t)² / (N² · w0 · (N − w0)),  d(t) = N·s0 − S·w0,
//! so t beats the best so far when d(t)²·den(best) > d(best)²·den(t), with
//! den = w0·(N − w0): no division. Empty bins after the best tie with it
//! exactly (nothing moves between the classes): the best is then a plateau
//! of bins, and its middle ((first + last) / 2, rounded down) is the split, so
//! a threshold between two separated modes sits mid-gap rather than at the
//! edge of the dark one (the next frame's bar may be a little lighter).
//! Two best splits are searched in the same pass: the plain one over every
//! candidate, and the limited one over the splits whose object class holds
//! at most `Params::otsu_object_limit` pixels (`binarize.otsu_object_max`).
//! Under white clouds the best two-class split lies between blue sky and
//! cloud; limited, it lies below the sky. The plain split is taken when its
//! object class holds at most `Params::otsu_plain_limit` pixels
//! (`binarize.otsu_plain_max`: two thick bars together are more than the
//! limit, a whole sky far more), else the limited one.
//! Below `OTSU_MAX_PIXELS` pixels every product fits 128 bits.

use crate::frame::Frame;
use perch_hdl::{Params, OTSU_BINS, OTSU_BIN_SHIFT};

/// Pixels per bin of Y10 >> OTSU_BIN_SHIFT over the whole frame.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Histogram {
    pub bins: Vec<u32>,
}

impl Histogram {
    /// N, the pixels counted, and S = Σ i·h(i).
    pub fn totals(&self) -> (u128, u128) {
        let n = self.bins.iter().map(|&c| c as u128).sum();
        let s = self
            .bins
            .iter()
            .enumerate()
            .map(|(i, &c)| i as u128 * c as u128)
            .sum();
        (n, s)
    }

    pub fn of(frame: &Frame) -> Histogram {
        let mut bins = vec![0u32; OTSU_BINS];
        for &y in &frame.y {
            bins[(y >> OTSU_BIN_SHIFT) as usize] += 1;
        }
        Histogram { bins }
    }
}

/// The bins t whose split "object when bin ≤ t" is a threshold within the
/// configured bounds: threshold = (t + 1) << OTSU_BIN_SHIFT.
pub fn candidates(params: &Params) -> std::ops::RangeInclusive<usize> {
    let b = &params.binarize;
    let bin = |v: u32| (v >> OTSU_BIN_SHIFT) as usize - 1;
    bin(b.otsu_min)..=bin(b.otsu_max)
}

/// The threshold of a split after bin t.
pub fn threshold_of_bin(t: usize) -> u32 {
    ((t + 1) as u32) << OTSU_BIN_SHIFT
}

/// Otsu's threshold (Y10: object when Y10 < it), or `None` when no candidate
/// split has a positive between-class variance (a flat or one-sided frame) or
/// the best split's class means are less than `binarize.otsu_min_contrast`
/// apart (a frame of sky alone splits its own gradient and noise). The means
/// differ by μ1 − μ0 = |d| / den bins, so the test is
/// 4·|d| ≥ otsu_min_contrast · den (a bin is 4 Y10 levels).
pub fn otsu_threshold(params: &Params, h: &Histogram) -> Option<u32> {
    let (n, s) = h.totals();
    let range = candidates(params);
    let limit = params.otsu_object_limit() as u128;
    let (mut w0, mut s0) = (0u128, 0u128);
    let (mut limited, mut plain) = (BestSplit::default(), BestSplit::default());
    for (t, &c) in h.bins.iter().enumerate().take(range.end() + 1) {
        w0 += c as u128;
        s0 += t as u128 * c as u128;
        if t < *range.start() {
            continue;
        }
        let (d, den) = ((n * s0).abs_diff(s * w0), w0 * (n - w0));
        plain.offer(t, d, den, w0);
        if w0 <= limit {
            limited.offer(t, d, den, w0);
        }
    }
    choose(params, &plain, &limited)
}

/// The split taken at the end of the search: the plain one when it passes
/// the contrast floor and its object class holds at most
/// `Params::otsu_plain_limit` pixels, else the limited one when it passes.
pub fn choose(params: &Params, plain: &BestSplit, limited: &BestSplit) -> Option<u32> {
    plain
        .threshold(params)
        .filter(|_| plain.w0 <= params.otsu_plain_limit() as u128)
        .or_else(|| limited.threshold(params))
}

/// The best split of the search so far: its plateau of bins first..=last,
/// |d|, d², den and its object class w0 (at its first bin: the plateau's
/// bins are empty, so the same over it); none yet: `plateau` is `None`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct BestSplit {
    pub plateau: Option<(usize, usize)>,
    pub d: u128,
    pub d2: u128,
    pub den: u128,
    pub w0: u128,
}

impl BestSplit {
    /// The split after bin t (|d|, den = w0·(N − w0) and w0): it beats the
    /// best when d²·den_best > d_best²·den, extends the best's plateau when
    /// it ties right after it, and counts not at all when den = 0.
    pub fn offer(&mut self, t: usize, d: u128, den: u128, w0: u128) {
        let d2 = d * d;
        if den == 0 {
            return;
        }
        let beats = match self.plateau {
            None => d2 > 0,
            Some(_) => d2 * self.den > self.d2 * den,
        };
        if beats {
            *self = BestSplit {
                plateau: Some((t, t)),
                d,
                d2,
                den,
                w0,
            };
        } else if let Some((first, last)) = self.plateau {
            if d2 * self.den == self.d2 * den && t == last + 1 {
                self.plateau = Some((first, t));
            }
        }
    }

    /// Its threshold (the plateau's middle), when its class means are at
    /// least `otsu_min_contrast` apart: 4·|d| ≥ otsu_min_contrast·den.
    pub fn threshold(&self, params: &Params) -> Option<u32> {
        let contrast = params.binarize.otsu_min_contrast as u128;
        let (first, last) = self.plateau?;
        (self.d << OTSU_BIN_SHIFT >= contrast * self.den)
            .then(|| threshold_of_bin((first + last) / 2))
    }
}

/// A binarizer threshold and whether a detection may trust it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Threshold {
    /// Y10: object when below.
    pub value: u32,
    /// Otsu's split of the frame before passed its contrast floor, or the
    /// configured static threshold (static mode, the first frame). A frame
    /// binarized with an untrusted threshold gives no bar.
    pub trusted: bool,
}

impl Threshold {
    /// The configured threshold (static mode; the first frame after reset).
    pub fn configured(params: &Params) -> Threshold {
        Threshold {
            value: params.binarize.y_threshold,
            trusted: true,
        }
    }
}

/// The bin the frame's mean Y lies in, rounded up: the first t with
/// N·t ≥ S (S = Σ i·h(i)), as the chip finds it from the A(t) = N·t − S it
/// accumulates anyway.
pub fn mean_bin(h: &Histogram) -> usize {
    let (n, s) = h.totals();
    (0..OTSU_BINS)
        .find(|&t| n * t as u128 >= s)
        .unwrap_or(OTSU_BINS - 1)
}

/// The threshold when Otsu's split fails: the otsu_min_contrast below the
/// frame's mean (Y10 = 4·mean_bin − otsu_min_contrast), within the Otsu
/// bounds. A pixel is then object only when it is as much darker than the
/// frame as a split's classes must differ, so a dim sky is not marked
/// whole, as a fixed threshold above it would.
pub fn fallback_threshold(params: &Params, h: &Histogram) -> u32 {
    fallback_of_mean(params, mean_bin(h))
}

/// The fallback for a frame whose mean lies in bin `mean`.
pub fn fallback_of_mean(params: &Params, mean: usize) -> u32 {
    let b = &params.binarize;
    let below = ((mean as i64) << OTSU_BIN_SHIFT) - b.otsu_min_contrast as i64;
    below.clamp(b.otsu_min as i64, b.otsu_max as i64) as u32
}

/// The threshold a frame after this histogram's is binarized with: Otsu's
/// (trusted), or the frame's fallback (untrusted) when Otsu's has none.
pub fn next_threshold(params: &Params, h: &Histogram) -> Threshold {
    match otsu_threshold(params, h) {
        Some(value) => Threshold {
            value,
            trusted: true,
        },
        None => Threshold {
            value: fallback_threshold(params, h),
            trusted: false,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hist(pairs: &[(usize, u32)]) -> Histogram {
        let mut bins = vec![0; OTSU_BINS];
        for &(i, c) in pairs {
            bins[i] = c;
        }
        Histogram { bins }
    }

    #[test]
    fn two_spikes_split_mid_gap() {
        let p = Params::default();
        // Dark at bin 30, sky at bin 150: every t in 30..150 separates them
        // equally; the middle of that plateau is the split.
        let h = hist(&[(30, 1000), (150, 9000)]);
        assert_eq!(
            otsu_threshold(&p, &h),
            Some(threshold_of_bin((30 + 149) / 2))
        );
    }

    #[test]
    fn classes_closer_than_the_contrast_give_none() {
        let mut p = Params::default();
        // Means 32 bins = 128 levels apart: exactly the default contrast.
        let h = hist(&[(100, 1000), (132, 1000)]);
        assert_eq!(
            otsu_threshold(&p, &h),
            Some(threshold_of_bin((100 + 131) / 2))
        );
        p.binarize.otsu_min_contrast = 129;
        assert_eq!(otsu_threshold(&p, &h), None);
    }

    #[test]
    fn a_flat_frame_has_no_threshold_and_falls_back() {
        let p = Params::default();
        assert_eq!(otsu_threshold(&p, &hist(&[(100, 5000)])), None);
        // Bin 100 is Y10 400..403: the fallback sits the contrast below it,
        // untrusted.
        assert_eq!(
            next_threshold(&p, &hist(&[(100, 5000)])),
            Threshold {
                value: 400 - 128,
                trusted: false
            }
        );
    }

    #[test]
    fn the_fallback_is_the_contrast_below_the_rounded_up_mean() {
        let p = Params::default();
        // Mean bin 100.5 rounds up to 101.
        let h = hist(&[(100, 500), (101, 500)]);
        assert_eq!(mean_bin(&h), 101);
        assert_eq!(fallback_threshold(&p, &h), 404 - 128);
        // Mean exactly 100: no rounding.
        assert_eq!(mean_bin(&hist(&[(99, 500), (101, 500)])), 100);
        // Clamped to the Otsu bounds at both ends.
        assert_eq!(
            fallback_threshold(&p, &hist(&[(20, 10)])),
            p.binarize.otsu_min
        );
        assert_eq!(
            fallback_threshold(&p, &hist(&[(255, 10)])),
            p.binarize.otsu_max
        );
        assert_eq!(mean_bin(&hist(&[(0, 10)])), 0);
    }

    #[test]
    fn the_search_stays_within_the_bounds() {
        let mut p = Params::default();
        // A flat histogram: the between-class variance peaks mid-range, so
        // bounds below the middle give their top, bounds above their bottom.
        let h = Histogram {
            bins: vec![100; OTSU_BINS],
        };
        (p.binarize.otsu_min, p.binarize.otsu_max) = (64, 400);
        assert_eq!(otsu_threshold(&p, &h), Some(400));
        (p.binarize.otsu_min, p.binarize.otsu_max) = (600, 1020);
        assert_eq!(otsu_threshold(&p, &h), Some(600));
    }

    #[test]
    fn matches_a_floating_point_otsu_on_a_bimodal_histogram() {
        let mut p = Params::default();
        p.binarize.otsu_max = 1020;
        let mut bins = vec![0u32; OTSU_BINS];
        for (i, b) in bins.iter_mut().enumerate() {
            let g = |m: f64, s: f64, a: f64| a * (-((i as f64 - m) / s).powi(2) / 2.0).exp();
            *b = (g(40.0, 6.0, 800.0) + g(170.0, 12.0, 3000.0)).round() as u32;
        }
        let h = Histogram { bins: bins.clone() };
        let n: f64 = bins.iter().map(|&c| c as f64).sum();
        let mu: f64 = bins
            .iter()
            .enumerate()
            .map(|(i, &c)| i as f64 * c as f64)
            .sum::<f64>()
            / n;
        // The textbook argmax, a plateau of empty bins split in its middle.
        let (mut best, mut first, mut last) = (-1.0, 0, 0);
        for t in candidates(&p) {
            let w = bins[..=t].iter().map(|&c| c as f64).sum::<f64>() / n;
            let m = bins[..=t]
                .iter()
                .enumerate()
                .map(|(i, &c)| i as f64 * c as f64)
                .sum::<f64>()
                / n;
            let v = (mu * w - m).powi(2) / (w * (1.0 - w));
            if v > best {
                (best, first, last) = (v, t, t);
            } else if v == best && t == last + 1 {
                last = t;
            }
        }
        assert!(last > first, "the mixture has empty bins between its modes");
        assert_eq!(
            otsu_threshold(&p, &h),
            Some(threshold_of_bin((first + last) / 2))
        );
    }
}
