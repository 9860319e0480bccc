//! Board definitions (a TOML file and its pin table, as data) and their
//! validation against the design's ports before anything is written.
//!
//! The boards in `constraints/` are compiled into the binary, so an installed
//! `perch` needs no source tree. A folder of the user's own boards
//! (`--boards DIR`, files `NAME.toml` and their pin tables) is searched first.

use crate::base::ports::{clock_port, port_bits, ports, ClockKind, Port};
use crate::fpga::clocks;
use crate::fpga::family::Family;
use crate::fpga::parts::device_flag;
use anyhow::{bail, Context, Result};
use perch_hdl::Params;
use serde::Deserialize;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The boards that ship with perch: (file name, contents).
const BUILTIN: &[(&str, &str)] = &[
    (
        "atlys.toml",
        include_str!("../../../constraints/atlys.toml"),
    ),
    (
        "atlys-pins.csv",
        include_str!("../../../constraints/atlys-pins.csv"),
    ),
    (
        "nexys-a7.toml",
        include_str!("../../../constraints/nexys-a7.toml"),
    ),
    (
        "nexys-a7-pins.csv",
        include_str!("../../../constraints/nexys-a7-pins.csv"),
    ),
    (
        "ulx3s.toml",
        include_str!("../../../constraints/ulx3s.toml"),
    ),
    (
        "ulx3s-pins.csv",
        include_str!("../../../constraints/ulx3s-pins.csv"),
    ),
];

/// The board as openFPGALoader names it: its cable and part come with the
/// name (`openFPGALoader -b NAME`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Program {
    pub openfpgaloader_board: String,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Clock {
    pub port: String,
    pub period_ns: f64,
}

/// The camera's inputs against PCLK's rising edge, as the camera (and the
/// wiring) guarantees them: the UCF's `OFFSET = IN`, the XDC's `set_input_delay`.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraInput {
    /// Valid at least this long before the edge (ns).
    pub setup_ns: f64,
    /// Held at least this long after it (ns).
    pub hold_ns: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Board {
    pub name: String,
    pub family: Family,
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
    /// ECP5: the system clock the family's PLL makes from the `clk` port
    /// (the board's oscillator). Without it `clk` is the system clock.
    #[serde(default)]
    pub system_clock_hz: Option<u32>,
    /// Bits per colour channel the board wires; sets `video.color_bits`.
    #[serde(default)]
    pub video_color_bits: Option<u32>,
    /// The board's HDMI port carries the overlay as DVI (`video.dvi`, ECP5:
    /// its lanes on `gpdi_dp<0..3>`, their clocks from a PLL of their own).
    #[serde(default)]
    pub dvi: bool,
    /// The camera's input timing; required.
    #[serde(default)]
    pub camera_input: Option<CameraInput>,
    /// How openFPGALoader reaches the board (`perch program`); none when
    /// it has no board entry for it.
    #[serde(default)]
    pub program: Option<Program>,
    pub clocks: Vec<Clock>,
    /// Port bit (`name` or `name<i>`) → package pin.
    pub pins: BTreeMap<String, String>,
    /// Port bits that want the FPGA's pull-up (a button to ground); the
    /// open-drain SCCB pins always get one.
    #[serde(default)]
    pub pullups: Vec<String>,
    /// Per-port-bit I/O standard where it differs from `iostandard`.
    #[serde(default)]
    pub iostandards: BTreeMap<String, String>,
    /// The pin table's rows, by package pin (read from `pin_table`).
    #[serde(skip)]
    pub facts: BTreeMap<String, PinFact>,
}

impl Board {
    /// The I/O standard of a port bit.
    pub fn iostandard_of(&self, bit: &str) -> &str {
        self.iostandards.get(bit).unwrap_or(&self.iostandard)
    }

