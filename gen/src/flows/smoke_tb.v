  // The fixed part of perch_smoke_tb (flows/smoke.rs writes the rest): the
  // board's oscillator on `clk`, the reset released, then XCLK's frequency
  // measured over XCLK_CYCLES cycles once it runs, and the first yaw pulse,
  // which with no receiver and no camera frame is T_stable. One verdict
  // line: SMOKE PASS, or SMOKE FAIL with what was seen. Its processes are
  // a testbench's event code, not logic: blocking assignments throughout.
  // verilator lint_off BLKSEQ
  always #(PIN_HALF_NS) clk = ~clk;

  integer xclk_edges = 0;
  realtime xclk_first = 0.0;
  realtime xclk_period_ns = 0.0;
  always @(posedge cam_xclk) begin
    if (xclk_edges == 0) xclk_first = $realtime;
    if (xclk_edges == XCLK_CYCLES) xclk_period_ns = ($realtime - xclk_first) / XCLK_CYCLES;
    xclk_edges = xclk_edges + 1;
  end

  realtime rise = -1.0;
  integer width_us;
  always @(posedge pwm_yaw) rise = $realtime;
  // A pulse is a rising edge followed by a falling one (not x -> 0 at start-up).
  always @(negedge pwm_yaw) if (rise >= 0.0) begin
    width_us = $rtoi(($realtime - rise) / 1000.0 + 0.5);
    if (xclk_period_ns == 0.0)
      $display("SMOKE FAIL: XCLK ran %0d cycles, not %0d", xclk_edges, XCLK_CYCLES);
    else if (xclk_period_ns < XCLK_PERIOD_NS * 0.999 || xclk_period_ns > XCLK_PERIOD_NS * 1.001)
      $display("SMOKE FAIL: XCLK period %0.3f ns, not %0.3f ns", xclk_period_ns, XCLK_PERIOD_NS);
    else if (width_us != STABLE_US)
      $display("SMOKE FAIL: the first yaw pulse is %0d us, not T_stable (%0d us)", width_us, STABLE_US);
    else
      $display("SMOKE PASS: XCLK %0.3f ns, the first yaw pulse %0d us (T_stable)", xclk_period_ns, width_us);
    $finish;
  end

  initial begin
    #(RESET_NS) reset_n = 1'b1;
    #(TIMEOUT_NS) $display("SMOKE FAIL: no yaw pulse within %0.0f ns", TIMEOUT_NS);
    $finish;
  end
  // verilator lint_on BLKSEQ
