//! `perch_top`: the board-level module around rust-hdl's core, written from
//! the port declaration. A port the board wires narrower than the core (the
//! video channels at `video.color_bits`) takes the core's top bits.

use crate::ports::{ports, Group, Port};
use perch_hdl::Params;

/// The instance name of the core inside `perch_top` (hierarchical paths start here).
pub const CORE_INSTANCE: &str = "core";

/// The core-side net of a port cut to fewer bits.
fn core_net(p: &Port) -> String {
    format!("{}_core", p.name)
}

pub fn wrapper(params: &Params) -> String {
    let ports = ports(params);
    let decls: Vec<String> = ports
        .iter()
        .map(|p| format!("    {} wire {}{}", p.dir.verilog(), p.range(), p.name))
        .collect();
    let cut: Vec<&Port> = ports.iter().filter(|p| p.core_width > p.width).collect();
    let mut body = String::new();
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
    for p in &ports {
        let net = if p.core_width > p.width {
            core_net(p)
        } else {
            p.name.to_string()
        };
        let conn = format!(".{}({net})", p.core);
        match lines.last_mut() {
            Some((g, list)) if *g == p.group => list.push(conn),
            _ => lines.push((p.group, vec![conn])),
        }
    }
    let conns: Vec<String> = lines
        .iter()
        .map(|(_, l)| format!("        {}", l.join(", ")))
        .collect();
    format!(
        "// The board-level top: the core with the video channels cut to video.color_bits.\n\
         module perch_top(\n{}\n);\n\
         {body}\
         \x20   perch_core {CORE_INSTANCE}(\n{}\n    );\n\
         endmodule\n",
        decls.join(",\n"),
        conns.join(",\n"),
    )
}