    /// Every port bit with its package pin and I/O standard, in port order
    /// (the board has been validated: every bit is placed).
    pub fn placements(&self, params: &Params) -> Vec<(String, &str, &str)> {
        port_bits(params)
            .into_iter()
            .map(|bit| {
                let pin = self.pins.get(&bit).map_or("", String::as_str);
                let std = self.iostandard_of(&bit);
                (bit, pin, std)
            })
            .collect()
    }

    /// The frequency of the clock the board feeds the `clk` port (the
    /// system clock, or on ECP5 the oscillator into the PLL), in Hz.
    pub fn input_hz(&self, params: &Params) -> Option<u32> {
        self.period_ns(clock_port(params, ClockKind::System).name)
            .filter(|t| *t > 0.0)
            .map(hz_of)
    }

    /// How the family's clock primitive makes XCLK (and on ECP5 the system
    /// clock) for these parameters, or why it cannot.
    pub fn clock_plan(&self, params: &Params) -> Result<clocks::XclkPlan, String> {
        clocks::plan(
            self.family,
            self.input_hz(params).unwrap_or(params.clock.system_hz),
            params.clock.system_hz,
            params.camera.xclk_hz,
        )
    }

    /// The clock period the board gives a port, if any.
    pub fn period_ns(&self, port: &str) -> Option<f64> {
        self.clocks
            .iter()
            .find(|c| c.port == port)
            .map(|c| c.period_ns)
    }
}

/// One row of a board's pin table.
#[derive(Debug, Clone)]
pub struct PinFact {
    pub bank: String,
    pub function: String,
}

/// Where boards are looked up: the user's folder (if any), then the built-in ones.
#[derive(Debug, Clone, Default)]
pub struct BoardSource<'a> {
    pub user_dir: Option<&'a Path>,
}

impl BoardSource<'_> {
    /// A board file's text: from the user's folder when it has it, else built in.
    fn file(&self, name: &str) -> Result<Option<(String, String)>> {
        if let Some(dir) = self.user_dir {
            let path = dir.join(name);
            if path.exists() {
                let text = std::fs::read_to_string(&path)
                    .with_context(|| format!("cannot read {}", path.display()))?;
                return Ok(Some((text, path.display().to_string())));
            }
        }
        Ok(BUILTIN
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(n, t)| (t.to_string(), format!("{n} (built in)"))))
    }

    /// Every board name this source knows, sorted.
    pub fn known(&self) -> Result<Vec<String>> {
        let mut names: BTreeSet<String> = BUILTIN
            .iter()
            .filter_map(|(n, _)| n.strip_suffix(".toml").map(str::to_string))
            .collect();
        if let Some(dir) = self.user_dir {
            let entries = std::fs::read_dir(dir)
                .with_context(|| format!("cannot read the boards folder {}", dir.display()))?;
            for e in entries.filter_map(|e| e.ok()) {
                if let Some(n) = e.file_name().to_str().and_then(|n| n.strip_suffix(".toml")) {
                    names.insert(n.to_string());
                }
            }
        }
        Ok(names.into_iter().collect())
    }

    /// The board and its pin table.
    pub fn load(&self, name: &str) -> Result<Board> {
        let Some((text, origin)) = self.file(&format!("{name}.toml"))? else {
            bail!(
                "unknown board `{name}`; the boards perch knows: {}{}",
                self.known()?.join(", "),
                if self.user_dir.is_none() {
                    " (--boards DIR adds a folder of your own)"
                } else {
                    ""
                }
            );
        };
        let mut board: Board =
            toml::from_str(&text).with_context(|| format!("board file {origin}"))?;
        let Some((table, table_origin)) = self.file(&board.pin_table)? else {
            bail!(
                "board `{name}`: its pin table `{}` is neither in the boards folder nor built in",
                board.pin_table
            );
        };
        for line in table
            .lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        {
            let cols: Vec<&str> = line.split(',').collect();
            if cols.len() < 4 {
                bail!("board `{name}`: malformed line in {table_origin}: `{line}`");
            }
            board.facts.insert(
                cols[1].to_string(),
                PinFact {
                    bank: cols[2].to_string(),
                    function: cols[3].to_string(),
                },
            );
        }
        Ok(board)
    }
}

