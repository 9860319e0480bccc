//! The whole-shape check (paper §5), after the extraction: the found bar's
//! band in the inner Hough space at the found angle, bin by bin against the
//! chord the inner circle allows there (`Params::inner_chord`), through the
//! front half's extraction port while the banks are still held. The rules
//! are the golden model's (`perch_sim::model::shape`): a bin is empty under
//! a quarter of its chord and full from three quarters; the band is
//! bar-like when filled (pixels ≥ 3/4 of the area, partial bins ≤ a quarter)
//! or evenly half filled (no bin empty or full, pixels ≥ 2/5 of the area).
//! All of it shifts and adds.
//!
//! Latency after the extraction's `done`: 5 clocks to place the band, one
//! clock a bin of it (at most `bar_diameter_max`), `EXT_LATENCY` + 3 to
//! drain, 2 to judge (`max_clocks`: 80 at the default).

use crate::layout::twos;
use crate::layout::{BANK_ADDR_BITS, BIN_BITS, COUNT_BITS, IDX_FRAC};
use crate::params::Params;
use rust_hdl::prelude::*;

/// The most clocks from the extraction's `done` to the check's `done`.
pub fn max_clocks(p: &Params) -> u64 {
    p.region.bar_diameter_max as u64 + 16
}

/// Width of the band's sums of pixels and of chords.
pub const SHAPE_SUM_BITS: usize = 24;
/// Address bits of the chord table (|ρ| in bins, below 128).
const CHORD_ADDR_BITS: usize = BIN_BITS - 1;

#[derive(Copy, Clone, Debug, PartialEq, LogicState)]
pub enum ShapeState {
    Idle,
    Row,
    BandLow,
    BandPlace,
    BandHigh,
    Pass,
    Drain,
    Judge,
    Finish,
}

#[derive(LogicBlock)]
pub struct ShapeCheck {
    pub clock: Signal<In, Clock>,
    /// Synchronous reset: abandon the check (no `done`).
    pub reset: Signal<In, Bit>,
    /// The extraction's `done`, with its result.
    pub start: Signal<In, Bit>,
    pub found: Signal<In, Bit>,
    pub index_q: Signal<In, Bits<16>>,
    pub rho_q: Signal<In, Bits<16>>,
    pub length: Signal<In, Bits<BANK_ADDR_BITS>>,
    // The front half's extraction port (inner area), while `busy`.
    pub ext_addr: Signal<Out, Bits<BANK_ADDR_BITS>>,
    pub ext_slice: Signal<Out, Bits<10>>,
    pub ext_upper: Signal<Out, Bit>,
    pub ext_data: Signal<In, Bits<COUNT_BITS>>,
    pub busy: Signal<Out, Bit>,
    /// One clock when the verdict is ready (also when nothing was found).
    pub done: Signal<Out, Bit>,
    pub bar_like: Signal<Out, Bit>,

    state: DFF<ShapeState>,
    index: DFF<Bits<16>>,
    rho: DFF<Bits<16>>,
    len: DFF<Bits<BANK_ADDR_BITS>>,
    row: DFF<Bits<16>>,
    lo_q: DFF<Bits<16>>,
    lo: DFF<Bits<16>>,
    hi: DFF<Bits<BANK_ADDR_BITS>>,
    slice: DFF<Bits<10>>,
    upper: DFF<Bit>,
    bin_at: DFF<Bits<BANK_ADDR_BITS>>,
    issuing: DFF<Bit>,
    drain: DFF<Bits<4>>,
    // The issued bins on their way to the data (EXT_LATENCY = 5 clocks),
    // with their |ρ|; the chord is looked up on the last step.
    p1_valid: DFF<Bit>,
    p1_r: DFF<Bits<CHORD_ADDR_BITS>>,
    p2_valid: DFF<Bit>,
    p2_r: DFF<Bits<CHORD_ADDR_BITS>>,
    p3_valid: DFF<Bit>,
    p3_r: DFF<Bits<CHORD_ADDR_BITS>>,
    p4_valid: DFF<Bit>,
    p4_r: DFF<Bits<CHORD_ADDR_BITS>>,
    p5_valid: DFF<Bit>,
    p5_chord: DFF<Bits<COUNT_BITS>>,
    /// The bins' votes beside their chords, tallied and judged.
    pub tally: BandTally,
    r_done: DFF<Bit>,

