//! `perch_top`: the board-level module around rust-hdl's core, written from
//! the port declaration. A port the board wires narrower than the core: an
//! output (the video channels at `video.color_bits`) takes the core's top
//! bits, an input (an 8-bit camera's data) enters at the top with zeros
//! below. Open-drain pins drive 0 or Z; XCLK comes from `perch_xclk`, and
//! on ECP5 the system clock too (`sys_clk`; the core is held in reset
//! until the PLL locks). With `video.dvi` (ECP5) the DVI output's clocks come
//! from a PLL of their own and its serializer drives the GPDI pins.

use crate::base::ports::{clock_port, ports, ClockKind, Dir, Group, Port, Source, DVI_PORT};
use crate::fpga::clocks::{makes_system_clock_plan, XclkPlan};
use crate::verilog::xclk::DVI_CLOCK_MODULE;
use perch_hdl::Params;

/// The instance name of the core inside `perch_top` (hierarchical paths start here).
pub const CORE_INSTANCE: &str = "core";

/// The core-side net of a port cut to fewer bits, or open drain.
fn core_net(p: &Port) -> String {
    match p.source {
        Source::OpenDrain => p.core.to_string(),
        _ => format!("{}_core", p.name),
    }
}

/// The instance name of `perch_xclk` inside `perch_top`.
pub const XCLK_INSTANCE: &str = "xclk_gen";

/// The net the core's system clock comes from when the PLL makes it.
pub const SYSTEM_CLOCK_NET: &str = "sys_clk";

/// The instance names of the DVI output's PLL and serializer inside `perch_top`.
pub const DVI_CLOCK_INSTANCE: &str = "dvi_clk_gen";
pub const DVI_PHY_INSTANCE: &str = "dvi_phy";

/// The DVI output's pixel clock net in `perch_top`.
pub const DVI_PIXEL_NET: &str = "dvi_pix_clk";

/// The nets of the core's TMDS symbols in `perch_top` (blue, green, red).
pub const DVI_SYMBOL_NETS: [&str; 3] = ["dvi_sym_b", "dvi_sym_g", "dvi_sym_r"];

/// Whether the top carries the DVI output: `video.dvi`, on a PLL board.
pub fn has_dvi(params: &Params, plan: XclkPlan) -> bool {
    params.video.dvi && makes_system_clock_plan(plan)
}

/// The DVI output: its PLL, the serializer, and the core's side of it (or
/// the core's DVI inputs tied off and its constant symbols left unread).
fn dvi_part(params: &Params, plan: XclkPlan, clk: &str) -> (String, String) {
    let [b, g, r] = DVI_SYMBOL_NETS;
    if !has_dvi(params, plan) {
        return (
            format!(
                "    // No DVI output: the core's symbols are constant 0.\n\
                 \x20   // verilator lint_off UNUSEDSIGNAL\n\
                 \x20   wire [9:0] {b}, {g}, {r};\n\
                 \x20   // verilator lint_on UNUSEDSIGNAL\n"
            ),
            format!(".dvi_clk(1'b0), .tmds_blue({b}), .tmds_green({g}), .tmds_red({r})"),
        );
    }
    (
        format!(
            "    // The DVI output: its clocks from a PLL of their own, the core's symbols\n\
             \x20   // serialized onto the GPDI pins.\n\
             \x20   wire dvi_ser_clk, {DVI_PIXEL_NET};\n\
             \x20   // verilator lint_off UNUSEDSIGNAL\n\
             \x20   wire dvi_locked;\n\
             \x20   // verilator lint_on UNUSEDSIGNAL\n\
             \x20   {DVI_CLOCK_MODULE} {DVI_CLOCK_INSTANCE}(.clk({clk}), .ser_clk(dvi_ser_clk), .pix_clk({DVI_PIXEL_NET}), .locked(dvi_locked));\n\
             \x20   wire [9:0] {b}, {g}, {r};\n\
             \x20   perch_dvi_phy {DVI_PHY_INSTANCE}(.pix_clk({DVI_PIXEL_NET}), .ser_clk(dvi_ser_clk), .sym_b({b}), .sym_g({g}), .sym_r({r}), .gpdi_dp({DVI_PORT}));\n"
        ),
        format!(".dvi_clk({DVI_PIXEL_NET}), .tmds_blue({b}), .tmds_green({g}), .tmds_red({r})"),
    )
}

