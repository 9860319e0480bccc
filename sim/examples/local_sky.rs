//! Experiment (issue 35): binarization against the local sky. The frame
//! before is cut into blocks of B×B pixels; each block's brightest pixel,
//! then the brightest of the blocks within R blocks, is that block's sky.
//! A pixel of the next frame is object when Y·256 < sky·α (α in Q8).
//! Run: `local_sky DIR [judge]` (the rendered scenes in DIR and the painted
//! ones of the same split), `local_sky DIR pixels` (how much of each bar,
//! and of what is not the bar, the rule marks) or `local_sky DIR contrast`.
use perch_hdl::Params;
use perch_sim::accuracy::{RHO_TOL_PX, THETA_TOL_DEG};
use perch_sim::model::binarize::{is_inner, PixelClass};
use perch_sim::model::{
    add_suppress, extract, geometry, hough, hough_threshold, otsu, process_frame_at, shape, Mode,
};
use perch_sim::rendered;
use perch_sim::scene::{synthesize_pair, Bar, SceneKind};
use perch_sim::Frame;
use std::collections::BTreeMap;
use std::path::Path;

#[derive(Clone, Copy, Debug)]
struct Rule {
    block: usize,
    reach: usize,
    alpha_q8: u32,
    /// No object where the local sky is below this (Y10).
    floor: u32,
    /// Erode after dilating (a closing).
    close: bool,
    /// The block's mean, not its brightest pixel.
    mean: bool,
}

/// Max (dilate) or min (erode) over the square of `reach` blocks about each.
fn square(m: &[u32], gw: usize, gh: usize, reach: usize, max: bool) -> Vec<u32> {
    let reach = reach as isize;
    let mut d = vec![0u32; gw * gh];
    for by in 0..gh as isize {
        for bx in 0..gw as isize {
            let mut v = if max { 0 } else { u32::MAX };
            for dy in -reach..=reach {
                for dx in -reach..=reach {
                    let (x, y) = (bx + dx, by + dy);
                    if x >= 0 && y >= 0 && (x as usize) < gw && (y as usize) < gh {
                        let c = m[y as usize * gw + x as usize];
                        v = if max { v.max(c) } else { v.min(c) };
                    }
                }
            }
            d[by as usize * gw + bx as usize] = v;
        }
    }
    d
}

/// Each block's brightest pixel, closed (dilated, then eroded when `close`)
/// over `reach` blocks: the sky about each block with narrow dark things filled.
fn sky_map(f: &Frame, r: &Rule) -> (usize, Vec<u32>) {
    let gw = f.width.div_ceil(r.block);
    let gh = f.height.div_ceil(r.block);
    let mut m = vec![0u32; gw * gh];
    for row in 0..f.height {
        for col in 0..f.width {
            let i = (row / r.block) * gw + col / r.block;
            let y = f.at(col, row) as u32;
            m[i] = if r.mean { m[i] + y } else { m[i].max(y) };
        }
    }
    if r.mean {
        m.iter_mut().for_each(|v| *v /= (r.block * r.block) as u32);
    }
    let d = square(&m, gw, gh, r.reach, true);
    if r.close {
        (gw, square(&d, gw, gh, r.reach, false))
    } else {
        (gw, d)
    }
}

fn classify(p: &Params, prev: &Frame, f: &Frame, r: &Rule) -> Vec<PixelClass> {
    if r.block == 0 {
        // Block 0: the model's own threshold (Otsu's of the frame before).
        let th = otsu::next_threshold(p, &otsu::Histogram::of(prev));
        let mut c = perch_sim::model::binarize::classify(p, f, th.value);
        if !th.trusted {
            c.iter_mut().for_each(|c| *c = PixelClass::Background);
        }
        return c;
    }
    let (gw, sky) = sky_map(prev, r);
    let mut out = Vec::with_capacity(f.y.len());
    for row in 0..f.height {
        for col in 0..f.width {
            let s = sky[(row / r.block) * gw + col / r.block];
            let y = f.at(col, row) as u32;
            let obj = y * 256 < s * r.alpha_q8 && s >= r.floor;
            out.push(if !obj {
                PixelClass::Background
            } else if is_inner(p, col, row) {
                PixelClass::Inner
            } else {
                PixelClass::Outer
            });
        }
    }
    out
}

