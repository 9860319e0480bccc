//! Seeded synthetic camera scenes with ground truth: an upward camera sees a
//! bright sky and, perhaps, a dark bar crossing the frame.
//!
//! Geometry is the model's: x = col + 0.5 − W/2, y = row + 0.5 − H/2 (y down),
//! a bar's centre line is x cos θ + y sin θ = ρ with θ in [0°, 180°).
//! Sizes scale with the configuration (valid radius, diameter range, frame),
//! so reduced configurations get proportionate scenes.

use crate::frame::Frame;
use perch_hdl::Params;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SceneKind {
    /// One bar, low noise.
    Clean,
    /// One bar, strong noise and an illumination gradient.
    Noisy,
    /// One bar and dark clutter in the outer area.
    Clutter,
    /// Two bars through the valid region: the thicker one is the answer.
    TwoBars,
    /// A bar with a bright specular stripe along part of its length.
    Specular,
    /// A washed-out bar, and dark blocks lined up along another line through
    /// the valid region but outside the inner circle (the Fig. 10 trap).
    WashedOutTrap,
    /// A bar within 3° of vertical in the image (θ near 0°/180°).
    NearVertical,
    /// Negative: a bar broken across the whole inner circle.
    BrokenInner,
    /// Negative: a bar entirely outside the inner circle.
    Outside,
    /// Negative: clutter alone (outer blobs, specks inside).
    ClutterOnly,
    /// Negative: a pair of thin parallel cables.
    Cables,
    /// One bar against a dim (dusk) sky darker than the static threshold.
    Dusk,
    /// One washed-out bar in haze: bright sky, the bar lighter than the
    /// static threshold.
    Haze,
    /// A sequence whose light falls from day to dusk while the bar stays
    /// (`sequence`); judged on every frame, the chip's way (the threshold of
    /// the frame before).
    LightingChange,
    /// A shiny bar: a bright stripe a tenth to a sixth of its diameter wide
    /// along most of its length, splitting its blob in two.
    StrongSpecular,
    /// Negative: nothing but sky, with a strong gradient and noise.
    EmptySky,
    /// Negative: a dim (dusk) sky darker than the static threshold, with a
    /// gradient, dark clutter outside the inner circle and specks inside:
    /// Otsu's split of it fails its contrast floor.
    DimEmptySky,
    /// Negative: a cloud's shadow, a large soft-edged darker region of the
    /// sky, over the inner circle.
    CloudShadow,
    /// Negative: two thin cables only 2 to 8 px apart (a hollow "bar").
    CloseCables,
    /// Two crossing bars: the thicker one nearer the edge of the valid
    /// region, so its chord in the frame is shorter than the thinner one's
    /// (under 0.8 of it). The thicker (nearer) one is the answer.
    CrossingBars,
}

impl SceneKind {
    pub const ALL: [SceneKind; 20] = [
        SceneKind::Clean,
        SceneKind::Noisy,
        SceneKind::Clutter,
        SceneKind::TwoBars,
        SceneKind::Specular,
        SceneKind::WashedOutTrap,
        SceneKind::NearVertical,
        SceneKind::BrokenInner,
        SceneKind::Outside,
        SceneKind::ClutterOnly,
        SceneKind::Cables,
        SceneKind::Dusk,
        SceneKind::Haze,
        SceneKind::LightingChange,
        SceneKind::StrongSpecular,
        SceneKind::EmptySky,
        SceneKind::DimEmptySky,
        SceneKind::CloudShadow,
        SceneKind::CloseCables,
        SceneKind::CrossingBars,
    ];

    /// The kinds before Otsu's threshold and the highlight tolerance came
    /// (the static threshold's table).
    pub const DAYLIGHT: [SceneKind; 11] = [
        SceneKind::Clean,
        SceneKind::Noisy,
        SceneKind::Clutter,
        SceneKind::TwoBars,
        SceneKind::Specular,
        SceneKind::WashedOutTrap,
        SceneKind::NearVertical,
        SceneKind::BrokenInner,
        SceneKind::Outside,
        SceneKind::ClutterOnly,
        SceneKind::Cables,
    ];

