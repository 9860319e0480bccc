// SIMULATION MODELS, not for synthesis: the Xilinx clock primitives perch_xclk
// uses, written for perch from their documented behaviour (UG382, UG472,
// UG381, UG471): the output frequency from the measured input period and
// the ratio, LOCKED after 8 input clocks; no
// phase alignment, jitter, duty-cycle or attribute checks. Not Xilinx's models.
// Delays are in ns: compile after a file with `timescale 1ns/1ps (the testbench).
// verilator lint_off DECLFILENAME
// verilator lint_off BLKSEQ
// verilator lint_off UNUSEDSIGNAL
// verilator lint_off UNUSEDPARAM
// verilator lint_off MULTIDRIVEN
// Both clock managers' output: IN's period measured between its rising
// edges, LOCKED after 8 of them (cleared by RST), then OUT at the measured
// period times RATIO (so a wrong input clock or a wrong multiplier shows at
// the output, whatever CLKIN_PERIOD says).
module perch_measured_clock #(
    parameter real RATIO = 1.0
) (
    input wire IN, RST,
    output reg OUT = 1'b0,
    output reg LOCKED = 1'b0
);
    integer edges = 0;
    realtime last = 0.0, period = 0.0;
    always @(posedge IN or posedge RST)
        if (RST) begin edges <= 0; LOCKED <= 1'b0; end
        else begin
            period = $realtime - last;
            last = $realtime;
            if (edges < 8) edges <= edges + 1;
            else LOCKED <= 1'b1;
        end
    // Each edge at its exact time from the first after lock, rounded to the
    // simulator's precision one at a time (no drift from a rounded period).
    realtime t0 = 0.0;
    integer out_edges = 0;
    always begin
        if (LOCKED) begin
            if (out_edges == 0) t0 = $realtime;
            out_edges = out_edges + 1;
            #(t0 + out_edges * period * RATIO / 2.0 - $realtime);
            OUT = ~OUT;
        end
        else begin #1; OUT = 1'b0; out_edges = 0; end
    end
endmodule

module DCM_SP #(
    parameter integer CLKFX_MULTIPLY = 4,
    parameter integer CLKFX_DIVIDE = 1,
    parameter real CLKIN_PERIOD = 10.0,
    parameter CLK_FEEDBACK = "1X"
) (
    input wire CLKIN, CLKFB, RST, PSEN, PSCLK, PSINCDEC, DSSEN,
    output wire CLKFX,
    output wire LOCKED
);
    // CLKIN_PERIOD is the tools' hint; the output follows the input itself.
    localparam real RATIO = 1.0 * CLKFX_DIVIDE / CLKFX_MULTIPLY;
    perch_measured_clock #(.RATIO(RATIO)) out(.IN(CLKIN), .RST(RST), .OUT(CLKFX), .LOCKED(LOCKED));
endmodule

module MMCME2_BASE #(
    parameter real CLKIN1_PERIOD = 10.0,
    parameter real CLKFBOUT_MULT_F = 5.0,
    parameter integer DIVCLK_DIVIDE = 1,
    parameter real CLKOUT0_DIVIDE_F = 1.0
) (
    input wire CLKIN1, CLKFBIN, PWRDWN, RST,
    output wire CLKFBOUT,
    output wire CLKOUT0,
    output wire LOCKED
);
    localparam real RATIO = DIVCLK_DIVIDE * CLKOUT0_DIVIDE_F / CLKFBOUT_MULT_F;
    assign CLKFBOUT = CLKIN1;
    perch_measured_clock #(.RATIO(RATIO)) out(.IN(CLKIN1), .RST(RST), .OUT(CLKOUT0), .LOCKED(LOCKED));
endmodule

module ODDR2 #(
    parameter DDR_ALIGNMENT = "NONE",
    parameter [0:0] INIT = 1'b0,
    parameter SRTYPE = "SYNC"
) (
    output reg Q = INIT,
    input wire C0, C1, CE, D0, D1, R, S
);
    // C1 is C0 inverted here: a rising C0 takes D0, a rising C1 takes D1.
    always @(posedge C0 or posedge C1)
        if (R) Q <= 1'b0; else if (S) Q <= 1'b1; else if (CE) Q <= C0 ? D0 : D1;
endmodule

module ODDR #(
    parameter DDR_CLK_EDGE = "OPPOSITE_EDGE",
    parameter [0:0] INIT = 1'b0,
    parameter SRTYPE = "SYNC"
) (
    output reg Q = INIT,
    input wire C, CE, D1, D2, R, S
);
    always @(C)
        if (R) Q <= 1'b0; else if (S) Q <= 1'b1; else if (CE) Q <= C ? D1 : D2;
endmodule
// verilator lint_on MULTIDRIVEN
// verilator lint_on UNUSEDPARAM
// verilator lint_on UNUSEDSIGNAL
// verilator lint_on BLKSEQ
// verilator lint_on DECLFILENAME
