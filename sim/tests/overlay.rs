//! The video overlay hardware against the model's picture, pixel for pixel.

use perch_hdl::{Params, YuvOrder, IDX_FRAC};
use perch_sim::configs::reduced;
use perch_sim::harness::overlay::run_overlay;
use perch_sim::lensed::{synthesize_through_lens, with_wide_lens};
use perch_sim::model::extract::Extraction;
use perch_sim::model::overlay::video_pixels;
use perch_sim::model::{process_frame, Mode};
use perch_sim::scene::{synthesize, SceneKind};

fn small(bits: u32, order: YuvOrder) -> Params {
    let mut p = reduced(96, 72, 16, 5);
    p.frame.yuv_order = order;
    p.extract.hough_floor = 24;
    p.video.color_bits = bits;
    p.validate().unwrap();
    p
}

/// The hardware's pixels of a 96-pixel-wide frame are the model's, or the
/// first that is not is named.
fn same_pixels(got: &[[u8; 3]], want: &[[u8; 3]], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: pixel count");
    if let Some(at) = (0..want.len()).find(|&j| got[j] != want[j]) {
        panic!(
            "{what}: pixel ({}, {}) is {:?}, the model says {:?}",
            at % 96,
            at / 96,
            got[at],
            want[at]
        );
    }
}

#[test]
fn overlay_pixels_equal_the_model_picture() {
    for (bits, order) in [(8, YuvOrder::Yuyv), (3, YuvOrder::Uyvy)] {
        let p = small(bits, order);
        let k16 = (p.angles() as u32) << IDX_FRAC;
        let mut frames = vec![];
        for (kind, seed) in [
            (SceneKind::Clean, 1),
            (SceneKind::NearVertical, 2),
            (SceneKind::Cables, 3),
        ] {
            let frame = synthesize(&p, kind, seed).frame;
            let detection = process_frame(&p, &frame, Mode::Split).extraction;
            frames.push((frame, p.binarize.y_threshold, detection));
        }
        // Hand-made detections: the wrap at index K (rounded up from K − 0.25), a far line.
        let frame = synthesize(&p, SceneKind::Clean, 4).frame;
        // A frame drawn with another threshold (Otsu's of the frame before).
        frames.push((frame.clone(), 700, Extraction::default()));
        frames.push((
            frame.clone(),
            p.binarize.y_threshold,
            Extraction {
                found: true,
                index_q: k16 - 4,
                rho_q: 5 << IDX_FRAC,
                length: 5,
                rows: 1,
            },
        ));
        frames.push((
            frame,
            p.binarize.y_threshold,
            Extraction {
                found: true,
                index_q: 37 << IDX_FRAC,
                rho_q: -(30 << IDX_FRAC) - 7,
                length: 5,
                rows: 1,
            },
        ));
        let got = run_overlay(&p, &frames);
        let mut greens = 0;
        for (i, (frame, threshold, detection)) in frames.iter().enumerate() {
            let want = video_pixels(&p, frame, *threshold, detection);
            same_pixels(&got[i], &want, &format!("{bits} bits, frame {i}"));
            greens += want.iter().filter(|px| px[1] > 0 && px[0] == 0).count();
        }
        assert!(
            greens > 200,
            "the line must be drawn: {greens} green pixels"
        );
    }
}

/// How far a picture's green pixels are from `detection`'s line in the
/// pinhole view (each pixel undistorted exactly, in pixels), the largest.
fn line_distance(p: &Params, pixels: &[[u8; 3]], detection: &Extraction) -> (usize, f64) {
    let w = p.frame.width as usize;
    let n = ((detection.index_q + (1 << (IDX_FRAC - 1))) >> IDX_FRAC) as usize;
    let t = p.angle_deg(n).to_radians();
    let rho = detection.rho_q as f64 / (1 << IDX_FRAC) as f64 / p.fiht2_gain(n);
    let (cx, cy) = ((w as f64 - 1.0) / 2.0, (p.frame.height as f64 - 1.0) / 2.0);
    let undistortion = p.lens.undistortion();
    let mut worst = (0, 0f64);
    for (i, px) in pixels.iter().enumerate() {
        if px[0] == 0 && px[1] > 0 && px[2] == 0 {
            let (u, v) = undistortion.px((i % w) as f64, (i / w) as f64).unwrap();
            let d = ((u - cx) * t.cos() + (v - cy) * t.sin() - rho).abs();
            worst = (worst.0 + 1, worst.1.max(d));
        }
    }
    worst
}

