// RAMB16BWER: a behavioural model written for perch (not Xilinx's), from
// the Spartan-6 Libraries Guide (UG615) and block RAM guide (UG383). Covered:
// widths 1/2/4/9/18/36, byte-lane write enables, WRITE_FIRST / READ_FIRST /
// NO_CHANGE, DO_REG with REGCE, synchronous reset to SRVAL, INIT_xx/INITP_xx,
// INIT_A/B. Not covered: asynchronous reset (treated as synchronous), reset
// priority (always the reset's), INIT_FILE; a same-edge read of an address
// the other port writes returns the old data and is reported (the first time).
// A behavioural model: its edges compute the word with blocking assignments
// and write the array from both ports' clocks, as the primitive does.
/* verilator lint_off DECLFILENAME */
/* verilator lint_off BLKSEQ */
/* verilator lint_off MULTIDRIVEN */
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
    // Accepted and not modelled (see above).
    /* verilator lint_off UNUSEDPARAM */
    parameter INIT_FILE = "NONE";
    parameter RSTTYPE = "SYNC";
    parameter RST_PRIORITY_A = "CE";
    parameter RST_PRIORITY_B = "CE";
    parameter SETUP_ALL = 1000;
    parameter SETUP_READ_FIRST = 3000;
    parameter SIM_DEVICE = "SPARTAN6";
    parameter SIM_COLLISION_CHECK = "ALL";
    /* verilator lint_on UNUSEDPARAM */
    parameter [35:0] SRVAL_A = 36'h0;
    parameter [35:0] SRVAL_B = 36'h0;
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
    parameter [255:0] INIT_20 = 256'h0;
    parameter [255:0] INIT_21 = 256'h0;
    parameter [255:0] INIT_22 = 256'h0;
    parameter [255:0] INIT_23 = 256'h0;
    parameter [255:0] INIT_24 = 256'h0;
    parameter [255:0] INIT_25 = 256'h0;
    parameter [255:0] INIT_26 = 256'h0;
    parameter [255:0] INIT_27 = 256'h0;
    parameter [255:0] INIT_28 = 256'h0;
    parameter [255:0] INIT_29 = 256'h0;
    parameter [255:0] INIT_2A = 256'h0;
    parameter [255:0] INIT_2B = 256'h0;
    parameter [255:0] INIT_2C = 256'h0;
    parameter [255:0] INIT_2D = 256'h0;
    parameter [255:0] INIT_2E = 256'h0;
    parameter [255:0] INIT_2F = 256'h0;
    parameter [255:0] INIT_30 = 256'h0;
    parameter [255:0] INIT_31 = 256'h0;
    parameter [255:0] INIT_32 = 256'h0;
    parameter [255:0] INIT_33 = 256'h0;
    parameter [255:0] INIT_34 = 256'h0;
    parameter [255:0] INIT_35 = 256'h0;
    parameter [255:0] INIT_36 = 256'h0;
    parameter [255:0] INIT_37 = 256'h0;
    parameter [255:0] INIT_38 = 256'h0;
    parameter [255:0] INIT_39 = 256'h0;
    parameter [255:0] INIT_3A = 256'h0;
    parameter [255:0] INIT_3B = 256'h0;
    parameter [255:0] INIT_3C = 256'h0;
    parameter [255:0] INIT_3D = 256'h0;
    parameter [255:0] INIT_3E = 256'h0;
    parameter [255:0] INIT_3F = 256'h0;
    parameter [255:0] INITP_00 = 256'h0;
    parameter [255:0] INITP_01 = 256'h0;
    parameter [255:0] INITP_02 = 256'h0;
    parameter [255:0] INITP_03 = 256'h0;
    parameter [255:0] INITP_04 = 256'h0;
    parameter [255:0] INITP_05 = 256'h0;
    parameter [255:0] INITP_06 = 256'h0;
    parameter [255:0] INITP_07 = 256'h0;

    // The array: 16 Kb of data and 2 Kb of parity, as bit addresses.
    reg [16383:0] all_d;
    reg [2047:0] all_p;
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
        all_d[32*256 +: 256] = INIT_20;
        all_d[33*256 +: 256] = INIT_21;
        all_d[34*256 +: 256] = INIT_22;
        all_d[35*256 +: 256] = INIT_23;
        all_d[36*256 +: 256] = INIT_24;
        all_d[37*256 +: 256] = INIT_25;
        all_d[38*256 +: 256] = INIT_26;
        all_d[39*256 +: 256] = INIT_27;
        all_d[40*256 +: 256] = INIT_28;
        all_d[41*256 +: 256] = INIT_29;
        all_d[42*256 +: 256] = INIT_2A;
        all_d[43*256 +: 256] = INIT_2B;
        all_d[44*256 +: 256] = INIT_2C;
        all_d[45*256 +: 256] = INIT_2D;
        all_d[46*256 +: 256] = INIT_2E;
        all_d[47*256 +: 256] = INIT_2F;
        all_d[48*256 +: 256] = INIT_30;
        all_d[49*256 +: 256] = INIT_31;
        all_d[50*256 +: 256] = INIT_32;
        all_d[51*256 +: 256] = INIT_33;
        all_d[52*256 +: 256] = INIT_34;
        all_d[53*256 +: 256] = INIT_35;
        all_d[54*256 +: 256] = INIT_36;
        all_d[55*256 +: 256] = INIT_37;
        all_d[56*256 +: 256] = INIT_38;
        all_d[57*256 +: 256] = INIT_39;
        all_d[58*256 +: 256] = INIT_3A;
        all_d[59*256 +: 256] = INIT_3B;
        all_d[60*256 +: 256] = INIT_3C;
        all_d[61*256 +: 256] = INIT_3D;
        all_d[62*256 +: 256] = INIT_3E;
        all_d[63*256 +: 256] = INIT_3F;
        all_p[0*256 +: 256] = INITP_00;
        all_p[1*256 +: 256] = INITP_01;
        all_p[2*256 +: 256] = INITP_02;
        all_p[3*256 +: 256] = INITP_03;
        all_p[4*256 +: 256] = INITP_04;
        all_p[5*256 +: 256] = INITP_05;
        all_p[6*256 +: 256] = INITP_06;
        all_p[7*256 +: 256] = INITP_07;
        if (!ok_width(DATA_WIDTH_A) || !ok_width(DATA_WIDTH_B) || DOA_REG > 1 || DOB_REG > 1) begin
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
        word = {18'h0, addr} / dbits(w);
    endfunction

    reg [35:0] latch_a = INIT_A, latch_b = INIT_B;
    reg [35:0] reg_a = INIT_A, reg_b = INIT_B;
    assign DOA = DOA_REG != 0 ? reg_a[31:0] : latch_a[31:0];
    assign DOPA = DOA_REG != 0 ? reg_a[35:32] : latch_a[35:32];
    assign DOB = DOB_REG != 0 ? reg_b[31:0] : latch_b[31:0];
    assign DOPB = DOB_REG != 0 ? reg_b[35:32] : latch_b[35:32];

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
                latch = {old_p, old_d};
            else if (mode == "WRITE_FIRST")
                latch = {new_p, new_d};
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
/* verilator lint_on MULTIDRIVEN */
/* verilator lint_on BLKSEQ */
/* verilator lint_on DECLFILENAME */
