//! One file per subcommand; only the binary calls them.

pub mod accuracy;
pub mod build;
pub mod calibrate;
pub mod config;
pub mod detect;
pub mod fly;
pub mod gen;
pub mod program;
pub mod prove;
pub mod report;
pub mod scene;
pub mod sim;
pub mod telemetry;
pub mod testbench;
pub mod timing;
