//! Experiment: candidate thresholds on rendered and painted tuning scenes.
use perch_hdl::{Params, OTSU_BINS};
use perch_sim::accuracy::{RHO_TOL_PX, THETA_TOL_DEG};
use perch_sim::model::otsu::{self, threshold_of_bin, Histogram, Threshold};
use perch_sim::model::{geometry, process_frame_at, Mode};
use perch_sim::rendered;
use perch_sim::scene::{synthesize_pair, Bar, SceneKind};
use perch_sim::Frame;
use std::path::Path;

type Method = fn(&Params, &Histogram, f64) -> Option<u32>;

fn stats(h: &Histogram, lo: usize, hi: usize) -> (f64, f64, f64) {
    let (mut w, mut s, mut s2) = (0.0, 0.0, 0.0);
    for i in lo..=hi {
        let c = h.bins[i] as f64;
        w += c;
        s += c * i as f64;
        s2 += c * (i * i) as f64;
    }
    (w, s, s2)
}

fn contrast_ok(p: &Params, h: &Histogram, t: usize) -> bool {
    let (w0, s0, _) = stats(h, 0, t);
    let (w1, s1, _) = stats(h, t + 1, OTSU_BINS - 1);
    w0 > 0.0 && w1 > 0.0 && (s1 / w1 - s0 / w0) * 4.0 >= p.binarize.otsu_min_contrast as f64
}

/// The split limited to `f` of the frame alone (the plain split not taken).
fn otsu_m(p: &Params, h: &Histogram, f: f64) -> Option<u32> {
    let mut p = p.clone();
    p.binarize.otsu_object_max = f;
    p.binarize.otsu_plain_max = 0.0;
    otsu::otsu_threshold(&p, h)
}

fn otsu_in(h: &Histogram, lo: usize, hi: usize, range: (usize, usize)) -> Option<usize> {
    let (n, s, _) = stats(h, lo, hi);
    let mut best = None;
    let mut bv = 0.0;
    let (mut w0, mut s0) = (0.0, 0.0);
    for t in lo..hi {
        w0 += h.bins[t] as f64;
        s0 += t as f64 * h.bins[t] as f64;
        if t < range.0 || t > range.1 || w0 == 0.0 || w0 == n {
            continue;
        }
        let d = n * s0 - s * w0;
        let v = d * d / (w0 * (n - w0));
        if v > bv {
            bv = v;
            best = Some(t);
        }
    }
    best
}

/// The plain split when its object class holds at most `f` of the frame,
/// else the split limited to a tenth.
fn hybrid(p: &Params, h: &Histogram, f: f64) -> Option<u32> {
    let n = stats(h, 0, OTSU_BINS - 1).0;
    match otsu_m(p, h, 1.0) {
        Some(v) if stats(h, 0, (v >> 2) as usize - 1).0 <= f * n => Some(v),
        _ => otsu_m(p, h, 0.10),
    }
}

fn range(p: &Params) -> (usize, usize) {
    let r = otsu::candidates(p);
    (*r.start(), *r.end())
}

fn recursive(p: &Params, h: &Histogram, f: f64) -> Option<u32> {
    let n = stats(h, 0, OTSU_BINS - 1).0;
    let mut hi = OTSU_BINS - 1;
    let mut t = otsu_in(h, 0, hi, range(p))?;
    for _ in 0..3 {
        if stats(h, 0, t).0 <= f * n {
            break;
        }
        hi = t;
        match otsu_in(h, 0, hi, range(p)) {
            Some(t2) => t = t2,
            None => break,
        }
    }
    contrast_ok(p, h, t).then(|| threshold_of_bin(t))
}

fn constrained(p: &Params, h: &Histogram, f: f64) -> Option<u32> {
    let (n, s, _) = stats(h, 0, OTSU_BINS - 1);
    let rg = range(p);
    let (mut w0, mut s0) = (0.0, 0.0);
    let mut best = None;
    let mut bv = 0.0;
    for t in 0..OTSU_BINS - 1 {
        w0 += h.bins[t] as f64;
        s0 += t as f64 * h.bins[t] as f64;
        if t < rg.0 || t > rg.1 || w0 == 0.0 || w0 > f * n {
            continue;
        }
        let d = n * s0 - s * w0;
        let v = d * d / (w0 * (n - w0));
        if v > bv {
            bv = v;
            best = Some(t);
        }
    }
    let t = best?;
    contrast_ok(p, h, t).then(|| threshold_of_bin(t))
}

