//! The ports of `perch_top`, declared once. The wrapper, the UCF and XDC
//! writers, the board validation, the testbench's DUT and the tests all read
//! this list.

use perch_hdl::Params;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dir {
    Input,
    Output,
}

impl Dir {
    pub fn verilog(self) -> &'static str {
        match self {
            Dir::Input => "input",
            Dir::Output => "output",
        }
    }
}

/// Which clock a clock port carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClockKind {
    /// The system clock: sets `clock.system_hz`.
    System,
    /// The camera's pixel clock.
    Camera,
}

/// Ports are grouped by what they connect to (one line of the core's
/// instantiation per group).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    System,
    Camera,
    FlightLink,
    Status,
    Telemetry,
    Video,
}

/// Where a port's signal comes from in the wrapper.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// The core's port of the same width (or cut: `core_width`).
    Core,
    /// Open drain: the core says "pull low" on `core`; the pin is 0 or Z
    /// and needs a pull-up (the UCF/XDC ask for the FPGA's).
    OpenDrain,
    /// The camera clock made by `perch_xclk` (the family's clock primitive).
    Xclk,
    /// The DVI output's lanes (`video.dvi`): the core's TMDS symbols through
    /// the board top's serializer, each pin a differential pair's true side.
    Dvi,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Port {
    /// The name on the board (`perch_top`).
    pub name: &'static str,
    /// The name on rust-hdl's core (`perch_core`).
    pub core: &'static str,
    pub dir: Dir,
    pub width: usize,
    /// The core's width, when the board wires fewer bits (the top bits).
    pub core_width: usize,
    pub clock: Option<ClockKind>,
    pub group: Group,
    pub source: Source,
}

impl Port {
    /// Every bit as the UCF (and board files) name it: `name`, `name<3>`.
    pub fn bits(&self) -> Vec<String> {
        self.bits_of(self.width)
    }

    /// Every bit a board may wire for the port, up to the core's width (a
    /// configuration may use fewer: an 8-bit camera, fewer colour bits).
    pub fn wirable_bits(&self) -> Vec<String> {
        self.bits_of(self.width.max(self.core_width))
    }

    fn bits_of(&self, n: usize) -> Vec<String> {
        if n == 1 {
            vec![self.name.to_string()]
        } else {
            (0..n).map(|i| format!("{}<{i}>", self.name)).collect()
        }
    }

    /// The Verilog declaration's range, `[9:0] ` or nothing for one bit.
    pub fn range(&self) -> String {
        range(self.width)
    }
}

/// A declaration's range for `width` bits: `[9:0] `, or nothing for one bit.
pub fn range(width: usize) -> String {
    if width == 1 {
        String::new()
    } else {
        format!("[{}:0] ", width - 1)
    }
}

