//! perch's integration tests, one test binary: each file below is a module
//! (one concern each), and `common` their shared helpers, compiled once
//! (a binary per file compiled the helpers into each, about 45 s apiece).

mod common;

mod any_config;
mod any_image;
mod board_top;
mod bringup;
mod build;
mod calibrate;
mod cli;
mod cocotb;
mod cosim;
mod dvi_phy;
mod faults;
mod fly;
mod fusesoc;
mod generate;
mod layers;
mod lens;
mod netlist;
mod program;
mod prove;
mod report;
mod timing;
mod top_icarus;
mod video;
