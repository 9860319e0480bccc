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

/// The FIHT2 constants of a configuration, looked up once.
#[derive(Debug, Clone, Copy)]
pub struct Fiht2 {
    /// K/2: the number of pipeline units.
    pub half: usize,
    pub shift: u32,
    pub frac: u32,
}

impl Fiht2 {
    pub fn new(params: &Params) -> Fiht2 {
        Fiht2 {
            half: params.half_angles(),
            shift: params.hough.shift,
            frac: params.hough.frac_bits,
        }
    }

    /// The values entering unit 0 for the pixel at doubled coordinates (x2, y2).
    #[inline]
    pub fn start(&self, x2: i32, y2: i32) -> (i32, i32) {
        (x2 << self.frac, y2 << self.frac)
    }

    /// One pipeline unit: two shifters, an adder and a subtractor.
    #[inline]
    pub fn step(&self, p: i32, q: i32) -> (i32, i32) {
        (p + (q >> self.shift), q - (p >> self.shift))
    }

    /// ρ bin (whole pixels, rounded half up) of a fixed-point value.
    #[inline]
    pub fn rho_bin(&self, p: i32) -> i32 {
        (p + (1 << self.frac)) >> (self.frac + 1)
    }

    /// The fixed-point value as pixels (for error measurements).
    pub fn to_px(&self, p: i32) -> f64 {
        p as f64 / (1u64 << (self.frac + 1)) as f64
    }

    /// The K values p_0..p_{K-1} of one pixel.
    pub fn values(&self, x2: i32, y2: i32, out: &mut [i32]) {
        let (lo, hi) = out.split_at_mut(self.half);
        let (mut p, mut q) = self.start(x2, y2);
        for n in 0..self.half {
            lo[n] = p;
            hi[n] = q;
            (p, q) = self.step(p, q);
        }
    }
}