/// All violations of the board against the design, each naming the port or pin.
/// The standard a bank's supply is judged by: an ECP5 emulated
/// differential output (LVCMOS33D) is its single-ended standard's pair, on
/// the same VCCIO.
fn bank_supply(iostandard: &str) -> &str {
    match iostandard.strip_suffix('D') {
        Some(single) if single.starts_with("LVCMOS") => single,
        _ => iostandard,
    }
}

/// What keeps the DVI output off the board: a board without an HDMI port
/// perch drives, a family other than ECP5, no PLL setting for its clocks.
fn dvi_errors(params: &Params, board: &Board) -> Vec<String> {
    if board.dvi && board.family != Family::Ecp5 {
        return vec![format!(
            "`dvi` is for ECP5 boards (their DDR output cells serialize the TMDS lanes); board `{}` is {}",
            board.name,
            board.family.name()
        )];
    }
    if !params.video.dvi {
        return vec![];
    }
    if !board.dvi {
        return vec![format!(
            "video.dvi: board `{}` has no HDMI port perch drives (the ULX3S's GPDI has one)",
            board.name
        )];
    }
    let osc = board.input_hz(params);
    match osc.map(clocks::dvi_plan) {
        Some(Ok(_)) => vec![],
        Some(Err(e)) => vec![e],
        None => vec!["video.dvi: the DVI PLL needs the oscillator's period_ns".to_string()],
    }
}

