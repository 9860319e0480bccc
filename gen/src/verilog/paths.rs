//! The hierarchical names a testbench reads inside `perch_top`, made in one
//! place from the instance and signal names rust-hdl gives the blocks (the
//! field names of `perch_hdl`'s structs) and checked against the emitted
//! text, so a renamed field fails at generation, not in a simulator.
//!
//! `Netlist` (the reader's view of the design's hierarchy) checks them.
//!
//! rust-hdl's naming: a child's output as its parent sees it is
//! `child$signal`; a register (a `DFF` written inline by `perch gen`) is
//! `name$q`; an element of an array of blocks is `name$i`.

pub use super::reader::Netlist;
use super::wrapper::CORE_INSTANCE;

/// The testbench's instance of `perch_top`.
pub const DUT: &str = "dut";

/// A name inside the design: instances from the core down, then a net.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HierPath {
    pub instances: Vec<String>,
    pub net: String,
}

impl HierPath {
    fn new(instances: &[&str], net: String) -> HierPath {
        HierPath {
            instances: instances.iter().map(|s| s.to_string()).collect(),
            net,
        }
    }

    /// As Verilog writes it from the testbench: `dut.core.front.phase$q`.
    pub fn verilog(&self) -> String {
        let mut parts = vec![DUT.to_string(), CORE_INSTANCE.to_string()];
        parts.extend(self.instances.iter().cloned());
        parts.push(self.net.clone());
        parts.join(".")
    }
}

/// The front half's sequencer phase register.
pub fn front_phase() -> HierPath {
    HierPath::new(&["front", "sequencer"], "phase_r$q".into())
}

/// Whether the front half's pass under way is void (aborted).
pub fn front_aborted() -> HierPath {
    HierPath::new(&["front", "sequencer"], "aborted_r$q".into())
}

/// The frame's object pixels inside the inner circle, and its refusal bits,
/// as latched at Reduce.
pub fn inner_objects() -> HierPath {
    HierPath::new(&["front", "inner_cover"], "objects_r$q".into())
}

pub fn refusal() -> HierPath {
    HierPath::new(&["front", "inner_cover"], "refusal_r$q".into())
}

/// A register of the core itself (`reset_sync2`: the synchronized reset).
pub fn core_register(name: &str) -> HierPath {
    HierPath::new(&[], format!("{name}$q"))
}

/// The largest combined vote of the frame (addition and suppression).
/// The threshold the last frame to end was binarized with.
pub fn otsu_used() -> HierPath {
    HierPath::new(&["front", "otsu", "choice"], "used_reg$q".into())
}

pub fn front_max_vote() -> HierPath {
    HierPath::new(&["front", "lanes"], "global_max$q".into())
}

/// The memory of slice `slice`'s Hough bank (both angles, both areas).
pub fn bank_memory(slice: usize) -> HierPath {
    HierPath::new(
        &["front", &format!("slices${slice}"), "bank", "ram"],
        "mem".into(),
    )
}

/// An output of the core (`led_found`, ...).
pub fn core_output(name: &str) -> HierPath {
    HierPath::new(&[], name.to_string())
}

/// An output of the camera capture (`valid`, `kind`, `y`, ...: its tokens
/// out of the FIFO), in the core.
pub fn capture(signal: &str) -> HierPath {
    HierPath::new(&[], format!("capture${signal}"))
}

/// An output of the extractor (`done`, `found`, `index_q`, ...), in the core.
pub fn extractor(signal: &str) -> HierPath {
    HierPath::new(&[], format!("extractor${signal}"))
}

/// An output of the whole-shape check (`done`, `bar_like`), in the core.
pub fn shape(signal: &str) -> HierPath {
    HierPath::new(&[], format!("shape${signal}"))
}

/// An output of the yaw control (`done`, `outcome`, `command`, `pulse_us`), in the core.
pub fn yaw(signal: &str) -> HierPath {
    HierPath::new(&[], format!("yaw${signal}"))
}

/// A register of the low-pass filter's window (`filled_r`, `next_slot`).
pub fn filter_register(name: &str) -> HierPath {
    HierPath::new(&["yaw", "filter", "window"], format!("{name}$q"))
}

/// Slot `i` of the low-pass filter's window.
pub fn filter_window(i: usize) -> HierPath {
    HierPath::new(&["yaw", "filter", "window"], format!("slots${i}$q"))
}

/// A register of the controller's memory (`prev_error`, `prev_valid`, `integral`).
pub fn controller_register(name: &str) -> HierPath {
    HierPath::new(&["yaw", "history"], format!("{name}$q"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use perch_hdl::front_half::Phase;
    use perch_hdl::Params;

    #[test]
    fn every_path_the_testbench_reads_is_in_the_emitted_verilog() {
        let mut p = Params::default();
        p.hough.shift = 4;
        let v = crate::verilog::emit(&p);
        let net = Netlist::read(&v);
        let mut all = vec![
            front_phase(),
            front_aborted(),
            inner_objects(),
            refusal(),
            otsu_used(),
            front_max_vote(),
            bank_memory(0),
        ];
        all.extend(["done", "found", "index_q", "rho_q", "length", "rows"].map(extractor));
        all.extend(["done", "outcome", "command", "pulse_us"].map(yaw));
        all.extend(["filled_r", "next_slot"].map(filter_register));
        all.extend(["prev_error", "prev_valid", "integral"].map(controller_register));
        all.push(filter_window(p.filter.window as usize - 1));
        net.check(&all).unwrap();
        assert!(!net.resolves(&bank_memory(p.half_angles())));
        assert!(!net.resolves(&controller_register("no_such_register")));
        assert_eq!(net.width(&extractor("index_q")), Some(16));
        assert_eq!(net.width(&extractor("found")), Some(1));
        assert_eq!(net.width(&bank_memory(0)), Some(perch_hdl::COUNT_BITS));
        // The sequencer's phase numbers are the enum's order.
        for (name, value) in [("Scan", Phase::Scan as u64), ("Hold", Phase::Hold as u64)] {
            assert!(
                v.contains(&format!("localparam Phase${name} = {value};")),
                "Phase${name}"
            );
        }
    }
}
