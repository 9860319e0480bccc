//! No panic on any image file: random bytes, and a good PNG, PGM and BMP
//! truncated, with random bytes overwritten, or with a header edited, all
//! load as a frame or fail with an error naming the file.

use perch_sim::configs::chip_64x48;
use perch_sim::scene::{synthesize, SceneKind};
use perch_sim::Frame;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

/// The same scene written in three formats.
fn good_files() -> Vec<(&'static str, Vec<u8>)> {
    let p = chip_64x48();
    let f = synthesize(&p, SceneKind::Clean, 1).frame;
    let px: Vec<u8> = f.y.iter().map(|&v| (v >> 2) as u8).collect();
    let img = image::GrayImage::from_raw(f.width as u32, f.height as u32, px).unwrap();
    let mut out = vec![];
    for (ext, format) in [
        ("png", image::ImageFormat::Png),
        ("pgm", image::ImageFormat::Pnm),
        ("bmp", image::ImageFormat::Bmp),
    ] {
        let mut bytes = std::io::Cursor::new(vec![]);
        img.write_to(&mut bytes, format).unwrap();
        out.push((ext, bytes.into_inner()));
    }
    out
}

/// What a file may do: load as a frame of the configured size, or fail
/// with an error naming it.
/// `Ok(true)`: it loaded; `Ok(false)`: refused, the file named.
fn loads_or_names_the_file(dir: &std::path::Path, ext: &str, bytes: &[u8]) -> Result<bool, String> {
    let p = chip_64x48();
    let path = dir.join(format!("case.{ext}"));
    std::fs::write(&path, bytes).unwrap();
    match Frame::load(&path, &p) {
        Ok(f) if (f.width, f.height) == (64, 48) && f.y.len() == 64 * 48 => Ok(true),
        Ok(f) => Err(format!("a frame of {}x{} loaded", f.width, f.height)),
        Err(e) if e.to_string().starts_with(&path.display().to_string()) => Ok(false),
        Err(e) => Err(format!("an error that does not name the file: {e}")),
    }
}

#[test]
fn random_and_damaged_files_load_or_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let good = good_files();
    for (ext, bytes) in &good {
        assert_eq!(
            loads_or_names_the_file(dir.path(), ext, bytes),
            Ok(true),
            "{ext}"
        );
    }
    let (loaded, refused) = (std::cell::Cell::new(0), std::cell::Cell::new(0));
    let mut runner = TestRunner::new(Config {
        cases: 300,
        ..Config::default()
    });
    let damage = (
        0usize..3,
        0usize..4,
        any::<u64>(),
        proptest::collection::vec((any::<usize>(), any::<u8>()), 1..8),
        proptest::collection::vec(any::<u8>(), 0..200),
    );
    runner
        .run(&damage, |(which, how, cut, edits, noise)| {
            let (ext, bytes) = &good[which];
            let mut b = bytes.clone();
            match how {
                // Truncated anywhere.
                0 => b.truncate((cut as usize) % b.len()),
                // Random bytes overwritten anywhere.
                1 => {
                    for &(at, v) in &edits {
                        let n = b.len();
                        b[at % n] = v;
                    }
                }
                // The header (its first 32 bytes) edited: sizes, depths, types.
                2 => {
                    for &(at, v) in &edits {
                        b[at % 32] = v;
                    }
                }
                // Noise alone, under the format's name.
                _ => b = noise.clone(),
            }
            match loads_or_names_the_file(dir.path(), ext, &b) {
                Ok(true) => loaded.set(loaded.get() + 1),
                Ok(false) => refused.set(refused.get() + 1),
                Err(e) => prop_assert!(false, "{e}"),
            }
            Ok(())
        })
        .unwrap();
    // Both outcomes occur: the damage is neither always fatal nor always harmless.
    println!("{} loaded, {} refused", loaded.get(), refused.get());
    assert!(loaded.get() > 10 && refused.get() > 10);
}