    /// The name on the command line (`perch scene --kind`).
    pub fn cli_name(self) -> &'static str {
        match self {
            SceneKind::Clean => "clean",
            SceneKind::Noisy => "noisy",
            SceneKind::Clutter => "clutter",
            SceneKind::TwoBars => "two-bars",
            SceneKind::Specular => "specular",
            SceneKind::WashedOutTrap => "trap",
            SceneKind::NearVertical => "near-vertical",
            SceneKind::BrokenInner => "broken-inner",
            SceneKind::Outside => "outside",
            SceneKind::ClutterOnly => "clutter-only",
            SceneKind::Cables => "cables",
            SceneKind::Dusk => "dusk",
            SceneKind::Haze => "haze",
            SceneKind::LightingChange => "lighting-change",
            SceneKind::StrongSpecular => "strong-specular",
            SceneKind::EmptySky => "empty-sky",
            SceneKind::DimEmptySky => "dim-empty-sky",
            SceneKind::CloudShadow => "cloud-shadow",
            SceneKind::CloseCables => "close-cables",
            SceneKind::CrossingBars => "crossing-bars",
        }
    }

    /// The kind a command-line name stands for.
    pub fn from_cli_name(name: &str) -> Option<SceneKind> {
        SceneKind::ALL.into_iter().find(|k| k.cli_name() == name)
    }

    /// The name in tables.
    pub fn name(self) -> &'static str {
        match self {
            SceneKind::Clean => "clean",
            SceneKind::Noisy => "noise+gradient",
            SceneKind::Clutter => "outer clutter",
            SceneKind::TwoBars => "two bars",
            SceneKind::Specular => "specular highlight",
            SceneKind::WashedOutTrap => "washed-out + blocks (Fig. 10)",
            SceneKind::NearVertical => "within 3° of vertical",
            SceneKind::BrokenInner => "neg: broken across inner",
            SceneKind::Outside => "neg: outside inner circle",
            SceneKind::ClutterOnly => "neg: clutter alone",
            SceneKind::Cables => "neg: two thin cables",
            SceneKind::Dusk => "dusk",
            SceneKind::Haze => "haze (washed-out bar)",
            SceneKind::LightingChange => "day to dusk (sequence)",
            SceneKind::StrongSpecular => "strong specular highlight",
            SceneKind::EmptySky => "neg: empty sky",
            SceneKind::DimEmptySky => "neg: dim empty sky, clutter",
            SceneKind::CloudShadow => "neg: cloud shadow",
            SceneKind::CloseCables => "neg: cables 2-8 px apart",
            SceneKind::CrossingBars => "crossing bars, thick one nearer",
        }
    }

    pub fn is_negative(self) -> bool {
        matches!(
            self,
            SceneKind::BrokenInner
                | SceneKind::Outside
                | SceneKind::ClutterOnly
                | SceneKind::Cables
                | SceneKind::EmptySky
                | SceneKind::DimEmptySky
                | SceneKind::CloudShadow
                | SceneKind::CloseCables
        )
    }
}

/// The bar a correct detector reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bar {
    pub theta_deg: f64,
    pub rho_px: f64,
    pub diameter_px: f64,
}

impl Bar {
    /// Does a detection (θ, ρ) match this bar within the tolerances? Handles the
    /// 0°/180° wrap, where (θ, ρ) and (θ ± 180°, −ρ) are the same line.
    pub fn matches(&self, theta_deg: f64, rho_px: f64, theta_tol: f64, rho_tol: f64) -> bool {
        let mut d = theta_deg - self.theta_deg;
        let mut rho = rho_px;
        if d > 90.0 {
            d -= 180.0;
            rho = -rho;
        } else if d < -90.0 {
            d += 180.0;
            rho = -rho;
        }
        d.abs() <= theta_tol && (rho - self.rho_px).abs() <= rho_tol
    }
}

#[derive(Debug, Clone)]
pub struct Scene {
    pub kind: SceneKind,
    pub seed: u64,
    pub frame: Frame,
    /// `None` for negatives: a correct detector reports `found: false`.
    pub truth: Option<Bar>,
}

/// A luminance canvas in Y10 units before noise and quantization.
struct Canvas {
    w: usize,
    h: usize,
    lum: Vec<f32>,
}

impl Canvas {
    fn xy(&self, i: usize) -> (f64, f64) {
        c_xy(self.w, self.h, i)
    }

    /// Y10 with sensor noise of standard deviation `sigma`.
    fn quantize(&self, rng: &mut ChaCha8Rng, sigma: f64) -> Vec<u16> {
        self.lum
            .iter()
            .map(|&v| (v as f64 + noise(rng, sigma)).round().clamp(0.0, 1023.0) as u16)
            .collect()
    }

    /// Paint every pixel whose centre satisfies `inside` with `value(i)`.
    fn paint(
        &mut self,
        inside: impl Fn(f64, f64) -> bool,
        mut value: impl FnMut(usize) -> Option<f32>,
    ) {
        for i in 0..self.lum.len() {
            let (x, y) = self.xy(i);
            if inside(x, y) {
                if let Some(v) = value(i) {
                    self.lum[i] = v;
                }
            }
        }
    }
}

