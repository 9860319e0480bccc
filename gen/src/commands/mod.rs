//! One file per subcommand; only the binary calls them.

pub mod build;
pub mod params_doc;