    issue_bin: Signal<Local, Bits<BIN_BITS>>,
    lo_shifted: Signal<Local, Bits<16>>,
    chords: ROM<Bits<COUNT_BITS>, CHORD_ADDR_BITS>,

    k_angles: Constant<Bits<16>>,
    half_angles: Constant<Bits<16>>,
    round_half: Constant<Bits<16>>,
    frac_shift: Constant<Bits<6>>,
    half_shift: Constant<Bits<6>>,
    sign16: Constant<Bits<16>>,
    sext_frac: Constant<Bits<16>>,
    zero16: Constant<Bits<16>>,
    rho_max16: Constant<Bits<16>>,
    rho_max: Constant<Bits<BIN_BITS>>,
    last_cell: Constant<Bits<BANK_ADDR_BITS>>,
}

impl ShapeCheck {
    pub fn new(p: &Params) -> ShapeCheck {
        // inner_chord is 0 from R_i on: the entries beyond rho_max are never read.
        let chords = (0..1u32 << CHORD_ADDR_BITS).map(|r| (p.inner_chord(r) as u64).to_bits());
        // The bits an arithmetic shift right by IDX_FRAC brings in for a negative value.
        let sext = (0xFFFFu64 << (16 - IDX_FRAC)) & 0xFFFF;
        ShapeCheck {
            clock: Default::default(),
            reset: Default::default(),
            start: Default::default(),
            found: Default::default(),
            index_q: Default::default(),
            rho_q: Default::default(),
            length: Default::default(),
            ext_addr: Default::default(),
            ext_slice: Default::default(),
            ext_upper: Default::default(),
            ext_data: Default::default(),
            busy: Default::default(),
            done: Default::default(),
            bar_like: Default::default(),
            state: Default::default(),
            index: Default::default(),
            rho: Default::default(),
            len: Default::default(),
            row: Default::default(),
            lo_q: Default::default(),
            lo: Default::default(),
            hi: Default::default(),
            slice: Default::default(),
            upper: Default::default(),
            bin_at: Default::default(),
            issuing: Default::default(),
            drain: Default::default(),
            p1_valid: Default::default(),
            p1_r: Default::default(),
            p2_valid: Default::default(),
            p2_r: Default::default(),
            p3_valid: Default::default(),
            p3_r: Default::default(),
            p4_valid: Default::default(),
            p4_r: Default::default(),
            p5_valid: Default::default(),
            p5_chord: Default::default(),
            tally: Default::default(),
            r_done: Default::default(),
            issue_bin: Default::default(),
            lo_shifted: Default::default(),
            chords: ROM::<Bits<COUNT_BITS>, CHORD_ADDR_BITS>::from(chords),
            k_angles: Constant::new((p.angles() as u64).to_bits()),
            half_angles: Constant::new((p.half_angles() as u64).to_bits()),
            round_half: Constant::new((1u64 << (IDX_FRAC - 1)).to_bits()),
            frac_shift: Constant::new((IDX_FRAC as u64).to_bits()),
            half_shift: Constant::new((IDX_FRAC as u64 - 1).to_bits()),
            sign16: Constant::new((1u64 << 15).to_bits()),
            sext_frac: Constant::new(sext.to_bits()),
            zero16: Constant::new(twos(0)),
            rho_max16: Constant::new((p.rho_max() as u64).to_bits()),
            rho_max: Constant::new((p.rho_max() as u64).to_bits()),
            last_cell: Constant::new((p.rho_bins() as u64 - 1).to_bits()),
        }
    }
}

