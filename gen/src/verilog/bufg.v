// verilator lint_off DECLFILENAME
module BUFG(input wire I, output wire O);
    assign O = I;
endmodule
// verilator lint_on DECLFILENAME

