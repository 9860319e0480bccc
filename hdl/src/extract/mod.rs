//! The Hough threshold (§3.4) and the nearest bar-like object extraction
//! (Algorithm 1), on the combined space the front half holds after addition
//! and suppression.
//!
//! The extractor reads one angle row per pass through the front half's
//! extraction port (one bank's outer cells, which hold the combined votes,
//! every ρ bin from the highest down). Two earlier
//! rows sit in a line buffer (a 256x2 RAM: bit 0 the previous row, bit 1 the
//! one before), so each cell is seen with its neighbours at angles n−1 and
//! n+1 while row n is scanned one pass late. Passes run over the virtual rows
//! −5..=K: rows below 0 and row K are banks K−5..K−1 and bank 0 read with ρ
//! mirrored (address bins−1−b), so the angle axis wraps as in the model and
//! rows −4..K−1 are measured.
//!
//! Per cell: tip = here ∧ no cell before it (b+1) in rows n−1, n, n+1 (the
//! four tip templates); a run then lasts to the first
//! `extract.max_gap_bins` + 1 blank cells in a row (or the row end), its tail
//! its last set cell, and is a candidate when its length and centre are in
//! range. Per row
//! the longest candidate wins (ties to the centre); at the row end the global
//! rules of Algorithm 1 apply (blunt-tip continuation or a new object). The
//! averaged angle index and distance are divided out at the end.
//!
//! Here: the passes, the line buffer and the sequence; in `run`, the row's
//! runs and its winner; in `rules`, the global rules.

pub mod rules;
pub mod run;

use crate::arith::{sign_bit, SeqMultiplier, SignedDivider};
use crate::binarize::twos;
use crate::layout::{BANK_ADDR_BITS, COUNT_BITS, IDX_FRAC, OUTER_BASE, WRAP_ROWS};
use crate::params::Params;
use rules::GlobalRules;
use run::{RowWinner, RunDetector};
use rust_hdl::prelude::*;

#[derive(Copy, Clone, Debug, PartialEq, LogicState)]
pub enum ExtractState {
    Idle,
    Threshold,
    Pass,
    CloseRun,
    RowEnd,
    DivIndex,
    DivRho,
    Finish,
}

#[derive(LogicBlock)]
pub struct Extractor {
    pub clock: Signal<In, Clock>,
    /// Synchronous reset: abandon a pass (back to idle, no `done`).
    pub reset: Signal<In, Bit>,
    /// The front half's `frame_done`: the combined space and `max_vote` are ready.
    pub start: Signal<In, Bit>,
    pub max_vote: Signal<In, Bits<COUNT_BITS>>,
    // The front half's extraction port.
    pub ext_addr: Signal<Out, Bits<BANK_ADDR_BITS>>,
    pub ext_slice: Signal<Out, Bits<10>>,
    pub ext_upper: Signal<Out, Bit>,
    pub ext_data: Signal<In, Bits<COUNT_BITS>>,
    /// One clock when the result is ready; the front half may clear its banks.
    pub done: Signal<Out, Bit>,
    pub busy: Signal<Out, Bit>,
    pub threshold: Signal<Out, Bits<COUNT_BITS>>,
    pub found: Signal<Out, Bit>,
    /// Averaged angle index, IDX_FRAC fraction bits.
    pub index_q: Signal<Out, Bits<16>>,
    /// Averaged centre distance in bins, IDX_FRAC fraction bits, two's complement.
    pub rho_q: Signal<Out, Bits<16>>,
    pub length: Signal<Out, Bits<BANK_ADDR_BITS>>,
    pub rows: Signal<Out, Bits<BANK_ADDR_BITS>>,

