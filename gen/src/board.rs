//! Board definitions (`constraints/NAME.toml` and its pin table), validated
//! against the design's ports before anything is written, and the UCF.

use crate::verilog::ports;
use anyhow::{bail, Context, Result};
use perch_hdl::Params;
use serde::Deserialize;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Clock {
    pub port: String,
    pub period_ns: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Board {
    pub name: String,
    pub family: String,
    pub part: String,
    pub package: String,
    pub speed: String,
    pub pin_table: String,
    /// Spartan-6: the board's VCCAUX (UCF `CONFIG VCCAUX`).
    #[serde(default)]
    pub vccaux: Option<String>,
    /// 7-series: the configuration bank voltage (XDC `CONFIG_VOLTAGE`, `CFGBVS`).
    #[serde(default)]
    pub config_voltage: Option<String>,
    pub iostandard: String,
    /// Bits per colour channel the board wires; sets `video.color_bits`.
    #[serde(default)]
    pub video_color_bits: Option<u32>,
    pub clocks: Vec<Clock>,
    /// Port bit (`name` or `name<i>`) → package pin.
    pub pins: BTreeMap<String, String>,
    /// Per-port-bit I/O standard where it differs from `iostandard`.
    #[serde(default)]
    pub iostandards: BTreeMap<String, String>,
}

/// One row of a board's pin table.
#[derive(Debug, Clone)]
pub struct PinFact {
    pub bank: String,
    pub function: String,
}

/// Where board files live: `constraints/` next to the workspace.
pub fn constraints_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("constraints")
}

pub fn load_board(name: &str) -> Result<(Board, BTreeMap<String, PinFact>)> {
    let dir = constraints_dir();
    let path = dir.join(format!("{name}.toml"));
    let text = std::fs::read_to_string(&path).with_context(|| {
        let known: Vec<String> = std::fs::read_dir(&dir)
            .map(|d| {
                d.filter_map(|e| e.ok())
                    .filter_map(|e| {
                        e.file_name()
                            .to_str()?
                            .strip_suffix(".toml")
                            .map(str::to_string)
                    })
                    .collect()
            })
            .unwrap_or_default();
        format!(
            "unknown board `{name}` (no {}); boards: {}",
            path.display(),
            known.join(", ")
        )
    })?;
    let board: Board =
        toml::from_str(&text).with_context(|| format!("board file {}", path.display()))?;
    let table_path = dir.join(&board.pin_table);
    let table = std::fs::read_to_string(&table_path).with_context(|| {
        format!(
            "board {name}: cannot read pin table {}",
            table_path.display()
        )
    })?;
    let mut facts = BTreeMap::new();
    for line in table
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        let cols: Vec<&str> = line.split(',').collect();
        if cols.len() < 4 {
            bail!("board {name}: malformed pin table line `{line}`");
        }
        facts.insert(
            cols[1].to_string(),
            PinFact {
                bank: cols[2].to_string(),
                function: cols[3].to_string(),
            },
        );
    }
    Ok((board, facts))
}

/// Every bit of every top-level port, as UCF names them (`name`, `name<3>`).
pub fn port_bits(params: &Params) -> Vec<String> {
    ports(params)
        .into_iter()
        .flat_map(|(name, _, w)| {
            (0..w).map(move |i| {
                if w == 1 {
                    name.to_string()
                } else {
                    format!("{name}<{i}>")
                }
            })
        })
        .collect()
}

