//! The lens unit (`[lens]`): each pixel's position in the pinhole view, the
//! model's bilinear interpolation between the grid's nodes
//! (`perch_sim::model::lens`) done by forward differences, with adders.
//!
//! With S = `grid_px` = 2^k, a pixel at a columns into cell c of a line
//! b rows into cell row j has the position T / S² (rounded), where
//!   T = S·R_c + a·(R_{c+1} − R_c),  R_c = S·N(c,j) + b·(N(c,j+1) − N(c,j)).
//! Along the line T grows by Δ_c = R_{c+1} − R_c a pixel; down the frame
//! each R_c grows by its node's step N(c,j+1) − N(c,j) a line. So:
//! - `first` holds S·N(c,0), the first line's R_c; `steps` every node's step;
//! - `rows` holds the next line's R_c, rewritten (R_c + step) as a line passes;
//! - a fetcher walks a line's columns, four clocks each (the tables' block
//!   RAM outputs registered before the sum), one column ahead of the pixels
//!   (R_{c+2} when the pixels enter cell c+1), and keeps the next line's
//!   R_0 and R_1 for its first pixel;
//! - when a pixel is taken, the next one's T is loaded (`along`: this T
//!   plus the Δ of its cell, the steps widened in registers beforehand), so
//!   its placement (position, in view or not, inner or not) has the two
//!   clocks until it comes (a pixel at most every other clock;
//!   `Placement`, two stages) and leaves from registers: latency one, as
//!   the binarizer's.
//! The arithmetic is exact, so it equals the model's closed form bit for bit.

use crate::layout::{twos, FIHT2_BITS, LENS_ADDR_BITS, LENS_COL_BITS, LENS_R_BITS, LENS_T_BITS};
use crate::params::{LensGrid, Params};
use rust_hdl::prelude::*;

const T: usize = LENS_T_BITS;
const R: usize = LENS_R_BITS;
/// A table word: x in the upper half, y in the lower.
const WORD: usize = 2 * LENS_R_BITS;

/// The lens unit's two tables, from the grid: S·N(c,0) of the first row, and
/// each node's step down, row by row (`rows − 1` rows).
pub fn tables(grid: &LensGrid) -> (Vec<(i64, i64)>, Vec<(i64, i64)>) {
    let s = 1i64 << grid.step_log2;
    let first = (0..grid.cols)
        .map(|c| {
            let (x, y) = grid.node(c, 0);
            (s * x, s * y)
        })
        .collect();
    let mut steps = Vec::with_capacity((grid.rows - 1) * grid.cols);
    for j in 0..grid.rows - 1 {
        for c in 0..grid.cols {
            let ((x0, y0), (x1, y1)) = (grid.node(c, j), grid.node(c, j + 1));
            steps.push((x1 - x0, y1 - y0));
        }
    }
    (first, steps)
}

fn word((x, y): (i64, i64)) -> Bits<WORD> {
    let mask = (1u64 << R) - 1;
    (((x as u64 & mask) << R) | (y as u64 & mask)).to_bits()
}

/// A read-only table of exactly its words (block RAM), read a clock after
/// its address. rust-hdl's `SyncROM` declares 2^address-bits words.
#[derive(LogicBlock, Default)]
pub struct LensTable {
    pub clock: Signal<In, Clock>,
    pub address: Signal<In, Bits<LENS_ADDR_BITS>>,
    pub data: Signal<Out, Bits<WORD>>,
    _words: Vec<Bits<WORD>>,
}

impl LensTable {
    pub fn new(values: &[(i64, i64)]) -> LensTable {
        LensTable {
            _words: values.iter().map(|&v| word(v)).collect(),
            ..Default::default()
        }
    }
}

impl Logic for LensTable {
    fn update(&mut self) {
        if self.clock.pos_edge() {
            let at = self.address.val().index();
            self.data.next = self._words.get(at).copied().unwrap_or_default();
        }
    }

    fn connect(&mut self) {
        self.data.connect();
    }

