//! The FIHT2 pipeline unit (Fig. 5): two registers, two shift blocks, one
//! adder and one subtractor. Unit n holds p_n and p_{K/2+n} of the pixel that
//! entered n clocks ago and hands the next unit
//!   p_{n+1} = p_n + (p_{K/2+n} >>> shift),  p_{K/2+n+1} = p_{K/2+n} − (p_n >>> shift).
//! The one-bit valid and inner flags travel with the pixel; the registers load
//! only with a pixel (`valid_in`) and hold it until the next.
//!
//! rust-hdl has no arithmetic right shift: `>>>` is a logical shift with the
//! top `shift` bits filled with the sign (`fill`).

use crate::layout::FIHT2_BITS;
use crate::params::Params;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct Fiht2Unit {
    pub clock: Signal<In, Clock>,
    pub p_in: Signal<In, Bits<FIHT2_BITS>>,
    pub q_in: Signal<In, Bits<FIHT2_BITS>>,
    pub valid_in: Signal<In, Bit>,
    pub inner_in: Signal<In, Bit>,
    /// p_n and p_{K/2+n}: this unit's registers, the ρ of angles n and K/2+n.
    pub p: Signal<Out, Bits<FIHT2_BITS>>,
    pub q: Signal<Out, Bits<FIHT2_BITS>>,
    pub valid: Signal<Out, Bit>,
    pub inner: Signal<Out, Bit>,
    /// p_{n+1} and p_{K/2+n+1} for the next unit.
    pub p_next: Signal<Out, Bits<FIHT2_BITS>>,
    pub q_next: Signal<Out, Bits<FIHT2_BITS>>,

    p_reg: DFF<Bits<FIHT2_BITS>>,
    q_reg: DFF<Bits<FIHT2_BITS>>,
    valid_reg: DFF<Bit>,
    inner_reg: DFF<Bit>,
    p_shifted: Signal<Local, Bits<FIHT2_BITS>>,
    q_shifted: Signal<Local, Bits<FIHT2_BITS>>,

    shift: Constant<Bits<5>>,
    sign: Constant<Bits<FIHT2_BITS>>,
    fill: Constant<Bits<FIHT2_BITS>>,
}

/// The sign bit of a FIHT2 register, and the fill of an arithmetic shift by s.
pub fn sign_and_fill(s: u32) -> (u64, u64) {
    let w = FIHT2_BITS as u32;
    (1u64 << (w - 1), ((1u64 << s) - 1) << (w - s))
}

impl Fiht2Unit {
    pub fn new(params: &Params) -> Fiht2Unit {
        let s = params.hough.shift;
        let (sign, fill) = sign_and_fill(s);
        Fiht2Unit {
            clock: Default::default(),
            p_in: Default::default(),
            q_in: Default::default(),
            valid_in: Default::default(),
            inner_in: Default::default(),
            p: Default::default(),
            q: Default::default(),
            valid: Default::default(),
            inner: Default::default(),
            p_next: Default::default(),
            q_next: Default::default(),
            p_reg: Default::default(),
            q_reg: Default::default(),
            valid_reg: Default::default(),
            inner_reg: Default::default(),
            p_shifted: Default::default(),
            q_shifted: Default::default(),
            shift: Constant::new((s as u64).to_bits()),
            sign: Constant::new(sign.to_bits()),
            fill: Constant::new(fill.to_bits()),
        }
    }
}

impl Logic for Fiht2Unit {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, p_reg, q_reg, valid_reg, inner_reg);
        // A pixel is held until the next one: the bank reads p, then q, from
        // these registers on two clocks in a row.
        if self.valid_in.val() {
            self.p_reg.d.next = self.p_in.val();
            self.q_reg.d.next = self.q_in.val();
            self.inner_reg.d.next = self.inner_in.val();
        }
        self.valid_reg.d.next = self.valid_in.val();
        // The two shift blocks (arithmetic: sign-filled).
        self.p_shifted.next = self.p_reg.q.val() >> self.shift.val();
        if (self.p_reg.q.val() & self.sign.val()).any() {
            self.p_shifted.next = (self.p_reg.q.val() >> self.shift.val()) | self.fill.val();
        }
        self.q_shifted.next = self.q_reg.q.val() >> self.shift.val();
        if (self.q_reg.q.val() & self.sign.val()).any() {
            self.q_shifted.next = (self.q_reg.q.val() >> self.shift.val()) | self.fill.val();
        }
        // The adder and the subtractor.
        self.p_next.next = self.p_reg.q.val() + self.q_shifted.val();
        self.q_next.next = self.q_reg.q.val() - self.p_shifted.val();
        self.p.next = self.p_reg.q.val();
        self.q.next = self.q_reg.q.val();
        self.valid.next = self.valid_reg.q.val();
        self.inner.next = self.inner_reg.q.val();
    }
}
