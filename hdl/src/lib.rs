//! perch hardware, described in rust-hdl, and the parameters it is built from.

pub mod add_suppress;
pub mod arith;
pub mod binarize;
pub mod camera_capture;
pub mod camera_setup;
pub mod dvi_out;
pub mod extract;
pub mod fiht2;
pub mod frame_store;
pub mod front_half;
pub mod hough_bank;
pub mod layout;
pub mod lens_marks;
pub mod otsu;
pub mod overlay;
pub mod painter;
pub mod params;
pub mod pipeline_slice;
pub mod rc_pwm;
pub mod shape;
pub mod telemetry;
pub mod tmds;
pub mod top;
pub mod undistort;
pub mod video_out;
pub mod video_sync;
pub mod yaw_control;

pub use layout::*;
pub use params::{
    ConfigError, Controller, LensGrid, LensModel, LensParams, Params, ThresholdMode, YuvOrder,
};
