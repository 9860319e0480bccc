//! The golden model's time per 640x480 frame (default configuration) on
//! synthesized scenes: `cargo bench -p perch-sim`.

use criterion::{criterion_group, criterion_main, Criterion};
use perch_hdl::Params;
use perch_sim::model::{process_frame, Mode};
use perch_sim::scene::{synthesize, SceneKind};

fn bench(c: &mut Criterion) {
    let p = Params::default();
    let scenes: Vec<_> = [
        SceneKind::Clean,
        SceneKind::Clutter,
        SceneKind::WashedOutTrap,
        SceneKind::ClutterOnly,
    ]
    .into_iter()
    .map(|k| synthesize(&p, k, 1))
    .collect();
    let mut g = c.benchmark_group("model_frame_640x480");
    for s in &scenes {
        g.bench_function(s.kind.name(), |b| {
            b.iter(|| process_frame(&p, &s.frame, Mode::Split))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
