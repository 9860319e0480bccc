use perch_hdl::Params;
use perch_sim::accuracy::*;
use perch_sim::model::Mode;
use perch_sim::scene::SceneKind;
fn main() {
    let n: usize = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(10);
    let p = Params::default();
    let s = score(&p, n, Mode::Split, &SceneKind::ALL);
    let w = score(&p, n, Mode::Whole, &SceneKind::ALL);
    println!("{}", table(&s, &w));
    for k in &s { if !k.wrong_seeds.is_empty() { println!("{:?} wrong {:?}", k.kind, k.wrong_seeds); } }
}