fn otsu3(p: &Params, h: &Histogram, _f: f64) -> Option<u32> {
    let rg = range(p);
    let mut cw = vec![0.0; OTSU_BINS + 1];
    let mut cs = vec![0.0; OTSU_BINS + 1];
    for i in 0..OTSU_BINS {
        cw[i + 1] = cw[i] + h.bins[i] as f64;
        cs[i + 1] = cs[i] + i as f64 * h.bins[i] as f64;
    }
    let term = |a: usize, b: usize| {
        let w = cw[b + 1] - cw[a];
        let s = cs[b + 1] - cs[a];
        if w > 0.0 {
            s * s / w
        } else {
            0.0
        }
    };
    let mut best = None;
    let mut bv = -1.0;
    for t1 in rg.0..=rg.1 {
        if cw[t1 + 1] == 0.0 {
            continue;
        }
        for t2 in t1 + 1..OTSU_BINS - 1 {
            let v = term(0, t1) + term(t1 + 1, t2) + term(t2 + 1, OTSU_BINS - 1);
            if v > bv {
                bv = v;
                best = Some(t1);
            }
        }
    }
    let t = best?;
    contrast_ok(p, h, t).then(|| threshold_of_bin(t))
}

fn kittler(p: &Params, h: &Histogram, _f: f64) -> Option<u32> {
    let rg = range(p);
    let mut best = None;
    let mut bj = f64::INFINITY;
    let n = stats(h, 0, OTSU_BINS - 1).0;
    for t in rg.0..=rg.1 {
        let (w0, s0, q0) = stats(h, 0, t);
        let (w1, s1, q1) = stats(h, t + 1, OTSU_BINS - 1);
        if w0 < 10.0 || w1 < 10.0 {
            continue;
        }
        let v0 = (q0 / w0 - (s0 / w0).powi(2)).max(0.25);
        let v1 = (q1 / w1 - (s1 / w1).powi(2)).max(0.25);
        let (p0, p1) = (w0 / n, w1 / n);
        let j = p0 * v0.ln() + p1 * v1.ln() - 2.0 * (p0 * p0.ln() + p1 * p1.ln());
        if j < bj {
            bj = j;
            best = Some(t);
        }
    }
    let t = best?;
    contrast_ok(p, h, t).then(|| threshold_of_bin(t))
}

fn kapur(p: &Params, h: &Histogram, _f: f64) -> Option<u32> {
    let rg = range(p);
    let n = stats(h, 0, OTSU_BINS - 1).0;
    let mut best = None;
    let mut bh = f64::NEG_INFINITY;
    for t in rg.0..=rg.1 {
        let w0 = stats(h, 0, t).0;
        let w1 = n - w0;
        if w0 == 0.0 || w1 == 0.0 {
            continue;
        }
        let ent = |lo: usize, hi: usize, w: f64| {
            (lo..=hi)
                .map(|i| h.bins[i] as f64 / w)
                .filter(|&q| q > 0.0)
                .map(|q| -q * q.ln())
                .sum::<f64>()
        };
        let e = ent(0, t, w0) + ent(t + 1, OTSU_BINS - 1, w1);
        if e > bh {
            bh = e;
            best = Some(t);
        }
    }
    let t = best?;
    contrast_ok(p, h, t).then(|| threshold_of_bin(t))
}

fn judge(
    p: &Params,
    m: Method,
    f: f64,
    prev: &Frame,
    frame: &Frame,
    truth: Option<Bar>,
) -> (bool, bool) {
    let h = Histogram::of(prev);
    let th = match m(p, &h, f) {
        Some(v) => Threshold {
            value: v,
            trusted: true,
        },
        None => Threshold {
            value: otsu::fallback_threshold(p, &h),
            trusted: false,
        },
    };
    let r = process_frame_at(p, frame, Mode::Split, th);
    let g = geometry(p, &r.reported());
    let ok = match (truth, g) {
        (None, None) => true,
        (Some(b), Some(g)) => b.matches(g.theta_deg, g.rho_px, THETA_TOL_DEG, RHO_TOL_PX),
        _ => false,
    };
    (ok, r.refusal.crowded)
}