impl Logic for ShapeCheck {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self, clock, state, index, rho, len, row, lo_q, lo, hi, slice, upper, bin_at, issuing,
            drain, p1_valid, p1_r, p2_valid, p2_r, p3_valid, p3_r, p4_valid, p4_r, p5_valid,
            p5_chord, r_done
        );
        self.r_done.d.next = false;

        // Issue: the inner cell of bin `bin_at` (area bit clear), and its |ρ|.
        self.ext_addr.next = self.bin_at.q.val();
        self.ext_slice.next = self.slice.q.val();
        self.ext_upper.next = self.upper.q.val();
        self.issue_bin.next = bit_cast::<BIN_BITS, BANK_ADDR_BITS>(self.bin_at.q.val());
        self.p1_r.d.next =
            bit_cast::<CHORD_ADDR_BITS, BIN_BITS>(self.issue_bin.val() - self.rho_max.val());
        if self.issue_bin.val() < self.rho_max.val() {
            self.p1_r.d.next =
                bit_cast::<CHORD_ADDR_BITS, BIN_BITS>(self.rho_max.val() - self.issue_bin.val());
        }
        self.p1_valid.d.next = self.issuing.q.val();
        self.p2_valid.d.next = self.p1_valid.q.val();
        self.p2_r.d.next = self.p1_r.q.val();
        self.p3_valid.d.next = self.p2_valid.q.val();
        self.p3_r.d.next = self.p2_r.q.val();
        self.p4_valid.d.next = self.p3_valid.q.val();
        self.p4_r.d.next = self.p3_r.q.val();
        self.chords.address.next = self.p4_r.q.val();
        self.p5_valid.d.next = self.p4_valid.q.val();
        self.p5_chord.d.next = self.chords.data.val();

        // Data: the bin's inner vote beside its chord, tallied; the verdict.
        self.tally.clock.next = self.clock.val();
        self.tally.clear.next = (self.state.q.val() == ShapeState::Idle) & self.start.val();
        self.tally.valid.next = self.p5_valid.q.val();
        self.tally.vote.next = self.ext_data.val();
        self.tally.chord.next = self.p5_chord.q.val();
        self.tally.judge.next = self.state.q.val() == ShapeState::Judge;

        // Band placement: arithmetic shift of lo_q by IDX_FRAC.
        self.lo_shifted.next = self.lo_q.q.val() >> self.frac_shift.val();
        if (self.lo_q.q.val() & self.sign16.val()).any() {
            self.lo_shifted.next =
                (self.lo_q.q.val() >> self.frac_shift.val()) | self.sext_frac.val();
        }

        match self.state.q.val() {
            ShapeState::Idle => {
                if self.start.val() {
                    self.index.d.next = self.index_q.val();
                    self.rho.d.next = self.rho_q.val();
                    self.len.d.next = self.length.val();
                    self.state.d.next = ShapeState::Judge;
                    if self.found.val() {
                        self.state.d.next = ShapeState::Row;
                    }
                }
            }
            ShapeState::Row => {
                // The nearest row; index K is row 0 with ρ negated.
                self.row.d.next =
                    (self.index.q.val() + self.round_half.val()) >> self.frac_shift.val();
                if ((self.index.q.val() + self.round_half.val()) >> self.frac_shift.val())
                    == self.k_angles.val()
                {
                    self.row.d.next = 0.into();
                    self.rho.d.next = self.zero16.val() - self.rho.q.val();
                }
                self.state.d.next = ShapeState::BandLow;
            }
            ShapeState::BandLow => {
                // lo_q = ρ − (length − 1)·2^(IDX_FRAC−1), plus a half for rounding.
                self.lo_q.d.next = self.rho.q.val()
                    - ((bit_cast::<16, BANK_ADDR_BITS>(self.len.q.val()) - 1)
                        << self.half_shift.val())
                    + self.round_half.val();
                self.slice.d.next = bit_cast::<10, 16>(self.row.q.val());
                self.upper.d.next = false;
                if self.row.q.val() >= self.half_angles.val() {
                    self.slice.d.next =
                        bit_cast::<10, 16>(self.row.q.val() - self.half_angles.val());
                    self.upper.d.next = true;
                }
                self.state.d.next = ShapeState::BandPlace;
            }
            ShapeState::BandPlace => {
                self.lo.d.next = self.lo_shifted.val() + self.rho_max16.val();
                self.state.d.next = ShapeState::BandHigh;
            }
            ShapeState::BandHigh => {
                // Clamped to the row: lo ≥ 0, hi ≤ the last bin.
                self.bin_at.d.next = bit_cast::<BANK_ADDR_BITS, 16>(self.lo.q.val());
                if (self.lo.q.val() & self.sign16.val()).any() {
                    self.bin_at.d.next = 0.into();
                }
                self.hi.d.next = bit_cast::<BANK_ADDR_BITS, 16>(
                    self.lo.q.val() + bit_cast::<16, BANK_ADDR_BITS>(self.len.q.val()) - 1,
                );
                if (self.lo.q.val() + bit_cast::<16, BANK_ADDR_BITS>(self.len.q.val()) - 1)
                    > bit_cast::<16, BANK_ADDR_BITS>(self.last_cell.val())
                {
                    self.hi.d.next = self.last_cell.val();
                }
                self.issuing.d.next = true;
                self.state.d.next = ShapeState::Pass;
            }
            ShapeState::Pass => {
                self.bin_at.d.next = self.bin_at.q.val() + 1;
                if self.bin_at.q.val() == self.hi.q.val() {
                    self.issuing.d.next = false;
                    self.drain.d.next = 7.into();
                    self.state.d.next = ShapeState::Drain;
                }
            }
            ShapeState::Drain => {
                self.drain.d.next = self.drain.q.val() - 1;
                if !self.drain.q.val().any() {
                    self.state.d.next = ShapeState::Judge;
                }
            }
            ShapeState::Judge => {
                self.state.d.next = ShapeState::Finish;
            }
            ShapeState::Finish => {
                self.r_done.d.next = true;
                self.state.d.next = ShapeState::Idle;
            }
            _ => {
                self.state.d.next = ShapeState::Idle;
            }
        }
        if self.reset.val() {
            self.state.d.next = ShapeState::Idle;
            self.issuing.d.next = false;
            self.r_done.d.next = false;
        }
        self.busy.next = self.state.q.val() != ShapeState::Idle;
        self.done.next = self.r_done.q.val();
        self.bar_like.next = self.tally.bar_like.val();
    }
}

