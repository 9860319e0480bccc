//! At the bench: the model's detection records (`golden`), clips,
//! rendered scenes' accuracy, the chip's telemetry and the plots.

pub mod accuracy;
pub mod calibrate;
pub mod clips;
pub mod plot;
pub mod record;
pub mod telemetry;