    fn hdl(&self) -> Verilog {
        let init: String = self
            ._words
            .iter()
            .enumerate()
            .map(|(i, w)| format!("   mem[{i}] = {WORD}'h{:x};\n", w.to_u64()))
            .collect();
        // The address bits the depth needs; the others tied into a signal
        // Verilator's -Wall takes as unused by its name (as `FrameStore`).
        let depth = self._words.len().max(2);
        let bits = usize::BITS - (depth - 1).leading_zeros();
        let unused = if bits as usize == LENS_ADDR_BITS {
            String::new()
        } else {
            format!(
                "wire unused_address_bits = &{{1'b0, address[{hi}:{bits}]}};\n",
                hi = LENS_ADDR_BITS - 1
            )
        };
        Verilog::Custom(format!(
            "\
reg [{top}:0] mem[0:{last}];
wire [{index_top}:0] index = address[{index_top}:0];
{unused}
initial begin
{init}end

always @(posedge clock) begin
   data <= mem[index];
end
",
            top = WORD - 1,
            last = self._words.len() - 1,
            index_top = bits - 1
        ))
    }

    fn timing(&self) -> Vec<TimingInfo> {
        vec![TimingInfo {
            name: "lens_table".into(),
            clock: "clock".into(),
            inputs: vec!["address".into()],
            outputs: vec!["data".into()],
        }]
    }
}

/// The widest |x| inside the inner circle at whole doubled row y, plus one
/// (zero where no x is), read a clock after y: a table of y's low 10 bits
/// as two's complement (no magnitude before it), zero beyond ±512. Kept in
/// logic (`rom_style`): as block RAM its output would be the slow part.
#[derive(LogicBlock, Default)]
pub struct WidestTable {
    pub clock: Signal<In, Clock>,
    pub y: Signal<In, Bits<16>>,
    pub data: Signal<Out, Bits<10>>,
    _words: Vec<u64>,
}

impl WidestTable {
    pub fn new(p: &Params) -> WidestTable {
        let r2 = 2 * p.inner_radius() as i64;
        let widest = |y: i64| {
            let room = r2 * r2 - y * y;
            let mut x = if room < 0 {
                -1
            } else {
                (room as f64).sqrt() as i64 + 1
            };
            while x >= 0 && x * x > room {
                x -= 1;
            }
            (x + 1) as u64
        };
        WidestTable {
            _words: (0..1024i64)
                .map(|i| widest(if i < 512 { i } else { 1024 - i }))
                .collect(),
            ..Default::default()
        }
    }
}

impl Logic for WidestTable {
    fn update(&mut self) {
        if self.clock.pos_edge() {
            let y = self.y.val().to_u64();
            let in_range = matches!(y >> 9, 0 | 0x7f);
            let at = (y & 1023) as usize;
            self.data.next = if in_range { self._words[at] } else { 0 }.to_bits();
        }
    }

    fn connect(&mut self) {
        self.data.connect();
    }

    fn hdl(&self) -> Verilog {
        let init: String = self
            ._words
            .iter()
            .enumerate()
            .map(|(i, w)| format!("   mem[{i}] = 10'd{w};\n"))
            .collect();
        Verilog::Custom(format!(
            "\
(* rom_style = \"logic\" *) reg [9:0] mem[0:1023];
wire in_range = (y[15:9] == 7'd0) | (y[15:9] == 7'h7f);
wire [9:0] word = in_range ? mem[y[9:0]] : 10'd0;
initial begin
{init}end

always @(posedge clock) begin
   data <= word;
end
"
        ))
    }

    fn timing(&self) -> Vec<TimingInfo> {
        vec![TimingInfo {
            name: "widest_table".into(),
            clock: "clock".into(),
            inputs: vec!["y".into()],
            outputs: vec!["data".into()],
        }]
    }
}

