//! Algorithm 1's global rules (`perch_sim::model::extract::GlobalObject`):
//! each row's winner continues a blunt tip, starts a new global object, or
//! changes nothing; the object's rows are summed for the averages.

use crate::arith::sign_bit;
use crate::layout::BANK_ADDR_BITS;
use rust_hdl::prelude::*;

/// With `take`, row `row_n`'s winner goes through the rules: it continues a
/// blunt tip (an object exists, the same tip, the row after the last
/// averaged one, and `blunt_ok`: length·256 ≥ P·the global length) and
/// joins the sums, or, longer than the object (or as long and nearer the
/// centre), replaces it. `grew` is high on the clock the global length
/// changes (the blunt test's product must be made again). `clear` forgets
/// the object (a new frame).
///
/// The comparisons with the object are registered a clock ahead of `take`
/// (its inputs hold for the clock before it: the row's winner is final by
/// then, the object changes only at a `take` or `clear`), so the sums'
/// multiplexers start from registers; `blunt_ok` is already a register.
#[derive(LogicBlock)]
pub struct GlobalRules {
    pub clock: Signal<In, Clock>,
    pub clear: Signal<In, Bit>,
    pub take: Signal<In, Bit>,
    /// The row's index, two's complement.
    pub row_n: Signal<In, Bits<16>>,
    pub loc_len: Signal<In, Bits<BANK_ADDR_BITS>>,
    pub loc_tip: Signal<In, Bits<BANK_ADDR_BITS>>,
    pub loc_c2: Signal<In, Bits<16>>,
    pub loc_abs: Signal<In, Bits<16>>,
    pub blunt_ok: Signal<In, Bit>,
    pub grew: Signal<Out, Bit>,
    pub length: Signal<Out, Bits<BANK_ADDR_BITS>>,
    pub count: Signal<Out, Bits<BANK_ADDR_BITS>>,
    /// Σ row index and Σ centre2 of the averaged rows, two's complement.
    pub sum_n: Signal<Out, Bits<32>>,
    pub sum_c2: Signal<Out, Bits<32>>,
    g_len: DFF<Bits<BANK_ADDR_BITS>>,
    g_tip: DFF<Bits<BANK_ADDR_BITS>>,
    g_abs: DFF<Bits<16>>,
    sum_n_r: DFF<Bits<32>>,
    sum_c2_r: DFF<Bits<32>>,
    count_r: DFF<Bits<BANK_ADDR_BITS>>,
    /// The row after the object's last averaged one (kept one ahead, so the
    /// comparison takes no subtraction).
    after: DFF<Bits<16>>,
    /// An object exists, the row has its tip and follows its last row.
    continues: DFF<Bit>,
    /// The row is longer than the object.
    longer: DFF<Bit>,
    /// Longer, or as long and nearer the centre: it replaces the object.
    replaces: DFF<Bit>,
    row_n32: Signal<Local, Bits<32>>,
    loc_c2_32: Signal<Local, Bits<32>>,
    /// `grew` as it is decided (the output is assigned once).
    grows: Signal<Local, Bit>,
    sign16: Constant<Bits<16>>,
    /// Sign extension of a negative 16-bit value to 32 bits.
    sext16: Constant<Bits<32>>,
}

impl Default for GlobalRules {
    fn default() -> GlobalRules {
        GlobalRules {
            clock: Default::default(),
            clear: Default::default(),
            take: Default::default(),
            row_n: Default::default(),
            loc_len: Default::default(),
            loc_tip: Default::default(),
            loc_c2: Default::default(),
            loc_abs: Default::default(),
            blunt_ok: Default::default(),
            grew: Default::default(),
            length: Default::default(),
            count: Default::default(),
            sum_n: Default::default(),
            sum_c2: Default::default(),
            g_len: Default::default(),
            g_tip: Default::default(),
            g_abs: Default::default(),
            sum_n_r: Default::default(),
            sum_c2_r: Default::default(),
            count_r: Default::default(),
            after: Default::default(),
            continues: Default::default(),
            longer: Default::default(),
            replaces: Default::default(),
            row_n32: Default::default(),
            loc_c2_32: Default::default(),
            grows: Default::default(),
            sign16: sign_bit(),
            sext16: Constant::new(0xFFFF_0000u64.to_bits()),
        }
    }
}

impl Logic for GlobalRules {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self, clock, g_len, g_tip, g_abs, sum_n_r, sum_c2_r, count_r, after, continues, longer,
            replaces
        );
        self.continues.d.next = self.count_r.q.val().any()
            & (self.loc_tip.val() == self.g_tip.q.val())
            & (self.after.q.val() == self.row_n.val());
        self.longer.d.next = self.loc_len.val() > self.g_len.q.val();
        self.replaces.d.next = (self.loc_len.val() > self.g_len.q.val())
            | ((self.loc_len.val() == self.g_len.q.val())
                & (self.loc_abs.val() < self.g_abs.q.val()));
        // The row's index and centre sign-extended to the sums' width.
        self.row_n32.next = bit_cast::<32, 16>(self.row_n.val());
        if (self.row_n.val() & self.sign16.val()).any() {
            self.row_n32.next = bit_cast::<32, 16>(self.row_n.val()) | self.sext16.val();
        }
        self.loc_c2_32.next = bit_cast::<32, 16>(self.loc_c2.val());
        if (self.loc_c2.val() & self.sign16.val()).any() {
            self.loc_c2_32.next = bit_cast::<32, 16>(self.loc_c2.val()) | self.sext16.val();
        }
        self.grows.next = false;
        if self.take.val() {
            if self.continues.q.val() & self.blunt_ok.val() {
                // Blunt tip: this row joins the average.
                if self.longer.q.val() {
                    self.g_len.d.next = self.loc_len.val();
                    self.grows.next = true;
                }
                self.sum_n_r.d.next = self.sum_n_r.q.val() + self.row_n32.val();
                self.sum_c2_r.d.next = self.sum_c2_r.q.val() + self.loc_c2_32.val();
                self.count_r.d.next = self.count_r.q.val() + 1;
                self.after.d.next = self.row_n.val() + 1;
            } else if self.replaces.q.val() {
                // A new global object.
                self.g_len.d.next = self.loc_len.val();
                self.g_tip.d.next = self.loc_tip.val();
                self.g_abs.d.next = self.loc_abs.val();
                self.grows.next = true;
                self.sum_n_r.d.next = self.row_n32.val();
                self.sum_c2_r.d.next = self.loc_c2_32.val();
                self.count_r.d.next = 1.into();
                self.after.d.next = self.row_n.val() + 1;
            }
        }
        if self.clear.val() {
            self.g_len.d.next = 0.into();
            self.count_r.d.next = 0.into();
            self.sum_n_r.d.next = 0.into();
            self.sum_c2_r.d.next = 0.into();
        }
        self.grew.next = self.grows.val();
        self.length.next = self.g_len.q.val();
        self.count.next = self.count_r.q.val();
        self.sum_n.next = self.sum_n_r.q.val();
        self.sum_c2.next = self.sum_c2_r.q.val();
    }
}