fn detail(p: &Params, m: Method, f: f64, s: &rendered::RenderedScene) {
    let h = Histogram::of(&s.prev);
    let th = m(p, &h, f);
    let t = th
        .map(|v| Threshold {
            value: v,
            trusted: true,
        })
        .unwrap_or(Threshold {
            value: otsu::fallback_threshold(p, &h),
            trusted: false,
        });
    let r = process_frame_at(p, &s.frame, Mode::Split, t);
    let g = geometry(p, &r.extraction);
    println!(
        "{:16} thr {:4} trusted {} inner {:6} refusal {:?} found {} bar_like {} g {:?} truth {:?}",
        s.name,
        t.value,
        t.trusted,
        r.inner_objects,
        r.refusal.name(),
        r.extraction.found,
        r.bar_like,
        g.map(|g| (g.theta_deg.round(), g.rho_px.round(), g.diameter_px.round())),
        s.truth
            .map(|b| (b.theta_deg.round(), b.rho_px.round(), b.diameter_px.round()))
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() > 3 && args[3] == "detail" {
        let p = Params::default();
        let dir = Path::new(&args[1]);
        let f: f64 = args[2].parse().unwrap();
        for n in rendered::names(dir).unwrap() {
            let s = rendered::load(&p, dir, &n).unwrap();
            detail(&p, otsu_m, f, &s);
        }
        return;
    }
    let dir = Path::new(&args[1]);
    let painted_seeds: u64 = args.get(2).map_or(10, |s| s.parse().unwrap());
    let judging = args.get(3).is_some_and(|s| s == "judge");
    let p = Params::default();
    let names = rendered::names(dir).unwrap();
    let scenes: Vec<_> = names
        .iter()
        .map(|n| rendered::load(&p, dir, n).unwrap())
        .filter(|s| (s.split() == rendered::Split::Judging) == judging)
        .collect();
    let painted: Vec<_> = SceneKind::ALL
        .iter()
        .filter(|k| **k != SceneKind::LightingChange)
        .flat_map(|&k| (0..painted_seeds).map(move |s| (k, if judging { 1000 + s } else { s })))
        .map(|(k, s)| (k, synthesize_pair(&p, k, s)))
        .collect();
    let only = std::env::var("METHODS").unwrap_or_default();
    let methods: [(&str, Method, &[f64]); 7] = [
        ("hybrid", hybrid, &[0.2, 0.3, 0.4]),
        ("model", otsu_m, &[1.0, 0.06, 0.08, 0.10, 0.12, 0.15]),
        ("recursive", recursive, &[0.1, 0.15, 0.2, 0.3]),
        ("constrained", constrained, &[0.1, 0.15, 0.2, 0.3]),
        ("otsu3", otsu3, &[0.0]),
        ("kittler", kittler, &[0.0]),
        ("kapur", kapur, &[0.0]),
    ];
    for (name, m, fs) in methods {
        if !only.is_empty() && !only.split(',').any(|o| o == name) {
            continue;
        }
        for &f in fs {
            let mut by_kind = std::collections::BTreeMap::<String, (usize, usize, usize)>::new();
            for s in &scenes {
                let (ok, crowded) = judge(&p, m, f, &s.prev, &s.frame, s.truth);
                let e = by_kind.entry(s.kind.clone()).or_default();
                e.0 += ok as usize;
                e.1 += 1;
                e.2 += crowded as usize;
            }
            let (rc, rn) = by_kind.values().fold((0, 0), |a, v| (a.0 + v.0, a.1 + v.1));
            let mut pk = std::collections::BTreeMap::<String, (usize, usize)>::new();
            for (k, (before, sc)) in &painted {
                let (ok, _) = judge(&p, m, f, before, &sc.frame, sc.truth);
                let e = pk.entry(k.name().to_string()).or_default();
                e.0 += ok as usize;
                e.1 += 1;
            }
            let (pc, pn) = pk.values().fold((0, 0), |a, v| (a.0 + v.0, a.1 + v.1));
            println!("{name:12} f={f:.2} rendered {rc}/{rn} painted {pc}/{pn}");
            let worst: Vec<String> = by_kind
                .iter()
                .filter(|(_, v)| v.0 < v.1)
                .map(|(k, v)| format!("{k} {}/{} (crowded {})", v.0, v.1, v.2))
                .collect();
            println!("    rendered misses: {}", worst.join(", "));
            let worst: Vec<String> = pk
                .iter()
                .filter(|(_, v)| v.0 < v.1)
                .map(|(k, v)| format!("{k} {}/{}", v.0, v.1))
                .collect();
            println!("    painted misses: {}", worst.join(", "));
        }
    }
}