/// Where a position is, from the accumulator's value T + 2^(T−1) + S²/2
/// (offset binary, rounded half up): its FIHT2 start values (the low bits
/// of T >> 2k), whether the pinhole view holds it, and whether it is inner.
/// Inner is x² + y² ≤ R_i² on the whole doubled coordinates, asked of a
/// table instead of squares: |x| ≤ the widest |x| inside at y
/// (`WidestTable`). Two stages: the position, the view, |x| and the
/// table's answer are registered, then compared, so an input held for two
/// clocks is placed at the outputs.
#[derive(LogicBlock)]
pub struct Placement {
    pub clock: Signal<In, Clock>,
    pub t_x: Signal<In, Bits<T>>,
    pub t_y: Signal<In, Bits<T>>,
    pub p0: Signal<Out, Bits<FIHT2_BITS>>,
    pub q0: Signal<Out, Bits<FIHT2_BITS>>,
    pub in_view: Signal<Out, Bit>,
    pub inner: Signal<Out, Bit>,

    widest: WidestTable,
    pos_x: Signal<Local, Bits<T>>,
    pos_y: Signal<Local, Bits<T>>,
    whole_x: Signal<Local, Bits<T>>,
    whole_y: Signal<Local, Bits<T>>,
    low_x: Signal<Local, Bits<16>>,
    low_y: Signal<Local, Bits<16>>,
    // The first stage's registers.
    p0_r: DFF<Bits<FIHT2_BITS>>,
    q0_r: DFF<Bits<FIHT2_BITS>>,
    view_r: DFF<Bit>,
    mag_x: DFF<Bits<16>>,
    two_step_log2: Constant<Bits<6>>,
    frac: Constant<Bits<5>>,
    view_lo_x: Constant<Bits<T>>,
    view_hi_x: Constant<Bits<T>>,
    view_lo_y: Constant<Bits<T>>,
    view_hi_y: Constant<Bits<T>>,
}

impl Placement {
    pub fn new(p: &Params) -> Placement {
        let k = p.lens.grid_px.trailing_zeros() as i64;
        let frac = p.hough.frac_bits as i64;
        let offset = 1i64 << (T as i64 - 1 - 2 * k);
        let (w, h) = (
            (p.frame.width as i64) << frac,
            (p.frame.height as i64) << frac,
        );
        Placement {
            clock: Default::default(),
            t_x: Default::default(),
            t_y: Default::default(),
            p0: Default::default(),
            q0: Default::default(),
            in_view: Default::default(),
            inner: Default::default(),
            widest: WidestTable::new(p),
            pos_x: Default::default(),
            pos_y: Default::default(),
            whole_x: Default::default(),
            whole_y: Default::default(),
            low_x: Default::default(),
            low_y: Default::default(),
            p0_r: Default::default(),
            q0_r: Default::default(),
            view_r: Default::default(),
            mag_x: Default::default(),
            two_step_log2: Constant::new((2 * k as u64).to_bits()),
            frac: Constant::new((frac as u64).to_bits()),
            view_lo_x: Constant::new(((offset - w) as u64).to_bits()),
            view_hi_x: Constant::new(((offset + w) as u64).to_bits()),
            view_lo_y: Constant::new(((offset - h) as u64).to_bits()),
            view_hi_y: Constant::new(((offset + h) as u64).to_bits()),
        }
    }
}

impl Logic for Placement {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, p0_r, q0_r, view_r, mag_x);
        self.widest.clock.next = self.clock.val();
        self.pos_x.next = self.t_x.val() >> self.two_step_log2.val();
        self.pos_y.next = self.t_y.val() >> self.two_step_log2.val();
        self.view_r.d.next = (self.pos_x.val() >= self.view_lo_x.val())
            & (self.pos_x.val() < self.view_hi_x.val())
            & (self.pos_y.val() >= self.view_lo_y.val())
            & (self.pos_y.val() < self.view_hi_y.val());
        self.p0_r.d.next = bit_cast::<FIHT2_BITS, T>(self.pos_x.val());
        self.q0_r.d.next = bit_cast::<FIHT2_BITS, T>(self.pos_y.val());
        self.whole_x.next = self.pos_x.val() >> self.frac.val();
        self.whole_y.next = self.pos_y.val() >> self.frac.val();
        self.low_x.next = bit_cast::<16, T>(self.whole_x.val());
        self.low_y.next = bit_cast::<16, T>(self.whole_y.val());
        self.mag_x.d.next = self.low_x.val();
        if self.low_x.val().get_bit(15) {
            self.mag_x.d.next = !self.low_x.val() + 1;
        }
        self.widest.y.next = self.low_y.val();
        self.p0.next = self.p0_r.q.val();
        self.q0.next = self.q0_r.q.val();
        self.in_view.next = self.view_r.q.val();
        self.inner.next = self.mag_x.q.val() < bit_cast::<16, 10>(self.widest.data.val());
    }
}