/// The band's bins tallied (the model's `shape::Shape::tally`) and judged
/// (`Shape::judge`): each bin's inner vote v beside its chord c, registered;
/// then the sums, the empty, partial and full bins, and the verdict.
#[derive(LogicBlock)]
pub struct BandTally {
    pub clock: Signal<In, Clock>,
    /// A new band: the tallies start from zero.
    pub clear: Signal<In, Bit>,
    /// A bin of the band: its vote and its chord.
    pub valid: Signal<In, Bit>,
    pub vote: Signal<In, Bits<COUNT_BITS>>,
    pub chord: Signal<In, Bits<COUNT_BITS>>,
    /// Judge the bins tallied (three clocks or more after the last
    /// `valid`: the bin's registers, the tallies, the tests): the verdict
    /// from the next clock.
    pub judge: Signal<In, Bit>,
    pub bar_like: Signal<Out, Bit>,

    v_valid: DFF<Bit>,
    v: DFF<Bits<COUNT_BITS>>,
    c: DFF<Bits<COUNT_BITS>>,
    /// The tallies (public for the simulations to compare).
    pub pixels: DFF<Bits<SHAPE_SUM_BITS>>,
    pub area: DFF<Bits<SHAPE_SUM_BITS>>,
    pub bins: DFF<Bits<BANK_ADDR_BITS>>,
    pub empty: DFF<Bits<BANK_ADDR_BITS>>,
    pub partial: DFF<Bits<BANK_ADDR_BITS>>,
    pub full: DFF<Bits<BANK_ADDR_BITS>>,
    /// The verdict's two tests of the tallies, registered (each is an
    /// adder into a comparison: one chain per clock, not two).
    filled_r: DFF<Bit>,
    even_r: DFF<Bit>,
    verdict: DFF<Bit>,
    four_v: Signal<Local, Bits<16>>,
    three_c: Signal<Local, Bits<16>>,
    filled: Signal<Local, Bit>,
    even: Signal<Local, Bit>,
}