pub fn wrapper(params: &Params, plan: XclkPlan) -> String {
    let ports = ports(params);
    let pll = makes_system_clock_plan(plan);
    let system = clock_port(params, ClockKind::System);
    let decls: Vec<String> = ports
        .iter()
        .map(|p| format!("    {} wire {}{}", p.dir.verilog(), p.range(), p.name))
        .collect();
    let cut: Vec<&Port> = ports
        .iter()
        .filter(|p| p.core_width > p.width && p.dir == Dir::Output)
        .collect();
    let mut body = String::new();
    for p in ports
        .iter()
        .filter(|p| p.core_width > p.width && p.dir == Dir::Input)
    {
        body += &format!(
            "    // The board wires {} of {} bits: they enter at the top.
    wire [{}:0] {} = {{{}, {}'b0}};
",
            p.width,
            p.core_width,
            p.core_width - 1,
            core_net(p),
            p.name,
            p.core_width - p.width
        );
    }
    for p in ports.iter().filter(|p| p.source == Source::OpenDrain) {
        body += &format!(
            "    // Open drain (pull-up on the pin).
    wire {n};
    assign {} = {n} ? 1'b0 : 1'bz;
",
            p.name,
            n = core_net(p)
        );
    }
    for p in ports.iter().filter(|p| p.source == Source::Xclk) {
        if pll {
            body += &format!(
                "    // The PLL makes the system clock: the core waits in reset for its lock.
    wire {SYSTEM_CLOCK_NET}, xclk_locked;
    perch_xclk {XCLK_INSTANCE}(.clk({}), .sys_clk({SYSTEM_CLOCK_NET}), .xclk({}), .locked(xclk_locked));
    wire core_reset_n = {} & xclk_locked;
",
                system.name,
                p.name,
                ports
                    .iter()
                    .find(|q| q.core == "reset_n")
                    .map_or("reset_n", |q| q.name)
            );
        } else {
            body += &format!(
                "    // verilator lint_off UNUSEDSIGNAL
    wire xclk_locked;
    // verilator lint_on UNUSEDSIGNAL
    perch_xclk {XCLK_INSTANCE}(.clk({}), .xclk({}), .locked(xclk_locked));
",
                system.name, p.name
            );
        }
    }
    if !cut.is_empty() {
        // The board wires the top bits only.
        body += "    // verilator lint_off UNUSEDSIGNAL\n";
        for p in &cut {
            body += &format!("    wire [{}:0] {};\n", p.core_width - 1, core_net(p));
        }
        body += "    // verilator lint_on UNUSEDSIGNAL\n";
        for p in &cut {
            body += &format!(
                "    assign {} = {}[{}:{}];\n",
                p.name,
                core_net(p),
                p.core_width - 1,
                p.core_width - p.width
            );
        }
    }
    let mut lines: Vec<(Group, Vec<String>)> = vec![];
    let (dvi_body, dvi_conns) = dvi_part(params, plan, system.name);
    body += &dvi_body;
    for p in ports
        .iter()
        .filter(|p| p.source != Source::Xclk && p.source != Source::Dvi)
    {
        let net = if p.core_width > p.width || p.source == Source::OpenDrain {
            core_net(p)
        } else if pll && p.clock == Some(ClockKind::System) {
            SYSTEM_CLOCK_NET.to_string()
        } else if pll && p.core == "reset_n" {
            "core_reset_n".to_string()
        } else {
            p.name.to_string()
        };
        let conn = format!(".{}({net})", p.core);
        match lines.last_mut() {
            Some((g, list)) if *g == p.group => list.push(conn),
            _ => lines.push((p.group, vec![conn])),
        }
    }
    // The core waits for XCLK before it lets the camera out of reset.
    if ports.iter().any(|p| p.source == Source::Xclk) {
        lines.push((Group::Camera, vec![".xclk_locked(xclk_locked)".to_string()]));
    }
    lines.push((Group::Video, vec![dvi_conns]));
    let conns: Vec<String> = lines
        .iter()
        .map(|(_, l)| format!("        {}", l.join(", ")))
        .collect();
    format!(
        "// The board-level top: the core with the video channels cut to video.color_bits,\n\
         // the camera's data to frame.data_bits, the SCCB pins open drain, and XCLK.\n\
         module perch_top(\n{}\n);\n\
         {body}\
         \x20   perch_core {CORE_INSTANCE}(\n{}\n    );\n\
         endmodule\n",
        decls.join(",\n"),
        conns.join(",\n"),
    )
}