/// Signed distance of (x, y) from the line (θ, ρ), and position along it.
fn line_coords(theta_deg: f64, rho: f64, x: f64, y: f64) -> (f64, f64) {
    let t = theta_deg.to_radians();
    (x * t.cos() + y * t.sin() - rho, -x * t.sin() + y * t.cos())
}

/// Length of the line's chord through the frame (sampled).
fn chord_in_frame(w: f64, h: f64, theta_deg: f64, rho: f64) -> f64 {
    let t = theta_deg.to_radians();
    let (fx, fy) = (rho * t.cos(), rho * t.sin());
    let (dx, dy) = (-t.sin(), t.cos());
    let mut len = 0.0;
    let mut s = -1000.0;
    while s < 1000.0 {
        let (x, y) = (fx + s * dx, fy + s * dy);
        if x.abs() < w / 2.0 && y.abs() < h / 2.0 {
            len += 0.5;
        }
        s += 0.5;
    }
    len
}

/// Approximately normal noise (sum of four uniforms), standard deviation `sigma`.
fn noise(rng: &mut ChaCha8Rng, sigma: f64) -> f64 {
    let s: f64 = (0..4).map(|_| rng.gen::<f64>() - 0.5).sum();
    s * sigma * 3f64.sqrt()
}

struct Ranges {
    r_v: f64,
    r_i: f64,
    d_min: f64,
    d_max: f64,
    w: f64,
    h: f64,
}

impl Ranges {
    fn new(p: &Params) -> Ranges {
        Ranges {
            r_v: p.region.valid_radius as f64,
            r_i: p.inner_radius() as f64,
            d_min: p.region.bar_diameter_min as f64,
            d_max: p.region.bar_diameter_max as f64,
            w: p.frame.width as f64,
            h: p.frame.height as f64,
        }
    }
    /// Diameters a detector must accept: clear of both ends of the range
    /// (a bar between two sampled angles shows a few bins narrower).
    fn diameter(&self, rng: &mut ChaCha8Rng) -> f64 {
        let lo = (self.d_min + 4.0).min(self.d_max);
        let hi = (self.d_max * 0.7).max(lo);
        rng.gen_range(lo..=hi)
    }
    fn rho(&self, rng: &mut ChaCha8Rng, frac: f64) -> f64 {
        rng.gen_range(-frac * self.r_v..=frac * self.r_v)
    }
}

/// Synthesize one scene. The same (params, kind, seed) always gives the same scene.
pub fn synthesize(params: &Params, kind: SceneKind, seed: u64) -> Scene {
    synthesize_pair(params, kind, seed).1
}

/// A scene's light: the sky, the dark of its objects, the illumination
/// gradient (amplitude, direction) and the sensor noise.
struct Light {
    sky: f64,
    dark: f64,
    amp: f64,
    dir: f64,
    sigma: f64,
}

impl Light {
    /// Daylight, noisier for `Noisy`; other light for dusk, haze and the
    /// empty skies (drawn after the daylight values, so daylight scenes keep theirs).
    fn draw(kind: SceneKind, rng: &mut ChaCha8Rng) -> Light {
        let noisy = kind == SceneKind::Noisy;
        let sky = rng.gen_range(560.0..900.0);
        let amp = if noisy {
            rng.gen_range(80.0..150.0)
        } else {
            rng.gen_range(0.0..40.0)
        };
        let dir = rng.gen_range(0.0..std::f64::consts::TAU);
        let sigma = if noisy {
            rng.gen_range(20.0..35.0)
        } else {
            rng.gen_range(3.0..10.0)
        };
        let dark = if noisy {
            rng.gen_range(60.0..140.0)
        } else {
            rng.gen_range(80.0..220.0)
        };
        let (sky, dark, amp) = match kind {
            SceneKind::Dusk => (
                rng.gen_range(190.0..330.0),
                rng.gen_range(20.0..90.0),
                amp / 2.0,
            ),
            SceneKind::Haze => (
                rng.gen_range(760.0..960.0),
                rng.gen_range(420.0..540.0),
                amp,
            ),
            SceneKind::EmptySky => (sky, dark, rng.gen_range(60.0..150.0)),
            SceneKind::DimEmptySky => (
                rng.gen_range(170.0..330.0),
                rng.gen_range(20.0..90.0),
                rng.gen_range(30.0..120.0),
            ),
            _ => (sky, dark, amp),
        };
        Light {
            sky,
            dark,
            amp,
            dir,
            sigma,
        }
    }
}

/// A scene being drawn: its canvas, its random stream, the ranges and the light.
struct Sketch<'a> {
    c: Canvas,
    rng: ChaCha8Rng,
    r: &'a Ranges,
    light: Light,
    half_diag: f64,
    seed: u64,
}

