//! `perch_xclk`: the camera's XCLK, made from the system clock by the
//! family's clock primitive and forwarded to the pin through a DDR output
//! register (a clock net never drives a pin directly): on Spartan-6 a
//! DCM_SP's CLKFX (M/D) on a BUFG into an ODDR2 (UG382, UG381); on
//! 7-series an MMCME2_BASE's CLKOUT0 on a BUFG into an ODDR (UG472, UG471).
//! On ECP5 the board's oscillator feeds an EHXPLLL that makes both the
//! system clock (CLKOP, also its feedback) and XCLK (CLKOS, into an
//! ODDRX1F) (FPGA-TN-02200 sysCLOCK, FPGA-TN-02035 sysIO).
//! `models()` are small behavioural models of those primitives for
//! simulation (frequency and lock only), written for perch: not the vendors'.

use crate::fpga::clocks::XclkPlan;

/// The clock input's period in ns, as the primitives' attribute wants it.
fn period_ns(system_hz: u32) -> String {
    format!("{:.3}", 1e9 / system_hz as f64)
}

/// The `perch_xclk` module: `clk` in, `xclk` (the pin) and `locked` out,
/// and on ECP5 `sys_clk`, the system clock. `input_hz` is `clk`'s frequency.
pub fn module(plan: XclkPlan, input_hz: u32) -> String {
    let p = period_ns(input_hz);
    let body = match plan {
        XclkPlan::Pll {
            clki_div,
            clkfb_div,
            clkop_div,
            clkos_div,
        } => return pll_module(input_hz, clki_div, clkfb_div, clkop_div, clkos_div),
        XclkPlan::Dcm { multiply, divide } => format!(
            "    // DCM_SP frequency synthesis: CLKFX = clk x {multiply} / {divide}.\n\
             \x20   wire fx, fx_g;\n\
             \x20   DCM_SP #(.CLKFX_MULTIPLY({multiply}), .CLKFX_DIVIDE({divide}), .CLKIN_PERIOD({p}), .CLK_FEEDBACK(\"NONE\")) dcm (\n\
             \x20       .CLKIN(clk), .CLKFB(1'b0), .RST(1'b0), .PSEN(1'b0), .PSCLK(1'b0), .PSINCDEC(1'b0), .DSSEN(1'b0),\n\
             \x20       .CLKFX(fx), .LOCKED(locked));\n\
             \x20   BUFG fx_buf(.I(fx), .O(fx_g));\n\
             \x20   // Forwarded: 1 on the rising edge, 0 on the falling one.\n\
             \x20   ODDR2 #(.DDR_ALIGNMENT(\"NONE\"), .INIT(1'b0), .SRTYPE(\"SYNC\")) forward (\n\
             \x20       .Q(xclk), .C0(fx_g), .C1(~fx_g), .CE(1'b1), .D0(1'b1), .D1(1'b0), .R(1'b0), .S(1'b0));\n"
        ),
        XclkPlan::Mmcm {
            multiply,
            divide,
            out_divide,
        } => format!(
            "    // MMCM: VCO = clk x {multiply} / {divide}, CLKOUT0 = VCO / {out_divide}.\n\
             \x20   wire fb, out0, out0_g;\n\
             \x20   MMCME2_BASE #(.CLKIN1_PERIOD({p}), .CLKFBOUT_MULT_F({multiply}.0), .DIVCLK_DIVIDE({divide}), .CLKOUT0_DIVIDE_F({out_divide}.0)) mmcm (\n\
             \x20       .CLKIN1(clk), .CLKFBIN(fb), .CLKFBOUT(fb), .CLKOUT0(out0), .LOCKED(locked), .PWRDWN(1'b0), .RST(1'b0));\n\
             \x20   BUFG out_buf(.I(out0), .O(out0_g));\n\
             \x20   // Forwarded: 1 on the rising edge, 0 on the falling one.\n\
             \x20   ODDR #(.DDR_CLK_EDGE(\"OPPOSITE_EDGE\"), .INIT(1'b0), .SRTYPE(\"SYNC\")) forward (\n\
             \x20       .Q(xclk), .C(out0_g), .CE(1'b1), .D1(1'b1), .D2(1'b0), .R(1'b0), .S(1'b0));\n"
        ),
    };
    format!(
        "// The camera's XCLK from the system clock (the family's clock primitive).\n\
         module perch_xclk(\n    input wire clk,\n    output wire xclk,\n    output wire locked\n);\n{body}endmodule\n"
    )
}

/// ECP5: one EHXPLLL makes the system clock (CLKOP, fed back) and XCLK
/// (CLKOS, forwarded through an ODDRX1F).
fn pll_module(
    input_hz: u32,
    clki_div: u32,
    clkfb_div: u32,
    clkop_div: u32,
    clkos_div: u32,
) -> String {
    let pll = ehxplll(
        input_hz,
        [clki_div, clkfb_div, clkop_div, clkos_div],
        "sys_clk",
        "xclk_pll",
    );
    format!(
        "// The system clock and the camera's XCLK from the board's oscillator (ECP5 EHXPLLL).\n\
         module perch_xclk(\n    input wire clk,\n    output wire sys_clk,\n    output wire xclk,\n    output wire locked\n);\n\
         \x20   wire xclk_pll;\n\
         {pll}\
         \x20   // Forwarded: 1 on the rising edge, 0 on the falling one.\n\
         \x20   ODDRX1F forward(.SCLK(xclk_pll), .RST(1'b0), .D0(1'b1), .D1(1'b0), .Q(xclk));\n\
         endmodule\n"
    )
}

