//! FIHT2 (eq. 1): the trigonometry-free incremental Hough transform.
//!
//! Unit n holds the pair (p_n, p_{K/2+n}); the next unit gets
//!   p_{n+1}     = p_n     + ε·p_{K/2+n}
//!   p_{K/2+n+1} = p_{K/2+n} − ε·p_n
//! with ε·v an arithmetic right shift by `shift`. p_0 = x and p_{K/2} = y, in
//! half-pixel units with `frac_bits` fraction bits. Each step rotates (x, y) by
//! δ = atan(ε) and grows it by sqrt(1 + ε²), so p_n ≈ g_n·(x cos nδ + y sin nδ)
//! and p_{K/2+n} ≈ g_n·(x cos(90°+nδ) + y sin(90°+nδ)), g_n = (1+ε²)^(n/2).

use perch_hdl::Params;

/// The K fixed-point values p_0..p_{K-1} of the pixel at doubled coordinates (x2, y2).
pub fn fiht2(params: &Params, x2: i32, y2: i32, out: &mut [i32]) {
    let half = params.half_angles();
    debug_assert_eq!(out.len(), 2 * half);
    let s = params.hough.shift;
    let mut p = x2 << params.hough.frac_bits;
    let mut q = y2 << params.hough.frac_bits;
    let (lo, hi) = out.split_at_mut(half);
    for n in 0..half {
        lo[n] = p;
        hi[n] = q;
        let next_p = p + (q >> s);
        let next_q = q - (p >> s);
        p = next_p;
        q = next_q;
    }
}

/// ρ bin (whole pixels, rounded half up) of a fixed-point FIHT2 value.
pub fn rho_bin(params: &Params, p: i32) -> i32 {
    let f = params.hough.frac_bits;
    (p + (1 << f)) >> (f + 1)
}

/// The fixed-point value as pixels (for error measurements).
pub fn to_px(params: &Params, p: i32) -> f64 {
    p as f64 / (1u64 << (params.hough.frac_bits + 1)) as f64
}