pub fn validate(params: &Params, board: &Board) -> Vec<String> {
    let mut errors = vec![];
    match board.family {
        Family::Spartan6 if board.vccaux.is_none() => {
            errors.push("a spartan6 board needs `vccaux` (the UCF's CONFIG VCCAUX)".into())
        }
        Family::Artix7 if board.config_voltage.is_none() => {
            errors.push("an artix7 board needs `config_voltage` (the XDC's CONFIG_VOLTAGE)".into())
        }
        Family::Ecp5 if board.system_clock_hz.is_none() => errors.push(
            "an ecp5 board needs `system_clock_hz` (the system clock its PLL makes from `clk`)"
                .into(),
        ),
        Family::Ecp5 if device_flag(&board.part).is_none() => errors.push(
            format!(
                "part `{}` is not an ECP5 part nextpnr-ecp5 knows (LFE5U-12F/25F/45F/85F, LFE5UM-25F/45F/85F)",
                board.part
            ),
        ),
        Family::Spartan6 | Family::Artix7 if board.system_clock_hz.is_some() => errors.push(
            format!(
                "`system_clock_hz` is for ECP5 boards (their PLL makes the system clock); on a {} board `clk` is the system clock",
                board.family.name()
            ),
        ),
        _ => {}
    }
    errors.extend(dvi_errors(params, board));
    let pclk = clock_port(params, ClockKind::Camera).name;
    match (board.camera_input, board.period_ns(pclk)) {
        (None, _) => errors.push(
            "the board needs `[camera_input]` (setup_ns, hold_ns: the camera's data against PCLK, \
             for the UCF's OFFSET IN and the XDC's set_input_delay)"
                .into(),
        ),
        (Some(c), Some(t)) if !(c.setup_ns >= 0.0 && c.hold_ns >= 0.0 && c.setup_ns + c.hold_ns < t) => {
            errors.push(format!(
                "camera_input: setup_ns ({}) and hold_ns ({}) must be non-negative and together below `{pclk}`'s period ({t} ns)",
                c.setup_ns, c.hold_ns
            ))
        }
        _ => {}
    }
    if let Err(e) = board.clock_plan(params) {
        errors.push(format!("{e} on the {} board", board.family.name()));
    }
    let bits = port_bits(params);
    let wanted: BTreeSet<&str> = bits.iter().map(String::as_str).collect();
    for bit in &bits {
        if !board.pins.contains_key(bit) {
            errors.push(format!("port bit `{bit}` has no pin"));
        }
    }
    // A board may place more bits of a port than the configuration uses (an
    // 8-bit camera on a 10-bit connector, fewer colour bits): those pins stay unused.
    let all_bits: BTreeSet<String> = ports(params).iter().flat_map(Port::wirable_bits).collect();
    for bit in board.pins.keys() {
        if !all_bits.contains(bit) {
            errors.push(format!(
                "pin map names `{bit}`, which is not a port bit of perch_top"
            ));
        }
    }
    for bit in &board.pullups {
        if !all_bits.contains(bit) {
            errors.push(format!(
                "`pullups` names `{bit}`, which is not a port bit of perch_top"
            ));
        }
    }
    let mut used: BTreeMap<&str, &str> = BTreeMap::new();
    for (bit, pin) in board
        .pins
        .iter()
        .filter(|(b, _)| wanted.contains(b.as_str()))
    {
        if let Some(other) = used.insert(pin.as_str(), bit.as_str()) {
            errors.push(format!("pin {pin} is used twice: `{other}` and `{bit}`"));
        }
        if !board.facts.contains_key(pin) {
            errors.push(format!(
                "`{bit}`: pin {pin} is not in the board's pin table ({})",
                board.pin_table
            ));
        }
    }
    let clock_ports: BTreeSet<&str> = ports(params)
        .iter()
        .filter(|p| p.clock.is_some())
        .map(|p| p.name)
        .collect();
    for clock in &board.clocks {
        if !clock_ports.contains(clock.port.as_str()) {
            errors.push(format!(
                "clock `{}` is not a clock port of perch_top (those are: {})",
                clock.port,
                clock_ports.iter().copied().collect::<Vec<_>>().join(", ")
            ));
        }
        if let Some(pin) = board.pins.get(&clock.port) {
            if board
                .facts
                .get(pin)
                .is_some_and(|f| !board.family.clock_capable(&f.function))
            {
                errors.push(format!(
                    "clock `{}` is on pin {pin}, which is not clock capable",
                    clock.port
                ));
            }
        }
        if !(clock.period_ns > 0.0) {
            errors.push(format!(
                "clock `{}`: period_ns must be positive",
                clock.port
            ));
        }
    }
    for port in &clock_ports {
        if board.period_ns(port).is_none() {
            errors.push(format!(
                "clock port `{port}` has no [[clocks]] entry (its period constrains the timing)"
            ));
        }
    }
    let mut per_bank: BTreeMap<&str, BTreeMap<&str, &str>> = BTreeMap::new();
    for (bit, pin) in &board.pins {
        if let Some(f) = board.facts.get(pin) {
            per_bank
                .entry(f.bank.as_str())
                .or_default()
                .insert(bank_supply(board.iostandard_of(bit)), bit.as_str());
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

/// The system clock a board's period gives, in Hz.
fn hz_of(period_ns: f64) -> u32 {
    (1e9 / period_ns).round() as u32
}

/// The parameters for `board`: `video.color_bits` set to what the board
/// wires, and `clock.system_hz` from the board's system clock unless the
/// configuration sets it (`system_hz_set`), in which case the two must agree
/// (on an ECP5 board the PLL makes the configuration's, within its ranges).
pub fn adapt_params(params: &Params, board: &Board, system_hz_set: bool) -> Result<Params> {
    let mut p = params.clone();
    if let Some(bits) = board.video_color_bits {
        if p.video.color_bits != bits {
            eprintln!(
                "perch: note: board `{}` wires {bits} bits per colour: video.color_bits = {bits}",
                board.name
            );
            p.video.color_bits = bits;
        }
    }
    if board.dvi && !p.video.dvi {
        eprintln!(
            "perch: note: board `{}` sends the overlay as DVI on its HDMI port: video.dvi = true",
            board.name
        );
        p.video.dvi = true;
    }
    let clk = clock_port(&p, ClockKind::System).name;
    if let Some(pll_hz) = board.system_clock_hz {
        // The PLL makes what the configuration asks, else the board's figure.
        if !system_hz_set {
            p.clock.system_hz = pll_hz;
        }
    } else if let Some(period) = board.period_ns(clk).filter(|t| *t > 0.0) {
        let board_hz = hz_of(period);
        if system_hz_set && p.clock.system_hz != board_hz {
            bail!(
                "the configuration's clock.system_hz = {} disagrees with board `{}`, whose `{clk}` \
                 has period_ns = {period} ({board_hz} Hz): set one to match the other, or drop \
                 clock.system_hz to take the board's",
                p.clock.system_hz,
                board.name
            );
        }
        p.clock.system_hz = board_hz;
    }
    p.validate()
        .map_err(|e| anyhow::anyhow!("board `{}`: {e}", board.name))?;
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(name: &str) -> Board {
        BoardSource::default().load(name).unwrap()
    }

    #[test]
    fn the_default_board_fits_the_default_design() {
        let board = load("atlys");
        let p = adapt_params(&Params::default(), &board, false).unwrap();
        assert_eq!(p.video.color_bits, 6);
        assert_eq!(validate(&p, &board), Vec::<String>::new());
        // The camera and the video on the VHDCI connector: 39 of its 40 I/O.
        let vhdci = board
            .placements(&p)
            .iter()
            .filter(|(b, _, _)| b.starts_with("cam_") || b.starts_with("vid_"))
            .count();
        assert_eq!(vhdci, 39);
    }

    #[test]
    fn bring_up_needs_the_camera_timing_and_an_xclk_the_primitive_makes() {
        let mut board = load("atlys");
        let p = adapt_params(&Params::default(), &board, false).unwrap();
        board.camera_input = None;
        let errors = validate(&p, &board).join("\n");
        assert!(errors.contains("needs `[camera_input]`"), "{errors}");
        let board = load("atlys");
        // Slower than a DCM_SP's CLKFX can run (the small simulation chip's XCLK).
        let q = perch_sim::configs::chip_64x48();
        let errors = validate(&q, &board).join("\n");
        assert!(
            errors.contains("camera.xclk_hz = 1000000: a Spartan-6 DCM_SP's CLKFX runs at"),
            "{errors}"
        );
        // An 8-bit camera on the board's 10 data pins: the top two stay unused.
        let mut q = p.clone();
        q.frame.data_bits = 8;
        assert_eq!(validate(&q, &board), Vec::<String>::new());
        assert!(!board
            .placements(&q)
            .iter()
            .any(|(b, _, _)| b == "cam_data<8>"));
    }

    #[test]
    fn the_dvi_output_is_only_on_a_board_with_an_hdmi_port_perch_drives() {
        let mut p = Params::default();
        p.video.dvi = true;
        let errors = validate(&p, &load("atlys")).join("\n");
        assert!(
            errors.contains("video.dvi: board `atlys` has no HDMI port perch drives"),
            "{errors}"
        );
        let mut spartan = load("atlys");
        spartan.dvi = true;
        let errors = validate(&Params::default(), &spartan).join("\n");
        assert!(errors.contains("`dvi` is for ECP5 boards"), "{errors}");
        let ulx3s = load("ulx3s");
        let q = adapt_params(&Params::default(), &ulx3s, false).unwrap();
        assert!(q.video.dvi);
        assert_eq!(validate(&q, &ulx3s), Vec::<String>::new());
        // Its PLL: 25 MHz x 5 = 125 MHz, VCO 750 MHz / 30 = 25 MHz.
        assert_eq!(
            clocks::dvi_plan(25_000_000),
            Ok(clocks::XclkPlan::Pll {
                clki_div: 1,
                clkfb_div: 5,
                clkop_div: 6,
                clkos_div: 30
            })
        );
    }

    #[test]
    fn every_violation_is_reported_by_name() {
        let mut board = load("atlys");
        board.pins.remove("vid_g<3>");
        board.pins.insert("led_found".into(), "U18".into()); // led_auto's pin
        board.pins.insert("rc_yaw".into(), "Z99".into());
        board.pins.insert("cam_pclk".into(), "U16".into()); // not clock capable (and cam_href's)
        board.pins.insert("spare".into(), "V5".into());
        board
            .iostandards
            .insert("led_error".into(), "LVCMOS25".into());
        board.clocks.retain(|c| c.port != "cam_pclk");
        board.clocks.push(Clock {
            port: "rc_yaw".into(),
            period_ns: 1.0,
        });
        let errors = validate(&Params::default(), &board).join("\n");
        for want in [
            "port bit `vid_g<3>` has no pin",
            "pin U18 is used twice",
            "`rc_yaw`: pin Z99 is not in the board's pin table",
            "pin map names `spare`, which is not a port bit of perch_top",
            "bank 1 mixes I/O standards",
            "clock `rc_yaw` is not a clock port of perch_top",
            "clock port `cam_pclk` has no [[clocks]] entry",
        ] {
            assert!(errors.contains(want), "missing `{want}` in:\n{errors}");
        }
        let mut board = load("atlys");
        board.pins.insert("cam_pclk".into(), "U16".into());
        let errors = validate(&Params::default(), &board).join("\n");
        assert!(
            errors.contains("clock `cam_pclk` is on pin U16, which is not clock capable"),
            "{errors}"
        );
    }

    #[test]
    fn fewer_colour_bits_leave_pins_unused() {
        let mut p = Params::default();
        p.video.color_bits = 4;
        let board = load("atlys");
        assert_eq!(validate(&p, &board), Vec::<String>::new());
        let placed = board.placements(&p);
        assert!(placed.iter().any(|(b, _, _)| b == "vid_r<3>"));
        assert!(!placed.iter().any(|(b, _, _)| b == "vid_r<4>"));
    }

    #[test]
    fn the_artix7_board_fits_the_design_at_its_colour_depth() {
        let board = load("nexys-a7");
        let p = adapt_params(&Params::default(), &board, false).unwrap();
        assert_eq!(p.video.color_bits, 4);
        assert_eq!(validate(&p, &board), Vec::<String>::new());
        // At 8 bits per colour the missing VGA bits are named.
        let errors = validate(&Params::default(), &board).join("\n");
        assert!(
            errors.contains("port bit `vid_r<7>` has no pin"),
            "{errors}"
        );
    }

    #[test]
    fn on_7_series_only_the_p_side_of_a_clock_capable_pair_takes_a_clock() {
        let a7 = Family::Artix7;
        assert!(a7.clock_capable("IO_L13P_T2_MRCC_15"));
        assert!(a7.clock_capable("IO_L12P_T1_MRCC_35"));
        assert!(!a7.clock_capable("IO_L13N_T2_MRCC_15"));
        assert!(!a7.clock_capable("IO_L1P_T0_AD0P_15"));
        assert!(!a7.clock_capable("IO"));
        let mut board = load("nexys-a7");
        let p = adapt_params(&Params::default(), &board, false).unwrap();
        board.pins.insert("cam_pclk".into(), "G16".into()); // MRCC, N side (and cam_data<0>'s)
        let errors = validate(&p, &board).join("\n");
        assert!(
            errors.contains("clock `cam_pclk` is on pin G16, which is not clock capable"),
            "{errors}"
        );
    }

    #[test]
    fn the_system_clock_comes_from_the_board_and_a_disagreement_names_both() {
        let mut board = load("atlys");
        board.clocks[0].period_ns = 20.0; // a 50 MHz oscillator
        let mut p = Params::default();
        assert_eq!(
            adapt_params(&p, &board, false).unwrap().clock.system_hz,
            50_000_000
        );
        p.clock.system_hz = 100_000_000;
        let err = adapt_params(&p, &board, true).unwrap_err().to_string();
        assert!(
            err.contains("clock.system_hz = 100000000")
                && err.contains("period_ns = 20 (50000000 Hz)"),
            "{err}"
        );
        p.clock.system_hz = 50_000_000;
        assert!(adapt_params(&p, &board, true).is_ok());
    }

    #[test]
    fn the_ecp5_board_fits_the_design_with_its_pll_making_the_system_clock() {
        let board = load("ulx3s");
        assert_eq!(board.family, Family::Ecp5);
        let p = adapt_params(&Params::default(), &board, false).unwrap();
        assert_eq!(p.video.color_bits, 4);
        assert_eq!(p.clock.system_hz, 90_000_000);
        assert_eq!(board.input_hz(&p), Some(25_000_000));
        assert_eq!(validate(&p, &board), Vec::<String>::new());
        // The configuration's system clock is what the PLL makes, if it can.
        let q = adapt_params(&Params::default(), &board, true).unwrap();
        assert_eq!(q.clock.system_hz, 100_000_000);
        assert_eq!(validate(&q, &board), Vec::<String>::new());
        let mut r = Params::default();
        r.clock.system_hz = 96_000_000; // 25 MHz x FB / CLKI: a PFD below 3.125 MHz
        let r = adapt_params(&r, &board, true).unwrap();
        let errors = validate(&r, &board).join("\n");
        assert!(
            errors.contains("clock.system_hz = 96000000")
                && errors.contains("camera.xclk_hz = 24000000")
                && errors.contains("on the ECP5 board"),
            "{errors}"
        );
        // Only primary clock pins take a clock: PCLK, not GR_PCLK or IO.
        assert!(Family::Ecp5.clock_capable("PCLK"));
        assert!(!Family::Ecp5.clock_capable("GR_PCLK"));
        assert!(!Family::Ecp5.clock_capable("IO"));
        let mut bad = board.clone();
        bad.pins.insert("cam_pclk".into(), "A9".into()); // gp2, GR_PCLK (and cam_data<0>'s)
        let errors = validate(&p, &bad).join("\n");
        assert!(
            errors.contains("clock `cam_pclk` is on pin A9, which is not clock capable"),
            "{errors}"
        );
        // The PLL's figure is the ECP5 board's; a Spartan-6 board has none.
        let mut odd = board.clone();
        odd.part = "LFE5U-99F".into();
        assert!(validate(&p, &odd)
            .join("\n")
            .contains("part `LFE5U-99F` is not an ECP5 part nextpnr-ecp5 knows"));
        let mut no_pll = board.clone();
        no_pll.system_clock_hz = None;
        assert!(validate(&p, &no_pll)
            .join("\n")
            .contains("an ecp5 board needs `system_clock_hz`"));
        let mut atlys = load("atlys");
        atlys.system_clock_hz = Some(100_000_000);
        let pa = adapt_params(&Params::default(), &load("atlys"), false).unwrap();
        assert!(validate(&pa, &atlys)
            .join("\n")
            .contains("`system_clock_hz` is for ECP5 boards"));
    }

    #[test]
    fn a_users_board_folder_is_searched_first_and_unknown_names_list_the_boards() {
        let dir = tempfile::tempdir().unwrap();
        let text = BUILTIN[0]
            .1
            .replace("name = \"atlys\"", "name = \"my-atlys\"");
        std::fs::write(dir.path().join("my-atlys.toml"), text).unwrap();
        let src = BoardSource {
            user_dir: Some(dir.path()),
        };
        // Its pin table is the built-in one (the folder has none).
        let b = src.load("my-atlys").unwrap();
        assert_eq!(b.name, "my-atlys");
        let p = adapt_params(&Params::default(), &b, false).unwrap();
        assert!(validate(&p, &b).is_empty());
        let err = src.load("zedboard").unwrap_err().to_string();
        assert!(
            err.contains("unknown board `zedboard`") && err.contains("atlys, my-atlys, nexys-a7"),
            "{err}"
        );
        let err = BoardSource::default()
            .load("zedboard")
            .unwrap_err()
            .to_string();
        assert!(err.contains("--boards DIR"), "{err}");
    }
}
