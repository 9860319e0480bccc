//! The DVI output's frame buffer: one bit for each 2x2 block of pixels
//! (object or not) for `DVI_BUFFERS` frames, written on the camera's clock
//! and read on the pixel clock. rust-hdl's `RAM` has a power-of-two depth
//! (2^18 bits, 16 block RAMs, for the 3 × 320 × 240 = 230,400 a 640x480
//! frame needs, where 15 hold it); this store declares exactly
//! `Params::dvi_buffer_bits` (yosys maps it to DP16KD in 16K×1).

use crate::params::Params;
use rust_hdl::prelude::*;

/// Address bits of the store (3 × 640 × 480 < 2^20).
pub const STORE_ADDR_BITS: usize = 20;

#[derive(LogicBlock, Default)]
pub struct FrameStore {
    pub read_address: Signal<In, Bits<STORE_ADDR_BITS>>,
    pub read_clock: Signal<In, Clock>,
    /// The bit at `read_address` one read clock ago.
    pub read_data: Signal<Out, Bit>,
    pub write_address: Signal<In, Bits<STORE_ADDR_BITS>>,
    pub write_clock: Signal<In, Clock>,
    pub write_data: Signal<In, Bit>,
    pub write_enable: Signal<In, Bit>,
    _bits: Vec<bool>,
}

impl FrameStore {
    pub fn new(p: &Params) -> FrameStore {
        FrameStore {
            // At least two bits, so that the address has a bit.
            _bits: vec![false; p.dvi_buffer_bits().max(2)],
            ..Default::default()
        }
    }
}

impl Logic for FrameStore {
    fn update(&mut self) {
        if self.read_clock.pos_edge() {
            let at = self.read_address.val().index();
            self.read_data.next = self._bits.get(at).copied().unwrap_or(false);
        }
        if self.write_clock.pos_edge() && self.write_enable.val() {
            let at = self.write_address.val().index();
            if let Some(bit) = self._bits.get_mut(at) {
                *bit = self.write_data.val();
            }
        }
    }

    fn connect(&mut self) {
        self.read_data.connect();
    }

    fn hdl(&self) -> Verilog {
        // The address bits the depth needs, sliced before the processes (the
        // width rewriter reads their statements); the others are tied into a
        // signal Verilator's -Wall takes as unused by its name.
        let depth = self._bits.len();
        let bits = usize::BITS - (depth - 1).leading_zeros();
        let top = bits - 1;
        let unused = if bits as usize == STORE_ADDR_BITS {
            String::new()
        } else {
            format!(
                "wire unused_address_bits = &{{1'b0, read_address[{hi}:{bits}], write_address[{hi}:{bits}]}};\n",
                hi = STORE_ADDR_BITS - 1
            )
        };
        Verilog::Custom(format!(
            "\
reg mem[0:{last}];
wire [{top}:0] read_index = read_address[{top}:0];
wire [{top}:0] write_index = write_address[{top}:0];
{unused}
always @(posedge read_clock) begin
   read_data <= mem[read_index];
end

always @(posedge write_clock) begin
   if (write_enable) begin
      mem[write_index] <= write_data;
   end
end
",
            last = depth - 1
        ))
    }

    fn timing(&self) -> Vec<TimingInfo> {
        vec![
            TimingInfo {
                name: "store_read".into(),
                clock: "read_clock".into(),
                inputs: vec!["read_address".into()],
                outputs: vec!["read_data".into()],
            },
            TimingInfo {
                name: "store_write".into(),
                clock: "write_clock".into(),
                inputs: vec![
                    "write_address".into(),
                    "write_data".into(),
                    "write_enable".into(),
                ],
                outputs: vec![],
            },
        ]
    }
}
