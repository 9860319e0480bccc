//! Writing what perch generates.

use anyhow::{Context, Result};
use std::path::Path;

/// Write `files` into `dir` (created if need be), shell scripts executable;
/// each file named on standard error as `who: wrote PATH`.
pub fn write_files<S: AsRef<str>>(dir: &Path, files: &[(S, String)], who: &str) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    for (name, text) in files {
        let path = dir.join(name.as_ref());
        std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
        #[cfg(unix)]
        if name.as_ref().ends_with(".sh") {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755))?;
        }
        eprintln!("{who}: wrote {}", path.display());
    }
    Ok(())
}