/// All violations of the board against the design, each naming the port or pin.
pub fn validate(params: &Params, board: &Board, facts: &BTreeMap<String, PinFact>) -> Vec<String> {
    let mut errors = vec![];
    if board.family != "spartan6" && board.family != "artix7" {
        errors.push(format!(
            "family `{}`: perch knows spartan6 and artix7",
            board.family
        ));
    }
    match board.family.as_str() {
        "spartan6" if board.vccaux.is_none() => {
            errors.push("a spartan6 board needs `vccaux` (the UCF's CONFIG VCCAUX)".into())
        }
        "artix7" if board.config_voltage.is_none() => {
            errors.push("an artix7 board needs `config_voltage` (the XDC's CONFIG_VOLTAGE)".into())
        }
        _ => {}
    }
    let bits = port_bits(params);
    let wanted: BTreeSet<&str> = bits.iter().map(String::as_str).collect();
    for bit in &bits {
        if !board.pins.contains_key(bit) {
            errors.push(format!("port bit `{bit}` has no pin"));
        }
    }
    for bit in board.pins.keys() {
        if !wanted.contains(bit.as_str()) {
            errors.push(format!(
                "pin map names `{bit}`, which is not a port bit of perch_top"
            ));
        }
    }
    let mut used: BTreeMap<&str, &str> = BTreeMap::new();
    for (bit, pin) in &board.pins {
        if let Some(other) = used.insert(pin.as_str(), bit.as_str()) {
            errors.push(format!("pin {pin} is used twice: `{other}` and `{bit}`"));
        }
        if !facts.contains_key(pin) {
            errors.push(format!(
                "`{bit}`: pin {pin} is not in the board's pin table ({})",
                board.pin_table
            ));
        }
    }
    for clock in &board.clocks {
        match board.pins.get(&clock.port) {
            None => errors.push(format!("clock `{}` is not placed", clock.port)),
            Some(pin) => {
                if facts
                    .get(pin)
                    .is_some_and(|f| !clock_capable(&board.family, &f.function))
                {
                    errors.push(format!(
                        "clock `{}` is on pin {pin}, which is not clock capable",
                        clock.port
                    ));
                }
            }
        }
        if !(clock.period_ns > 0.0) {
            errors.push(format!(
                "clock `{}`: period_ns must be positive",
                clock.port
            ));
        }
    }
    let mut per_bank: BTreeMap<&str, BTreeMap<&str, &str>> = BTreeMap::new();
    for (bit, pin) in &board.pins {
        if let Some(f) = facts.get(pin) {
            let std = board.iostandards.get(bit).unwrap_or(&board.iostandard);
            per_bank
                .entry(f.bank.as_str())
                .or_default()
                .insert(std.as_str(), bit.as_str());
        }
    }
    for (bank, stds) in per_bank {
        if stds.len() > 1 {
            let list: Vec<String> = stds.iter().map(|(s, b)| format!("{s} (`{b}`)")).collect();
            errors.push(format!(
                "bank {bank} mixes I/O standards: {}",
                list.join(", ")
            ));
        }
    }
    errors
}

/// A pin function that can drive a global clock buffer: Spartan-6 `GCLK`
/// pins; on 7-series the P side of a clock-capable pair (`IO_L13P_T2_MRCC_15`).
fn clock_capable(family: &str, function: &str) -> bool {
    if family == "artix7" {
        let p_side = function
            .strip_prefix("IO_L")
            .map(|rest| {
                rest.trim_start_matches(|c: char| c.is_ascii_digit())
                    .starts_with('P')
            })
            .unwrap_or(false);
        p_side && (function.contains("MRCC") || function.contains("SRCC"))
    } else {
        function.contains("GCLK")
    }
}

/// The board's parameters: `video.color_bits` set to what the board wires,
/// with a note when that changes the configuration.
pub fn adapt_params(params: &Params, board: &Board) -> Result<Params> {
    let mut p = params.clone();
    if let Some(bits) = board.video_color_bits {
        if p.video.color_bits != bits {
            eprintln!(
                "perch: note: board `{}` wires {bits} bits per colour: video.color_bits = {bits}",
                board.name
            );
            p.video.color_bits = bits;
            p.validate()
                .map_err(|e| anyhow::anyhow!("board `{}`: {e}", board.name))?;
        }
    }
    Ok(p)
}

/// A port bit as XDC names it: `name<3>` → `name[3]`.
fn xdc_name(bit: &str) -> String {
    bit.replace('<', "[").replace('>', "]")
}

