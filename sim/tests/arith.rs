//! The once-a-frame arithmetic's multiplier (`SeqMultiplier`, the
//! extractor's and the yaw control's) against Rust's own product: random
//! operands, zero and full-width ones, started while idle and while busy.

use perch_hdl::arith::SeqMultiplier;
use perch_sim::harness::tick;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rust_hdl::prelude::*;

fn value_of<const N: usize>(b: Bits<N>) -> u64 {
    (0..N).map(|i| (b.get_bit(i) as u64) << i).sum()
}

/// Start a × b; the clocks until `busy` falls, and the product then.
fn multiply(m: &mut SeqMultiplier, a: u64, b: u64) -> (u32, u64) {
    m.a.next = a.to_bits();
    m.b.next = b.to_bits();
    m.start.next = true;
    tick(m, |m| &mut m.clock);
    m.start.next = false;
    // The operands may change once taken.
    m.a.next = 0xdead_beef_u64.to_bits();
    m.b.next = 0x1234_5678_u64.to_bits();
    let mut clocks = 0;
    while m.busy.val() || clocks == 0 {
        assert!(m.busy.val(), "busy the clock after start");
        tick(m, |m| &mut m.clock);
        clocks += 1;
        assert!(clocks <= 34, "{a} x {b}: still busy");
    }
    (clocks, value_of(m.product.val()))
}

#[test]
fn the_multiplier_gives_every_product_and_is_busy_until_it_does() {
    let mut m = SeqMultiplier::default();
    m.connect_all();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut cases: Vec<(u64, u64)> = vec![
        (0, 0),
        (5, 0),
        (0, 9),
        (u32::MAX as u64, u32::MAX as u64),
        (1, 1),
    ];
    for _ in 0..200 {
        let top = rng.gen_range(1..=32);
        cases.push((rng.gen::<u32>() as u64, rng.gen_range(0u64..1 << top)));
    }
    let mut most = 0;
    for (a, b) in cases {
        let (clocks, product) = multiply(&mut m, a, b);
        assert_eq!(product, a * b, "{a} x {b}");
        // A clock to take the operands, then one per bit of b up to its top
        // one (one when b is zero: `busy` is registered from `start`).
        let bits = 64 - b.leading_zeros();
        assert_eq!(clocks, 1 + bits.max(1), "{a} x {b}");
        most = most.max(clocks);
    }
    assert_eq!(most, 33);
}