impl Sketch<'_> {
    /// The illumination gradient at (x, y): full strength on the sky.
    fn gradient(&self) -> impl Fn(f64, f64) -> f64 {
        let (amp, dir, half_diag) = (self.light.amp, self.light.dir, self.half_diag);
        move |x, y| amp * (x * dir.cos() + y * dir.sin()) / half_diag
    }

    /// A bar (θ, ρ, diameter) of luminance `lum`.
    fn bar(&mut self, theta: f64, rho: f64, d: f64, lum: f64) {
        self.c.paint(
            |x, y| line_coords(theta, rho, x, y).0.abs() <= d / 2.0,
            |_| Some(lum as f32),
        );
    }

    /// `count` blobs (ellipses or rectangles) clear of the inner circle.
    fn blobs_outside(&mut self, count: usize, lum: (f64, f64)) {
        let r = self.r;
        for _ in 0..count {
            let rng = &mut self.rng;
            let rad = rng.gen_range(0.04..0.12) * r.h;
            let (bx, by) = loop {
                let bx = rng.gen_range(-r.w / 2.0..r.w / 2.0);
                let by = rng.gen_range(-r.h / 2.0..r.h / 2.0);
                if (bx * bx + by * by).sqrt() > r.r_i + rad + 4.0 {
                    break (bx, by);
                }
            };
            let (ax, ay) = (rad * rng.gen_range(0.5..1.0), rad * rng.gen_range(0.5..1.0));
            let lum = rng.gen_range(lum.0..lum.1) as f32;
            let square = rng.gen_bool(0.5);
            self.c.paint(
                |x, y| {
                    let (u, v) = ((x - bx) / ax, (y - by) / ay);
                    if square {
                        u.abs() <= 1.0 && v.abs() <= 1.0
                    } else {
                        u * u + v * v <= 1.0
                    }
                },
                |_| Some(lum),
            );
        }
    }

    /// Small dark specks (radius 1..3 px) within 0.7 R_i of the centre.
    fn specks_inside(&mut self, count: usize) {
        let (r_i, dark) = (self.r.r_i, self.light.dark);
        for _ in 0..count {
            let (sx, sy) = (
                self.rng.gen_range(-r_i..r_i) * 0.7,
                self.rng.gen_range(-r_i..r_i) * 0.7,
            );
            let rad = self.rng.gen_range(1.0..3.0);
            self.c.paint(
                |x, y| (x - sx).powi(2) + (y - sy).powi(2) <= rad * rad,
                |_| Some(dark as f32),
            );
        }
    }

    /// What the scene kind draws, and its bar if it has one to find.
    fn objects(&mut self, kind: SceneKind) -> Option<Bar> {
        match kind {
            SceneKind::Clean
            | SceneKind::Noisy
            | SceneKind::Clutter
            | SceneKind::NearVertical
            | SceneKind::Dusk
            | SceneKind::Haze => self.shadowed_bar(kind),
            SceneKind::CloudShadow => self.cloud_shadow(),
            SceneKind::CloseCables => {
                let theta: f64 = self.rng.gen_range(0.0..180.0);
                let rho = self.r.rho(&mut self.rng, 0.6);
                let width = self.rng.gen_range(1.0..2.5f64);
                let sep = width + self.rng.gen_range(2.0..8.0);
                self.cable_pair(theta, rho, width, sep)
            }
            SceneKind::CrossingBars => self.crossing_bars(),
            SceneKind::TwoBars => self.two_bars(),
            SceneKind::Specular | SceneKind::StrongSpecular => {
                self.specular(kind == SceneKind::StrongSpecular)
            }
            SceneKind::WashedOutTrap => self.washed_out_trap(),
            SceneKind::BrokenInner => self.broken_inner(),
            SceneKind::Outside => self.outside(),
            SceneKind::ClutterOnly => {
                let n = self.rng.gen_range(5..=12);
                self.blobs_outside(n, (60.0, 250.0));
                let n = self.rng.gen_range(2..=6);
                self.specks_inside(n);
                None
            }
            SceneKind::EmptySky => None,
            SceneKind::DimEmptySky => {
                let dark = self.light.dark;
                let n = self.rng.gen_range(3..=8);
                self.blobs_outside(n, (dark * 0.5, dark * 1.5));
                let n = self.rng.gen_range(0..=4);
                self.specks_inside(n);
                None
            }
            SceneKind::LightingChange => unreachable!("a sequence, drawn by light_sequence"),
            SceneKind::Cables => {
                let theta: f64 = self.rng.gen_range(0.0..180.0);
                let rho = self.r.rho(&mut self.rng, 0.6);
                let width = self
                    .rng
                    .gen_range(1.0..2.5f64)
                    .min(self.r.d_min * 0.4)
                    .max(1.0);
                let sep = self.rng.gen_range(1.5..4.0) * self.r.d_min + width;
                self.cable_pair(theta, rho, width, sep)
            }
        }
    }

    /// One bar, partly shadowed (a fraction of the gradient reaches it);
    /// clutter outside the inner circle for `Clutter`.
    fn shadowed_bar(&mut self, kind: SceneKind) -> Option<Bar> {
        let theta = if kind == SceneKind::NearVertical {
            self.rng.gen_range(-3.0..3.0f64).rem_euclid(180.0)
        } else {
            self.rng.gen_range(0.0..180.0)
        };
        let (rho, d) = (
            self.r.rho(&mut self.rng, 0.8),
            self.r.diameter(&mut self.rng),
        );
        let (grad, dark, w, r) = (self.gradient(), self.light.dark, self.c.w, self.r);
        self.c.paint(
            |x, y| line_coords(theta, rho, x, y).0.abs() <= d / 2.0,
            |i| {
                let (x, y) = (((i % w) as f64) - r.w / 2.0, ((i / w) as f64) - r.h / 2.0);
                Some((dark + 0.3 * grad(x, y)) as f32)
            },
        );
        if kind == SceneKind::Clutter {
            let n = self.rng.gen_range(4..=10);
            self.blobs_outside(n, (60.0, 250.0));
        }
        Some(Bar {
            theta_deg: theta,
            rho_px: rho,
            diameter_px: d,
        })
    }

    /// A large disc darker by 150..300, its soft edge (a twentieth of its
    /// radius) crossing the inner circle within 0.6 R_i of the centre: a
    /// dark region whose edge is a curve across the view.
    fn cloud_shadow(&mut self) -> Option<Bar> {
        let rad = self.rng.gen_range(0.4..1.0) * self.r.h;
        let phi = self.rng.gen_range(0.0..std::f64::consts::TAU);
        let at = rad + self.rng.gen_range(-0.6..0.6) * self.r.r_i;
        let (cx, cy) = (at * phi.cos(), at * phi.sin());
        let depth = self.rng.gen_range(150.0..300.0);
        for i in 0..self.c.lum.len() {
            let (x, y) = self.c.xy(i);
            let e = ((x - cx).powi(2) + (y - cy).powi(2)).sqrt() / rad;
            let k = ((1.025 - e) / 0.05).clamp(0.0, 1.0);
            self.c.lum[i] -= (depth * k) as f32;
        }
        None
    }

    /// Two thin parallel cables `sep` apart about ρ: not a bar.
    fn cable_pair(&mut self, theta: f64, rho: f64, width: f64, sep: f64) -> Option<Bar> {
        let dark = self.light.dark;
        self.bar(theta, rho - sep / 2.0, width, dark);
        self.bar(theta, rho + sep / 2.0, width, dark);
        None
    }

    /// A thick bar crossed by a thinner one whose chord in the frame is
    /// longer; the thick one is the bar to find.
    fn crossing_bars(&mut self) -> Option<Bar> {
        let (r, rng) = (self.r, &mut self.rng);
        let (a, b) = loop {
            let t1: f64 = rng.gen_range(0.0..180.0);
            let t2 = (t1 + rng.gen_range(30.0..150.0)).rem_euclid(180.0);
            let r1 = rng.gen_range(0.5..0.85) * r.r_v * if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
            let r2 = r.rho(rng, 0.3);
            let d1 = rng.gen_range((r.d_min + 14.0).min(r.d_max * 0.7)..=r.d_max * 0.7);
            let d2 = rng.gen_range((r.d_min + 2.0).min(d1 / 2.0)..=d1 / 2.0);
            let (c1, c2) = (
                chord_in_frame(r.w, r.h, t1, r1),
                chord_in_frame(r.w, r.h, t2, r2),
            );
            if c1 < 0.8 * c2 {
                break ((t1, r1, d1), (t2, r2, d2));
            }
        };
        self.pair_of_bars(a, b)
    }

    /// Two bars of comparable chords (the Hough threshold is relative to
    /// the strongest vote); the thicker is the bar to find.
    fn two_bars(&mut self) -> Option<Bar> {
        let (r, rng) = (self.r, &mut self.rng);
        let (a, b) = loop {
            let t1: f64 = rng.gen_range(0.0..180.0);
            let t2 = (t1 + rng.gen_range(20.0..160.0)).rem_euclid(180.0);
            let (r1, r2) = (r.rho(rng, 0.8), r.rho(rng, 0.8));
            let d1 = rng.gen_range((r.d_min + 12.0).min(r.d_max * 0.7)..=r.d_max * 0.7);
            let d2 = rng.gen_range((r.d_min + 4.0).min(d1 - 8.0)..=d1 - 8.0);
            let (c1, c2) = (
                chord_in_frame(r.w, r.h, t1, r1),
                chord_in_frame(r.w, r.h, t2, r2),
            );
            if c1.min(c2) >= 0.85 * c1.max(c2) {
                break ((t1, r1, d1), (t2, r2, d2));
            }
        };
        self.pair_of_bars(a, b)
    }

    /// Bars `b` then `a` (θ, ρ, diameter); `a` is the truth.
    fn pair_of_bars(&mut self, a: (f64, f64, f64), b: (f64, f64, f64)) -> Option<Bar> {
        let dark = self.light.dark;
        self.bar(b.0, b.1, b.2, dark);
        self.bar(a.0, a.1, a.2, dark);
        Some(Bar {
            theta_deg: a.0,
            rho_px: a.1,
            diameter_px: a.2,
        })
    }

    /// A bar with a bright stripe along it: short and thin, or (`strong`)
    /// long and a tenth to a sixth of its width.
    fn specular(&mut self, strong: bool) -> Option<Bar> {
        let (r, half_diag) = (self.r, self.half_diag);
        let theta = self.rng.gen_range(0.0..180.0);
        let rho = r.rho(&mut self.rng, 0.8);
        let d = self
            .rng
            .gen_range((r.d_min + 10.0).min(r.d_max * 0.7)..=r.d_max * 0.7);
        self.bar(theta, rho, d, self.light.dark);
        let rng = &mut self.rng;
        let off = rng.gen_range(-d / 4.0..=d / 4.0);
        let (stripe, len, at) = if strong {
            (
                rng.gen_range(0.1..0.17) * d,
                rng.gen_range(0.5..0.9) * 2.0 * half_diag,
                rng.gen_range(-r.w / 8.0..r.w / 8.0),
            )
        } else {
            (
                rng.gen_range(2.0..3.0),
                rng.gen_range(0.15..0.25) * r.w,
                rng.gen_range(-r.w / 4.0..r.w / 4.0),
            )
        };
        let bright = rng.gen_range(850.0..1000.0) as f32;
        self.c.paint(
            |x, y| {
                let (dist, along) = line_coords(theta, rho, x, y);
                (dist - off).abs() <= stripe / 2.0 && (along - at).abs() <= len / 2.0
            },
            |_| Some(bright),
        );
        Some(Bar {
            theta_deg: theta,
            rho_px: rho,
            diameter_px: d,
        })
    }

    /// Fig. 10's trap: a washed-out bar half covered with dark speckle, and
    /// dark blocks along a second line outside the inner circle, nearly touching.
    fn washed_out_trap(&mut self) -> Option<Bar> {
        let (r, half_diag, dark) = (self.r, self.half_diag, self.light.dark);
        let rng = &mut self.rng;
        let theta: f64 = rng.gen_range(0.0..180.0);
        let rho = r.rho(rng, 0.6);
        let d = rng.gen_range((r.d_min + 8.0).min(r.d_max * 0.45)..=r.d_max * 0.45);
        let coverage = rng.gen_range(0.45..0.55);
        let faint = rng.gen_range(450.0..600.0) as f32;
        let mut speckle = ChaCha8Rng::seed_from_u64(self.seed.wrapping_mul(31) + 7);
        self.c.paint(
            |x, y| line_coords(theta, rho, x, y).0.abs() <= d / 2.0,
            |_| {
                Some(if speckle.gen_bool(coverage) {
                    dark as f32
                } else {
                    faint
                })
            },
        );
        let rng = &mut self.rng;
        let t2 = (theta + rng.gen_range(30.0..150.0)).rem_euclid(180.0);
        let r2 = r.rho(rng, 0.7);
        let side = rng.gen_range(0.55..0.75) * r.d_max;
        let gap = 0.1 * side;
        let start = (r.r_i * r.r_i - r2 * r2).max(0.0).sqrt() + side * 0.75;
        let block_lum = rng.gen_range(60.0..200.0) as f32;
        for sign in [-1.0, 1.0] {
            let mut at = start + side / 2.0;
            while at < half_diag {
                let centre = sign * at;
                self.c.paint(
                    |x, y| {
                        let (dist, along) = line_coords(t2, r2, x, y);
                        dist.abs() <= side / 2.0 && (along - centre).abs() <= side / 2.0
                    },
                    |_| Some(block_lum),
                );
                at += side + gap;
            }
        }
        Some(Bar {
            theta_deg: theta,
            rho_px: rho,
            diameter_px: d,
        })
    }

    /// A bar with a gap over the inner circle: no bar through the centre.
    fn broken_inner(&mut self) -> Option<Bar> {
        let (theta, rho, d) = (
            self.rng.gen_range(0.0..180.0),
            self.r.rho(&mut self.rng, 0.8),
            self.r.diameter(&mut self.rng),
        );
        let (gap, dark) = (self.r.r_i + 6.0, self.light.dark);
        self.c.paint(
            |x, y| line_coords(theta, rho, x, y).0.abs() <= d / 2.0 && x * x + y * y > gap * gap,
            |_| Some(dark as f32),
        );
        None
    }

    /// A bar clear of the inner circle.
    fn outside(&mut self) -> Option<Bar> {
        let theta: f64 = self.rng.gen_range(0.0..180.0);
        let d = self.r.diameter(&mut self.rng);
        let near = self.r.r_i + d / 2.0 + 8.0;
        let dist = self.rng.gen_range(near..near + 0.25 * self.r.h);
        let rho = if self.rng.gen_bool(0.5) { dist } else { -dist };
        self.bar(theta, rho, d, self.light.dark);
        None
    }
}