/// The XDC for Vivado: pins and standards, configuration voltage, clock
/// periods, the two clocks asynchronous.
pub fn xdc(params: &Params, board: &Board) -> String {
    let voltage = board.config_voltage.as_deref().unwrap_or("3.3");
    let mut out = format!(
        "# perch_top.xdc for the {} board ({}{}{}) — generated by `perch gen`; do not edit.\n\
         # Parameters hash {}.\n\n\
         set_property CFGBVS VCCO [current_design]\n\
         set_property CONFIG_VOLTAGE {voltage} [current_design]\n\n",
        board.name,
        board.part,
        board.package,
        board.speed,
        params.hash_hex(),
    );
    for bit in port_bits(params) {
        let std = board.iostandards.get(&bit).unwrap_or(&board.iostandard);
        out += &format!(
            "set_property -dict {{ PACKAGE_PIN {} IOSTANDARD {std} }} [get_ports {{ {} }}]\n",
            board.pins[&bit],
            xdc_name(&bit)
        );
    }
    out += "\n";
    for c in &board.clocks {
        out += &format!(
            "create_clock -name {p} -period {:.3} [get_ports {{ {p} }}]\n",
            c.period_ns,
            p = c.port
        );
    }
    if board.clocks.len() == 2 {
        out += &format!(
            "# Only the capture FIFO and the handshake synchronizers cross between the clocks.\n\
             set_clock_groups -asynchronous -group [get_clocks {}] -group [get_clocks {}]\n",
            board.clocks[0].port, board.clocks[1].port
        );
    }
    out
}

