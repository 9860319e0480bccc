//! The video overlay hardware against the model's picture, pixel for pixel.

use perch_hdl::{Params, YuvOrder, IDX_FRAC};
use perch_sim::configs::reduced;
use perch_sim::harness::overlay::run_overlay;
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
            assert_eq!(got[i].len(), want.len(), "frame {i}: pixel count");
            if let Some(at) = (0..want.len()).find(|&j| got[i][j] != want[j]) {
                panic!(
                    "{bits} bits, frame {i}: pixel ({}, {}) is {:?}, the model says {:?}",
                    at % 96,
                    at / 96,
                    got[i][at],
                    want[at]
                );
            }
            greens += want.iter().filter(|px| px[1] > 0 && px[0] == 0).count();
        }
        assert!(
            greens > 200,
            "the line must be drawn: {greens} green pixels"
        );
    }
}
