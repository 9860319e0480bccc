// A block RAM primitive's model (in `ram_gl`, yosys's netlist of one of
// perch's memories) against the RTL memory it replaces (`ram_rtl`): every
// word written, then RAM_CLOCKS clocks of random writes and reads, every
// read compared. The test defines RAM_AW, RAM_DW and RAM_CLOCKS first.
`timescale 1ns/1ps
module ram_tb;
  reg clk = 0;
  always #5 clk = ~clk;
  reg [`RAM_AW-1:0] ra = 0, wa = 0;
  reg [`RAM_DW-1:0] wd = 0;
  reg we = 0;
  wire [`RAM_DW-1:0] rtl_q, gl_q;
  ram_rtl rtl(.read_address(ra), .read_clock(clk), .read_data(rtl_q),
    .write_address(wa), .write_clock(clk), .write_data(wd), .write_enable(we));
  ram_gl gl(.read_address(ra), .read_clock(clk), .read_data(gl_q),
    .write_address(wa), .write_clock(clk), .write_data(wd), .write_enable(we));
  integer i, bad = 0, reads = 0;
  initial begin
    // Fill every word first (the RTL memory starts at zero, the block RAM
    // at its INIT, which yosys leaves undefined for unused bits).
    for (i = 0; i < (1 << `RAM_AW); i = i + 1) begin
      @(negedge clk); we = 1; wa = i; wd = $random;
    end
    for (i = 0; i < `RAM_CLOCKS; i = i + 1) begin
      @(negedge clk);
      if (i > 0) begin
        reads = reads + 1;
        if (rtl_q !== gl_q) begin
          bad = bad + 1;
          if (bad < 5) $display("MISMATCH at %0d: address %0d, rtl %h, netlist %h", i, ra, rtl_q, gl_q);
        end
      end
      we = $random; wa = $random; wd = $random;
      // Often the address just written, or the one about to be.
      ra = ($random & 3) == 0 ? wa : $random;
    end
    $display("READS %0d MISMATCHES %0d", reads, bad);
    $finish;
  end
endmodule