/// A scene and the camera frame before it: the same view with its own
/// sensor noise (a lighting-change sequence's frame before its last). The
/// chip binarizes a frame with the threshold of the one before, so this is
/// how it sees a scene.
pub fn synthesize_pair(params: &Params, kind: SceneKind, seed: u64) -> (Frame, Scene) {
    synthesize_pair_wide(params, kind, seed, (0, 0))
}

/// `synthesize_pair` painted `margin` (columns, lines) further out on each
/// side: the same scene and draws (every object is placed by the frame's
/// size), more of its sky, for a wide lens to see; its frames are the
/// wider ones, the frame's centre theirs. Sensor noise is drawn over the
/// wider canvas, so it is not the narrow one's. Not for the lighting
/// sequence (its frames are the narrow ones).
pub fn synthesize_pair_wide(
    params: &Params,
    kind: SceneKind,
    seed: u64,
    margin: (usize, usize),
) -> (Frame, Scene) {
    if kind == SceneKind::LightingChange {
        assert_eq!(
            margin,
            (0, 0),
            "the lighting sequence is painted at the frame's size"
        );
        let mut frames = light_sequence(params, seed);
        let last = frames.pop().expect("a sequence has frames");
        let before = frames.pop().expect("a sequence has two frames");
        return (before.frame, last);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (kind as u64) << 56);
    let r = Ranges::new(params);
    let (w, h) = (
        params.frame.width as usize + 2 * margin.0,
        params.frame.height as usize + 2 * margin.1,
    );
    let light = Light::draw(kind, &mut rng);
    let mut s = Sketch {
        c: Canvas {
            w,
            h,
            lum: vec![light.sky as f32; w * h],
        },
        rng,
        r: &r,
        light,
        half_diag: (r.w * r.w + r.h * r.h).sqrt() / 2.0,
        seed,
    };
    let grad = s.gradient();
    for i in 0..s.c.lum.len() {
        let (x, y) = s.c.xy(i);
        s.c.lum[i] += grad(x, y) as f32;
    }
    let truth = s.objects(kind);
    let sigma = s.light.sigma;
    let y = s.c.quantize(&mut s.rng, sigma);
    // The frame before: fresh noise from its own stream (the scene's own
    // draws above are untouched by it).
    let mut before_rng = ChaCha8Rng::seed_from_u64(seed ^ (kind as u64) << 56 ^ 0x5eed_0001);
    let before = Frame::new(w, h, s.c.quantize(&mut before_rng, sigma));
    (
        before,
        Scene {
            kind,
            seed,
            frame: Frame::new(w, h, y),
            truth,
        },
    )
}

