//! The hardware's fixed widths and the Hough bank's addressing: compile-time
//! constants (rust-hdl widths are types), shared by the hardware, the model,
//! the harnesses and the generator. `Params::validate` refuses configurations
//! that do not fit them.

/// Fraction bits of the averaged angle index and distance (blunt-tip averaging).
pub const IDX_FRAC: u32 = 4;
/// Angles are carried in degrees with this many fraction bits (filter, PWM).
pub const DEG_FRAC: u32 = 8;
/// Extra angle rows the extraction scans before index 0 (rows K-4..K-1 with
/// rho negated) so that a blunt tip straddling 0°/180° is averaged as one.
pub const WRAP_ROWS: usize = 4;

/// Fraction bits of a combined vote's chord weight (`Params::chord_weight`).
pub const CHORD_WEIGHT_FRAC: u32 = 6;

/// Fraction bits of the overlay's line coefficients.
pub const LINE_FRAC: u32 = 12;
/// Half the overlay line's width: 0.75 px in doubled coordinates at 2^LINE_FRAC.
pub const LINE_HALF_WIDTH: i64 = 3 << (LINE_FRAC - 1);

/// Two's complement of a small signed value in N bits (a `Constant`'s value).
pub fn twos<const N: usize>(v: i64) -> rust_hdl::prelude::Bits<N> {
    use rust_hdl::prelude::ToBits;
    let mask = if N >= 64 { u64::MAX } else { (1u64 << N) - 1 };
    ((v as u64) & mask).to_bits()
}

// Fixed widths of the hardware (rust-hdl widths are compile-time constants);
// `validate` refuses configurations that do not fit them.
/// Width of a FIHT2 register (two's complement).
pub const FIHT2_BITS: usize = 20;
/// Width of a Hough RAM word: a vote counter, or inner + outer after suppression.
pub const COUNT_BITS: usize = 12;
/// Address bits of one Hough bank: the area bit (outer = 1) above 8 ρ-bin bits.
pub const BANK_ADDR_BITS: usize = 9;
/// The largest inner radius whose 2 x (2 R_i − 1) cells fit one bank.
pub const MAX_INNER_RADIUS: u32 = 1 << (BANK_ADDR_BITS - 2);
/// Width of the count of object pixels inside the inner circle: its area at
/// `MAX_INNER_RADIUS`, π·128² ≈ 51,472 pixels, fits.
pub const INNER_COUNT_BITS: usize = 16;
/// Width of the pixel coordinate and square registers of the binarizer.
pub const COORD_BITS: usize = 26;
/// Width of a pulse width in µs (the PWM command, a receiver pulse, which
/// saturates at the top value).
pub const PULSE_BITS: usize = 16;
/// Width of the PWM unit's µs counter within a PWM frame.
pub const PWM_COUNT_BITS: usize = 17;
/// Width of a receiver channel's µs counter since its last good pulse.
pub const RC_AGE_BITS: usize = 24;
/// Width of the camera capture's word and line counters.
pub const LINE_COUNT_BITS: usize = 13;
/// Width of the system clocks per µs counter.
pub const TICK_BITS: usize = 10;
/// Address bits of the camera's SCCB register-table ROM.
pub const SETUP_ROM_BITS: usize = 8;
/// Width of the camera setup's wait counter, in µs (reset, boot).
pub const SETUP_US_BITS: usize = 21;
/// The longest reset or boot wait of the camera setup, µs.
pub const SETUP_MAX_US: u32 = 1_000_000;
const _: () = assert!((SETUP_MAX_US as u64) < 1 << SETUP_US_BITS);
/// The telemetry UART's bit time may be this far off the configured rate.
pub const UART_MAX_BAUD_ERROR: f64 = 0.025;

/// Otsu's histogram: Y10 >> OTSU_BIN_SHIFT, 256 bins of 4 levels.
pub const OTSU_BIN_SHIFT: u32 = 2;
pub const OTSU_BIN_BITS: usize = 8;
pub const OTSU_BINS: usize = 1 << OTSU_BIN_BITS;
/// Otsu's exact arithmetic fits 128 bits for frames of fewer pixels than this.
pub const OTSU_MAX_PIXELS: u32 = 1 << 19;
/// Width of a histogram bin's count (a frame's pixels).
pub const OTSU_COUNT_BITS: usize = 19;
/// The extraction's tail search bridges at most this many blank bins.
pub const MAX_GAP_BINS: u32 = 15;

/// Address bits of one bank: the angle bit above an angle's area and bin bits.
pub const SLICE_ADDR_BITS: usize = BANK_ADDR_BITS + 1;
/// Address of the outer area's cell 0 (within an angle).
pub const OUTER_BASE: u64 = 1 << (BANK_ADDR_BITS - 1);
/// Address of angle K/2 + n's cell 0.
pub const UPPER_BASE: u64 = 1 << BANK_ADDR_BITS;
/// The address bit that selects angle K/2 + n (`addr[9]`).
pub const UPPER_BIT: usize = SLICE_ADDR_BITS - 1;
/// The address bit that selects the outer area (`addr[8]`).
pub const OUTER_BIT: usize = BANK_ADDR_BITS - 1;
/// Bits of the ρ bin, the low end of a bank address (`addr[7:0]`).
pub const BIN_BITS: usize = BANK_ADDR_BITS - 1;

/// The bank address of a cell: angle `upper` (K/2 + n), area, ρ bin (offset by rho_max).
pub fn cell_address(upper: bool, outer: bool, bin: usize) -> usize {
    bin + if outer { OUTER_BASE as usize } else { 0 } + if upper { UPPER_BASE as usize } else { 0 }
}

// The lens unit (`[lens]`, `undistort.rs`).
/// Width of its position accumulator: a position in the pinhole view times
/// the grid's S² (two's complement).
pub const LENS_T_BITS: usize = 48;
/// Width of a node interpolated down to a line (times S) and of a node's
/// step down the grid (two's complement); `validate` keeps |S·N| < 2^30.
pub const LENS_R_BITS: usize = 32;
/// Address bits of the table of steps down the grid: (rows − 1)·cols ≤ 2^13.
pub const LENS_ADDR_BITS: usize = 13;
/// Address bits of the register file of one line's nodes: at most 256 columns.
pub const LENS_COL_BITS: usize = 8;
/// The finest grid the lens unit keeps up with: it fetches a column in three
/// clocks and a line's first three columns before its pixel S (a pixel comes
/// at most every other clock).
pub const LENS_MIN_GRID_PX: u32 = 8;