/// The UCF for ISE: pins and standards, clock periods, VCCAUX.
pub fn ucf(params: &Params, board: &Board) -> String {
    let mut out = format!(
        "# perch_top.ucf for the {} board ({}-{}{}) — generated by `perch gen`; do not edit.\n\
         # Parameters hash {}.\n\n\
         CONFIG VCCAUX = \"{}\";\n\n",
        board.name,
        board.part,
        board.package,
        board.speed,
        params.hash_hex(),
        board.vccaux.as_deref().unwrap_or("3.3")
    );
    for bit in port_bits(params) {
        let std = board.iostandards.get(&bit).unwrap_or(&board.iostandard);
        out += &format!(
            "NET \"{bit}\" LOC = \"{}\" | IOSTANDARD = {std};\n",
            board.pins[&bit]
        );
    }
    out += "\n";
    for c in &board.clocks {
        out += &format!(
            "NET \"{p}\" TNM_NET = \"{p}\";\nTIMESPEC \"TS_{p}\" = PERIOD \"{p}\" {} ns HIGH 50%;\n",
            c.period_ns,
            p = c.port
        );
    }
    if board.clocks.len() == 2 {
        let (a, b) = (&board.clocks[0].port, &board.clocks[1].port);
        out += &format!(
            "# The clocks are asynchronous: only the capture FIFO and the handshake synchronizers cross.\n\
             TIMESPEC \"TS_{a}_{b}\" = FROM \"{a}\" TO \"{b}\" TIG;\n\
             TIMESPEC \"TS_{b}_{a}\" = FROM \"{b}\" TO \"{a}\" TIG;\n"
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn atlys() -> (Board, BTreeMap<String, PinFact>) {
        load_board("atlys").unwrap()
    }

    #[test]
    fn the_default_board_fits_the_default_design() {
        let (board, facts) = atlys();
        assert_eq!(
            validate(&Params::default(), &board, &facts),
            Vec::<String>::new()
        );
    }

    #[test]
    fn every_violation_is_reported_by_name() {
        let (mut board, facts) = atlys();
        board.pins.remove("vid_g<3>");
        board.pins.insert("led_found".into(), "U18".into()); // led_auto's pin
        board.pins.insert("rc_yaw".into(), "Z99".into());
        board.pins.insert("cam_pclk".into(), "U16".into()); // not clock capable (and cam_href's)
        board.pins.insert("spare".into(), "V5".into());
        board
            .iostandards
            .insert("led_error".into(), "LVCMOS25".into());
        let errors = validate(&Params::default(), &board, &facts).join("\n");
        for want in [
            "port bit `vid_g<3>` has no pin",
            "pin U18 is used twice",
            "`rc_yaw`: pin Z99 is not in the board's pin table",
            "clock `cam_pclk` is on pin U16, which is not clock capable",
            "pin map names `spare`, which is not a port bit of perch_top",
            "bank 1 mixes I/O standards",
        ] {
            assert!(errors.contains(want), "missing `{want}` in:\n{errors}");
        }
    }

    #[test]
    fn fewer_colour_bits_need_fewer_pins() {
        let (board, facts) = atlys();
        let mut p = Params::default();
        p.video.color_bits = 4;
        let errors = validate(&p, &board, &facts);
        assert!(
            errors
                .iter()
                .any(|e| e.contains("`vid_r<7>`, which is not a port bit")),
            "{errors:?}"
        );
    }

    #[test]
    fn the_artix7_board_fits_the_design_at_its_colour_depth() {
        let (board, facts) = load_board("nexys-a7").unwrap();
        let p = adapt_params(&Params::default(), &board).unwrap();
        assert_eq!(p.video.color_bits, 4);
        assert_eq!(validate(&p, &board, &facts), Vec::<String>::new());
        // At 8 bits per colour the missing VGA bits are named.
        let errors = validate(&Params::default(), &board, &facts).join("\n");
        assert!(
            errors.contains("port bit `vid_r<7>` has no pin"),
            "{errors}"
        );
    }

    #[test]
    fn on_7_series_only_the_p_side_of_a_clock_capable_pair_takes_a_clock() {
        assert!(clock_capable("artix7", "IO_L13P_T2_MRCC_15"));
        assert!(clock_capable("artix7", "IO_L12P_T1_MRCC_35"));
        assert!(!clock_capable("artix7", "IO_L13N_T2_MRCC_15"));
        assert!(!clock_capable("artix7", "IO_L1P_T0_AD0P_15"));
        assert!(!clock_capable("artix7", "IO"));
        let (mut board, facts) = load_board("nexys-a7").unwrap();
        let p = adapt_params(&Params::default(), &board).unwrap();
        board.pins.insert("cam_pclk".into(), "G16".into()); // MRCC, N side (and cam_data<0>'s)
        let errors = validate(&p, &board, &facts).join("\n");
        assert!(
            errors.contains("clock `cam_pclk` is on pin G16, which is not clock capable"),
            "{errors}"
        );
    }

    #[test]
    fn xdc_places_every_bit_with_bus_brackets_and_both_clocks() {
        let (board, _) = load_board("nexys-a7").unwrap();
        let p = adapt_params(&Params::default(), &board).unwrap();
        let x = xdc(&p, &board);
        for bit in port_bits(&p) {
            assert!(
                x.contains(&format!("[get_ports {{ {} }}]", xdc_name(&bit))),
                "{bit}"
            );
        }
        assert!(x.contains("set_property -dict { PACKAGE_PIN D17 IOSTANDARD LVCMOS33 } [get_ports { cam_data[9] }]"));
        assert!(x.contains("create_clock -name clk -period 10.000 [get_ports { clk }]"));
        assert!(x.contains("create_clock -name cam_pclk -period 40.000 [get_ports { cam_pclk }]"));
        assert!(x.contains(
            "set_clock_groups -asynchronous -group [get_clocks clk] -group [get_clocks cam_pclk]"
        ));
        assert!(x.contains("set_property CONFIG_VOLTAGE 3.3 [current_design]"));
    }

    #[test]
    fn ucf_places_every_bit_and_constrains_both_clocks() {
        let (board, _) = atlys();
        let p = Params::default();
        let u = ucf(&p, &board);
        for bit in port_bits(&p) {
            assert!(u.contains(&format!("NET \"{bit}\" LOC = ")), "{bit}");
        }
        assert!(u.contains("NET \"cam_data<9>\" LOC = \"V12\" | IOSTANDARD = LVCMOS33;"));
        assert!(u.contains("TIMESPEC \"TS_clk\" = PERIOD \"clk\" 10 ns HIGH 50%;"));
        assert!(u.contains("TIMESPEC \"TS_cam_pclk\" = PERIOD \"cam_pclk\" 40 ns HIGH 50%;"));
        assert!(u.contains("CONFIG VCCAUX = \"3.3\";"));
    }
}
