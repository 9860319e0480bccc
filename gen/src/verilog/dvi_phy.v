// perch_dvi_phy: the DVI output's serializer on ECP5 (`video.dvi`, in
// perch_top). Three TMDS symbols a pixel clock (blue, green, red), each sent
// least significant bit first, two bits per fast clock through an ODDRX1F,
// and the clock lane's 1111100000 beside them: low for the first five bits,
// so a symbol starts where the clock falls (cocotbext-dvi's receiver frames
// symbols there; a monitor finds the boundary from the control symbols).
// `ser_clk` is five times `pix_clk`, from the same PLL: a toggle of the
// pixel clock's, seen two fast clocks later, loads the next symbols while
// the pixel registers hold them still.
// verilator lint_off DECLFILENAME
module perch_dvi_phy(
    input wire pix_clk,
    input wire ser_clk,
    input wire [9:0] sym_b,
    input wire [9:0] sym_g,
    input wire [9:0] sym_r,
    output wire [3:0] gpdi_dp
);
    reg pix_toggle = 1'b0;
    always @(posedge pix_clk) pix_toggle <= ~pix_toggle;
    reg [2:0] seen = 3'b000;
    always @(posedge ser_clk) seen <= {seen[1:0], pix_toggle};
    wire load = seen[2] ^ seen[1];
    reg [9:0] sh_b = 10'd0;
    reg [9:0] sh_g = 10'd0;
    reg [9:0] sh_r = 10'd0;
    reg [9:0] sh_c = 10'd0;
    always @(posedge ser_clk)
        if (load) begin
            sh_b <= sym_b;
            sh_g <= sym_g;
            sh_r <= sym_r;
            sh_c <= 10'b1111100000;
        end else begin
            sh_b <= {2'b00, sh_b[9:2]};
            sh_g <= {2'b00, sh_g[9:2]};
            sh_r <= {2'b00, sh_r[9:2]};
            sh_c <= {2'b00, sh_c[9:2]};
        end
    ODDRX1F ddr_b(.D0(sh_b[0]), .D1(sh_b[1]), .SCLK(ser_clk), .RST(1'b0), .Q(gpdi_dp[0]));
    ODDRX1F ddr_g(.D0(sh_g[0]), .D1(sh_g[1]), .SCLK(ser_clk), .RST(1'b0), .Q(gpdi_dp[1]));
    ODDRX1F ddr_r(.D0(sh_r[0]), .D1(sh_r[1]), .SCLK(ser_clk), .RST(1'b0), .Q(gpdi_dp[2]));
    ODDRX1F ddr_c(.D0(sh_c[0]), .D1(sh_c[1]), .SCLK(ser_clk), .RST(1'b0), .Q(gpdi_dp[3]));
endmodule
// verilator lint_on DECLFILENAME