/// The model's stages after the binarizer, on given classes: the bar (θ,
/// ρ, diameter) when found, bar-like and not crowded, and why not.
fn detect(p: &Params, classes: &[PixelClass]) -> (Option<(f64, f64, f64)>, String) {
    let inner = classes.iter().filter(|&&c| c == PixelClass::Inner).count() as u32;
    let spaces = hough::vote(p, classes);
    let combined = add_suppress::add_suppress(p, &spaces);
    let threshold = hough_threshold::hough_threshold(p, combined.max_vote);
    let e = extract::extract(p, &combined, threshold);
    let s = shape::check(p, &spaces.inner, &e);
    let g = geometry(p, &e).map(|g| (g.theta_deg, g.rho_px, g.diameter_px));
    let why = format!(
        "inner {inner} found {} fill {:.2} partial {}/{} empty {} extracted {:?}",
        e.found,
        s.fill(),
        s.partial,
        s.bins,
        s.empty,
        g.map(|g| (g.0.round(), g.1.round(), g.2.round()))
    );
    let cover: f64 = std::env::var("COVER").map_or(1.0, |c| c.parse().unwrap());
    let crowded = cover > 0.0 && inner as f64 > p.bar_cover_limit() as f64 * cover;
    // EDGE: partial bins allowed beyond a quarter of the band (its soft edges).
    let edge: u32 = std::env::var("EDGE").map_or(0, |c| c.parse().unwrap());
    let filled = 4 * s.pixels >= 3 * s.area && 4 * s.partial <= s.bins + 4 * edge;
    let even = s.empty == 0 && s.full == 0 && 5 * s.pixels >= 2 * s.area;
    let bar_like = s.bins > 0 && (filled || even);
    let ok = e.found && !crowded && (!p.extract.shape_check || bar_like);
    (if ok { g } else { None }, why)
}

fn correct(truth: Option<Bar>, g: Option<(f64, f64, f64)>) -> bool {
    match (truth, g) {
        (None, None) => true,
        (Some(b), Some(g)) => b.matches(g.0, g.1, THETA_TOL_DEG, RHO_TOL_PX),
        _ => false,
    }
}