    mul: SeqMultiplier,
    div: SignedDivider,
    runs: RunDetector,
    winner: RowWinner,
    rules: GlobalRules,
    line_buffer: RAM<Bits<2>, 8>,
    state: DFF<ExtractState>,
    thr: DFF<Bits<COUNT_BITS>>,
    // Pass position: virtual row v (two's complement), its bank, the cell.
    v: DFF<Bits<16>>,
    slice: DFF<Bits<10>>,
    upper: DFF<Bit>,
    bin_at: DFF<Bits<BANK_ADDR_BITS>>,
    issuing: DFF<Bit>,
    /// The cell issued one, two and three clocks ago (the port's read takes
    /// `EXT_LATENCY` = 4; the line buffer is read a clock before the data).
    i_valid: DFF<Bit>,
    i_cell: DFF<Bits<BANK_ADDR_BITS>>,
    i2_valid: DFF<Bit>,
    i2_cell: DFF<Bits<BANK_ADDR_BITS>>,
    i3_valid: DFF<Bit>,
    i3_cell: DFF<Bits<BANK_ADDR_BITS>>,
    d_valid: DFF<Bit>,
    d_cell: DFF<Bits<BANK_ADDR_BITS>>,
    /// Clocks CloseRun waits for the last candidate to reach the winner.
    drain: DFF<Bits<3>>,
    /// The blunt-tip test (row length·256 ≥ the global length·blunt), a
    /// register: valid a clock after the row's winner and the product settle.
    blunt_ok: DFF<Bit>,
    mul_idle: DFF<Bit>,
    div_started: DFF<Bit>,
    r_found: DFF<Bit>,
    r_index: DFF<Bits<32>>,
    r_rho: DFF<Bits<32>>,
    r_done: DFF<Bit>,

    // Combinational helpers.
    here: Signal<Local, Bit>,
    above: Signal<Local, Bit>,
    below: Signal<Local, Bit>,
    row_n: Signal<Local, Bits<16>>,
    mirrored: Signal<Local, Bit>,
    measuring: Signal<Local, Bit>,
    /// The RowEnd step fires (the multiplier is free for the blunt product).
    row_end: Signal<Local, Bit>,
    /// The average's numerator (index or ρ), assigned to the divider once.
    avg_num: Signal<Local, Bits<32>>,
    /// Threshold's last clock: a new frame's scan begins.
    scan_begins: Signal<Local, Bit>,

    k_angles: Constant<Bits<16>>,
    last_slice: Constant<Bits<10>>,
    first_slice: Constant<Bits<10>>,
    first_v: Constant<Bits<16>>,
    first_measured_v: Constant<Bits<16>>,
    last_cell: Constant<Bits<BANK_ADDR_BITS>>,
    outer_area: Constant<Bits<BANK_ADDR_BITS>>,
    ratio_q8: Constant<Bits<32>>,
    blunt_q8: Constant<Bits<32>>,
    floor: Constant<Bits<COUNT_BITS>>,
    sign16: Constant<Bits<16>>,
    sign32: Constant<Bits<32>>,
    wrap_q: Constant<Bits<32>>,
    zero32: Constant<Bits<32>>,
    frac_shift: Constant<Bits<6>>,
    frac_shift_plus1: Constant<Bits<6>>,
}