/// A clean scene with the given bar (θ, ρ, diameter in pixels): the sky, an illumination gradient and sensor noise drawn
/// from `seed` as for `SceneKind::Clean`. The closed-loop simulation renders
/// its camera frames with this.
pub fn render_bar(params: &Params, b: Bar, seed: u64) -> Frame {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let r = Ranges::new(params);
    let (w, h) = (params.frame.width as usize, params.frame.height as usize);
    let sky = rng.gen_range(560.0..900.0);
    let amp = rng.gen_range(0.0..40.0);
    let dir = rng.gen_range(0.0..std::f64::consts::TAU);
    let sigma = rng.gen_range(3.0..10.0);
    let dark = rng.gen_range(80.0..220.0);
    let half_diag = (r.w * r.w + r.h * r.h).sqrt() / 2.0;
    let grad = |x: f64, y: f64| amp * (x * dir.cos() + y * dir.sin()) / half_diag;
    let mut c = Canvas {
        w,
        h,
        lum: vec![sky as f32; w * h],
    };
    for i in 0..c.lum.len() {
        let (x, y) = c.xy(i);
        c.lum[i] += grad(x, y) as f32;
    }
    c.paint(
        |x, y| line_coords(b.theta_deg, b.rho_px, x, y).0.abs() <= b.diameter_px / 2.0,
        |i| {
            let (x, y) = c_xy(w, h, i);
            Some((dark + 0.3 * grad(x, y)) as f32)
        },
    );
    let y = c.quantize(&mut rng, sigma);
    Frame::new(w, h, y)
}

