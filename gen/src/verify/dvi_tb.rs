//! The testbench's check of the DVI output (`video.dvi`, on a top that
//! carries it): the core's TMDS symbols at the pixel clock, framed by
//! their own control symbols, against the model's pictures (`dvi.v`), and
//! its `$readmemh` file. A top without the DVI output gets a stub that is
//! done at once.

use crate::verilog::wrapper::{DVI_PIXEL_NET, DVI_SYMBOL_NETS};
use perch_hdl::Params;
use perch_sim::model::dvi::active_symbols;
use std::fmt::Write as _;

/// The check's fixed part.
const CHECK_V: &str = include_str!("testbench/dvi.v");

/// The stub for a top without the DVI output.
const NO_DVI: &str = "  // No DVI output on this top.\n  wire dvi_done = 1'b1;\n  task dvi_summary;\n    begin end\n  endtask\n";

/// The pictures the monitor may see, in order: black until a frame is
/// published, then each whole frame's (`FaultExpectations::dvi`).
pub fn pictures(p: &Params, dvi: &[Option<Vec<[u8; 3]>>]) -> Vec<Vec<[u8; 3]>> {
    let t = p.dvi_timing();
    let black = vec![[0u8; 3]; t.h_active * t.v_active];
    std::iter::once(black)
        .chain(dvi.iter().flatten().cloned())
        .collect()
}

/// The check (or the stub, without `dvi`): its localparams, the symbol
/// nets read from inside the top, and the fixed part.
pub fn check(p: &Params, dvi: bool, pictures: usize) -> String {
    if !dvi {
        return NO_DVI.to_string();
    }
    let t = p.dvi_timing();
    let [b, g, r] = DVI_SYMBOL_NETS;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "  localparam DVI_W = {}, DVI_H = {}, DVI_PICTURES = {pictures}, DVI_SYNC_LOW = {};",
        t.h_active, t.v_active, t.sync_low as u8
    );
    let _ = writeln!(
        s,
        "  wire dvi_clk = dut.{DVI_PIXEL_NET};\n  wire [9:0] dvi_b = dut.{b}, dvi_g = dut.{g}, dvi_r = dut.{r};"
    );
    s + CHECK_V
}

/// `exp_dvi.hex`: each picture's active symbols, {blue, green, red}.
pub fn symbols_table(p: &Params, pictures: &[Vec<[u8; 3]>]) -> String {
    let t = p.dvi_timing();
    let mut s = String::new();
    for picture in pictures {
        for [b, g, r] in active_symbols(&t, picture) {
            let _ = writeln!(s, "{:08x}", (b as u32) << 20 | (g as u32) << 10 | r as u32);
        }
    }
    s
}
