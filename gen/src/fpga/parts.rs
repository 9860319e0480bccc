//! The parts perch knows: each one's capacity (from its data sheet) and
//! the flags its tools name it by. A new part is an entry here.

use crate::fpga::family::Family;

#[derive(Debug, Clone, Copy)]
pub struct Capacity {
    pub device: &'static str,
    /// The family: its synthesis command, its cells.
    pub family: Family,
    /// The 18 Kb block RAM and the DSP cell of the family.
    pub bram18_cell: &'static str,
    pub dsp_cell: &'static str,
    pub luts: u64,
    pub ffs: u64,
    /// 18 Kb block RAMs.
    pub ramb16: u64,
    pub dsp: u64,
}

/// XC6SLX45 capacity (DS160): LUT6, flip-flops, 18 Kb block RAMs (each
/// splits into two 9 Kb RAMB8BWER), DSP48A1 slices.
pub const XC6SLX45: Capacity = Capacity {
    device: "XC6SLX45",
    family: Family::Spartan6,
    bram18_cell: "RAMB16BWER",
    dsp_cell: "DSP48A1",
    luts: 27_288,
    ffs: 54_576,
    ramb16: 116,
    dsp: 58,
};

/// XC7A100T capacity (DS180): LUT6, flip-flops, 135 RAMB36E1 = 270 RAMB18E1, DSP48E1.
pub const XC7A100T: Capacity = Capacity {
    device: "XC7A100T",
    family: Family::Artix7,
    bram18_cell: "RAMB18E1",
    dsp_cell: "DSP48E1",
    luts: 63_400,
    ffs: 126_800,
    ramb16: 270,
    dsp: 240,
};

/// LFE5U-85F capacity (FPGA-DS-02012): 83,640 LUT4 (two per slice, each
/// with a flip-flop), 208 sysMEM EBRs (DP16KD, 18 Kb), 156 18x18 multipliers.
pub const LFE5U_85F: Capacity = Capacity {
    device: "LFE5U-85F",
    family: Family::Ecp5,
    bram18_cell: "DP16KD",
    dsp_cell: "MULT18X18D",
    luts: 83_640,
    ffs: 83_640,
    ramb16: 208,
    dsp: 156,
};

/// The parts perch knows, each with its family.
pub const PARTS: [Capacity; 3] = [XC6SLX45, XC7A100T, LFE5U_85F];

/// The capacity of a board's part (`xc6slx45`, `xc7a100t`, `LFE5U-85F`).
pub fn capacity_of(part: &str) -> Option<Capacity> {
    PARTS
        .into_iter()
        .find(|c| c.device.eq_ignore_ascii_case(part))
}

impl Capacity {
    pub fn is_ecp5(&self) -> bool {
        self.family == Family::Ecp5
    }
}

/// nextpnr-ecp5's device flag for a part (`LFE5U-85F` → `--85k`).
pub fn device_flag(part: &str) -> Option<&'static str> {
    match part.to_ascii_uppercase().as_str() {
        "LFE5U-12F" => Some("--12k"),
        "LFE5U-25F" => Some("--25k"),
        "LFE5U-45F" => Some("--45k"),
        "LFE5U-85F" => Some("--85k"),
        "LFE5UM-25F" => Some("--um-25k"),
        "LFE5UM-45F" => Some("--um-45k"),
        "LFE5UM-85F" => Some("--um-85k"),
        _ => None,
    }
}