impl Default for BandTally {
    fn default() -> BandTally {
        BandTally {
            clock: Default::default(),
            clear: Default::default(),
            valid: Default::default(),
            vote: Default::default(),
            chord: Default::default(),
            judge: Default::default(),
            bar_like: Default::default(),
            v_valid: Default::default(),
            v: Default::default(),
            c: Default::default(),
            pixels: Default::default(),
            area: Default::default(),
            bins: Default::default(),
            empty: Default::default(),
            partial: Default::default(),
            full: Default::default(),
            filled_r: Default::default(),
            even_r: Default::default(),
            verdict: Default::default(),
            four_v: Default::default(),
            three_c: Default::default(),
            filled: Default::default(),
            even: Default::default(),
        }
    }
}

impl Logic for BandTally {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self, clock, v_valid, v, c, pixels, area, bins, empty, partial, full, filled_r, even_r,
            verdict
        );
        self.v_valid.d.next = self.valid.val();
        self.v.d.next = self.vote.val();
        self.c.d.next = self.chord.val();
        self.four_v.next = bit_cast::<16, COUNT_BITS>(self.v.q.val()) << 2;
        self.three_c.next = bit_cast::<16, COUNT_BITS>(self.c.q.val())
            + (bit_cast::<16, COUNT_BITS>(self.c.q.val()) << 1);
        if self.v_valid.q.val() {
            self.pixels.d.next =
                self.pixels.q.val() + bit_cast::<SHAPE_SUM_BITS, COUNT_BITS>(self.v.q.val());
            self.area.d.next =
                self.area.q.val() + bit_cast::<SHAPE_SUM_BITS, COUNT_BITS>(self.c.q.val());
            self.bins.d.next = self.bins.q.val() + 1;
            if self.four_v.val() < bit_cast::<16, COUNT_BITS>(self.c.q.val()) {
                self.empty.d.next = self.empty.q.val() + 1;
            } else if self.four_v.val() >= self.three_c.val() {
                self.full.d.next = self.full.q.val() + 1;
            } else {
                self.partial.d.next = self.partial.q.val() + 1;
            }
        }
        if self.clear.val() {
            self.pixels.d.next = 0.into();
            self.area.d.next = 0.into();
            self.bins.d.next = 0.into();
            self.empty.d.next = 0.into();
            self.partial.d.next = 0.into();
            self.full.d.next = 0.into();
        }
        // The verdict: filled, or evenly half filled; none without bins.
        self.filled.next = ((self.pixels.q.val() << 2)
            >= (self.area.q.val() + (self.area.q.val() << 1)))
            & ((bit_cast::<16, BANK_ADDR_BITS>(self.partial.q.val()) << 2)
                <= bit_cast::<16, BANK_ADDR_BITS>(self.bins.q.val()));
        self.even.next = !self.empty.q.val().any()
            & !self.full.q.val().any()
            & ((self.pixels.q.val() + (self.pixels.q.val() << 2)) >= (self.area.q.val() << 1));
        self.filled_r.d.next = self.filled.val();
        self.even_r.d.next = self.even.val();
        // `bins` itself, not registered: a band without bins is judged the
        // clock after its clear, before the tests have seen the zeros.
        if self.judge.val() {
            self.verdict.d.next =
                (self.filled_r.q.val() | self.even_r.q.val()) & self.bins.q.val().any();
        }
        self.bar_like.next = self.verdict.q.val();
    }
}
