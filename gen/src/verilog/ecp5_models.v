// SIMULATION MODELS, not for synthesis: the ECP5 clock primitives perch_xclk
// uses on ECP5, written for perch from their documented behaviour
// (FPGA-TN-02200 sysCLOCK, FPGA-TN-02035 sysIO): the output frequencies
// from the dividers and the measured CLKI period, LOCK after 8 input clocks;
// no phase, jitter, duty-cycle or attribute checks. Not Lattice's models.
// Delays are in ns: compile after a file with `timescale 1ns/1ps (the testbench).
// verilator lint_off DECLFILENAME
// verilator lint_off BLKSEQ
// verilator lint_off UNUSEDSIGNAL
// verilator lint_off UNUSEDPARAM
// verilator lint_off MULTIDRIVEN
module EHXPLLL #(
    parameter integer CLKI_DIV = 1,
    parameter integer CLKFB_DIV = 1,
    parameter integer CLKOP_DIV = 8,
    parameter integer CLKOS_DIV = 8,
    parameter integer CLKOP_CPHASE = 0,
    parameter integer CLKOP_FPHASE = 0,
    parameter integer CLKOS_CPHASE = 0,
    parameter integer CLKOS_FPHASE = 0,
    parameter FEEDBK_PATH = "CLKOP",
    parameter CLKOP_ENABLE = "ENABLED",
    parameter CLKOS_ENABLE = "ENABLED",
    parameter PLLRST_ENA = "DISABLED",
    parameter INTFB_WAKE = "DISABLED",
    parameter STDBY_ENABLE = "DISABLED",
    parameter DPHASE_SOURCE = "DISABLED",
    parameter OUTDIVIDER_MUXA = "DIVA",
    parameter OUTDIVIDER_MUXB = "DIVB",
    parameter OUTDIVIDER_MUXC = "DIVC",
    parameter OUTDIVIDER_MUXD = "DIVD"
) (
    input wire CLKI, CLKFB, RST, STDBY, PHASESEL0, PHASESEL1, PHASEDIR, PHASESTEP,
    input wire PHASELOADREG, PLLWAKESYNC, ENCLKOP,
    output reg CLKOP = 1'b0,
    output reg CLKOS = 1'b0,
    output reg LOCK = 1'b0
);
    // CLKI's period, measured between its rising edges.
    realtime last = 0.0, period = 0.0;
    integer edges = 0;
    always @(posedge CLKI or posedge RST)
        if (RST) begin edges <= 0; LOCK <= 1'b0; end
        else begin
            period = $realtime - last;
            last = $realtime;
            if (edges < 8) edges <= edges + 1;
            else LOCK <= 1'b1;
        end
    // CLKOP = CLKI x CLKFB_DIV / CLKI_DIV; CLKOS = CLKOP x CLKOP_DIV / CLKOS_DIV.
    // Each edge at its exact time from the first after lock, rounded to the
    // simulator's precision one at a time: a half period of 6.667 ns
    // stays 75 MHz over a run instead of drifting with its rounding.
    realtime op_t0 = 0.0, os_t0 = 0.0;
    integer op_edges = 0, os_edges = 0;
    always begin
        if (LOCK) begin
            if (op_edges == 0) op_t0 = $realtime;
            op_edges = op_edges + 1;
            #(op_t0 + op_edges * period * CLKI_DIV / (2.0 * CLKFB_DIV) - $realtime);
            CLKOP = ~CLKOP;
        end
        else begin #1; CLKOP = 1'b0; op_edges = 0; end
    end
    always begin
        if (LOCK) begin
            if (os_edges == 0) os_t0 = $realtime;
            os_edges = os_edges + 1;
            #(os_t0 + os_edges * period * CLKI_DIV * CLKOS_DIV / (2.0 * CLKFB_DIV * CLKOP_DIV)
              - $realtime);
            CLKOS = ~CLKOS;
        end
        else begin #1; CLKOS = 1'b0; os_edges = 0; end
    end
endmodule

// Both inputs taken at SCLK's rising edge, as the cell does: D0 out for
// the high half, D1 for the low half (a serializer's pairs stay pairs).
module ODDRX1F(
    input wire D0, D1, SCLK, RST,
    output reg Q = 1'b0
);
    reg d1_r = 1'b0;
    always @(posedge SCLK) d1_r <= D1;
    always @(SCLK)
        if (RST) Q <= 1'b0; else Q <= SCLK ? D0 : d1_r;
endmodule
// verilator lint_on MULTIDRIVEN
// verilator lint_on UNUSEDPARAM
// verilator lint_on UNUSEDSIGNAL
// verilator lint_on BLKSEQ
// verilator lint_on DECLFILENAME