#[test]
fn through_a_wide_lens_the_overlay_bends_with_the_bar_and_equals_the_model() {
    for (lens, order) in [("fisheye", YuvOrder::Yuyv), ("barrel", YuvOrder::Uyvy)] {
        let p = with_wide_lens(&small(8, order), lens, 8);
        let mut frames = vec![];
        for (kind, seed) in [(SceneKind::Clean, 1), (SceneKind::NearVertical, 2)] {
            let frame = synthesize_through_lens(&p, kind, seed).frame;
            let detection = process_frame(&p, &frame, Mode::Split).extraction;
            assert!(detection.found, "{lens}: {kind:?} is found");
            frames.push((frame, p.binarize.y_threshold, detection));
        }
        // A line far from the centre, where the lens bends it most.
        let far = Extraction {
            found: true,
            index_q: 7 << IDX_FRAC,
            rho_q: -(28 << IDX_FRAC) - 5,
            length: 5,
            rows: 1,
        };
        let frame = frames[0].0.clone();
        frames.push((frame.clone(), p.binarize.y_threshold, far.clone()));
        frames.push((frame, 700, Extraction::default()));
        let got = run_overlay(&p, &frames);
        let pinhole = Params {
            lens: Default::default(),
            ..p.clone()
        };
        let colour = |want: &[[u8; 3]], c: [u8; 3]| want.iter().filter(|&&px| px == c).count();
        for (i, (frame, threshold, detection)) in frames.iter().enumerate() {
            let want = video_pixels(&p, frame, *threshold, detection);
            same_pixels(&got[i], &want, &format!("{lens}, frame {i}"));
            // Both rings are drawn whole: about 2π·R pixels each, or more.
            let (valid, inner) = (colour(&want, [0, 0, 0]), colour(&want, [255, 255, 0]));
            assert!(
                valid >= 90 && inner >= 120,
                "{lens}, frame {i}: rings {valid}, {inner}"
            );
            // The broken twin: the pinhole view's geometry on the same frame.
            let flat = video_pixels(&pinhole, frame, *threshold, detection);
            let differ = (0..want.len()).filter(|&j| flat[j] != want[j]).count();
            assert!(
                differ > 100,
                "{lens}, frame {i}: {differ} pixels differ from the pinhole's"
            );
            if detection.found {
                // Drawn through the lens the line is on the bar's line in
                // the pinhole view; the pinhole's geometry strays from it.
                let (n, bent) = line_distance(&p, &want, detection);
                let (_, straight) = line_distance(&p, &flat, detection);
                eprintln!(
                    "{lens}, frame {i}: {n} line pixels, {bent:.2} px, pinhole's {straight:.2} px"
                );
                // (A pixel at the line's edge, the grid's interpolation and
                // the whole coordinates: about 1 px at the centre, 2 where
                // the fisheye squeezes the view by two.)
                assert!(n >= 40, "{lens}, frame {i}: {n} line pixels");
                assert!(bent < 2.5, "{lens}, frame {i}: {bent:.2} px off the line");
                if i == 2 {
                    assert!(
                        straight > 5.0 * bent,
                        "{lens}: the far line, {straight:.2} px off"
                    );
                }
            } else {
                assert_eq!(colour(&want, [0, 255, 0]), 0, "{lens}, frame {i}: no line");
            }
        }
    }
}