#[derive(LogicBlock)]
pub struct Undistorter {
    pub clock: Signal<In, Clock>,
    /// A pixel is taken this clock (at most every other clock).
    pub valid: Signal<In, Bit>,
    pub sof: Signal<In, Bit>,
    pub sol: Signal<In, Bit>,
    /// The last pixel's position in the pinhole view (FIHT2 start values).
    pub p0: Signal<Out, Bits<FIHT2_BITS>>,
    pub q0: Signal<Out, Bits<FIHT2_BITS>>,
    /// The pinhole view's frame holds it (−W ≤ 2x < W, −H ≤ 2y < H).
    pub in_view: Signal<Out, Bit>,
    /// x² + y² ≤ R_i² on its whole doubled coordinates (meaningful in view).
    pub inner: Signal<Out, Bit>,

    first: LensTable,
    steps: LensTable,
    rows: RAM<Bits<WORD>, LENS_COL_BITS>,

    // The pixels' side: the next pixel's T along the line, the step Δ of
    // the last pixel's cell, R_{c+1}, a and b.
    along_x: DFF<Bits<T>>,
    along_y: DFF<Bits<T>>,
    dl_x: DFF<Bits<T>>,
    dl_y: DFF<Bits<T>>,
    ahead_x: DFF<Bits<R>>,
    ahead_y: DFF<Bits<R>>,
    col_a: DFF<Bits<8>>,
    row_b: DFF<Bits<8>>,
    /// The steps table's first address for this line's cell row (j·cols).
    step_base: DFF<Bits<LENS_ADDR_BITS>>,

    // The fetcher: column, stage (0 address, 1 the tables read, 2 the sum
    // written, 3 hand over), the column's R_c and step, the slot the
    // pixels take R_{c+2} from.
    f_col: DFF<Bits<LENS_COL_BITS>>,
    f_stage: DFF<Bits<2>>,
    f_busy: DFF<Bit>,
    f_top: DFF<Bit>,
    /// The column's R_c and step as read (the tables' outputs registered).
    f_now: DFF<Bits<WORD>>,
    f_step: DFF<Bits<WORD>>,
    slot: DFF<Bits<WORD>>,
    slot_full: DFF<Bit>,
    next0: DFF<Bits<WORD>>,
    next1: DFF<Bits<WORD>>,

