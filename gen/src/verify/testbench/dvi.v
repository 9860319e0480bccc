  // ---- the DVI output's check (video.dvi): perch_tb's fixed part ----
  // Generated before it: DVI_W, DVI_H, DVI_PICTURES (the pictures the
  // monitor may see, in order: 0 black before any frame is published, then
  // each whole frame's), the symbol nets dvi_b, dvi_g, dvi_r and their
  // clock dvi_clk. A monitor frame begins after a VSYNC pulse (blue's
  // control symbol with C1 at its pulse level); its DVI_W x DVI_H data
  // symbols must be those of the picture shown last or of the next one;
  // every picture but the black one must be shown at least once.
  reg [29:0] exp_dvi [0:DVI_PICTURES*DVI_W*DVI_H-1];
  initial $readmemh("exp_dvi.hex", exp_dvi);
  integer dvi_pic = 0, dvi_px = -1, dvi_frames = 0, dvi_first_bad = -1;
  integer dvi_shown [0:DVI_PICTURES-1];
  integer dvi_i;
  initial for (dvi_i = 0; dvi_i < DVI_PICTURES; dvi_i = dvi_i + 1) dvi_shown[dvi_i] = 0;
  reg dvi_is_cur = 1'b0, dvi_is_next = 1'b0, dvi_in_vsync = 1'b0;
  reg [29:0] dvi_word, dvi_bad_got, dvi_bad_want;
  wire dvi_blank = dvi_b == 10'h354 || dvi_b == 10'h0ab || dvi_b == 10'h154 || dvi_b == 10'h2ab;
  // Blue's control symbols by (C1, C0): 354 (0,0), 0ab (0,1), 154 (1,0), 2ab (1,1).
  wire dvi_c1 = dvi_b == 10'h154 || dvi_b == 10'h2ab;
  wire dvi_done = dvi_shown[DVI_PICTURES-1] > 0;
  always @(posedge dvi_clk) begin
    if (dvi_blank) begin
      if ((dvi_c1 ^ DVI_SYNC_LOW) && !dvi_in_vsync) dvi_px = 0;
      dvi_in_vsync = dvi_c1 ^ DVI_SYNC_LOW;
    end else if (dvi_px >= 0) begin
      dvi_word = {dvi_b, dvi_g, dvi_r};
      if (dvi_px == 0) begin
        dvi_is_cur = 1'b1;
        dvi_is_next = dvi_pic + 1 < DVI_PICTURES;
        dvi_first_bad = -1;
      end
      if (dvi_word !== exp_dvi[dvi_pic*DVI_W*DVI_H + dvi_px]) dvi_is_cur = 1'b0;
      if (dvi_is_next && dvi_word !== exp_dvi[(dvi_pic+1)*DVI_W*DVI_H + dvi_px]) begin
        dvi_is_next = 1'b0;
        if (dvi_first_bad < 0) begin
          dvi_first_bad = dvi_px;
          dvi_bad_got = dvi_word;
          dvi_bad_want = exp_dvi[(dvi_pic+1)*DVI_W*DVI_H + dvi_px];
        end
      end
      dvi_px = dvi_px + 1;
      if (dvi_px == DVI_W*DVI_H) begin
        dvi_frames = dvi_frames + 1;
        if (dvi_is_cur)
          dvi_shown[dvi_pic] = dvi_shown[dvi_pic] + 1;
        else if (dvi_is_next) begin
          dvi_pic = dvi_pic + 1;
          dvi_shown[dvi_pic] = dvi_shown[dvi_pic] + 1;
        end else begin
          mismatches = mismatches + 1;
          $display("DVI MISMATCH monitor frame %0d is neither picture %0d nor %0d: pixel (%0d, %0d) symbols %h, picture %0d's %h",
            dvi_frames, dvi_pic, dvi_pic + 1, dvi_first_bad % DVI_W, dvi_first_bad / DVI_W,
            dvi_bad_got, dvi_pic + 1, dvi_bad_want);
        end
        dvi_px = -1;
      end
    end
  end
  task dvi_summary;
    integer k;
    begin
      for (k = 1; k < DVI_PICTURES; k = k + 1)
        if (dvi_shown[k] == 0) begin
          mismatches = mismatches + 1;
          $display("DVI MISMATCH picture %0d was never shown", k);
        end
      $write("DVI %0d monitor frames; shown per picture:", dvi_frames);
      for (k = 0; k < DVI_PICTURES; k = k + 1) $write(" %0d", dvi_shown[k]);
      $display("");
    end
  endtask
