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
//! Here: the Hough threshold and the sequence. In `pass`, where each pass
//! reads and the line buffer that shows each cell with its neighbours; in
//! `run`, the row's runs and its winner; in `rules`, the global rules; in
//! `average`, the divisions at the end.

pub mod average;
pub mod pass;
pub mod rules;
pub mod run;

use crate::arith::SeqMultiplier;
use crate::layout::{BANK_ADDR_BITS, COUNT_BITS};
use crate::params::Params;
use average::Averages;
use pass::{CellNeighbours, PassAddress};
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
    /// The averages (`average::Averages`).
    Divide,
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
    pass: PassAddress,
    cells: CellNeighbours,
    runs: RunDetector,
    winner: RowWinner,
    rules: GlobalRules,
    averages: Averages,
    state: DFF<ExtractState>,
    thr: DFF<Bits<COUNT_BITS>>,
    /// Clocks CloseRun waits for the last candidate to reach the winner.
    drain: DFF<Bits<3>>,
    /// The blunt-tip test (row length·256 ≥ the global length·blunt), a
    /// register: valid a clock after the row's winner and the product settle.
    blunt_ok: DFF<Bit>,
    mul_idle: DFF<Bit>,
    r_done: DFF<Bit>,

    /// The RowEnd step fires (the multiplier is free for the blunt product).
    row_end: Signal<Local, Bit>,
    /// Threshold's last clock: a new frame's scan begins.
    scan_begins: Signal<Local, Bit>,

    ratio_q8: Constant<Bits<32>>,
    blunt_q8: Constant<Bits<32>>,
    floor: Constant<Bits<COUNT_BITS>>,
}

impl Extractor {
    pub fn new(p: &Params) -> Extractor {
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
            pass: PassAddress::new(p),
            cells: Default::default(),
            runs: RunDetector::new(p),
            winner: RowWinner::new(p),
            rules: Default::default(),
            averages: Averages::new(p),
            state: Default::default(),
            thr: Default::default(),
            drain: Default::default(),
            blunt_ok: Default::default(),
            mul_idle: Default::default(),
            r_done: Default::default(),
            row_end: Default::default(),
            scan_begins: Default::default(),
            ratio_q8: Constant::new((p.hough_ratio_q8() as u64).to_bits()),
            blunt_q8: Constant::new((p.blunt_gain_q8() as u64).to_bits()),
            floor: Constant::new((p.extract.hough_floor as u64).to_bits()),
        }
    }
}

impl Logic for Extractor {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, state, thr, drain, blunt_ok, mul_idle, r_done);
        self.mul.clock.next = self.clock.val();
        self.pass.clock.next = self.clock.val();
        self.cells.clock.next = self.clock.val();
        self.runs.clock.next = self.clock.val();
        self.winner.clock.next = self.clock.val();
        self.rules.clock.next = self.clock.val();
        self.averages.clock.next = self.clock.val();
        self.mul.start.next = false;
        self.mul.a.next = bit_cast::<32, COUNT_BITS>(self.max_vote.val());
        self.mul.b.next = self.ratio_q8.val();
        self.r_done.d.next = false;
        self.scan_begins.next =
            (self.state.q.val() == ExtractState::Threshold) & !self.mul.busy.val();
        self.row_end.next = (self.state.q.val() == ExtractState::RowEnd)
            & !self.mul.busy.val()
            & self.mul_idle.q.val();

        // The passes over the rows, and each cell with its neighbours.
        self.pass.reset.next = self.reset.val();
        self.pass.first_pass.next = self.scan_begins.val();
        self.pass.next_pass.next = self.row_end.val();
        self.ext_addr.next = self.pass.ext_addr.val();
        self.ext_slice.next = self.pass.ext_slice.val();
        self.ext_upper.next = self.pass.ext_upper.val();
        self.cells.issuing.next = self.pass.issuing.val();
        self.cells.bin.next = self.pass.bin.val();
        self.cells.ext_data.next = self.ext_data.val();
        self.cells.threshold.next = self.thr.q.val();

        // Row n's runs, its winner, and the global rules at the row's end.
        self.runs.bin.next = self.cells.at_bin.val();
        self.runs.above.next = self.cells.above.val();
        self.runs.here.next = self.cells.here.val();
        self.runs.below.next = self.cells.below.val();
        self.runs.shift.next = self.cells.valid.val();
        self.runs.step.next = (self.state.q.val() == ExtractState::Pass)
            & self.cells.valid.val()
            & self.pass.measuring.val();
        self.runs.close.next = self.state.q.val() == ExtractState::CloseRun;
        self.runs.clear.next = self.scan_begins.val() | self.row_end.val();
        self.winner.cand.next = self.runs.cand.val();
        self.winner.cand_tip.next = self.runs.cand_tip.val();
        self.winner.cand_tail.next = self.runs.cand_tail.val();
        self.winner.clear.next = self.scan_begins.val() | self.row_end.val();
        self.rules.row_n.next = self.pass.row_n.val();
        self.rules.loc_len.next = self.winner.length.val();
        self.rules.loc_tip.next = self.winner.tip.val();
        self.rules.loc_c2.next = self.winner.centre2.val();
        self.rules.loc_abs.next = self.winner.centre2_abs.val();
        self.rules.blunt_ok.next = self.blunt_ok.q.val();
        self.rules.take.next =
            self.row_end.val() & self.pass.measuring.val() & self.winner.length.val().any();
        self.rules.clear.next = self.scan_begins.val();
        self.blunt_ok.d.next = (bit_cast::<64, BANK_ADDR_BITS>(self.winner.length.val()) << 8)
            >= self.mul.product.val();
        self.mul_idle.d.next = !self.mul.busy.val();

        // The averages, once the last pass has ended.
        self.averages.reset.next = self.reset.val();
        self.averages.start.next = self.row_end.val() & self.pass.last_pass.val();
        self.averages.count.next = self.rules.count.val();
        self.averages.sum_n.next = self.rules.sum_n.val();
        self.averages.sum_c2.next = self.rules.sum_c2.val();

        match self.state.q.val() {
            ExtractState::Idle => {
                if self.start.val() {
                    self.mul.start.next = true;
                    self.state.d.next = ExtractState::Threshold;
                }
            }
            ExtractState::Threshold => {
                // The Hough threshold: max_vote·ratio, at least the floor.
                if self.scan_begins.val() {
                    self.thr.d.next = bit_cast::<COUNT_BITS, 64>(self.mul.product.val() >> 8);
                    if bit_cast::<COUNT_BITS, 64>(self.mul.product.val() >> 8) < self.floor.val() {
                        self.thr.d.next = self.floor.val();
                    }
                    self.state.d.next = ExtractState::Pass;
                }
            }
            ExtractState::Pass => {
                if self.cells.valid.val() & (self.cells.at_bin.val() == 0) {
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
                    self.state.d.next = ExtractState::Pass;
                    if self.pass.last_pass.val() {
                        self.state.d.next = ExtractState::Divide;
                    }
                }
            }
            ExtractState::Divide => {
                if self.averages.done.val() {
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
        self.found.next = self.averages.found.val();
        self.index_q.next = self.averages.index_q.val();
        self.rho_q.next = self.averages.rho_q.val();
        self.length.next = self.rules.length.val();
        self.rows.next = self.rules.count.val();
    }
}
