use perch_hdl::Params;
use perch_sim::model::{process_frame, Mode};
use perch_sim::scene::{synthesize, SceneKind};
fn main() {
    let p = Params::default();
    let s = synthesize(&p, SceneKind::Clutter, 1);
    let t = std::time::Instant::now();
    for _ in 0..100 {
        std::hint::black_box(process_frame(&p, &s.frame, Mode::Split));
    }
    println!("{:?}/frame", t.elapsed() / 100);
    let r = process_frame(&p, &s.frame, Mode::Split);
    println!(
        "object pixels {}",
        r.classes
            .iter()
            .filter(|c| **c != perch_sim::model::binarize::PixelClass::Background)
            .count()
    );
}
#[allow(dead_code)]
fn count() {}
