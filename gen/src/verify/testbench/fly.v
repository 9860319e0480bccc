  // ---- perch_fly_tb's fixed part: the camera fed from standard input,
  // the pins and results reported to standard output ----
  // Generated before it: FRAMES, LEAD, RESET_NS, END_MS, the camera's
  // localparams, the DUT, the nets read from inside it (extractor_found,
  // extractor_index_q, yaw_done) and the receiver's processes.
  reg [9:0] pixels [0:W*H-1];
  integer i, got, fd_in;
  function [9:0] pixel_y;
    input integer fr, r, c;
    pixel_y = pixels[r*W + c];
  endfunction
  // Frame fr's pixels are asked for when its first line is due.
  task lines_due;
    input integer fr;
    begin
      $display("FRAME %0d", fr);
      $fflush;
      for (i = 0; i < W*H; i = i + 1) got = $fscanf(fd_in, "%h", pixels[i]);
    end
  endtask
  initial begin
    fd_in = $fopen("/dev/stdin", "r");
    #(RESET_NS) reset_n = 1'b1;
    repeat (LEAD) @(negedge cam_pclk);
    for (f = 0; f < FRAMES; f = f + 1) send_frame;
    cam_vsync = 1'b1;
    repeat (VSYNC_CYCLES) @(negedge cam_pclk);
    cam_vsync = 1'b0;
  end

  // Every pulse on the PWM pin, reported when it ends.
  time rise_ns = 0;
  reg pulse_auto = 1'b0;
  always @(posedge pwm_yaw) begin
    rise_ns = $time;
    pulse_auto = led_auto;
  end
  always @(negedge pwm_yaw) begin
    $display("PULSE %0d %0d", ($time - rise_ns + 500) / 1000, pulse_auto);
    $fflush;
  end

  // Every frame's result; the run ends with the last.
  integer results = 0;
  always @(negedge core_clk) begin
    if (yaw_done) begin
      $display("RESULT %0d %0d", extractor_found, extractor_index_q);
      $fflush;
      results = results + 1;
      if (results == FRAMES) $finish;
    end
  end

  // Or when the time is up (a frame that never completes).
  initial begin
    repeat (END_MS) #1000000;
    $display("TIMEOUT after %0d results", results);
    $finish;
  end
