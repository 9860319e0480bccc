//! The front half's sequencer: the phases after a frame's last pixel (see
//! `PhaseLengths`), the slices the two lanes scan, and each scan read's
//! place (bin, inner or outer cell, angle n or K/2 + n).

use super::{lower_slices, scan_period, Phase, PhaseLengths};
use crate::layout::BANK_ADDR_BITS;
use crate::params::Params;
use rust_hdl::prelude::*;

/// Vote until the frame's last pixel (`accept` with `pix_eof`) or an
/// `abort` of an open frame; then Drain, Scan (every slot, angle n then
/// K/2 + n, `scan_period` clocks each: 2·bins reads, inner cell then outer
/// of each bin), Reduce (`frame_done` follows), Hold until `release_banks`,
/// Clear, and Vote again. A `reset` turns work in progress into an aborted
/// pass (drained and cleared).
#[derive(LogicBlock)]
pub struct PhaseSequencer {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    pub abort: Signal<In, Bit>,
    /// A pixel is taken this clock, and its frame marks.
    pub accept: Signal<In, Bit>,
    pub pix_sof: Signal<In, Bit>,
    pub pix_eof: Signal<In, Bit>,
    pub release_banks: Signal<In, Bit>,
    pub phase: Signal<Out, Phase>,
    /// The phase of the next clock.
    pub phase_next: Signal<Out, Phase>,
    /// The same unless this clock's pixel is the frame's last (then it is
    /// Drain): what a test of the next phase with no pixel taken reads, so
    /// that the pixel handshake enters it at its last gate.
    pub phase_next_no_eof: Signal<Out, Phase>,
    pub counter: Signal<Out, Bits<16>>,
    /// `counter` and `upper` on the next clock.
    pub counter_next: Signal<Out, Bits<16>>,
    pub upper_next: Signal<Out, Bit>,
    /// The slots being scanned (the lower lane's, the upper lane's) and
    /// whether their angle is K/2 + n.
    pub slot: Signal<Out, Bits<10>>,
    pub slot_hi: Signal<Out, Bits<10>>,
    pub upper: Signal<Out, Bit>,
    /// Drain's last clock: the lanes' maxima start from zero.
    pub start_maxima: Signal<Out, Bit>,
    /// A frame is open (its first pixel taken, its last not yet).
    pub frame_open: Signal<Out, Bit>,
    /// The pass in progress was aborted: its result is void.
    pub aborted: Signal<Out, Bit>,
    /// One clock after Reduce: the Hough result is ready.
    pub frame_done: Signal<Out, Bit>,
    /// The scan read issued last clock: valid, outer cell, upper angle, bin.
    pub read_valid: Signal<Out, Bit>,
    pub read_outer: Signal<Out, Bit>,
    pub read_upper: Signal<Out, Bit>,
    pub read_bin: Signal<Out, Bits<BANK_ADDR_BITS>>,
    phase_r: DFF<Phase>,
    counter_r: DFF<Bits<16>>,
    slot_r: DFF<Bits<10>>,
    slot_hi_r: DFF<Bits<10>>,
    upper_r: DFF<Bit>,
    frame_open_r: DFF<Bit>,
    aborted_r: DFF<Bit>,
    done: DFF<Bit>,
    data_valid: DFF<Bit>,
    data_outer: DFF<Bit>,
    data_upper: DFF<Bit>,
    data_bin: DFF<Bits<BANK_ADDR_BITS>>,
    /// `start_maxima` as it is decided (the output is assigned once).
    maxima_start: Signal<Local, Bit>,
    /// The next phase before, and after, the frame's last pixel is seen.
    phase_rest: Signal<Local, Phase>,
    phase_n: Signal<Local, Phase>,
    /// The counter and the lower lane's slot on the next clock.
    counter_n: Signal<Local, Bits<16>>,
    slot_n: Signal<Local, Bits<10>>,
    /// The counter at each phase's last clock, the slot at the last: the
    /// comparisons made a clock ahead from the next values, so that the
    /// next phase (which the pixel handshake waits on across the die) is
    /// a few gates from registers.
    at_drain_last: DFFWithInit<Bit>,
    at_scan_last: DFFWithInit<Bit>,
    at_clear_last: DFFWithInit<Bit>,
    at_last_slot: DFFWithInit<Bit>,
    drain_last: Constant<Bits<16>>,
    scan_reads: Constant<Bits<16>>,
    scan_last: Constant<Bits<16>>,
    last_slot: Constant<Bits<10>>,
    lower_count: Constant<Bits<10>>,
    clear_last: Constant<Bits<16>>,
}

