// RAMB8BWER: a behavioural model written for perch (not Xilinx's), from the
// Spartan-6 Libraries Guide for HDL Designs (UG615) and the block RAM user
// guide (UG383), for simulating yosys's synth_xilinx -family xc6s netlist
// (yosys ships only a black box of this primitive). 9 Kb: 8 Kb of data and
// 1 Kb of parity, addressed in bits by the 13-bit address.
// Covered: RAM_MODE "TDP" with widths 1/2/4/9/18 on each port and "SDP"
// with width 36 (port A writes: data {DIBDI, DIADI}, parity {DIPBDIP,
// DIPADIP}, byte enables {WEBWEU, WEAWEL}; port B reads: {DOBDO, DOADO},
// {DOPBDOP, DOPADOP}), byte-lane write enables, WRITE_FIRST / READ_FIRST /
// NO_CHANGE (TDP), DOA_REG/DOB_REG with REGCE, synchronous reset to SRVAL
// (EN_RSTRAM), INIT_xx/INITP_xx, INIT_A/INIT_B.
// Not covered: asynchronous reset (treated as synchronous), reset priority
// (always the reset's), INIT_FILE. A read of bits the other port writes on
// the same edge returns the old data (the hardware's result is undefined):
// each such collision is counted in `collisions` and the first reported.
// The suite checks the SDP 36-bit mode (yosys's mapping of Otsu's histogram)
// against the RTL memory; the TDP paths are the RAMB16BWER model's, unexercised.
// A behavioural model: its edges compute the word with blocking assignments
// and write the array from both ports' clocks, as the primitive does.
/* verilator lint_off DECLFILENAME */
/* verilator lint_off BLKSEQ */
/* verilator lint_off MULTIDRIVEN */
module RAMB8BWER(
    output [15:0] DOADO, output [15:0] DOBDO, output [1:0] DOPADOP, output [1:0] DOPBDOP,
    input [12:0] ADDRAWRADDR, input [12:0] ADDRBRDADDR, input CLKAWRCLK, input CLKBRDCLK,
    input [15:0] DIADI, input [15:0] DIBDI, input [1:0] DIPADIP, input [1:0] DIPBDIP,
    input ENAWREN, input ENBRDEN, input REGCEA, input REGCEBREGCE, input RSTA, input RSTBRST,
    input [1:0] WEAWEL, input [1:0] WEBWEU);
    parameter integer DATA_WIDTH_A = 0;
    parameter integer DATA_WIDTH_B = 0;
    parameter integer DOA_REG = 0;
    parameter integer DOB_REG = 0;
    parameter EN_RSTRAM_A = "TRUE";
    parameter EN_RSTRAM_B = "TRUE";
    parameter [17:0] INIT_A = 18'h0;
    parameter [17:0] INIT_B = 18'h0;
    // Accepted and not modelled (see above).
    /* verilator lint_off UNUSEDPARAM */
    parameter INIT_FILE = "NONE";
    parameter RAM_MODE = "TDP";
    parameter RSTTYPE = "SYNC";
    parameter RST_PRIORITY_A = "CE";
    parameter RST_PRIORITY_B = "CE";
    parameter SETUP_ALL = 1000;
    parameter SETUP_READ_FIRST = 3000;
    parameter SIM_COLLISION_CHECK = "ALL";
    /* verilator lint_on UNUSEDPARAM */
    parameter [17:0] SRVAL_A = 18'h0;
    parameter [17:0] SRVAL_B = 18'h0;
    parameter WRITE_MODE_A = "WRITE_FIRST";
    parameter WRITE_MODE_B = "WRITE_FIRST";
    parameter [255:0] INIT_00 = 256'h0;
    parameter [255:0] INIT_01 = 256'h0;
    parameter [255:0] INIT_02 = 256'h0;
    parameter [255:0] INIT_03 = 256'h0;
    parameter [255:0] INIT_04 = 256'h0;
    parameter [255:0] INIT_05 = 256'h0;
    parameter [255:0] INIT_06 = 256'h0;
    parameter [255:0] INIT_07 = 256'h0;
    parameter [255:0] INIT_08 = 256'h0;
    parameter [255:0] INIT_09 = 256'h0;
    parameter [255:0] INIT_0A = 256'h0;
    parameter [255:0] INIT_0B = 256'h0;
    parameter [255:0] INIT_0C = 256'h0;
    parameter [255:0] INIT_0D = 256'h0;
    parameter [255:0] INIT_0E = 256'h0;
    parameter [255:0] INIT_0F = 256'h0;
    parameter [255:0] INIT_10 = 256'h0;
    parameter [255:0] INIT_11 = 256'h0;
    parameter [255:0] INIT_12 = 256'h0;
    parameter [255:0] INIT_13 = 256'h0;
    parameter [255:0] INIT_14 = 256'h0;
    parameter [255:0] INIT_15 = 256'h0;
    parameter [255:0] INIT_16 = 256'h0;
    parameter [255:0] INIT_17 = 256'h0;
    parameter [255:0] INIT_18 = 256'h0;
    parameter [255:0] INIT_19 = 256'h0;
    parameter [255:0] INIT_1A = 256'h0;
    parameter [255:0] INIT_1B = 256'h0;
    parameter [255:0] INIT_1C = 256'h0;
    parameter [255:0] INIT_1D = 256'h0;
    parameter [255:0] INIT_1E = 256'h0;
    parameter [255:0] INIT_1F = 256'h0;
    parameter [255:0] INITP_00 = 256'h0;
    parameter [255:0] INITP_01 = 256'h0;
    parameter [255:0] INITP_02 = 256'h0;
    parameter [255:0] INITP_03 = 256'h0;

    localparam SDP = RAM_MODE == "SDP";
    reg [8191:0] all_d;
    reg [1023:0] all_p;
    integer collisions = 0;
    initial begin
        all_d[0*256 +: 256] = INIT_00;
        all_d[1*256 +: 256] = INIT_01;
        all_d[2*256 +: 256] = INIT_02;
        all_d[3*256 +: 256] = INIT_03;
        all_d[4*256 +: 256] = INIT_04;
        all_d[5*256 +: 256] = INIT_05;
        all_d[6*256 +: 256] = INIT_06;
        all_d[7*256 +: 256] = INIT_07;
        all_d[8*256 +: 256] = INIT_08;
        all_d[9*256 +: 256] = INIT_09;
        all_d[10*256 +: 256] = INIT_0A;
        all_d[11*256 +: 256] = INIT_0B;
        all_d[12*256 +: 256] = INIT_0C;
        all_d[13*256 +: 256] = INIT_0D;
        all_d[14*256 +: 256] = INIT_0E;
        all_d[15*256 +: 256] = INIT_0F;
        all_d[16*256 +: 256] = INIT_10;
        all_d[17*256 +: 256] = INIT_11;
        all_d[18*256 +: 256] = INIT_12;
        all_d[19*256 +: 256] = INIT_13;
        all_d[20*256 +: 256] = INIT_14;
        all_d[21*256 +: 256] = INIT_15;
        all_d[22*256 +: 256] = INIT_16;
        all_d[23*256 +: 256] = INIT_17;
        all_d[24*256 +: 256] = INIT_18;
        all_d[25*256 +: 256] = INIT_19;
        all_d[26*256 +: 256] = INIT_1A;
        all_d[27*256 +: 256] = INIT_1B;
        all_d[28*256 +: 256] = INIT_1C;
        all_d[29*256 +: 256] = INIT_1D;
        all_d[30*256 +: 256] = INIT_1E;
        all_d[31*256 +: 256] = INIT_1F;
        all_p[0*256 +: 256] = INITP_00;
        all_p[1*256 +: 256] = INITP_01;
        all_p[2*256 +: 256] = INITP_02;
        all_p[3*256 +: 256] = INITP_03;
        if (SDP ? (DATA_WIDTH_A != 36 || DATA_WIDTH_B != 36)
                : (!ok_width(DATA_WIDTH_A) || !ok_width(DATA_WIDTH_B))
            || DOA_REG > 1 || DOB_REG > 1 || (RAM_MODE != "TDP" && !SDP)) begin
            $display("RAMB8BWER model (%m): unsupported RAM_MODE %0s DATA_WIDTH_A %0d / DATA_WIDTH_B %0d / DOA_REG %0d / DOB_REG %0d",
                RAM_MODE, DATA_WIDTH_A, DATA_WIDTH_B, DOA_REG, DOB_REG);
            $finish;
        end
    end

    function ok_width;
        input integer w;
        ok_width = w == 1 || w == 2 || w == 4 || w == 9 || w == 18;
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
        input [12:0] addr;
        word = {19'h0, addr} / dbits(w);
    endfunction
    // A read of bits the other port writes on the same edge.
    function overlap;
        input integer wa;
        input [12:0] aa;
        input integer wb;
        input [12:0] ab;
        integer sa, sb;
        begin
            sa = word(wa, aa) * dbits(wa);
            sb = word(wb, ab) * dbits(wb);
            overlap = sa < sb + dbits(wb) && sb < sa + dbits(wa);
        end
    endfunction

    // One port's clock edge: the word read (before any write), the write by
    // byte lane, the output latch by the write mode. In SDP the write port
    // (A) passes its whole word and the read port (B) writes nothing.
    task port;
        input integer w;
        input [12:0] addr;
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
                latch = {old_p, old_d};
            else if (mode == "WRITE_FIRST")
                latch = {new_p, new_d};
        end
    endtask

    // The output latches and registers: per port in TDP, one 36-bit word
    // for the read port in SDP (low half on the A outputs, high on B).
    reg [17:0] latch_a = INIT_A;
    reg [35:0] latch_b = SDP ? {INIT_B[17:16], INIT_A[17:16], INIT_B[15:0], INIT_A[15:0]} : {18'h0, INIT_B};
    reg [17:0] reg_a = INIT_A;
    reg [35:0] reg_b = SDP ? {INIT_B[17:16], INIT_A[17:16], INIT_B[15:0], INIT_A[15:0]} : {18'h0, INIT_B};
    wire [17:0] out_a = DOA_REG != 0 ? reg_a[17:0] : latch_a[17:0];
    wire [35:0] out_b = DOB_REG != 0 ? reg_b : latch_b;
    assign DOADO = SDP ? out_b[15:0] : out_a[15:0];
    assign DOBDO = SDP ? out_b[31:16] : out_b[15:0];
    assign DOPADOP = SDP ? out_b[33:32] : out_a[17:16];
    assign DOPBDOP = SDP ? out_b[35:34] : out_b[17:16];
    wire [35:0] srval_b = SDP ? {SRVAL_B[17:16], SRVAL_A[17:16], SRVAL_B[15:0], SRVAL_A[15:0]} : {18'h0, SRVAL_B};

    // The read port's view: in SDP it reads and never writes.
    wire [31:0] di_b = SDP ? 32'h0 : {16'h0, DIBDI};
    wire [3:0] dip_b = SDP ? 4'h0 : {2'h0, DIPBDIP};
    wire [3:0] we_b = SDP ? 4'h0 : {2'h0, WEBWEU};
    // The write port's view: in SDP the whole word from both halves.
    wire [31:0] di_a = SDP ? {DIBDI, DIADI} : {16'h0, DIADI};
    wire [3:0] dip_a = SDP ? {DIPBDIP, DIPADIP} : {2'h0, DIPADIP};
    wire [3:0] we_a = SDP ? {WEBWEU, WEAWEL} : {2'h0, WEAWEL};

    reg [35:0] next_b;
    // The task's word; a TDP port's is 18 bits wide.
    /* verilator lint_off UNUSEDSIGNAL */
    reg [35:0] next_a;
    /* verilator lint_on UNUSEDSIGNAL */
    always @(posedge CLKAWRCLK) if (ENAWREN) begin
        next_a = {18'h0, latch_a};
        port(DATA_WIDTH_A, ADDRAWRADDR, di_a, dip_a, we_a, RSTA && !SDP, EN_RSTRAM_A == "TRUE", {18'h0, SRVAL_A}, WRITE_MODE_A, next_a);
        if (ENBRDEN && (|we_a || |we_b) && overlap(DATA_WIDTH_A, ADDRAWRADDR, DATA_WIDTH_B, ADDRBRDADDR)) begin
            if (collisions == 0) $display("RAMB8BWER model (%m): both ports at one address on one edge, one writing, at %0t", $time);
            collisions = collisions + 1;
        end
        if (!SDP) latch_a <= next_a[17:0];
    end
    always @(posedge CLKAWRCLK) if (REGCEA && !SDP) reg_a <= (RSTA && EN_RSTRAM_A == "TRUE") ? SRVAL_A : latch_a;
    always @(posedge CLKBRDCLK) if (ENBRDEN) begin
        next_b = latch_b;
        port(DATA_WIDTH_B, ADDRBRDADDR, di_b, dip_b, we_b, RSTBRST, EN_RSTRAM_B == "TRUE", srval_b, WRITE_MODE_B, next_b);
        latch_b <= next_b;
    end
    always @(posedge CLKBRDCLK) if (REGCEBREGCE) reg_b <= (RSTBRST && EN_RSTRAM_B == "TRUE") ? srval_b : latch_b;
endmodule
/* verilator lint_on MULTIDRIVEN */
/* verilator lint_on BLKSEQ */
/* verilator lint_on DECLFILENAME */
