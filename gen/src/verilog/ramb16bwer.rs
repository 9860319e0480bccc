//! A behavioural simulation model of Spartan-6's RAMB16BWER block RAM, for
//! co-simulating yosys's `synth_xilinx -family xc6s` netlist: yosys 0.23
//! ships simulation models of the 7-series block RAMs but only a black box
//! of this one (`cells_xtra.v`). Written from the port and attribute
//! descriptions of Xilinx's Spartan-6 Libraries Guide for HDL Designs
//! (UG615) and the block RAM user guide (UG383). It is a model, not
//! Xilinx's: it covers the modes a design uses when yosys maps memories to
//! it, and says so when asked for another.
//!
//! Covered: both ports, data widths 1, 2, 4, 9, 18 and 36 (parity bits with
//! 9, 18 and 36), byte-lane write enables, WRITE_FIRST / READ_FIRST /
//! NO_CHANGE, the optional output register (DO_REG, REGCE), synchronous
//! output reset to SRVAL (EN_RSTRAM), the initial contents (INIT_00..3F,
//! INITP_00..07) and the output latches' INIT_A/INIT_B. Not covered:
//! RSTTYPE = "ASYNC" is treated as synchronous, the reset priority is
//! always the reset's, INIT_FILE is ignored, and a read on one port of the
//! address the other port writes on the same clock edge returns the old data
//! (the hardware's result is undefined there): such a collision is counted
//! and reported once.

use std::fmt::Write as _;

