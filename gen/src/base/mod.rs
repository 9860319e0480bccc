//! The floor everything stands on: the one runner of external programs
//! (`tools`), the configuration file (`config`), an OpenCV calibration
//! file (`opencv`) and `perch_top`'s ports (`ports`).

pub mod config;
pub mod files;
pub mod opencv;
pub mod ports;
pub mod tools;
