  // ---- perch_cocotb's fixed part: the stream and the buses' far ends ----
  // Generated before it: the localparams (SLOTS, LEAD, RESET_NS and the
  // camera's), the DUT, the receiver's processes, and camera.v (the camera
  // and the clocks). Nothing here judges: the Python tests (test_perch.py)
  // attach cocotb's bus models to the nets below.

  // The stream's frames, sent one after another from power-up as the
  // model's timeline has them.
  reg [9:0] pixels [0:SLOTS*W*H-1];
  initial $readmemh("pixels.hex", pixels);
  function [9:0] pixel_y;
    input integer fr, r, c;
    pixel_y = pixels[(fr*H + r)*W + c];
  endfunction
  task lines_due;
    input integer fr;
    begin end
  endtask
  initial begin
    #(RESET_NS) reset_n = 1'b1;
    repeat (LEAD) @(negedge cam_pclk);
    for (f = 0; f < SLOTS; f = f + 1) send_frame;
    cam_vsync = 1'b1;
    repeat (VSYNC_CYCLES) @(negedge cam_pclk);
    cam_vsync = 1'b0;
  end

  // The camera's SCCB pins, open drain with the board's pull-ups: the
  // target model pulls them low through these (cocotbext-i2c's sda_o and
  // scl_o), as the camera's own pins would.
  reg sccb_sda_o = 1'b1;
  reg sccb_scl_o = 1'b1;
  assign cam_siod = sccb_sda_o ? 1'bz : 1'b0;
  assign cam_sioc = sccb_scl_o ? 1'bz : 1'b0;
