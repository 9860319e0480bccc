//! The configuration file a command is given: the parameters, validated, and
//! which keys the file set (a board supplies what the file leaves out).

use anyhow::{Context, Result};
use perch_hdl::Params;
use std::path::Path;

#[derive(Debug, Clone)]
pub struct Config {
    pub params: Params,
    /// The file sets `[clock] system_hz` (otherwise a board's clock does).
    pub sets_system_hz: bool,
}

/// Load and validate `path`, or the defaults.
pub fn load(path: Option<&Path>) -> Result<Config> {
    let Some(path) = path else {
        return Ok(Config {
            params: Params::default(),
            sets_system_hz: false,
        });
    };
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read config {}", path.display()))?;
    let params =
        Params::from_toml(&text).with_context(|| format!("invalid config {}", path.display()))?;
    // It parsed as `Params`, so it is a TOML table.
    let table: toml::Table = toml::from_str(&text).unwrap_or_default();
    let sets_system_hz = table
        .get("clock")
        .and_then(|c| c.get("system_hz"))
        .is_some();
    Ok(Config {
        params,
        sets_system_hz,
    })
}

/// The parameters alone, for commands without a board.
pub fn load_params(path: Option<&Path>) -> Result<Params> {
    Ok(load(path)?.params)
}
