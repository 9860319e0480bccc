//! Experiment: one painted scene the chip's way, stage by stage.
use perch_hdl::Params;
use perch_sim::model::{geometry, Detector, Mode};
use perch_sim::scene::{synthesize_pair, SceneKind};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kind = SceneKind::ALL
        .iter()
        .copied()
        .find(|k| k.name() == args[1])
        .expect("kind");
    let mut p = Params::default();
    if let Some(f) = args.get(3) {
        p.binarize.otsu_object_max = f.parse().unwrap();
    }
    for seed in args[2].split(',').map(|s| s.parse::<u64>().unwrap()) {
        let (before, scene) = synthesize_pair(&p, kind, seed);
        let mut d = Detector::new(&p, Mode::Split);
        d.step(&before);
        let r = d.step(&scene.frame).frame;
        println!(
            "seed {seed}: thr {} inner {} refusal {:?} found {} shape {:?} g {:?}",
            r.y_threshold,
            r.inner_objects,
            r.refusal.name(),
            r.extraction.found,
            r.shape,
            geometry(&p, &r.extraction).map(|g| (
                g.theta_deg.round(),
                g.rho_px.round(),
                g.diameter_px.round()
            ))
        );
    }
}