/// ECP5: the DVI output's clocks from the board's oscillator, an EHXPLLL of
/// their own (the system clock's VCO rarely divides to both): the
/// serializer's (CLKOP, fed back) and the pixel clock (CLKOS).
pub fn dvi_clock_module(plan: XclkPlan, input_hz: u32) -> String {
    let XclkPlan::Pll {
        clki_div,
        clkfb_div,
        clkop_div,
        clkos_div,
    } = plan
    else {
        panic!("the DVI clocks come from an ECP5 PLL plan, not {plan:?}");
    };
    let pll = ehxplll(
        input_hz,
        [clki_div, clkfb_div, clkop_div, clkos_div],
        "ser_clk",
        "pix_clk",
    );
    format!(
        "// The DVI output's serial and pixel clocks from the board's oscillator (ECP5 EHXPLLL).\n\
         module {DVI_CLOCK_MODULE}(\n    input wire clk,\n    output wire ser_clk,\n    output wire pix_clk,\n    output wire locked\n);\n\
         {pll}\
         endmodule\n"
    )
}

/// The DVI clocks' module.
pub const DVI_CLOCK_MODULE: &str = "perch_dvi_clk";

/// An EHXPLLL instance `pll` fed by `clk`, fed back from CLKOP (`op`),
/// CLKOS on `os`, LOCK on `locked`; `divs` = CLKI_DIV, CLKFB_DIV, CLKOP_DIV,
/// CLKOS_DIV. The phase settings are the dividers less one, as Lattice's
/// tools and `ecppll` write them.
fn ehxplll(input_hz: u32, divs: [u32; 4], op: &str, os: &str) -> String {
    let [clki_div, clkfb_div, clkop_div, clkos_div] = divs;
    let mhz = |hz: f64| format!("{:.6}", hz / 1e6);
    let op_hz = input_hz as f64 * clkfb_div as f64 / clki_div as f64;
    let os_hz = op_hz * clkop_div as f64 / clkos_div as f64;
    format!(
        "\x20   // CLKOP = clk x {clkfb_div} / {clki_div} = {op_mhz} MHz (VCO {vco_mhz} MHz), CLKOS = VCO / {clkos_div} = {os_mhz} MHz.\n\
         \x20   (* FREQUENCY_PIN_CLKI=\"{in_mhz}\", FREQUENCY_PIN_CLKOP=\"{op_mhz}\", FREQUENCY_PIN_CLKOS=\"{os_mhz}\", ICP_CURRENT=\"12\", LPF_RESISTOR=\"8\", MFG_ENABLE_FILTEROPAMP=\"1\", MFG_GMCREF_SEL=\"2\" *)\n\
         \x20   EHXPLLL #(.PLLRST_ENA(\"DISABLED\"), .INTFB_WAKE(\"DISABLED\"), .STDBY_ENABLE(\"DISABLED\"), .DPHASE_SOURCE(\"DISABLED\"),\n\
         \x20       .OUTDIVIDER_MUXA(\"DIVA\"), .OUTDIVIDER_MUXB(\"DIVB\"), .OUTDIVIDER_MUXC(\"DIVC\"), .OUTDIVIDER_MUXD(\"DIVD\"),\n\
         \x20       .CLKI_DIV({clki_div}), .CLKFB_DIV({clkfb_div}), .FEEDBK_PATH(\"CLKOP\"),\n\
         \x20       .CLKOP_ENABLE(\"ENABLED\"), .CLKOP_DIV({clkop_div}), .CLKOP_CPHASE({op_phase}), .CLKOP_FPHASE(0),\n\
         \x20       .CLKOS_ENABLE(\"ENABLED\"), .CLKOS_DIV({clkos_div}), .CLKOS_CPHASE({os_phase}), .CLKOS_FPHASE(0)) pll (\n\
         \x20       .RST(1'b0), .STDBY(1'b0), .CLKI(clk), .CLKFB({op}), .CLKOP({op}), .CLKOS({os}),\n\
         \x20       .PHASESEL0(1'b0), .PHASESEL1(1'b0), .PHASEDIR(1'b1), .PHASESTEP(1'b1), .PHASELOADREG(1'b1),\n\
         \x20       .PLLWAKESYNC(1'b0), .ENCLKOP(1'b0), .LOCK(locked));\n",
        in_mhz = mhz(input_hz as f64),
        op_mhz = mhz(op_hz),
        os_mhz = mhz(os_hz),
        vco_mhz = mhz(op_hz * clkop_div as f64),
        op_phase = clkop_div - 1,
        os_phase = clkos_div - 1,
    )
}

/// The simulation models of the Xilinx clock primitives, next to perch_top.v.
pub const MODELS_FILE: &str = "perch_models.v";

/// Behavioural models of DCM_SP, MMCME2_BASE, ODDR2, ODDR, EHXPLLL, ODDRX1F and (with
/// `with_bufg`; yosys's cells_sim.v has its own) BUFG, for simulation only.
pub fn models(with_bufg: bool) -> String {
    let bufg = if with_bufg { BUFG_MODEL } else { "" };
    format!("{bufg}{XILINX_CLOCK_MODELS}\n{ECP5_MODELS}")
}

/// BUFG as a wire (the clock buffer has no behaviour to model).
const BUFG_MODEL: &str = include_str!("bufg.v");

/// The Xilinx primitives' simulation models (DCM_SP, MMCME2_BASE, ODDR2, ODDR).
pub const XILINX_CLOCK_MODELS: &str = include_str!("xilinx_clocks.v");

/// The ECP5 primitives' simulation models (EHXPLLL, ODDRX1F).
pub const ECP5_MODELS: &str = include_str!("ecp5_models.v");