/// Of the truth's bar inside the inner circle: the share of its core marked
/// object, and the share of the rest of the inner circle marked.
fn pixel_shares(p: &Params, f: &Frame, c: &[PixelClass], b: Bar) -> (f64, f64) {
    let beyond = rendered::beyond_edge(f, b);
    let (mut core, mut core_obj, mut rest, mut rest_obj) = (0, 0, 0, 0);
    for row in 0..f.height {
        for col in 0..f.width {
            if !is_inner(p, col, row) {
                continue;
            }
            let d = beyond(col, row);
            let obj = c[row * f.width + col] != PixelClass::Background;
            if d < -1.5 {
                core += 1;
                core_obj += obj as u32;
            } else if d > 3.0 {
                rest += 1;
                rest_obj += obj as u32;
            }
        }
    }
    (
        core_obj as f64 / core.max(1) as f64,
        rest_obj as f64 / rest.max(1) as f64,
    )
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dir = Path::new(&args[1]);
    let mode = args.get(2).map(String::as_str).unwrap_or("");
    let judging = mode == "judge" || std::env::var("JUDGE").is_ok();
    let p = Params::default();
    let scenes: Vec<_> = rendered::names(dir)
        .unwrap()
        .iter()
        .map(|n| rendered::load(&p, dir, n).unwrap())
        .filter(|s| (s.split() == rendered::Split::Judging) == judging)
        .collect();
    let rules: Vec<Rule> = std::env::var("RULES")
        .unwrap_or("32,1,160,0 32,1,180,0 32,1,200,0 16,2,180,0 32,2,180,0".into())
        .split_whitespace()
        .map(|r| {
            let v: Vec<u32> = r.split(',').map(|x| x.parse().unwrap()).collect();
            Rule {
                block: v[0] as usize,
                reach: v[1] as usize,
                alpha_q8: v[2],
                floor: v[3],
                close: v.get(4).is_some_and(|&c| c & 1 == 1),
                mean: v.get(4).is_some_and(|&c| c & 2 == 2),
            }
        })
        .collect();
    if mode == "png" {
        // The first rule's object pixels of each scene, as DIR/NAME.sky.png.
        let out = Path::new(&args[3]);
        for s in &scenes {
            let c = classify(&p, &s.prev, &s.frame, &rules[0]);
            let y = c
                .iter()
                .map(|&c| match c {
                    PixelClass::Background => 255u8,
                    PixelClass::Outer => 128,
                    PixelClass::Inner => 0,
                })
                .collect();
            image::GrayImage::from_raw(s.frame.width as u32, s.frame.height as u32, y)
                .unwrap()
                .save(out.join(format!("{}.sky.png", s.name)))
                .unwrap();
        }
        return;
    }
    if mode == "contrast" {
        // Each bar's contrast with the sky beside it (`rendered::contrast`).
        for s in &scenes {
            if let Some(b) = s.truth {
                let c = rendered::contrast(&p, s, b);
                println!("{:16} ratio {c:.2}", s.name);
            }
        }
        return;
    }
    if mode == "pixels" {
        for r in &rules {
            println!("{r:?}");
            for s in &scenes {
                if let Some(b) = s.truth {
                    let c = classify(&p, &s.prev, &s.frame, r);
                    let (core, rest) = pixel_shares(&p, &s.frame, &c, b);
                    println!("  {:16} bar {:5.2} rest {:5.3}", s.name, core, rest);
                }
            }
        }
        return;
    }
    let painted_seeds: u64 = std::env::var("PAINTED").map_or(0, |s| s.parse().unwrap());
    let painted: Vec<_> = SceneKind::ALL
        .iter()
        .filter(|k| **k != SceneKind::LightingChange)
        .flat_map(|&k| (0..painted_seeds).map(move |s| (k, if judging { 1000 + s } else { s })))
        .map(|(k, s)| (k, synthesize_pair(&p, k, s)))
        .collect();
    // The default model beside the rules.
    let mut base = BTreeMap::<String, (u32, u32)>::new();
    for s in &scenes {
        let th = otsu::next_threshold(&p, &otsu::Histogram::of(&s.prev));
        let r = process_frame_at(&p, &s.frame, Mode::Split, th);
        let g = geometry(&p, &r.reported()).map(|g| (g.theta_deg, g.rho_px, g.diameter_px));
        let e = base.entry(s.kind.clone()).or_default();
        e.0 += correct(s.truth, g) as u32;
        e.1 += 1;
    }
    let show = |name: &str, m: &BTreeMap<String, (u32, u32)>| {
        let (c, n) = m.values().fold((0, 0), |a, v| (a.0 + v.0, a.1 + v.1));
        let miss: Vec<String> = m
            .iter()
            .filter(|(_, v)| v.0 < v.1)
            .map(|(k, v)| format!("{k} {}/{}", v.0, v.1))
            .collect();
        println!("{name:28} {c}/{n}   misses: {}", miss.join(", "));
    };
    show("default model", &base);
    for r in &rules {
        let mut m = BTreeMap::<String, (u32, u32)>::new();
        for s in &scenes {
            let (g, why) = detect(&p, &classify(&p, &s.prev, &s.frame, r));
            let ok = correct(s.truth, g);
            if std::env::var("DETAIL").is_ok() && !ok {
                let t = s
                    .truth
                    .map(|b| (b.theta_deg.round(), b.rho_px.round(), b.diameter_px.round()));
                println!("    {:16} {why} truth {t:?}", s.name);
            }
            let e = m.entry(s.kind.clone()).or_default();
            e.0 += ok as u32;
            e.1 += 1;
        }
        show(&format!("rendered {r:?}"), &m);
        if !painted.is_empty() {
            let mut m = BTreeMap::<String, (u32, u32)>::new();
            for (k, (before, sc)) in &painted {
                let (g, _) = detect(&p, &classify(&p, before, &sc.frame, r));
                let e = m.entry(k.name().to_string()).or_default();
                e.0 += correct(sc.truth, g) as u32;
                e.1 += 1;
            }
            show("  painted", &m);
        }
    }
}
