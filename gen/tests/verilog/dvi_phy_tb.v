`timescale 1ns/1ps
// The DVI serializer's testbench: a symbol triple a pixel clock from a
// fixed sequence, printed as sent; the four lanes sampled in the middle of
// each half of the fast clock, printed as received bits. The test aligns
// and compares them.
module dvi_phy_tb;
    reg pix_clk = 1'b0;
    reg ser_clk = 1'b0;
    always #20 pix_clk = ~pix_clk;
    always #4 ser_clk = ~ser_clk;
    reg [9:0] sym_b = 10'd0, sym_g = 10'd0, sym_r = 10'd0;
    wire [3:0] gpdi_dp;
    perch_dvi_phy dut(.pix_clk(pix_clk), .ser_clk(ser_clk), .sym_b(sym_b), .sym_g(sym_g),
                      .sym_r(sym_r), .gpdi_dp(gpdi_dp));
    reg [31:0] lfsr = 32'h1234_5678;
    integer k = 0;
    always @(posedge pix_clk) begin
        lfsr = {lfsr[30:0], lfsr[31] ^ lfsr[21] ^ lfsr[1] ^ lfsr[0]};
        sym_b <= lfsr[9:0];
        sym_g <= lfsr[19:10];
        sym_r <= {lfsr[29:20]};
        $display("SENT %0d %03x %03x %03x", k, lfsr[9:0], lfsr[19:10], lfsr[29:20]);
        k = k + 1;
        if (k == 300) $finish;
    end
    always @(ser_clk) begin
        #2 $display("BITS %b%b%b%b", gpdi_dp[3], gpdi_dp[2], gpdi_dp[1], gpdi_dp[0]);
    end
endmodule
