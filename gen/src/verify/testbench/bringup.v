  // ---- The bring-up checks (perch_tb's fixed part, after the checker) ----
  // Generated before it: SCCB_N, SETUP_NS, the SCCB timing minimums T_*,
  // WRITE_BITS, XCLK_PS, SYSCLK_PS, HSYNC_LOW, HS_START, HS_WANT, LINE_PCLK, UART_N,
  // UART_BIT_NS, UART_HALF_BIT_NS, UART_FILE, LINE_CHARS. Each prints
  // `<WHAT> MISMATCH ...` on a difference and a summary line at the end
  // (bringup_summary).

  // ---- The camera's SCCB bus (an SCCB slave model) ----
  reg [47:0] exp_sccb [0:(SCCB_N > 0 ? SCCB_N : 1)-1];
  initial $readmemh("exp_sccb.hex", exp_sccb);
  integer sccb_writes = 0, sccb_bits = 0, sccb_bad = 0;
  reg [27:0] sccb_word;
  reg sccb_busy = 1'b0;
  time scl_rise = 0, scl_fall = 0, sda_edge = 0, sccb_stop = 0, sccb_start = 0;
  task sccb_mismatch;
    input [8*48-1:0] what;
    input integer got;
    input integer want;
    begin
      sccb_bad = sccb_bad + 1;
      mismatches = mismatches + 1;
      if (sccb_bad <= 5)
        $display("SCCB MISMATCH write %0d: %0s: bus %0d, want %0d", sccb_writes, what, got, want);
    end
  endtask
  always @(cam_siod) begin
    sda_edge = $time;
    if (cam_sioc === 1'b1 && cam_siod === 1'b0) begin
      // Start: SIOD falls while SIOC is high.
      if (sccb_stop != 0 && $time - sccb_stop < T_BUF_NS) sccb_mismatch("bus free time (ns)", $time - sccb_stop, T_BUF_NS);
      if (sccb_writes == 0 && $time < SETUP_NS) sccb_mismatch("first start before reset and boot (ns)", $time, SETUP_NS);
      if (sccb_writes > 0 && sccb_writes <= SCCB_N && $time - sccb_stop < exp_sccb[sccb_writes-1][23:0] * 1000)
        sccb_mismatch("pause after the write before (us)", ($time - sccb_stop) / 1000, exp_sccb[sccb_writes-1][23:0]);
      if (cam_reset_n !== 1'b1 || cam_pwdn !== 1'b0) sccb_mismatch("camera in reset or powered down", cam_reset_n, 1);
      sccb_busy = 1'b1;
      sccb_bits = 0;
      sccb_start = $time;
    end else if (cam_sioc === 1'b1 && cam_siod === 1'b1 && sccb_busy) begin
      // Stop: SIOD rises while SIOC is high.
      if ($time - scl_rise < T_SU_STO_NS) sccb_mismatch("stop setup (ns)", $time - scl_rise, T_SU_STO_NS);
      // SIOC's last rise before the stop is not a bit.
      if (sccb_bits != WRITE_BITS + 1) sccb_mismatch("bits in the write", sccb_bits - 1, WRITE_BITS);
      else if (sccb_writes >= SCCB_N) sccb_mismatch("writes", sccb_writes + 1, SCCB_N);
      else begin
        if (sccb_word[27:20] != exp_sccb[sccb_writes][47:40]) sccb_mismatch("address", sccb_word[27:20], exp_sccb[sccb_writes][47:40]);
        if (sccb_word[18:11] != exp_sccb[sccb_writes][39:32]) sccb_mismatch("register", sccb_word[18:11], exp_sccb[sccb_writes][39:32]);
        if (sccb_word[9:2] != exp_sccb[sccb_writes][31:24]) sccb_mismatch("value", sccb_word[9:2], exp_sccb[sccb_writes][31:24]);
        if (sccb_word[19] !== 1'b1 || sccb_word[10] !== 1'b1 || sccb_word[1] !== 1'b1) sccb_mismatch("a ninth bit not released", 0, 1);
      end
      sccb_busy = 1'b0;
      sccb_writes = sccb_writes + 1;
      sccb_stop = $time;
    end
  end
  always @(posedge cam_sioc) begin
    if (sccb_busy) begin
      if (scl_rise > sccb_start && $time - scl_rise < T_CYC_NS) sccb_mismatch("SIOC period (ns)", $time - scl_rise, T_CYC_NS);
      if ($time - scl_fall < T_LOW_NS) sccb_mismatch("SIOC low (ns)", $time - scl_fall, T_LOW_NS);
      if ($time - sda_edge < T_SU_DAT_NS) sccb_mismatch("data setup (ns)", $time - sda_edge, T_SU_DAT_NS);
      sccb_word = {sccb_word[26:0], cam_siod === 1'b1};
      sccb_bits = sccb_bits + 1;
    end
    scl_rise = $time;
  end
  always @(negedge cam_sioc) begin
    if (sccb_busy) begin
      if (sccb_bits == 0 && $time - sccb_start < T_HD_STA_NS) sccb_mismatch("start hold (ns)", $time - sccb_start, T_HD_STA_NS);
      if (sccb_bits > 0 && $time - scl_rise < T_HIGH_NS) sccb_mismatch("SIOC high (ns)", $time - scl_rise, T_HIGH_NS);
    end
    scl_fall = $time;
  end

  // ---- XCLK (the period over 1000 cycles after 100 of lock) ----
  integer xclk_edges = 0;
  realtime xclk_t0 = 0, xclk_t1 = 0;
  always @(posedge cam_xclk) begin
    xclk_edges = xclk_edges + 1;
    if (xclk_edges == 100) xclk_t0 = $realtime;
    if (xclk_edges == 1100) xclk_t1 = $realtime;
  end

  // ---- The core's clock, likewise (a PLL on the board makes it: a wrong
  // divider shows here first) ----
  integer sys_edges = 0;
  realtime sys_t0 = 0, sys_t1 = 0;
  always @(posedge core_clk) begin
    sys_edges = sys_edges + 1;
    if (sys_edges == 100) sys_t0 = $realtime;
    if (sys_edges == 1100) sys_t1 = $realtime;
  end

  // ---- HSYNC, each pulse HS_START PCLK after data enable falls (or
  // whole line periods, LINE_PCLK PCLK, after: it runs on through the
  // vertical blanking), HS_WANT PCLK long (the configured width, cut where
  // the line period ends) unless a line begins; every frame has pulses ----
  integer de_low = 0, hs_len = 0, hs_pulses = 0, hs_bad = 0, hs_slot;
  integer hs_per_slot [0:SLOTS-1];
  initial for (hs_slot = 0; hs_slot < SLOTS; hs_slot = hs_slot + 1) hs_per_slot[hs_slot] = 0;
  reg hs_last = 1'b0;
  wire hs_on = vid_hsync ^ HSYNC_LOW;
  always @(negedge cam_pclk) begin
    if (hs_on && !hs_last) begin
      hs_pulses = hs_pulses + 1;
      if (vslot >= 0 && vslot < SLOTS) hs_per_slot[vslot] = hs_per_slot[vslot] + 1;
      if (vslot >= 0 && vslot < SLOTS && slot_tab[vslot][SLOT_VIDEO_BIT] && vid_de !== 1'b1
          && (de_low < HS_START || (de_low - HS_START) % LINE_PCLK != 0)) begin
        hs_bad = hs_bad + 1;
        mismatches = mismatches + 1;
        if (bad[vslot] == 0) $display("FRAME %0d MISMATCH HSYNC began %0d PCLK after data enable fell, want %0d (+ whole lines of %0d)", vslot, de_low, HS_START, LINE_PCLK);
        slot_mismatch(vslot);
      end
      hs_len = 0;
    end
    if (hs_on) hs_len = hs_len + 1;
    if (!hs_on && hs_last && vid_de !== 1'b1 && hs_len != HS_WANT && vslot >= 0 && vslot < SLOTS && slot_tab[vslot][SLOT_VIDEO_BIT]) begin
      hs_bad = hs_bad + 1;
      mismatches = mismatches + 1;
      if (bad[vslot] == 0) $display("FRAME %0d MISMATCH HSYNC lasted %0d PCLK, want %0d", vslot, hs_len, HS_WANT);
      slot_mismatch(vslot);
    end
    hs_last = hs_on;
    de_low = (vid_de === 1'b1) ? 0 : de_low + 1;
  end

  // ---- The telemetry UART (8N1, a bit UART_BIT_NS long) ----
  reg [8:0] exp_uart [0:(UART_N > 0 ? UART_N : 1)-1];
  initial $readmemh("exp_uart.hex", exp_uart);
  integer uart_fd, uart_count = 0, uart_bad = 0, ub;
  reg [7:0] uart_byte;
  initial uart_fd = $fopen(UART_FILE, "wb");
  always begin
    @(negedge uart_tx);
    #(UART_HALF_BIT_NS);
    if (uart_tx === 1'b0) begin
      for (ub = 0; ub < 8; ub = ub + 1) begin
        #(UART_BIT_NS);
        uart_byte[ub] = uart_tx;
      end
      #(UART_BIT_NS);
      if (uart_tx !== 1'b1) begin
        mismatches = mismatches + 1;
        $display("UART MISMATCH byte %0d: no stop bit", uart_count);
      end
      $fwrite(uart_fd, "%c", uart_byte);
      $fflush(uart_fd);
      if (uart_count >= UART_N) begin
        uart_bad = uart_bad + 1;
        mismatches = mismatches + 1;
        if (uart_bad <= 5) $display("UART MISMATCH byte %0d: %h where the model has no more", uart_count, uart_byte);
      end else if (exp_uart[uart_count][8] && uart_byte !== exp_uart[uart_count][7:0]) begin
        uart_bad = uart_bad + 1;
        mismatches = mismatches + 1;
        if (uart_bad <= 5) $display("UART MISMATCH byte %0d (line %0d): hardware %h, model %h", uart_count, uart_count / LINE_CHARS, uart_byte, exp_uart[uart_count][7:0]);
      end
      uart_count = uart_count + 1;
    end
  end

  // The run may end once the telemetry is through.
  wire bringup_done = uart_count >= UART_N;

  // The summary lines (in the testbench's `summary`).
  task bringup_summary;
    begin
      if (sccb_writes != SCCB_N) begin
        mismatches = mismatches + 1;
        $display("SCCB MISMATCH %0d writes, the table has %0d", sccb_writes, SCCB_N);
      end
      $display("SCCB %0d writes", sccb_writes);
      if (xclk_edges < 1100) begin
        mismatches = mismatches + 1;
        $display("XCLK MISMATCH %0d cycles seen (1100 needed)", xclk_edges);
      end else if (xclk_t1 - xclk_t0 > XCLK_PS * 1.001 || xclk_t1 - xclk_t0 < XCLK_PS * 0.999) begin
        // 1000 periods in ns: the period in ps.
        mismatches = mismatches + 1;
        $display("XCLK MISMATCH period %0.1f ps, want %0.1f", xclk_t1 - xclk_t0, XCLK_PS);
      end else
        $display("XCLK %0.1f ps", xclk_t1 - xclk_t0);
      for (hs_slot = 0; hs_slot < SLOTS; hs_slot = hs_slot + 1)
        if (slot_tab[hs_slot][SLOT_VIDEO_BIT] && hs_per_slot[hs_slot] == 0) begin
          mismatches = mismatches + 1;
          $display("FRAME %0d MISMATCH no HSYNC pulse in the frame", hs_slot);
        end
      if (sys_edges < 1100) begin
        mismatches = mismatches + 1;
        $display("SYSCLK MISMATCH %0d cycles seen (1100 needed)", sys_edges);
      end else if (sys_t1 - sys_t0 > SYSCLK_PS * 1.001 || sys_t1 - sys_t0 < SYSCLK_PS * 0.999) begin
        mismatches = mismatches + 1;
        $display("SYSCLK MISMATCH period %0.1f ps, want %0.1f", sys_t1 - sys_t0, SYSCLK_PS);
      end else
        $display("SYSCLK %0.1f ps", sys_t1 - sys_t0);
      $display("HSYNC %0d pulses", hs_pulses);
      if (uart_count != UART_N) begin
        mismatches = mismatches + 1;
        $display("UART MISMATCH %0d bytes, the model %0d", uart_count, UART_N);
      end
      $display("UART %0d bytes", uart_count);
    end
  endtask