impl PhaseSequencer {
    pub fn new(p: &Params) -> PhaseSequencer {
        let len = PhaseLengths::new(p);
        let c16 = |v: u64| Constant::new(v.to_bits::<16>());
        let lower = lower_slices(p) as u64;
        PhaseSequencer {
            clock: Default::default(),
            reset: Default::default(),
            abort: Default::default(),
            accept: Default::default(),
            pix_sof: Default::default(),
            pix_eof: Default::default(),
            release_banks: Default::default(),
            phase: Default::default(),
            phase_next: Default::default(),
            phase_next_no_eof: Default::default(),
            counter_next: Default::default(),
            upper_next: Default::default(),
            counter: Default::default(),
            slot: Default::default(),
            slot_hi: Default::default(),
            upper: Default::default(),
            start_maxima: Default::default(),
            frame_open: Default::default(),
            aborted: Default::default(),
            frame_done: Default::default(),
            read_valid: Default::default(),
            read_outer: Default::default(),
            read_upper: Default::default(),
            read_bin: Default::default(),
            phase_r: Default::default(),
            counter_r: Default::default(),
            slot_r: Default::default(),
            slot_hi_r: Default::default(),
            upper_r: Default::default(),
            frame_open_r: Default::default(),
            aborted_r: Default::default(),
            done: Default::default(),
            data_valid: Default::default(),
            data_outer: Default::default(),
            data_upper: Default::default(),
            data_bin: Default::default(),
            maxima_start: Default::default(),
            phase_rest: Default::default(),
            phase_n: Default::default(),
            counter_n: Default::default(),
            slot_n: Default::default(),
            // After reset the counter and the slot are 0.
            at_drain_last: DFFWithInit::new(len.drain == 1),
            at_scan_last: DFFWithInit::new(scan_period(p) == 1),
            at_clear_last: DFFWithInit::new(len.clear == 1),
            at_last_slot: DFFWithInit::new(lower == 1),
            drain_last: c16(len.drain - 1),
            scan_reads: c16(2 * p.rho_bins() as u64),
            scan_last: c16(scan_period(p) - 1),
            last_slot: Constant::new((lower - 1).to_bits()),
            lower_count: Constant::new(lower.to_bits()),
            clear_last: c16(len.clear - 1),
        }
    }
}

impl Logic for PhaseSequencer {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            phase_r,
            counter_r,
            slot_r,
            slot_hi_r,
            upper_r,
            frame_open_r,
            aborted_r,
            done,
            data_valid,
            data_outer,
            data_upper,
            data_bin,
            at_drain_last,
            at_scan_last,
            at_clear_last,
            at_last_slot
        );
        self.counter_n.next = self.counter_r.q.val();
        self.slot_n.next = self.slot_r.q.val();
        self.done.d.next = false;
        self.maxima_start.next = false;
        // A scan read's place: counter 2b + o reads cell o of bin b.
        self.data_valid.d.next = false;
        self.data_outer.d.next = self.counter_r.q.val().get_bit(0);
        self.data_upper.d.next = self.upper_r.q.val();
        self.data_bin.d.next = bit_cast::<BANK_ADDR_BITS, 16>(self.counter_r.q.val() >> 1);
        self.phase_rest.next = self.phase_r.q.val();
        match self.phase_r.q.val() {
            Phase::Vote => {
                if self.accept.val() & self.pix_sof.val() {
                    self.frame_open_r.d.next = true;
                    self.aborted_r.d.next = false;
                }
                // The counter is 0 throughout the vote (every way in leaves
                // it so), as the drain needs: not set here, so that the
                // pixel handshake stays out of the banks' read address.
                // The frame's last pixel ends the vote below, after the
                // reset (so that `phase_next_no_eof` leaves it out); an
                // abort in the same clock then does not void the frame.
                if self.abort.val() & self.frame_open_r.q.val() {
                    self.phase_rest.next = Phase::Drain;
                    self.frame_open_r.d.next = false;
                    if !(self.accept.val() & self.pix_eof.val()) {
                        self.aborted_r.d.next = true;
                    }
                }
            }
            Phase::Drain => {
                self.counter_n.next = self.counter_r.q.val() + 1;
                if self.at_drain_last.q.val() {
                    self.phase_rest.next = Phase::Scan;
                    self.counter_n.next = 0.into();
                    self.slot_n.next = 0.into();
                    self.slot_hi_r.d.next = self.lower_count.val();
                    self.upper_r.d.next = false;
                    self.maxima_start.next = true;
                }
            }
            Phase::Scan => {
                self.data_valid.d.next = self.counter_r.q.val() < self.scan_reads.val();
                self.counter_n.next = self.counter_r.q.val() + 1;
                if self.at_scan_last.q.val() {
                    self.counter_n.next = 0.into();
                    self.upper_r.d.next = !self.upper_r.q.val();
                    if self.upper_r.q.val() {
                        self.slot_n.next = self.slot_r.q.val() + 1;
                        self.slot_hi_r.d.next = self.slot_hi_r.q.val() + 1;
                        if self.at_last_slot.q.val() {
                            self.phase_rest.next = Phase::Reduce;
                        }
                    }
                }
            }
            Phase::Reduce => {
                self.phase_rest.next = Phase::Hold;
                self.done.d.next = true;
            }
            Phase::Hold => {
                if self.release_banks.val() {
                    self.phase_rest.next = Phase::Clear;
                    self.counter_n.next = 0.into();
                }
            }
            Phase::Clear => {
                self.counter_n.next = self.counter_r.q.val() + 1;
                if self.at_clear_last.q.val() {
                    self.phase_rest.next = Phase::Vote;
                    self.counter_n.next = 0.into();
                }
            }
            _ => {
                self.phase_rest.next = Phase::Vote;
                self.counter_n.next = 0.into();
            }
        }
        // Reset: work in progress (a frame open, or the post-frame phases)
        // becomes an aborted pass, which drains the pipeline and clears the
        // banks; an idle front half stays idle.
        if self.reset.val() {
            self.frame_open_r.d.next = false;
            if (self.phase_r.q.val() != Phase::Vote) | self.frame_open_r.q.val() {
                self.phase_rest.next = Phase::Drain;
                self.counter_n.next = 0.into();
                self.aborted_r.d.next = true;
            }
        }
        self.phase_n.next = self.phase_rest.val();
        if (self.phase_r.q.val() == Phase::Vote) & self.accept.val() & self.pix_eof.val() {
            self.phase_n.next = Phase::Drain;
            self.frame_open_r.d.next = false;
        }
        self.phase_r.d.next = self.phase_n.val();
        self.counter_r.d.next = self.counter_n.val();
        self.slot_r.d.next = self.slot_n.val();
        self.at_drain_last.d.next = self.counter_n.val() == self.drain_last.val();
        self.at_scan_last.d.next = self.counter_n.val() == self.scan_last.val();
        self.at_clear_last.d.next = self.counter_n.val() == self.clear_last.val();
        self.at_last_slot.d.next = self.slot_n.val() == self.last_slot.val();
        self.start_maxima.next = self.maxima_start.val();
        self.phase.next = self.phase_r.q.val();
        self.phase_next.next = self.phase_n.val();
        self.phase_next_no_eof.next = self.phase_rest.val();
        self.counter.next = self.counter_r.q.val();
        self.counter_next.next = self.counter_n.val();
        self.upper_next.next = self.upper_r.d.val();
        self.slot.next = self.slot_r.q.val();
        self.slot_hi.next = self.slot_hi_r.q.val();
        self.upper.next = self.upper_r.q.val();
        self.frame_open.next = self.frame_open_r.q.val();
        self.aborted.next = self.aborted_r.q.val();
        self.frame_done.next = self.done.q.val();
        self.read_valid.next = self.data_valid.q.val();
        self.read_outer.next = self.data_outer.q.val();
        self.read_upper.next = self.data_upper.q.val();
        self.read_bin.next = self.data_bin.q.val();
    }
}

