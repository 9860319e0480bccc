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
