//! The golden model's and the blocks' tests, one test binary: each file
//! below is a module (one block or concern each), built and linked once
//! rather than 22 times.

mod accuracy;
mod arith;
mod binarize;
mod bring_up;
mod camera_capture;
mod dvi_out;
mod extract;
mod fiht2;
mod fiht2_error;
mod fly;
mod front_half;
mod hough_bank;
mod otsu;
mod overlay;
mod rc_pwm;
mod realtime;
mod rendered;
mod shape;
mod tmds;
mod top;
mod video_sync;
mod yaw_control;
