//! The FIHT2 unit (eq. 1) against the model, on random and extreme values.

use perch_hdl::fiht2::Fiht2Unit;
use perch_hdl::{Params, FIHT2_BITS};
use perch_sim::harness::tick;
use perch_sim::harness::{fiht2_bits, fiht2_value};
use perch_sim::model::fiht2::Fiht2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rust_hdl::prelude::*;

#[test]
fn fiht2_unit_computes_eq1_on_random_and_extreme_values() {
    for shift in [3, 6, 8] {
        let mut p = Params::default();
        p.hough.shift = shift;
        let model = Fiht2::new(&p);
        let mut uut = Fiht2Unit::new(&p);
        uut.connect_all();
        let mut rng = ChaCha8Rng::seed_from_u64(shift as u64);
        let lim = (1 << (FIHT2_BITS - 2)) - 1; // |p|, |q| the frame can reach, with room for one step
        let edges = [0, 1, -1, 63, -64, lim, -lim, 1 << 8, -(1 << 8)];
        let mut cases: Vec<(i32, i32)> = edges
            .iter()
            .flat_map(|&a| edges.iter().map(move |&b| (a, b)))
            .collect();
        cases.extend((0..5000).map(|_| (rng.gen_range(-lim..=lim), rng.gen_range(-lim..=lim))));
        for (a, b) in cases {
            uut.p_in.next = fiht2_bits(a);
            uut.q_in.next = fiht2_bits(b);
            uut.valid_in.next = true;
            tick(&mut uut, |u| &mut u.clock);
            assert_eq!(fiht2_value(uut.p.val()), a);
            assert_eq!(fiht2_value(uut.q.val()), b);
            assert_eq!(
                (fiht2_value(uut.p_next.val()), fiht2_value(uut.q_next.val())),
                model.step(a, b),
                "shift {shift}: ({a}, {b})"
            );
            // Without a pixel the registers hold the last one (the bank reads q a clock later).
            uut.valid_in.next = false;
            uut.p_in.next = fiht2_bits(b);
            tick(&mut uut, |u| &mut u.clock);
            assert!(!uut.valid.val());
            assert_eq!((fiht2_value(uut.p.val()), fiht2_value(uut.q.val())), (a, b));
        }
    }
}