/// Frames of a `SceneKind::LightingChange` sequence.
pub const LIGHT_SEQUENCE_FRAMES: usize = 6;

/// A bar that stays while the light falls from day to dusk over
/// `LIGHT_SEQUENCE_FRAMES` frames (a cloud, the sun setting behind a
/// building): sky and bar dim by the same factor each frame, 1 down to
/// 0.3–0.45, with fresh sensor noise every frame.
pub fn light_sequence(params: &Params, seed: u64) -> Vec<Scene> {
    let kind = SceneKind::LightingChange;
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (kind as u64) << 56);
    let r = Ranges::new(params);
    let (w, h) = (params.frame.width as usize, params.frame.height as usize);
    let sky = rng.gen_range(600.0..850.0);
    let dark = rng.gen_range(60.0..160.0);
    let sigma = rng.gen_range(3.0..8.0);
    let last = rng.gen_range(0.3..0.45);
    let theta = rng.gen_range(0.0..180.0);
    let (rho, d) = (r.rho(&mut rng, 0.8), r.diameter(&mut rng));
    let truth = Bar {
        theta_deg: theta,
        rho_px: rho,
        diameter_px: d,
    };
    (0..LIGHT_SEQUENCE_FRAMES)
        .map(|i| {
            let f = 1.0 - (1.0 - last) * i as f64 / (LIGHT_SEQUENCE_FRAMES - 1) as f64;
            let mut c = Canvas {
                w,
                h,
                lum: vec![(sky * f) as f32; w * h],
            };
            c.paint(
                |x, y| line_coords(theta, rho, x, y).0.abs() <= d / 2.0,
                |_| Some((dark * f) as f32),
            );
            Scene {
                kind,
                seed,
                frame: Frame::new(w, h, c.quantize(&mut rng, sigma)),
                truth: Some(truth),
            }
        })
        .collect()
}