impl Extractor {
    pub fn new(p: &Params) -> Extractor {
        let k = p.angles() as i64;
        let half = p.half_angles() as u64;
        let first = k - WRAP_ROWS as i64 - 1; // bank of virtual row −5
        Extractor {
            clock: Default::default(),
            reset: Default::default(),
            start: Default::default(),
            max_vote: Default::default(),
            ext_addr: Default::default(),
            ext_slice: Default::default(),
            ext_upper: Default::default(),
            ext_data: Default::default(),
            done: Default::default(),
            busy: Default::default(),
            threshold: Default::default(),
            found: Default::default(),
            index_q: Default::default(),
            rho_q: Default::default(),
            length: Default::default(),
            rows: Default::default(),
            mul: Default::default(),
            div: Default::default(),
            runs: RunDetector::new(p),
            winner: RowWinner::new(p),
            rules: Default::default(),
            line_buffer: RAM::from((0..256).map(|_| Bits::<2>::from(0u64))),
            state: Default::default(),
            thr: Default::default(),
            v: Default::default(),
            slice: Default::default(),
            upper: Default::default(),
            bin_at: Default::default(),
            issuing: Default::default(),
            i_valid: Default::default(),
            i_cell: Default::default(),
            i2_valid: Default::default(),
            i2_cell: Default::default(),
            i3_valid: Default::default(),
            i3_cell: Default::default(),
            d_valid: Default::default(),
            d_cell: Default::default(),
            drain: Default::default(),
            blunt_ok: Default::default(),
            mul_idle: Default::default(),
            div_started: Default::default(),
            r_found: Default::default(),
            r_index: Default::default(),
            r_rho: Default::default(),
            r_done: Default::default(),
            here: Default::default(),
            above: Default::default(),
            below: Default::default(),
            row_n: Default::default(),
            mirrored: Default::default(),
            measuring: Default::default(),
            row_end: Default::default(),
            scan_begins: Default::default(),
            avg_num: Default::default(),
            k_angles: Constant::new((k as u64).to_bits()),
            last_slice: Constant::new((half - 1).to_bits()),
            first_slice: Constant::new(((first as u64) % half).to_bits()),
            first_v: Constant::new(twos(-(WRAP_ROWS as i64) - 1)),
            first_measured_v: Constant::new(twos(-(WRAP_ROWS as i64) + 1)),
            last_cell: Constant::new((p.rho_bins() as u64 - 1).to_bits()),
            outer_area: Constant::new(OUTER_BASE.to_bits()),
            ratio_q8: Constant::new((p.hough_ratio_q8() as u64).to_bits()),
            blunt_q8: Constant::new((p.blunt_gain_q8() as u64).to_bits()),
            floor: Constant::new((p.extract.hough_floor as u64).to_bits()),
            sign16: sign_bit(),
            sign32: sign_bit(),
            wrap_q: Constant::new(((k as u64) << IDX_FRAC).to_bits()),
            zero32: crate::arith::zero(),
            frac_shift: Constant::new((IDX_FRAC as u64).to_bits()),
            frac_shift_plus1: Constant::new((IDX_FRAC as u64 + 1).to_bits()),
        }
    }
}