    r_now: Signal<Local, Bits<WORD>>,
    r_x: Signal<Local, Bits<R>>,
    r_y: Signal<Local, Bits<R>>,
    step_x: Signal<Local, Bits<R>>,
    step_y: Signal<Local, Bits<R>>,
    sum_x: Signal<Local, Bits<R>>,
    sum_y: Signal<Local, Bits<R>>,
    // Two's complement R-bit values widened to T bits: (v ^ 2^(R−1)) − 2^(R−1).
    n0_x: Signal<Local, Bits<R>>,
    n0_y: Signal<Local, Bits<R>>,
    d_sol_x: Signal<Local, Bits<R>>,
    d_sol_y: Signal<Local, Bits<R>>,
    d_cell_x: Signal<Local, Bits<R>>,
    d_cell_y: Signal<Local, Bits<R>>,
    slot_x: Signal<Local, Bits<R>>,
    slot_y: Signal<Local, Bits<R>>,
    /// The step from the pixel taken to the next: its cell's Δ.
    delta_x: Signal<Local, Bits<T>>,
    delta_y: Signal<Local, Bits<T>>,
    // Widened, registered: they settle long before a pixel needs them.
    cell_dl_x: DFF<Bits<T>>,
    cell_dl_y: DFF<Bits<T>>,
    sol_dl_x: DFF<Bits<T>>,
    sol_dl_y: DFF<Bits<T>>,
    // The outputs, registered: the next pixel's placement is worked out
    // while it comes (a pixel at most every other clock, `Placement` takes
    // two). Along a line it is at `along`, loaded when the pixel before is
    // taken; a line's first pixel at the next line's node value
    // (`line_start`, and `line_next` after it), a frame's first a constant.
    line_x: DFF<Bits<T>>,
    line_y: DFF<Bits<T>>,
    line_next_x: DFF<Bits<T>>,
    line_next_y: DFF<Bits<T>>,
    along: Placement,
    line_start: Placement,
    frame_start: Placement,
    out_p0: DFF<Bits<FIHT2_BITS>>,
    out_q0: DFF<Bits<FIHT2_BITS>>,
    out_view: DFF<Bit>,
    out_inner: DFF<Bit>,

    t_first_x: Constant<Bits<T>>,
    t_first_y: Constant<Bits<T>>,
    dl_first_x: Constant<Bits<T>>,
    dl_first_y: Constant<Bits<T>>,
    along_first_x: Constant<Bits<T>>,
    along_first_y: Constant<Bits<T>>,
    ahead_first_x: Constant<Bits<R>>,
    ahead_first_y: Constant<Bits<R>>,
    last_a: Constant<Bits<8>>,
    last_col: Constant<Bits<LENS_COL_BITS>>,
    cols: Constant<Bits<LENS_ADDR_BITS>>,
    step_log2: Constant<Bits<6>>,
    sign_r: Constant<Bits<R>>,
    sign_wide: Constant<Bits<T>>,
    /// 2^(T−1) + S²/2 − 2^(R−1)·S: a line start's node value, widened
    /// from R bits (xor 2^(R−1)) and times S, in offset binary rounded.
    line_bias: Constant<Bits<T>>,
}