/// The frame's object pixels inside the inner circle, counted a clock
/// behind the pixels (`counting`: a pixel of an open frame is in the
/// binarizer's register), and at `latch` (Reduce) why the frame gives no
/// bar: bit 0 its threshold was untrusted, bit 1 the count exceeds
/// `Params::bar_cover_limit` (the model's `Refusal::bits`). The count
/// starts again after the latch.
#[derive(LogicBlock)]
pub struct InnerCover {
    pub clock: Signal<In, Clock>,
    pub counting: Signal<In, Bit>,
    pub object: Signal<In, Bit>,
    pub inner: Signal<In, Bit>,
    pub latch: Signal<In, Bit>,
    pub trusted: Signal<In, Bit>,
    pub inner_objects: Signal<Out, Bits<INNER_COUNT_BITS>>,
    pub refusal: Signal<Out, Bits<2>>,
    /// An object pixel inside the inner circle, counted a clock later (the
    /// circle's test into the count's carry chain was the chip's longest
    /// path; the drain before the latch covers the clock).
    hit: DFF<Bit>,
    count: DFF<Bits<INNER_COUNT_BITS>>,
    objects_r: DFF<Bits<INNER_COUNT_BITS>>,
    refusal_r: DFF<Bits<2>>,
    cover_limit: Constant<Bits<INNER_COUNT_BITS>>,
}

use crate::layout::INNER_COUNT_BITS;

impl InnerCover {
    pub fn new(p: &Params) -> InnerCover {
        InnerCover {
            clock: Default::default(),
            counting: Default::default(),
            object: Default::default(),
            inner: Default::default(),
            latch: Default::default(),
            trusted: Default::default(),
            inner_objects: Default::default(),
            refusal: Default::default(),
            hit: Default::default(),
            count: Default::default(),
            objects_r: Default::default(),
            refusal_r: Default::default(),
            cover_limit: Constant::new((p.bar_cover_limit() as u64).to_bits()),
        }
    }
}

impl Logic for InnerCover {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, hit, count, objects_r, refusal_r);
        self.hit.d.next = self.counting.val() & self.object.val() & self.inner.val();
        if self.hit.q.val() {
            self.count.d.next = self.count.q.val() + 1;
        }
        if self.latch.val() {
            self.objects_r.d.next = self.count.q.val();
            self.refusal_r.d.next = 0.into();
            if self.count.q.val() > self.cover_limit.val() {
                self.refusal_r.d.next = 2.into();
                if !self.trusted.val() {
                    self.refusal_r.d.next = 3.into();
                }
            } else if !self.trusted.val() {
                self.refusal_r.d.next = 1.into();
            }
            self.count.d.next = 0.into();
        }
        self.inner_objects.next = self.objects_r.q.val();
        self.refusal.next = self.refusal_r.q.val();
    }
}
