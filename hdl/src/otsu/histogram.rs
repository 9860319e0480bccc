//! The frame's Y histogram (the model's `otsu::histogram`): 256 bins of
//! Y10 >> 2 in a block RAM, each pixel's bin read, its count registered the
//! next clock and written + 1 the clock after, with the pixel count N and
//! the sum S of their bins; in the pass, bin t read (`read`), then
//! registered and zeroed behind the read (`take`). A read on the clock of a
//! write to its bin (the next pixel two clocks later, or the pass's first
//! read beside the last pixel's write) takes the written count instead of
//! the block RAM's: the block RAM's output goes into a register and nothing
//! else, so the histogram keeps the system clock.

use crate::layout::{OTSU_BINS, OTSU_BIN_BITS, OTSU_COUNT_BITS};
use crate::params::{Params, ThresholdMode};
use rust_hdl::prelude::*;

/// Width of S, the sum of the frame's bins.
pub const SUM_BITS: usize = 27;

#[derive(LogicBlock)]
pub struct Histogram {
    pub clock: Signal<In, Clock>,
    /// Count this pixel.
    pub count_pixel: Signal<In, Bit>,
    pub y10: Signal<In, Bits<10>>,
    /// The pass has taken N and S: start them again for the next frame.
    pub restart: Signal<In, Bit>,
    /// The pass reads bin `t` this clock ...
    pub read: Signal<In, Bit>,
    /// ... and takes it the next: h(t) registered, the bin zeroed.
    pub take: Signal<In, Bit>,
    pub t: Signal<In, Bits<OTSU_BIN_BITS>>,
    /// h(t), from the clock after `take`.
    pub h: Signal<Out, Bits<OTSU_COUNT_BITS>>,
    /// N and S of the pixels counted since the last `restart`.
    pub count: Signal<Out, Bits<OTSU_COUNT_BITS>>,
    pub total: Signal<Out, Bits<SUM_BITS>>,

    hist: RAM<Bits<OTSU_COUNT_BITS>, OTSU_BIN_BITS>,
    inc_pending: DFF<Bit>,
    inc_bin: DFF<Bits<OTSU_BIN_BITS>>,
    /// The pixel's bin and count a clock later: written + 1.
    write_pending: DFF<Bit>,
    write_bin: DFF<Bits<OTSU_BIN_BITS>>,
    count_r: DFF<Bits<OTSU_COUNT_BITS>>,
    /// The last clock's write to the bin the last clock read, and its data.
    forward: DFF<Bit>,
    written: DFF<Bits<OTSU_COUNT_BITS>>,
    fresh: Signal<Local, Bits<OTSU_COUNT_BITS>>,
    rd_addr: Signal<Local, Bits<OTSU_BIN_BITS>>,
    wr_en: Signal<Local, Bit>,
    wr_addr: Signal<Local, Bits<OTSU_BIN_BITS>>,
    wr_data: Signal<Local, Bits<OTSU_COUNT_BITS>>,
    n_count: DFF<Bits<OTSU_COUNT_BITS>>,
    s_total: DFF<Bits<SUM_BITS>>,
    /// h(t), registered: the block RAM's output has no time to spare.
    h_r: DFF<Bits<OTSU_COUNT_BITS>>,
    bin: Signal<Local, Bits<OTSU_BIN_BITS>>,
    read_data: Signal<Local, Bits<OTSU_COUNT_BITS>>,
    enabled: Constant<Bit>,
}

impl Histogram {
    pub fn new(p: &Params) -> Histogram {
        Histogram {
            clock: Default::default(),
            count_pixel: Default::default(),
            y10: Default::default(),
            restart: Default::default(),
            read: Default::default(),
            take: Default::default(),
            t: Default::default(),
            h: Default::default(),
            count: Default::default(),
            total: Default::default(),
            hist: RAM::from((0..OTSU_BINS).map(|_| Bits::<OTSU_COUNT_BITS>::from(0u64))),
            inc_pending: Default::default(),
            inc_bin: Default::default(),
            write_pending: Default::default(),
            write_bin: Default::default(),
            count_r: Default::default(),
            forward: Default::default(),
            written: Default::default(),
            fresh: Default::default(),
            rd_addr: Default::default(),
            wr_en: Default::default(),
            wr_addr: Default::default(),
            wr_data: Default::default(),
            n_count: Default::default(),
            s_total: Default::default(),
            h_r: Default::default(),
            bin: Default::default(),
            read_data: Default::default(),
            enabled: Constant::new(p.binarize.mode == ThresholdMode::Otsu),
        }
    }
}

impl Logic for Histogram {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self,
            clock,
            inc_pending,
            inc_bin,
            write_pending,
            write_bin,
            count_r,
            forward,
            written,
            n_count,
            s_total,
            h_r
        );
        self.hist.read_clock.next = self.clock.val();
        self.hist.write_clock.next = self.clock.val();
        self.bin.next = bit_cast::<OTSU_BIN_BITS, 10>(self.y10.val() >> 2);
        self.read_data.next = 0.into();
        if self.enabled.val() {
            self.read_data.next = self.hist.read_data.val();
        }
        // The bin's count as it is now: the block RAM's, or the write that
        // went in on the clock it was read.
        self.fresh.next = self.read_data.val();
        if self.forward.q.val() {
            self.fresh.next = self.written.q.val();
        }
        // A pixel: its bin read now, its count registered next clock, + 1
        // written the clock after. (Never written in static mode, so
        // synthesis removes the histogram.)
        self.rd_addr.next = self.bin.val();
        self.wr_en.next = self.write_pending.q.val() & self.enabled.val();
        self.wr_addr.next = self.write_bin.q.val();
        self.wr_data.next = self.count_r.q.val() + 1;
        self.inc_pending.d.next = self.count_pixel.val() & self.enabled.val();
        self.write_pending.d.next = self.inc_pending.q.val();
        self.write_bin.d.next = self.inc_bin.q.val();
        self.count_r.d.next = self.fresh.val();
        if self.count_pixel.val() & self.enabled.val() {
            self.inc_bin.d.next = self.bin.val();
            self.n_count.d.next = self.n_count.q.val() + 1;
            self.s_total.d.next =
                self.s_total.q.val() + bit_cast::<SUM_BITS, OTSU_BIN_BITS>(self.bin.val());
        }
        if self.restart.val() {
            self.n_count.d.next = 0.into();
            self.s_total.d.next = 0.into();
        }
        // The pass: bin t read, then taken and zeroed behind the read.
        if self.read.val() {
            self.rd_addr.next = self.t.val();
        }
        if self.take.val() {
            self.h_r.d.next = self.fresh.val();
            self.wr_en.next = self.enabled.val();
            self.wr_addr.next = self.t.val();
            self.wr_data.next = 0.into();
        }
        // The block RAM's ports from locals: a child's input read back in
        // this block would be a delta late in rust-hdl's simulation.
        self.hist.read_address.next = self.rd_addr.val();
        self.hist.write_enable.next = self.wr_en.val();
        self.hist.write_address.next = self.wr_addr.val();
        self.hist.write_data.next = self.wr_data.val();
        self.forward.d.next = self.wr_en.val() & (self.wr_addr.val() == self.rd_addr.val());
        self.written.d.next = self.wr_data.val();
        self.h.next = self.h_r.q.val();
        self.count.next = self.n_count.q.val();
        self.total.next = self.s_total.q.val();
    }
}