impl Undistorter {
    pub fn new(p: &Params) -> Undistorter {
        let grid = p.lens_grid().expect("the lens unit needs a lens");
        let (first, steps) = tables(&grid);
        let k = grid.step_log2 as i64;
        let s = 1i64 << k;
        // Offset binary, rounded: (T + bias) >> 2k is the position + 2^(T−1−2k).
        let bias = (1i64 << (T - 1)) + (1i64 << (2 * k - 1));
        Undistorter {
            clock: Default::default(),
            valid: Default::default(),
            sof: Default::default(),
            sol: Default::default(),
            p0: Default::default(),
            q0: Default::default(),
            in_view: Default::default(),
            inner: Default::default(),
            first: LensTable::new(&first),
            steps: LensTable::new(&steps),
            rows: RAM::from((0..1usize << LENS_COL_BITS).map(|_| Bits::<WORD>::from(0u64))),
            along_x: Default::default(),
            along_y: Default::default(),
            dl_x: Default::default(),
            dl_y: Default::default(),
            ahead_x: Default::default(),
            ahead_y: Default::default(),
            col_a: Default::default(),
            row_b: Default::default(),
            step_base: Default::default(),
            f_col: Default::default(),
            f_stage: Default::default(),
            f_busy: Default::default(),
            f_top: Default::default(),
            f_now: Default::default(),
            f_step: Default::default(),
            slot: Default::default(),
            slot_full: Default::default(),
            next0: Default::default(),
            next1: Default::default(),
            r_now: Default::default(),
            r_x: Default::default(),
            r_y: Default::default(),
            step_x: Default::default(),
            step_y: Default::default(),
            sum_x: Default::default(),
            sum_y: Default::default(),
            n0_x: Default::default(),
            n0_y: Default::default(),
            d_sol_x: Default::default(),
            d_sol_y: Default::default(),
            d_cell_x: Default::default(),
            d_cell_y: Default::default(),
            slot_x: Default::default(),
            slot_y: Default::default(),
            delta_x: Default::default(),
            delta_y: Default::default(),
            cell_dl_x: Default::default(),
            cell_dl_y: Default::default(),
            sol_dl_x: Default::default(),
            sol_dl_y: Default::default(),
            line_x: Default::default(),
            line_y: Default::default(),
            line_next_x: Default::default(),
            line_next_y: Default::default(),
            along: Placement::new(p),
            line_start: Placement::new(p),
            frame_start: Placement::new(p),
            out_p0: Default::default(),
            out_q0: Default::default(),
            out_view: Default::default(),
            out_inner: Default::default(),
            t_first_x: Constant::new(twos(s * first[0].0 + bias)),
            t_first_y: Constant::new(twos(s * first[0].1 + bias)),
            dl_first_x: Constant::new(twos(first[1].0 - first[0].0)),
            dl_first_y: Constant::new(twos(first[1].1 - first[0].1)),
            along_first_x: Constant::new(twos(s * first[0].0 + bias + first[1].0 - first[0].0)),
            along_first_y: Constant::new(twos(s * first[0].1 + bias + first[1].1 - first[0].1)),
            ahead_first_x: Constant::new(twos(first[1].0)),
            ahead_first_y: Constant::new(twos(first[1].1)),
            last_a: Constant::new(((s - 1) as u64).to_bits()),
            last_col: Constant::new(((grid.cols - 1) as u64).to_bits()),
            cols: Constant::new((grid.cols as u64).to_bits()),
            step_log2: Constant::new((k as u64).to_bits()),
            sign_r: Constant::new((1u64 << (R - 1)).to_bits()),
            sign_wide: Constant::new((1u64 << (R - 1)).to_bits()),
            line_bias: Constant::new(twos(bias - (s << (R - 1)))),
        }
    }
}

