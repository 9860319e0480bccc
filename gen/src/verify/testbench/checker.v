  // ---- perch_tb's fixed part: the stream, the checks, the verdicts ----
  // Generated before it: the localparams (the stream's sizes, the record
  // layout, the slot and PWM words' bits, the run's times), the DUT and
  // the nets read from inside it (front_phase, front_aborted, core_reset,
  // extractor_done, yaw_done), the receiver's processes, and the tasks
  // that know the record's fields and the banks' paths: unpack_fault,
  // check_banks, hough_checks, extraction_checks, yaw_checks.

  // The stream's frames (SLOTS); the frames with a result (FRAMES) and
  // their place in the stream; the frames aborted, in order.
  reg [9:0] pixels [0:SLOTS*W*H-1];
  reg [SLOT_BITS-1:0] slot_tab [0:SLOTS-1];
  reg [15:0] exp_slot [0:FRAMES-1];
  reg [15:0] exp_abort [0:ABORTS];
  reg [COUNT_BITS-1:0] exp_raw [0:FRAMES*HALF*BANK_WORDS-1];
  reg [COUNT_BITS-1:0] exp_comb [0:FRAMES*HALF*BANK_WORDS-1];
  reg [31:0] exp_rec [0:FRAMES*REC-1];
  reg [VIDEO_BITS-1:0] exp_video [0:SLOTS*W*H-1];
  initial begin
    $readmemh("exp_video.hex", exp_video);
    $readmemh("pixels.hex", pixels);
    $readmemh("slots.hex", slot_tab);
    $readmemh("exp_slot.hex", exp_slot);
    $readmemh("exp_abort.hex", exp_abort);
    $readmemh("exp_raw.hex", exp_raw);
    $readmemh("exp_comb.hex", exp_comb);
    $readmemh("exp_rec.hex", exp_rec);
  end
  integer cycles = 0;
  always @(posedge core_clk) cycles = cycles + 1;

  // The camera: each frame of the stream, shaped by its fault, if any.
  function [9:0] pixel_y;
    input integer fr, r, c;
    pixel_y = pixels[(fr*H + r)*W + c];
  endfunction
  task lines_due;
    input integer fr;
    begin end
  endtask
  integer cam_slot = -1;
  initial begin
    #(RESET_NS) reset_n = 1'b1;
    repeat (LEAD) @(negedge cam_pclk);
    for (f = 0; f < SLOTS; f = f + 1) begin
      cam_slot = f;
      unpack_fault(f);
      send_frame;
    end
    fk = 0;
    cam_vsync = 1'b1;
    repeat (VSYNC_CYCLES) @(negedge cam_pclk);
    cam_vsync = 1'b0;
  end

  // The checker. A mismatch is charged to a frame of the stream.
  reg [31:0] want_pulse = STABLE_US;
  integer want_frame = -1, want_slot = -1;
  reg [31:0] pulse_want;
  integer pulse_frame, pulse_slot;
  reg pulse_auto = 1'b0;
  integer pulses = 0;
  time rise_ns = 0;
  integer width_us;
  integer mismatches = 0;
  integer bad [0:SLOTS-1];
  integer i;
  initial for (i = 0; i < SLOTS; i = i + 1) bad[i] = 0;
  task slot_mismatch;
    input integer s;
    begin
      mismatches = mismatches + 1;
      if (s >= 0 && s < SLOTS) bad[s] = 1;
    end
  endtask

  // The video output: every pixel of each frame against the model's overlay
  // (sampled between PCLK rising edges, a pixel every two PCLK while HREF is
  // high; a frame begins at VSYNC), where the frame's video is compared.
  integer vslot = -1, vpixel = 0, vphase = 0;
  integer vcount [0:SLOTS-1];
  integer vi;
  initial for (vi = 0; vi < SLOTS; vi = vi + 1) vcount[vi] = 0;
  reg last_vid_vsync = 1'b0;
  reg [VIDEO_BITS-1:0] vgot;
  wire vsync_on = vid_vsync ^ VSYNC_LOW;
  always @(negedge cam_pclk) begin
    if (vsync_on && !last_vid_vsync) begin
      vslot = cam_slot;
      vpixel = 0;
    end
    last_vid_vsync = vsync_on;
    if (vid_de) begin
      if (vphase % 2 == 0 && vslot >= 0 && vslot < SLOTS && vpixel < W*H) begin
        if (slot_tab[vslot][SLOT_VIDEO_BIT]) begin
          vgot = {vid_r, vid_g, vid_b};
          if (vgot !== exp_video[vslot*W*H + vpixel]) begin
            if (bad[vslot] == 0)
              $display("FRAME %0d MISMATCH video pixel (%0d, %0d): hardware %h, model %h",
                vslot, vpixel % W, vpixel / W, vgot, exp_video[vslot*W*H + vpixel]);
            slot_mismatch(vslot);
          end
        end
        vpixel = vpixel + 1;
        vcount[vslot] = vpixel;
      end
      vphase = vphase + 1;
    end else
      vphase = 0;
  end

  task bank_mismatch;
    input integer fr;
    input combined;
    input integer slice;
    input integer addr;
    input integer got;
    input integer want;
    begin
      if (bad[exp_slot[fr]] == 0)
        $display("FRAME %0d MISMATCH %0s angle %0d %0s bin %0d: hardware %0d, model %0d",
          exp_slot[fr], combined ? "combined space" : "Hough space", slice + HALF*addr[UPPER_BIT],
          addr[OUTER_BIT] ? "outer" : "inner", addr[BIN_BITS-1:0], got, want);
      slot_mismatch(exp_slot[fr]);
    end
  endtask

  task field;
    input integer fr;
    input [8*24-1:0] what;
    input integer index;
    input [31:0] got;
    input [31:0] want;
    begin
      if (got !== want) begin
        if (bad[exp_slot[fr]] == 0)
          $display("FRAME %0d MISMATCH %0s %0d: hardware %0d, model %0d", exp_slot[fr], what, index, got, want);
        slot_mismatch(exp_slot[fr]);
      end
    end
  endtask

  // A frame's stages: the scan and the Hough result of each pass that is
  // not aborted, the extraction, the yaw control. An abort and a result
  // are of the frame the chip has open (`open_slot`), which must be the
  // model's next abort or result.
  integer frame_scan = 0, frame_hold = 0, frame_ext = 0, frame_yaw = 0, aborts = 0;
  reg [2:0] last_phase = 3'd0;
  reg last_aborted = 1'b0;
  always @(negedge core_clk) begin
    if (front_aborted && !last_aborted) begin
      // The abort is of the frame the chip has open: the model's next
      // abort, or a frame the model keeps.
      while (aborts < ABORTS && exp_abort[aborts] < open_slot) begin
        $display("FRAME %0d MISMATCH never aborted", exp_abort[aborts]);
        slot_mismatch(exp_abort[aborts]);
        aborts = aborts + 1;
      end
      if (aborts < ABORTS && exp_abort[aborts] == open_slot)
        aborts = aborts + 1;
      else begin
        $display("FRAME %0d MISMATCH aborted where the model keeps it", open_slot);
        slot_mismatch(open_slot);
      end
    end
    last_aborted = front_aborted;
    if (core_reset) begin
      want_pulse = STABLE_US;
      want_slot = cam_slot;
    end
    if (front_phase == PHASE_SCAN && last_phase != PHASE_SCAN && !front_aborted) begin
      if (frame_scan < FRAMES) check_banks(frame_scan, 1'b0);
      frame_scan = frame_scan + 1;
    end
    if (front_phase == PHASE_HOLD && last_phase != PHASE_HOLD && !front_aborted) begin
      if (frame_hold < FRAMES) begin
        check_banks(frame_hold, 1'b1);
        hough_checks(frame_hold);
      end
      frame_hold = frame_hold + 1;
    end
    last_phase = front_phase;
    if (extractor_done) begin
      if (frame_ext < FRAMES) extraction_checks(frame_ext);
      frame_ext = frame_ext + 1;
    end
    if (yaw_done) begin
      if (frame_yaw >= FRAMES) begin
        $display("FRAME %0d MISMATCH a result where the model has none", open_slot);
        slot_mismatch(open_slot);
      end else begin
        if (open_slot != exp_slot[frame_yaw]) begin
          $display("FRAME %0d MISMATCH a result where the model has none (the model's next is frame %0d's)", open_slot, exp_slot[frame_yaw]);
          slot_mismatch(open_slot);
        end
        yaw_checks(frame_yaw);
        // Every stage of this frame must have been compared.
        if (frame_scan <= frame_yaw || frame_hold <= frame_yaw || frame_ext <= frame_yaw) begin
          if (bad[exp_slot[frame_yaw]] == 0)
            $display("FRAME %0d MISMATCH a stage went uncompared (scan %0d, Hough result %0d, extraction %0d frames so far)",
              exp_slot[frame_yaw], frame_scan, frame_hold, frame_ext);
          slot_mismatch(exp_slot[frame_yaw]);
        end
        want_pulse = exp_rec[frame_yaw*REC + PULSE_AT];
        want_frame = frame_yaw;
        want_slot = exp_slot[frame_yaw];
        if (bad[exp_slot[frame_yaw]] == 0) $display("FRAME %0d MATCH", exp_slot[frame_yaw]);
      end
      frame_yaw = frame_yaw + 1;
    end
  end

  // Every PWM pulse on the pin, one per PWM frame: its mode as the model
  // of the receiver says (exp_pwm), its width the command in force when it
  // began in automatic mode (T_stable before the first frame's command and
  // after a reset), the manual width in manual mode.
  reg [PWM_AUTO_BIT:0] exp_pwm [0:PWM_FRAMES-1];
  initial $readmemh("exp_pwm.hex", exp_pwm);
  time last_rise_ns = 0;
  reg exp_auto;
  integer exp_width;
  // The pin as the system clock samples it (a gate-level netlist's pin,
  // a LUT output, may glitch within a time step); only 0 → 1 → 0: a
  // four-state simulator's edges from x at power-up are not pulses.
  reg pwm_s = 1'b0;
  always @(negedge core_clk) pwm_s <= pwm_yaw;
  reg rose = 1'b0;
  always @(posedge pwm_s) begin
    if (pwm_s === 1'b1) begin
      rose = 1'b1;
      last_rise_ns = rise_ns;
      rise_ns = $time;
      pulse_want = want_pulse;
      pulse_frame = want_frame;
      pulse_slot = want_slot;
      pulse_auto = led_auto;
    end
  end
  task pwm_mismatch;
    input [8*40-1:0] what;
    input integer got;
    input integer want;
    begin
      if (pulse_slot < 0) begin
        mismatches = mismatches + 1;
        $display("PWM MISMATCH before the first frame: pulse %0d at %0d ns: %0s: hardware %0d, model %0d", pulses, rise_ns, what, got, want);
      end else begin
        $display("FRAME %0d MISMATCH pwm pulse %0d at %0d ns: %0s: hardware %0d, model %0d", pulse_slot, pulses, rise_ns, what, got, want);
        slot_mismatch(pulse_slot);
      end
    end
  endtask
  always @(negedge pwm_s) if (rose && pwm_s === 1'b0) begin
    rose = 1'b0;
    width_us = ($time - rise_ns + 500) / 1000;
    if (pulses < PWM_FRAMES) begin
      exp_auto = exp_pwm[pulses][PWM_AUTO_BIT];
      exp_width = exp_auto ? pulse_want : exp_pwm[pulses][PWM_AUTO_BIT-1:0];
      if (pulses > 0 && rise_ns - last_rise_ns != PWM_NS)
        pwm_mismatch("ns since the pulse before", rise_ns - last_rise_ns, PWM_NS);
      else if (pulse_auto != exp_auto)
        pwm_mismatch("automatic mode", pulse_auto, exp_auto);
      else if (width_us != exp_width)
        pwm_mismatch("us", width_us, exp_width);
    end
    pulses = pulses + 1;
    // Done once the last frame's command, the receiver's last pulse, the
    // bring-up's lines and the DVI output's last picture are through.
    if (pulse_frame == FRAMES - 1 && (RC_END_NS == 0 || $time >= RC_END_NS) && bringup_done && dvi_done) finish_run;
  end

  // Or when the time is up (a frame that never completes).
  initial begin
    repeat (END_MS) #1000000;
    finish_run;
  end

  reg finished = 1'b0;
  task finish_run;
    begin
      if (!finished) begin
        finished = 1'b1;
        summary;
        $finish;
      end
    end
  endtask

  task summary;
    integer s;
    begin
    if (frame_yaw < FRAMES || frame_scan < FRAMES || frame_hold < FRAMES || frame_ext < FRAMES) begin
      mismatches = mismatches + 1;
      $display("INCOMPLETE of %0d frames with a result: scan began for %0d, Hough result for %0d, extraction for %0d, yaw control for %0d",
        FRAMES, frame_scan, frame_hold, frame_ext, frame_yaw);
    end
    for (s = aborts; s < ABORTS; s = s + 1) begin
      $display("FRAME %0d MISMATCH never aborted", exp_abort[s]);
      slot_mismatch(exp_abort[s]);
    end
    for (s = 0; s < SLOTS; s = s + 1) begin
      if (slot_tab[s][SLOT_VIDEO_BIT] && vcount[s] != W*H) begin
        if (bad[s] == 0)
          $display("FRAME %0d MISMATCH video: hardware %0d pixels, model %0d", s, vcount[s], W*H);
        slot_mismatch(s);
      end
    end
    // The frames with a result said MATCH when it came; those without (a
    // fault the model drops, handled as it says) now.
    for (s = 0; s < SLOTS; s = s + 1)
      if (!slot_tab[s][SLOT_RESULT_BIT] && bad[s] == 0) $display("FRAME %0d MATCH", s);
    if (pulses == 0) begin
      mismatches = mismatches + 1;
      $display("NO PWM pulse measured");
    end
    bringup_summary;
    dvi_summary;
    $display("CYCLES %0d", cycles);
    $display("PULSES %0d", pulses);
    if (mismatches == 0) $display("PASS");
    else $display("FAIL %0d mismatches", mismatches);
    end
  endtask