/// The model's Verilog-2001 text.
pub fn model() -> String {
    let mut params = String::new();
    for i in 0..64 {
        let _ = writeln!(params, "    parameter [255:0] INIT_{i:02X} = 256'h0;");
    }
    for i in 0..8 {
        let _ = writeln!(params, "    parameter [255:0] INITP_{i:02X} = 256'h0;");
    }
    let mut init = String::new();
    for i in 0..64 {
        let _ = writeln!(init, "        all_d[{i}*256 +: 256] = INIT_{i:02X};");
    }
    for i in 0..8 {
        let _ = writeln!(init, "        all_p[{i}*256 +: 256] = INITP_{i:02X};");
    }
    format!(
        r#"// RAMB16BWER: a behavioural model written for perch (not Xilinx's), from
// the Spartan-6 Libraries Guide (UG615) and block RAM guide (UG383). Covered:
// widths 1/2/4/9/18/36, byte-lane write enables, WRITE_FIRST / READ_FIRST /
// NO_CHANGE, DO_REG with REGCE, synchronous reset to SRVAL, INIT_xx/INITP_xx,
// INIT_A/B. Not covered: asynchronous reset (treated as synchronous), reset
// priority (always the reset's), INIT_FILE; a same-edge read of an address
// the other port writes returns the old data and is reported (the first time).
module RAMB16BWER(
    output [31:0] DOA, output [31:0] DOB, output [3:0] DOPA, output [3:0] DOPB,
    input [13:0] ADDRA, input [13:0] ADDRB, input CLKA, input CLKB,
    input [31:0] DIA, input [31:0] DIB, input [3:0] DIPA, input [3:0] DIPB,
    input ENA, input ENB, input REGCEA, input REGCEB, input RSTA, input RSTB,
    input [3:0] WEA, input [3:0] WEB);
    parameter integer DATA_WIDTH_A = 0;
    parameter integer DATA_WIDTH_B = 0;
    parameter integer DOA_REG = 0;
    parameter integer DOB_REG = 0;
    parameter EN_RSTRAM_A = "TRUE";
    parameter EN_RSTRAM_B = "TRUE";
    parameter [35:0] INIT_A = 36'h0;
    parameter [35:0] INIT_B = 36'h0;
    parameter INIT_FILE = "NONE";
    parameter RSTTYPE = "SYNC";
    parameter RST_PRIORITY_A = "CE";
    parameter RST_PRIORITY_B = "CE";
    parameter SETUP_ALL = 1000;
    parameter SETUP_READ_FIRST = 3000;
    parameter SIM_DEVICE = "SPARTAN6";
    parameter SIM_COLLISION_CHECK = "ALL";
    parameter [35:0] SRVAL_A = 36'h0;
    parameter [35:0] SRVAL_B = 36'h0;
    parameter WRITE_MODE_A = "WRITE_FIRST";
    parameter WRITE_MODE_B = "WRITE_FIRST";
{params}
    // The array: 16 Kb of data and 2 Kb of parity, as bit addresses.
    reg [16383:0] all_d;
    reg [2047:0] all_p;
    integer collisions = 0;
    initial begin
{init}        if (!ok_width(DATA_WIDTH_A) || !ok_width(DATA_WIDTH_B) || DOA_REG > 1 || DOB_REG > 1) begin
            $display("RAMB16BWER model (%m): unsupported DATA_WIDTH_A %0d / DATA_WIDTH_B %0d / DOA_REG %0d / DOB_REG %0d",
                DATA_WIDTH_A, DATA_WIDTH_B, DOA_REG, DOB_REG);
            $finish;
        end
    end

    function ok_width;
        input integer w;
        ok_width = w == 1 || w == 2 || w == 4 || w == 9 || w == 18 || w == 36;
    endfunction
    // Data bits per word (the parity bits are an eighth of them from 9 up).
    function integer dbits;
        input integer w;
        dbits = w >= 9 ? w / 9 * 8 : w;
    endfunction
    function integer pbits;
        input integer w;
        pbits = w >= 9 ? w / 9 : 0;
    endfunction
    // The word index of an address: the low log2(data bits) bits are unused.
    function integer word;
        input integer w;
        input [13:0] addr;
        word = addr / dbits(w);
    endfunction

    reg [35:0] latch_a = INIT_A, latch_b = INIT_B;
    reg [35:0] reg_a = INIT_A, reg_b = INIT_B;
    assign DOA = DOA_REG ? reg_a[31:0] : latch_a[31:0];
    assign DOPA = DOA_REG ? reg_a[35:32] : latch_a[35:32];
    assign DOB = DOB_REG ? reg_b[31:0] : latch_b[31:0];
    assign DOPB = DOB_REG ? reg_b[35:32] : latch_b[35:32];

    // One port's clock edge: the word read (before any write), the write
    // by byte lane, the output latch by the write mode, the output register.
    task port;
        input integer w;
        input [13:0] addr;
        input [31:0] di;
        input [3:0] dip;
        input [3:0] we;
        input rst;
        input en_rstram;
        input [35:0] srval;
        input [8*11:1] mode;
        inout [35:0] latch;
        integer i, n, np, at, lanes;
        reg [31:0] old_d, new_d;
        reg [3:0] old_p, new_p;
        reg wrote;
        begin
            n = dbits(w);
            np = pbits(w);
            at = word(w, addr);
            old_d = 0;
            old_p = 0;
            for (i = 0; i < n; i = i + 1) old_d[i] = all_d[at * n + i];
            for (i = 0; i < np; i = i + 1) old_p[i] = all_p[at * np + i];
            new_d = old_d;
            new_p = old_p;
            wrote = 0;
            lanes = n >= 8 ? n / 8 : 1;
            for (i = 0; i < lanes; i = i + 1)
                if (we[i]) begin
                    wrote = 1;
                    if (n >= 8) begin
                        new_d[i*8 +: 8] = di[i*8 +: 8];
                        new_p[i] = dip[i];
                    end else
                        new_d = di & ((32'h1 << n) - 1);
                end
            // Written after the edge, so that both ports read the old contents.
            if (wrote) begin
                for (i = 0; i < n; i = i + 1) all_d[at * n + i] <= new_d[i];
                for (i = 0; i < np; i = i + 1) all_p[at * np + i] <= new_p[i];
            end
            if (rst && en_rstram == 1)
                latch = srval;
            else if (!wrote || mode == "READ_FIRST")
                latch = {{old_p, old_d}};
            else if (mode == "WRITE_FIRST")
                latch = {{new_p, new_d}};
        end
    endtask

    // A read of bits the other port writes on the same edge.
    function overlap;
        input integer wa;
        input [13:0] aa;
        input integer wb;
        input [13:0] ab;
        integer sa, sb;
        begin
            sa = word(wa, aa) * dbits(wa);
            sb = word(wb, ab) * dbits(wb);
            overlap = sa < sb + dbits(wb) && sb < sa + dbits(wa);
        end
    endfunction
    reg [35:0] next_a, next_b;
    always @(posedge CLKA) if (ENA) begin
        next_a = latch_a;
        port(DATA_WIDTH_A, ADDRA, DIA, DIPA, WEA, RSTA, EN_RSTRAM_A == "TRUE", SRVAL_A, WRITE_MODE_A, next_a);
        if (ENB && (|WEA || |WEB) && overlap(DATA_WIDTH_A, ADDRA, DATA_WIDTH_B, ADDRB)) begin
            if (collisions == 0) $display("RAMB16BWER model (%m): both ports at one address on one edge, one writing, at %0t", $time);
            collisions = collisions + 1;
        end
        latch_a <= next_a;
    end
    always @(posedge CLKA) if (REGCEA) reg_a <= (RSTA && EN_RSTRAM_A == "TRUE") ? SRVAL_A : latch_a;
    always @(posedge CLKB) if (ENB) begin
        next_b = latch_b;
        port(DATA_WIDTH_B, ADDRB, DIB, DIPB, WEB, RSTB, EN_RSTRAM_B == "TRUE", SRVAL_B, WRITE_MODE_B, next_b);
        latch_b <= next_b;
    end
    always @(posedge CLKB) if (REGCEB) reg_b <= (RSTB && EN_RSTRAM_B == "TRUE") ? SRVAL_B : latch_b;
endmodule
"#
    )
}
