//! perch's golden software model, scene synthesis, and the harnesses that
//! check the hardware against the model.

pub mod accuracy;
pub mod chessboard;
pub mod configs;
pub mod expect;
pub mod faults;
pub mod fly;
pub mod frame;
pub mod harness;
pub mod lensed;
pub mod model;
pub mod rendered;
pub mod scene;
pub mod stimulus;
pub mod telemetry;
pub mod video;

pub use frame::{Frame, FrameError};