/// The centre of pixel `i` of a `w` x `h` frame, from the frame's centre.
fn c_xy(w: usize, h: usize, i: usize) -> (f64, f64) {
    (
        (i % w) as f64 + 0.5 - w as f64 / 2.0,
        (i / w) as f64 + 0.5 - h as f64 / 2.0,
    )
}

/// `per_kind` scenes of every kind, seeds 0.., in a fixed order.
pub fn suite(params: &Params, per_kind: usize) -> Vec<Scene> {
    SceneKind::ALL
        .iter()
        .flat_map(|&k| (0..per_kind as u64).map(move |s| (k, s)))
        .map(|(k, s)| synthesize(params, k, s))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scenes_are_reproducible_and_differ_by_seed() {
        let p = Params::default();
        let a = synthesize(&p, SceneKind::Clean, 3);
        let b = synthesize(&p, SceneKind::Clean, 3);
        let c = synthesize(&p, SceneKind::Clean, 4);
        assert_eq!(a.frame, b.frame);
        assert_ne!(a.frame, c.frame);
        assert_eq!(a.truth, b.truth);
    }

    #[test]
    fn truth_matching_handles_the_wrap() {
        let bar = Bar {
            theta_deg: 179.0,
            rho_px: 10.0,
            diameter_px: 20.0,
        };
        assert!(bar.matches(0.5, -10.0, 2.0, 4.0));
        assert!(!bar.matches(0.5, 10.0, 2.0, 4.0));
        assert!(bar.matches(178.0, 12.0, 2.0, 4.0));
        assert!(!bar.matches(175.0, 10.0, 2.0, 4.0));
    }

    #[test]
    fn negatives_have_no_truth_and_positives_have_one() {
        let p = Params::default();
        for k in SceneKind::ALL {
            assert_eq!(
                synthesize(&p, k, 1).truth.is_none(),
                k.is_negative(),
                "{k:?}"
            );
        }
    }
}
