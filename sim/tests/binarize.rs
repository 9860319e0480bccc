//! The binarizer against the model: every pixel's class and FIHT2 start values.

use perch_hdl::binarize::Binarizer;
use perch_hdl::Params;
use perch_sim::harness::fiht2_value;
use perch_sim::harness::tick;
use perch_sim::model::binarize::{classify, doubled_xy, PixelClass};
use perch_sim::model::fiht2::Fiht2;
use perch_sim::Frame;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rust_hdl::prelude::*;

#[test]
fn binarizer_classifies_and_places_every_pixel_like_the_model() {
    // Two frames of random luma around the threshold, 160x120, one after the
    // other (the second resyncs at its sof), each at its own threshold.
    let mut p = Params::default();
    p.frame.width = 160;
    p.frame.height = 120;
    p.region.valid_radius = 40;
    p.region.bar_diameter_max = 20;
    p.validate().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut frame = || {
        Frame::new(
            160,
            120,
            (0..160 * 120).map(|_| rng.gen_range(300..340)).collect(),
        )
    };
    let frames = [frame(), frame()];
    assert_ne!(frames[0], frames[1]);
    let f = Fiht2::new(&p);
    let mut uut = Binarizer::new(&p);
    uut.connect_all();
    // The static threshold, then one Otsu might give.
    for (frame, threshold) in frames.iter().zip([p.binarize.y_threshold, 312]) {
        let classes = classify(&p, frame, threshold);
        uut.threshold.next = (threshold as u64).to_bits();
        for row in 0..120 {
            for col in 0..160 {
                uut.valid.next = true;
                uut.sof.next = row == 0 && col == 0;
                uut.sol.next = col == 0;
                uut.y10.next = (frame.at(col, row) as u64).to_bits();
                tick(&mut uut, |u| &mut u.clock);
                let class = classes[row * 160 + col];
                let (x2, y2) = doubled_xy(&p, col, row);
                assert!(uut.out_valid.val());
                assert_eq!(
                    uut.object.val(),
                    class != PixelClass::Background,
                    "({col}, {row})"
                );
                if class != PixelClass::Background {
                    assert_eq!(
                        uut.inner.val(),
                        class == PixelClass::Inner,
                        "({col}, {row})"
                    );
                }
                assert_eq!(
                    (fiht2_value(uut.p0.val()), fiht2_value(uut.q0.val())),
                    f.start(x2, y2),
                    "({col}, {row})"
                );
            }
        }
        // A gap without pixels changes nothing.
        uut.valid.next = false;
        tick(&mut uut, |u| &mut u.clock);
        assert!(!uut.out_valid.val() && !uut.object.val());
    }
}

/// Through a wide lens each pixel is classified and placed at its position
/// in the pinhole view: the lens unit's forward differences equal the
/// model's interpolation bit for bit, at full size and on the reduced chip's
/// frame, pixels coming every other clock as the front half takes them.
#[test]
fn through_a_wide_lens_the_binarizer_places_every_pixel_like_the_model() {
    use perch_sim::lensed::with_wide_lens;
    use perch_sim::model::lens::Positions;
    let mut compared = 0usize;
    let mut dropped = 0usize;
    for name in ["barrel", "fisheye"] {
        for (base, grid_px) in [
            (Params::default(), 16),
            (perch_sim::configs::chip_64x48(), 8),
        ] {
            let p = with_wide_lens(&base, name, grid_px);
            let (w, h) = (p.frame.width as usize, p.frame.height as usize);
            let mut rng = ChaCha8Rng::seed_from_u64(11);
            let frame = Frame::new(w, h, (0..w * h).map(|_| rng.gen_range(300..340)).collect());
            let threshold = 320;
            let classes = classify(&p, &frame, threshold);
            let positions = Positions::of(&p);
            let mut uut = Binarizer::new(&p);
            assert_eq!(uut.lens.len(), 1);
            uut.connect_all();
            uut.threshold.next = (threshold as u64).to_bits();
            // Two frames on the small one: the second restarts at its sof.
            for _ in 0..if w > 100 { 1 } else { 2 } {
                for row in 0..h {
                    for col in 0..w {
                        uut.valid.next = true;
                        uut.sof.next = row == 0 && col == 0;
                        uut.sol.next = col == 0;
                        uut.y10.next = (frame.at(col, row) as u64).to_bits();
                        tick(&mut uut, |u| &mut u.clock);
                        let i = row * w + col;
                        let class = classes[i];
                        let at = format!("{name} {w}x{h} ({col}, {row})");
                        assert_eq!(uut.object.val(), class != PixelClass::Background, "{at}");
                        match positions.get(i) {
                            Some(pos) => {
                                let got = (fiht2_value(uut.p0.val()), fiht2_value(uut.q0.val()));
                                assert_eq!(got, pos, "{at}");
                                compared += 1;
                            }
                            None => dropped += 1,
                        }
                        if class != PixelClass::Background {
                            assert_eq!(uut.inner.val(), class == PixelClass::Inner, "{at}");
                        }
                        uut.valid.next = false;
                        tick(&mut uut, |u| &mut u.clock);
                    }
                }
            }
        }
    }
    // Both lenses see beyond the pinhole view: some pixels are dropped (a
    // third of the fisheye's frame).
    assert!(dropped > 0 && compared > dropped, "{compared} {dropped}");

    // The broken twin: the lens unit built for k1 one per cent stronger
    // places pixels the model does not.
    let p = with_wide_lens(&perch_sim::configs::chip_64x48(), "barrel", 8);
    let mut off = p.clone();
    off.lens.dist[0] *= 1.01;
    let positions = Positions::of(&p);
    let mut uut = Binarizer::new(&off);
    uut.connect_all();
    let (w, h) = (p.frame.width as usize, p.frame.height as usize);
    let mut differ = 0;
    for i in 0..w * h {
        uut.valid.next = true;
        uut.sof.next = i == 0;
        uut.sol.next = i % w == 0;
        tick(&mut uut, |u| &mut u.clock);
        let got = (fiht2_value(uut.p0.val()), fiht2_value(uut.q0.val()));
        differ += usize::from(positions.get(i).is_some_and(|pos| pos != got));
        uut.valid.next = false;
        tick(&mut uut, |u| &mut u.clock);
    }
    assert!(differ > w * h / 4, "{differ} of {} pixels differ", w * h);
}