impl Logic for Undistorter {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            along_x,
            along_y,
            dl_x,
            dl_y,
            ahead_x,
            ahead_y,
            col_a,
            row_b,
            step_base,
            f_col,
            f_stage,
            f_busy,
            f_top,
            f_now,
            f_step,
            slot,
            slot_full,
            next0,
            next1,
            cell_dl_x,
            cell_dl_y,
            sol_dl_x,
            sol_dl_y,
            line_x,
            line_y,
            line_next_x,
            line_next_y,
            out_p0,
            out_q0,
            out_view,
            out_inner
        );
        self.along.clock.next = self.clock.val();
        self.line_start.clock.next = self.clock.val();
        self.frame_start.clock.next = self.clock.val();
        self.first.clock.next = self.clock.val();
        self.steps.clock.next = self.clock.val();
        self.rows.read_clock.next = self.clock.val();
        self.rows.write_clock.next = self.clock.val();

        // The fetcher's column: R_c of this line (the first line's from
        // `first`), its step, and R_c + step for the next line.
        self.first.address.next = bit_cast::<LENS_ADDR_BITS, LENS_COL_BITS>(self.f_col.q.val());
        self.steps.address.next =
            self.step_base.q.val() + bit_cast::<LENS_ADDR_BITS, LENS_COL_BITS>(self.f_col.q.val());
        self.rows.read_address.next = self.f_col.q.val();
        self.rows.write_address.next = self.f_col.q.val();
        self.r_now.next = self.rows.read_data.val();
        if self.f_top.q.val() {
            self.r_now.next = self.first.data.val();
        }
        self.r_x.next = bit_cast::<R, WORD>(self.f_now.q.val() >> 32);
        self.r_y.next = bit_cast::<R, WORD>(self.f_now.q.val());
        self.step_x.next = bit_cast::<R, WORD>(self.f_step.q.val() >> 32);
        self.step_y.next = bit_cast::<R, WORD>(self.f_step.q.val());
        self.sum_x.next = self.r_x.val() + self.step_x.val();
        self.sum_y.next = self.r_y.val() + self.step_y.val();
        self.rows.write_data.next =
            (bit_cast::<WORD, R>(self.sum_x.val()) << 32) | bit_cast::<WORD, R>(self.sum_y.val());
        self.rows.write_enable.next = false;
        if self.f_busy.q.val() {
            if self.f_stage.q.val() == 0 {
                self.f_stage.d.next = 1.into();
            } else if self.f_stage.q.val() == 1 {
                // The tables' outputs registered: a block RAM's output is slow.
                self.f_now.d.next = self.r_now.val();
                self.f_step.d.next = self.steps.data.val();
                self.f_stage.d.next = 2.into();
            } else if self.f_stage.q.val() == 2 {
                self.rows.write_enable.next = true;
                if self.f_col.q.val() == 0 {
                    self.next0.d.next = self.rows.write_data.val();
                }
                if self.f_col.q.val() == 1 {
                    self.next1.d.next = self.rows.write_data.val();
                }
                self.f_stage.d.next = 3.into();
            } else if (self.f_col.q.val() < 2) | !self.slot_full.q.val() {
                // Columns 0 and 1 reach the pixels through next0 and next1.
                if self.f_col.q.val() >= 2 {
                    self.slot.d.next = self.f_now.q.val();
                    self.slot_full.d.next = true;
                }
                self.f_stage.d.next = 0.into();
                if self.f_col.q.val() == self.last_col.val() {
                    self.f_busy.d.next = false;
                } else {
                    self.f_col.d.next = self.f_col.q.val() + 1;
                }
            }
        }

        // The pixels: the first of the frame and of a line start from the
        // nodes' values; along a line T grows by Δ, which changes as the
        // pixels enter a cell (R_{c+2} − R_{c+1}, from the slot). `along`
        // is loaded with the next pixel's T when a pixel is taken.
        self.n0_x.next = bit_cast::<R, WORD>(self.next0.q.val() >> 32) ^ self.sign_r.val();
        self.n0_y.next = bit_cast::<R, WORD>(self.next0.q.val()) ^ self.sign_r.val();
        // A line's first pixel, S·R_0 of the line, and the pixel after it.
        self.line_x.d.next =
            (bit_cast::<T, R>(self.n0_x.val()) << self.step_log2.val()) + self.line_bias.val();
        self.line_y.d.next =
            (bit_cast::<T, R>(self.n0_y.val()) << self.step_log2.val()) + self.line_bias.val();
        self.line_next_x.d.next = self.line_x.q.val() + self.sol_dl_x.q.val();
        self.line_next_y.d.next = self.line_y.q.val() + self.sol_dl_y.q.val();
        self.along.t_x.next = self.along_x.q.val();
        self.along.t_y.next = self.along_y.q.val();
        self.line_start.t_x.next = self.line_x.q.val();
        self.line_start.t_y.next = self.line_y.q.val();
        self.frame_start.t_x.next = self.t_first_x.val();
        self.frame_start.t_y.next = self.t_first_y.val();
        self.d_sol_x.next = (bit_cast::<R, WORD>(self.next1.q.val() >> 32)
            - bit_cast::<R, WORD>(self.next0.q.val() >> 32))
            ^ self.sign_r.val();
        self.d_sol_y.next = (bit_cast::<R, WORD>(self.next1.q.val())
            - bit_cast::<R, WORD>(self.next0.q.val()))
            ^ self.sign_r.val();
        self.sol_dl_x.d.next = bit_cast::<T, R>(self.d_sol_x.val()) - self.sign_wide.val();
        self.sol_dl_y.d.next = bit_cast::<T, R>(self.d_sol_y.val()) - self.sign_wide.val();
        self.slot_x.next = bit_cast::<R, WORD>(self.slot.q.val() >> 32);
        self.slot_y.next = bit_cast::<R, WORD>(self.slot.q.val());
        self.d_cell_x.next = (self.slot_x.val() - self.ahead_x.q.val()) ^ self.sign_r.val();
        self.d_cell_y.next = (self.slot_y.val() - self.ahead_y.q.val()) ^ self.sign_r.val();
        self.cell_dl_x.d.next = bit_cast::<T, R>(self.d_cell_x.val()) - self.sign_wide.val();
        self.cell_dl_y.d.next = bit_cast::<T, R>(self.d_cell_y.val()) - self.sign_wide.val();
        // A pixel along the line at a = 0 has entered a new cell.
        self.delta_x.next = self.dl_x.q.val();
        self.delta_y.next = self.dl_y.q.val();
        if self.col_a.q.val() == self.last_a.val() {
            self.delta_x.next = self.cell_dl_x.q.val();
            self.delta_y.next = self.cell_dl_y.q.val();
        }
        if self.valid.val() {
            if self.sof.val() | self.sol.val() {
                self.col_a.d.next = 0.into();
                self.f_col.d.next = 0.into();
                self.f_stage.d.next = 0.into();
                self.f_busy.d.next = true;
                self.slot_full.d.next = false;
            }
            if self.sof.val() {
                self.along_x.d.next = self.along_first_x.val();
                self.along_y.d.next = self.along_first_y.val();
                self.dl_x.d.next = self.dl_first_x.val();
                self.dl_y.d.next = self.dl_first_y.val();
                self.ahead_x.d.next = self.ahead_first_x.val();
                self.ahead_y.d.next = self.ahead_first_y.val();
                self.row_b.d.next = 0.into();
                self.step_base.d.next = 0.into();
                self.f_top.d.next = true;
            } else if self.sol.val() {
                self.along_x.d.next = self.line_next_x.q.val();
                self.along_y.d.next = self.line_next_y.q.val();
                self.dl_x.d.next = self.sol_dl_x.q.val();
                self.dl_y.d.next = self.sol_dl_y.q.val();
                self.ahead_x.d.next = bit_cast::<R, WORD>(self.next1.q.val() >> 32);
                self.ahead_y.d.next = bit_cast::<R, WORD>(self.next1.q.val());
                self.row_b.d.next = self.row_b.q.val() + 1;
                if self.row_b.q.val() == self.last_a.val() {
                    self.row_b.d.next = 0.into();
                    self.step_base.d.next = self.step_base.q.val() + self.cols.val();
                }
                self.f_top.d.next = false;
            } else {
                self.along_x.d.next = self.along_x.q.val() + self.delta_x.val();
                self.along_y.d.next = self.along_y.q.val() + self.delta_y.val();
                self.dl_x.d.next = self.delta_x.val();
                self.dl_y.d.next = self.delta_y.val();
                self.col_a.d.next = self.col_a.q.val() + 1;
                if self.col_a.q.val() == self.last_a.val() {
                    self.col_a.d.next = 0.into();
                    self.ahead_x.d.next = self.slot_x.val();
                    self.ahead_y.d.next = self.slot_y.val();
                    self.slot_full.d.next = false;
                }
            }
        }

        // The pixel taken leaves placed a clock later, from registers.
        if self.valid.val() {
            self.out_p0.d.next = self.along.p0.val();
            self.out_q0.d.next = self.along.q0.val();
            self.out_view.d.next = self.along.in_view.val();
            self.out_inner.d.next = self.along.inner.val();
            if self.sol.val() {
                self.out_p0.d.next = self.line_start.p0.val();
                self.out_q0.d.next = self.line_start.q0.val();
                self.out_view.d.next = self.line_start.in_view.val();
                self.out_inner.d.next = self.line_start.inner.val();
            }
            if self.sof.val() {
                self.out_p0.d.next = self.frame_start.p0.val();
                self.out_q0.d.next = self.frame_start.q0.val();
                self.out_view.d.next = self.frame_start.in_view.val();
                self.out_inner.d.next = self.frame_start.inner.val();
            }
        }
        self.p0.next = self.out_p0.q.val();
        self.q0.next = self.out_q0.q.val();
        self.in_view.next = self.out_view.q.val();
        self.inner.next = self.out_inner.q.val();
    }
}
