//! Chessboard frames through one of the wide lenses, as `perch calibrate`
//! is tested on (`gen/tests/calibrate.rs`):
//! `cargo run --release -p perch-sim --example chessboards -- barrel|fisheye COUNT DIR`.

use perch_sim::chessboard::{poses_in_view, render, Board, Rays};
use perch_sim::lensed::wide_lenses;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [name, count, dir] = &args[..] else {
        eprintln!("usage: chessboards barrel|fisheye COUNT DIR");
        std::process::exit(2);
    };
    let Some((_, p)) = wide_lenses().into_iter().find(|(n, _)| n == name) else {
        eprintln!("no wide lens named {name}");
        std::process::exit(2);
    };
    let count: usize = count.parse().expect("COUNT is a number");
    let board = Board {
        cols: 9,
        rows: 6,
        square_mm: 25.0,
    };
    let rays = Rays::of(&p);
    std::fs::create_dir_all(dir).expect("DIR can be made");
    for (i, pose) in poses_in_view(&p, &board, count, 7).iter().enumerate() {
        let f = render(&rays, &board, pose, i as u64);
        let bytes: Vec<u8> = f.y.iter().map(|&v| (v >> 2) as u8).collect();
        let path = format!("{dir}/{name}-{i:02}.png");
        image::GrayImage::from_raw(f.width as u32, f.height as u32, bytes)
            .expect("a frame")
            .save(&path)
            .expect("the frame is written");
        println!("{path}");
    }
}
