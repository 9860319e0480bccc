//! The DVI output (`video.dvi`) in rust-hdl against the model: every monitor
//! frame's symbols are those of the model's link sending the model's
//! picture (`dvi_pixels`) of the last published camera frame, black before
//! the first; each camera frame is shown, in order, for one to three
//! monitor frames.

use perch_hdl::Params;
use perch_sim::configs::chip_64x48;
use perch_sim::harness::dvi::run_dvi;
use perch_sim::model::dvi::{frame_symbols, receive};
use perch_sim::model::overlay::dvi_pixels;
use perch_sim::model::tmds::TmdsEncoder;
use perch_sim::model::{process_frame, Mode};
use perch_sim::scene::{synthesize, SceneKind};

/// Where the first frame's first symbol is: it leaves three clocks after the
/// counters stand at (0, 0) (the store and the painter, the colour, the
/// encoder), and the harness samples after each clock.
const LATENCY: usize = 2;

fn dvi_chip() -> Params {
    let mut p = chip_64x48();
    p.video.dvi = true;
    p.validate().unwrap();
    p
}

/// Each whole monitor frame in `symbols` against the sequence `pictures`:
/// how many frames showed each, or the first frame that is none of them (or
/// is sent otherwise than the model's link sends it).
fn judge(
    p: &Params,
    symbols: &[[u16; 3]],
    pictures: &[Vec<[u8; 3]>],
) -> Result<Vec<usize>, String> {
    let t = p.dvi_timing();
    let frame_clocks = t.h_total() * t.v_total();
    let mut shown = vec![0usize; pictures.len()];
    let mut at = 0usize;
    for k in 0..(symbols.len() - LATENCY) / frame_clocks {
        let got = &symbols[LATENCY + k * frame_clocks..][..frame_clocks];
        let picture = receive(got, t.h_total(), t.sync_low)
            .map_err(|e| format!("monitor frame {k}: {e}"))?
            .picture;
        while at < pictures.len() && picture != pictures[at] {
            at += 1;
        }
        if at == pictures.len() {
            return Err(format!(
                "monitor frame {k} is no picture of the sequence after {shown:?}"
            ));
        }
        // Every symbol, the blanking's too, as the model's link sends it.
        let want = frame_symbols(&t, &pictures[at], &mut [TmdsEncoder::default(); 3]);
        if got != &want[..] {
            return Err(format!(
                "monitor frame {k}: the symbols differ from the model's link"
            ));
        }
        shown[at] += 1;
    }
    Ok(shown)
}

#[test]
fn every_monitor_frame_is_the_models_picture_of_the_latest_camera_frame() {
    let p = dvi_chip();
    let t = p.dvi_timing();
    let mut frames = vec![];
    let mut drawn = perch_sim::model::extract::Extraction::default();
    for (kind, seed) in [
        (SceneKind::Clean, 1),
        (SceneKind::NearVertical, 2),
        (SceneKind::Cables, 3),
    ] {
        let frame = synthesize(&p, kind, seed).frame;
        let result = process_frame(&p, &frame, Mode::Split);
        frames.push((frame, p.binarize.y_threshold, drawn));
        drawn = result.reported();
    }
    let symbols = run_dvi(&p, &frames, 3 * t.h_total() * t.v_total());
    let black = vec![[0u8; 3]; t.h_active * t.v_active];
    let mut pictures = vec![black];
    pictures.extend(frames.iter().map(|(f, th, d)| dvi_pixels(&p, f, *th, d)));
    let shown = judge(&p, &symbols, &pictures).unwrap();
    assert!(shown[0] >= 1, "black before the first frame: {shown:?}");
    for (i, n) in shown.iter().enumerate().skip(1) {
        assert!(
            (1..=3).contains(n),
            "picture {i} shown {n} times: {shown:?}"
        );
    }
    // The pictures differ (else the order proves nothing), and the line is drawn.
    assert!(pictures.windows(2).all(|w| w[0] != w[1]));
    assert!(
        pictures[2].iter().any(|px| *px == [0, 255, 0]),
        "the line on frame 1"
    );
    // The twin: one pixel of frame 1's picture changed, and the monitor
    // frames showing it are no picture of the sequence.
    let mut twin = pictures.clone();
    twin[2][100] = if twin[2][100] == [255; 3] {
        [255, 0, 0]
    } else {
        [255; 3]
    };
    let shown_first = shown[0] + shown[1];
    assert_eq!(
        judge(&p, &symbols, &twin),
        Err(format!(
            "monitor frame {shown_first} is no picture of the sequence after {:?}",
            [shown[0], shown[1], 0, 0]
        ))
    );
}