impl Logic for Extractor {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            state,
            thr,
            v,
            slice,
            upper,
            bin_at,
            issuing,
            i_valid,
            i_cell,
            i2_valid,
            i2_cell,
            i3_valid,
            i3_cell,
            d_valid,
            d_cell,
            drain,
            blunt_ok,
            mul_idle,
            div_started,
            r_found,
            r_index,
            r_rho,
            r_done
        );
        self.mul.clock.next = self.clock.val();
        self.div.clock.next = self.clock.val();
        self.runs.clock.next = self.clock.val();
        self.winner.clock.next = self.clock.val();
        self.rules.clock.next = self.clock.val();
        self.line_buffer.read_clock.next = self.clock.val();
        self.line_buffer.write_clock.next = self.clock.val();
        self.mul.start.next = false;
        self.mul.a.next = bit_cast::<32, COUNT_BITS>(self.max_vote.val());
        self.mul.b.next = self.ratio_q8.val();
        self.div.start.next = false;
        self.r_done.d.next = false;

        // Virtual row v: mirrored below 0 and at K; row n = v − 1 is measured from v = −3.
        self.mirrored.next =
            (self.v.q.val() & self.sign16.val()).any() | (self.v.q.val() == self.k_angles.val());
        self.measuring.next =
            !((self.v.q.val() - self.first_measured_v.val()) & self.sign16.val()).any();
        self.row_n.next = self.v.q.val() - 1;
        self.scan_begins.next =
            (self.state.q.val() == ExtractState::Threshold) & !self.mul.busy.val();
        self.row_end.next = (self.state.q.val() == ExtractState::RowEnd)
            & !self.mul.busy.val()
            & self.mul_idle.q.val();

        // Issue stage: the bank cell and the line-buffer cell of `cell`.
        self.ext_slice.next = self.slice.q.val();
        self.ext_upper.next = self.upper.q.val();
        // The combined space is the outer area's cells.
        self.ext_addr.next = self.bin_at.q.val() | self.outer_area.val();
        if self.mirrored.val() {
            self.ext_addr.next =
                (self.last_cell.val() - self.bin_at.q.val()) | self.outer_area.val();
        }
        self.i_valid.d.next = self.issuing.q.val();
        self.i_cell.d.next = self.bin_at.q.val();
        self.i2_valid.d.next = self.i_valid.q.val();
        self.i2_cell.d.next = self.i_cell.q.val();
        self.i3_valid.d.next = self.i2_valid.q.val();
        self.i3_cell.d.next = self.i2_cell.q.val();
        self.line_buffer.read_address.next = bit_cast::<8, BANK_ADDR_BITS>(self.i3_cell.q.val());
        self.d_valid.d.next = self.i3_valid.q.val();
        self.d_cell.d.next = self.i3_cell.q.val();

        // Data stage: rows n+1 (bank, thresholded), n and n−1 (line buffer).
        self.below.next = self.ext_data.val() >= self.thr.q.val();
        self.here.next = self.line_buffer.read_data.val().get_bit(0);
        self.above.next = self.line_buffer.read_data.val().get_bit(1);
        self.line_buffer.write_enable.next = self.d_valid.q.val();
        self.line_buffer.write_address.next = bit_cast::<8, BANK_ADDR_BITS>(self.d_cell.q.val());
        // Bit 0: this row (n+1), bit 1: row n, for the next two passes.
        self.line_buffer.write_data.next = 0.into();
        if self.below.val() & self.here.val() {
            self.line_buffer.write_data.next = 3.into();
        } else if self.here.val() {
            self.line_buffer.write_data.next = 2.into();
        } else if self.below.val() {
            self.line_buffer.write_data.next = 1.into();
        }

        // Row n's runs, its winner, and the global rules at the row's end.
        self.runs.bin.next = self.d_cell.q.val();
        self.runs.above.next = self.above.val();
        self.runs.here.next = self.here.val();
        self.runs.below.next = self.below.val();
        self.runs.shift.next = self.d_valid.q.val();
        self.runs.step.next = (self.state.q.val() == ExtractState::Pass)
            & self.d_valid.q.val()
            & self.measuring.val();
        self.runs.close.next = self.state.q.val() == ExtractState::CloseRun;
        self.runs.clear.next = self.scan_begins.val() | self.row_end.val();
        self.winner.cand.next = self.runs.cand.val();
        self.winner.cand_tip.next = self.runs.cand_tip.val();
        self.winner.cand_tail.next = self.runs.cand_tail.val();
        self.winner.clear.next = self.scan_begins.val() | self.row_end.val();
        self.rules.row_n.next = self.row_n.val();
        self.rules.loc_len.next = self.winner.length.val();
        self.rules.loc_tip.next = self.winner.tip.val();
        self.rules.loc_c2.next = self.winner.centre2.val();
        self.rules.loc_abs.next = self.winner.centre2_abs.val();
        self.rules.blunt_ok.next = self.blunt_ok.q.val();
        self.rules.take.next =
            self.row_end.val() & self.measuring.val() & self.winner.length.val().any();
        self.rules.clear.next = self.scan_begins.val();
        self.blunt_ok.d.next = (bit_cast::<64, BANK_ADDR_BITS>(self.winner.length.val()) << 8)
            >= self.mul.product.val();
        self.mul_idle.d.next = !self.mul.busy.val();

        // Rounded division for the averages: floor((2·num + den) / (2·den)).
        self.div.den.next = bit_cast::<32, BANK_ADDR_BITS>(self.rules.count.val()) << 1;
        self.avg_num.next = (self.rules.sum_n.val() << self.frac_shift_plus1.val())
            + bit_cast::<32, BANK_ADDR_BITS>(self.rules.count.val());
        if self.state.q.val() == ExtractState::DivRho {
            self.avg_num.next = (self.rules.sum_c2.val() << self.frac_shift.val())
                + bit_cast::<32, BANK_ADDR_BITS>(self.rules.count.val());
        }
        self.div.num.next = self.avg_num.val();

        match self.state.q.val() {
            ExtractState::Idle => {
                if self.start.val() {
                    self.mul.start.next = true;
                    self.state.d.next = ExtractState::Threshold;
                }
            }
            ExtractState::Threshold => {
                if self.scan_begins.val() {
                    self.thr.d.next = bit_cast::<COUNT_BITS, 64>(self.mul.product.val() >> 8);
                    if bit_cast::<COUNT_BITS, 64>(self.mul.product.val() >> 8) < self.floor.val() {
                        self.thr.d.next = self.floor.val();
                    }
                    self.v.d.next = self.first_v.val();
                    self.slice.d.next = self.first_slice.val();
                    self.upper.d.next = true;
                    self.bin_at.d.next = self.last_cell.val();
                    self.issuing.d.next = true;
                    self.state.d.next = ExtractState::Pass;
                }
            }
            ExtractState::Pass => {
                if self.issuing.q.val() {
                    self.bin_at.d.next = self.bin_at.q.val() - 1;
                    if self.bin_at.q.val() == 0 {
                        self.issuing.d.next = false;
                    }
                }
                if self.d_valid.q.val() & (self.d_cell.q.val() == 0) {
                    self.drain.d.next = 4.into();
                    self.state.d.next = ExtractState::CloseRun;
                }
            }
            ExtractState::CloseRun => {
                // The open run is a candidate on the first clock; the
                // candidate stages empty and `blunt_ok` follows the row's
                // winner before RowEnd reads them.
                self.drain.d.next = self.drain.q.val() - 1;
                if !self.drain.q.val().any() {
                    self.state.d.next = ExtractState::RowEnd;
                }
            }
            ExtractState::RowEnd => {
                if self.row_end.val() {
                    // The blunt product of a new global length.
                    self.mul.a.next = bit_cast::<32, BANK_ADDR_BITS>(self.winner.length.val());
                    self.mul.b.next = self.blunt_q8.val();
                    self.mul.start.next = self.rules.grew.val();
                    // The next pass.
                    self.v.d.next = self.v.q.val() + 1;
                    self.slice.d.next = self.slice.q.val() + 1;
                    if self.slice.q.val() == self.last_slice.val() {
                        self.slice.d.next = 0.into();
                        self.upper.d.next = !self.upper.q.val();
                    }
                    self.bin_at.d.next = self.last_cell.val();
                    self.issuing.d.next = true;
                    self.state.d.next = ExtractState::Pass;
                    if self.v.q.val() == self.k_angles.val() {
                        self.issuing.d.next = false;
                        self.state.d.next = ExtractState::DivIndex;
                        self.div_started.d.next = false;
                    }
                }
            }
            ExtractState::DivIndex => {
                if !self.rules.count.val().any() {
                    self.r_found.d.next = false;
                    self.state.d.next = ExtractState::Finish;
                } else if !self.div_started.q.val() {
                    self.div.start.next = true;
                    self.div_started.d.next = true;
                } else if !self.div.busy.val() {
                    self.r_index.d.next = self.div.quotient.val();
                    self.div_started.d.next = false;
                    self.state.d.next = ExtractState::DivRho;
                }
            }
            ExtractState::DivRho => {
                if !self.div_started.q.val() {
                    self.div.start.next = true;
                    self.div_started.d.next = true;
                } else if !self.div.busy.val() {
                    self.r_rho.d.next = self.div.quotient.val();
                    self.r_found.d.next = true;
                    if (self.r_index.q.val() & self.sign32.val()).any() {
                        // Index below 0: the same line at index + K with ρ negated.
                        self.r_index.d.next = self.r_index.q.val() + self.wrap_q.val();
                        self.r_rho.d.next = self.zero32.val() - self.div.quotient.val();
                    }
                    self.state.d.next = ExtractState::Finish;
                }
            }
            ExtractState::Finish => {
                self.r_done.d.next = true;
                self.state.d.next = ExtractState::Idle;
            }
            _ => {
                self.state.d.next = ExtractState::Idle;
            }
        }
        if self.reset.val() {
            self.state.d.next = ExtractState::Idle;
            self.r_done.d.next = false;
        }

        self.done.next = self.r_done.q.val();
        self.busy.next = self.state.q.val() != ExtractState::Idle;
        self.threshold.next = self.thr.q.val();
        self.found.next = self.r_found.q.val();
        self.index_q.next = bit_cast::<16, 32>(self.r_index.q.val());
        self.rho_q.next = bit_cast::<16, 32>(self.r_rho.q.val());
        self.length.next = self.rules.length.val();
        self.rows.next = self.rules.count.val();
    }
}
