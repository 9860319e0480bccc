  // ---- The camera and the clocks (perch's testbenches share this part) ----
  // Generated before it: the localparams W, H, YUYV, DROP, CHROMA,
  // VSYNC_CYCLES, BACK_PORCH, H_BLANK, V_BLANK, the fault kinds F_*, the
  // half periods CLK_HALF_NS (the clock pin) and PCLK_HALF_NS, and the DUT's nets.
  // The testbench around it declares `pixel_y(f, row, col)`, the Y value
  // of frame f's pixel, and `lines_due(f)`, run when frame f's first line
  // is due (after VSYNC and the back porch).

  // The frame's fault, if any (perch_sim::faults: kind, row, column,
  // amount; fk = 0 for none).
  integer fk = 0, frow = 0, fcol = 0, famt = 0, line_px, prow, pcol;
  integer f, row, col;
  // The frame whose first pixel was sent last: what the chip works on.
  integer open_slot = -1;
  reg first_px = 1'b0;
  reg reset_req = 1'b0;

  // The two clocks, unrelated: the clock pin (the system clock, or the
  // oscillator the board's PLL makes it from) and the camera's PCLK
  // (which a fault may stop: pclk_run); and the reset button, pressed for
  // famt µs when a frame's fault asks (reset_req).
  reg pclk_run = 1'b1;
  always #(CLK_HALF_NS) clk = ~clk;
  always #(PCLK_HALF_NS) if (pclk_run) cam_pclk = ~cam_pclk;
  always begin
    wait (reset_req);
    reset_req = 1'b0;
    reset_n = 1'b0;
    repeat (famt) #1000;
    reset_n = 1'b1;
  end

  // One camera frame on the pins, frame f: VSYNC, back porch, the lines (Y
  // and chroma per pixel), front porch. The frame's fault shapes the lines
  // here, stops PCLK or asks the reset process for a pulse. open_slot
  // follows the frame whose first pixel went out last.
  task send_frame;
    begin
      first_px = 1'b1;
      if (fk != F_MISSING_VSYNC) cam_vsync = 1'b1;
      repeat (VSYNC_CYCLES) @(negedge cam_pclk);
      cam_vsync = 1'b0;
      repeat (BACK_PORCH) @(negedge cam_pclk);
      lines_due(f);
      for (row = 0; row < H + (fk == F_EXTRA_LINES ? famt : 0); row = row + 1) begin
        if (fk != F_MISSING_LINES || row < frow || row >= frow + famt) begin
          line_px = W + (fk == F_LONG_LINE && row == frow ? famt : 0)
            - (fk == F_SHORT_LINE && row == frow ? famt : 0);
          for (col = 0; col < line_px; col = col + 1) begin
            if (row == frow && col == fcol && fk == F_PCLK_STOP) begin
              pclk_run = 1'b0;
              repeat (famt) #1000;
              pclk_run = 1'b1;
            end
            if (row == frow && col == fcol && fk == F_RESET_PULSE) reset_req = 1'b1;
            prow = row % H;
            pcol = col % W;
            cam_href = !(fk == F_HREF_GLITCH && row == frow && col >= fcol && col < fcol + famt);
            if (cam_href && first_px) begin
              open_slot = f;
              first_px = 1'b0;
            end
            cam_data = YUYV ? (pixel_y(f, prow, pcol) >> DROP) : CHROMA;
            @(negedge cam_pclk);
            cam_data = YUYV ? CHROMA : (pixel_y(f, prow, pcol) >> DROP);
            @(negedge cam_pclk);
          end
          cam_href = 1'b0;
          cam_data = 0;
          repeat (H_BLANK) @(negedge cam_pclk);
        end
      end
      repeat (V_BLANK) @(negedge cam_pclk);
    end
  endtask