/// The ports of `perch_top` for these parameters (video channels are
/// `video.color_bits` wide, the camera data `frame.data_bits`).
pub fn ports(params: &Params) -> Vec<Port> {
    let c = params.video.color_bits as usize;
    let port = |name, core, dir, width, group| Port {
        name,
        core,
        dir,
        width,
        core_width: width,
        clock: None,
        group,
        source: Source::Core,
    };
    let open_drain = |name, core| Port {
        source: Source::OpenDrain,
        ..port(name, core, Dir::Output, 1, Group::Camera)
    };
    let clock = |name, core, kind, group| Port {
        clock: Some(kind),
        ..port(name, core, Dir::Input, 1, group)
    };
    let video = |name| Port {
        core_width: 8,
        ..port(name, name, Dir::Output, c, Group::Video)
    };
    use Dir::{Input, Output};
    let mut list = vec![
        clock("clk", "clock", ClockKind::System, Group::System),
        port("reset_n", "reset_n", Input, 1, Group::System),
        clock("cam_pclk", "cam_pclk", ClockKind::Camera, Group::Camera),
        port("cam_href", "cam_href", Input, 1, Group::Camera),
        port("cam_vsync", "cam_vsync", Input, 1, Group::Camera),
        Port {
            core_width: 10,
            ..port(
                "cam_data",
                "cam_data",
                Input,
                params.frame.data_bits as usize,
                Group::Camera,
            )
        },
        Port {
            source: Source::Xclk,
            ..port("cam_xclk", "", Output, 1, Group::Camera)
        },
        port("cam_reset_n", "cam_reset_n", Output, 1, Group::Camera),
        port("cam_pwdn", "cam_pwdn", Output, 1, Group::Camera),
        open_drain("cam_sioc", "cam_sioc_low"),
        open_drain("cam_siod", "cam_siod_low"),
        port("rc_yaw", "rc_yaw", Input, 1, Group::FlightLink),
        port("rc_trigger", "rc_trigger", Input, 1, Group::FlightLink),
        port("pwm_yaw", "pwm_yaw", Output, 1, Group::FlightLink),
        port("led_auto", "led_auto", Output, 1, Group::Status),
        port("led_found", "led_found", Output, 1, Group::Status),
        port("led_error", "led_error", Output, 1, Group::Status),
        port("led_refused", "led_refused", Output, 1, Group::Status),
        port("uart_tx", "uart_tx", Output, 1, Group::Telemetry),
        video("vid_r"),
        video("vid_g"),
        video("vid_b"),
        port("vid_de", "vid_de", Output, 1, Group::Video),
        port("vid_hsync", "vid_hsync", Output, 1, Group::Video),
        port("vid_vsync", "vid_vsync", Output, 1, Group::Video),
    ];
    if params.video.dvi {
        // Blue, green, red, clock: the order of the board files' gpdi_dp.
        list.push(Port {
            source: Source::Dvi,
            ..port(DVI_PORT, "", Output, DVI_CLOCK_LANE + 1, Group::Video)
        });
    }
    list
}

/// The DVI output's port (`video.dvi`).
pub const DVI_PORT: &str = "gpdi_dp";
/// The DVI port's clock lane, above the data lanes (blue at 0: the lane
/// that carries the syncs).
pub const DVI_CLOCK_LANE: usize = 3;

/// The camera's inputs timed against PCLK (data, HREF, VSYNC).
pub fn camera_inputs(params: &Params) -> Vec<Port> {
    ports(params)
        .into_iter()
        .filter(|p| p.group == Group::Camera && p.dir == Dir::Input && p.clock.is_none())
        .collect()
}

/// Every bit of every port, as the UCF and board files name them.
pub fn port_bits(params: &Params) -> Vec<String> {
    ports(params).iter().flat_map(Port::bits).collect()
}

/// The port that carries `kind` of clock.
pub fn clock_port(params: &Params, kind: ClockKind) -> Port {
    ports(params)
        .into_iter()
        .find(|p| p.clock == Some(kind))
        .expect("perch_top has both clocks")
}

/// A testbench's nets for `perch_top` (regs for the inputs, starting at 0;
/// wires for the outputs; each named like its port) and the instance `dut`.
pub fn testbench_dut(params: &Params) -> String {
    let ports = ports(params);
    let mut out = String::new();
    for p in &ports {
        match p.dir {
            Dir::Input => out += &format!("  reg {}{} = {}'h0;\n", p.range(), p.name, p.width),
            // An open-drain pin has its pull-up on the board.
            Dir::Output if p.source == Source::OpenDrain => {
                out += &format!("  tri1 {}{};\n", p.range(), p.name)
            }
            Dir::Output => out += &format!("  wire {}{};\n", p.range(), p.name),
        }
    }
    let conns: Vec<String> = ports
        .iter()
        .map(|p| format!(".{n}({n})", n = p.name))
        .collect();
    out += &format!("  perch_top dut({});\n", conns.join(", "));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bits_follow_the_colour_depth_and_the_ucf_naming() {
        let mut p = Params::default();
        p.video.color_bits = 4;
        let bits = port_bits(&p);
        assert!(bits.contains(&"cam_data<9>".to_string()));
        assert!(bits.contains(&"vid_r<3>".to_string()));
        assert!(!bits.contains(&"vid_r<4>".to_string()));
        assert_eq!(bits.iter().filter(|b| b.starts_with("vid_")).count(), 15);
        p.frame.data_bits = 8;
        assert!(!port_bits(&p).contains(&"cam_data<8>".to_string()));
        assert_eq!(clock_port(&p, ClockKind::System).name, "clk");
        assert_eq!(clock_port(&p, ClockKind::Camera).name, "cam_pclk");
    }
}
