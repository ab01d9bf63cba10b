//! Where results go: a file, written atomically (a temporary file in the
//! target's folder renamed into place, by `skyband_image`), or standard
//! output for `-o -` (CSV of `points` and `grid` only). Every output is
//! checked before any work: its extension, and that it is a new path or a
//! writable regular file and none of the run's inputs (by file identity).
//! The rules are in `docs/reliability.md`.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
pub use skyband_image::write_png_rgb8;
use skyband_image::{check_output, write_atomic};

/// The name that means standard output.
pub const STDOUT_NAME: &str = "-";
/// Longest file name most file systems take, bytes.
const MAX_FILE_NAME_BYTES: usize = 255;

/// Where a CSV result goes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Destination {
    Stdout,
    File(PathBuf),
}

impl Destination {
    /// `-o PATH` of a command that writes CSV: `-` or a `.csv` file name.
    pub fn csv(path: &Path) -> Result<Destination> {
        if path.as_os_str() == STDOUT_NAME {
            return Ok(Destination::Stdout);
        }
        require_extension(
            path,
            &["csv"],
            "a CSV file name (OUT.csv), or `-o -` for standard output",
        )?;
        Ok(Destination::File(path.to_path_buf()))
    }

    /// Checks the destination against the run's inputs (see [`check_file`]).
    pub fn check(&self, inputs: &[PathBuf]) -> Result<()> {
        match self {
            Destination::Stdout => Ok(()),
            Destination::File(p) => check_file(p, inputs),
        }
    }

    /// Writes `bytes` (to standard output in one piece, or atomically).
    pub fn write(&self, bytes: &[u8]) -> Result<()> {
        match self {
            Destination::Stdout => {
                let mut out = std::io::stdout().lock();
                out.write_all(bytes)
                    .and_then(|()| out.flush())
                    .context("cannot write to standard output")
            }
            Destination::File(p) => Ok(write_atomic(p, bytes)?),
        }
    }

    /// How messages name it.
    pub fn describe(&self) -> String {
        match self {
            Destination::Stdout => "standard output".into(),
            Destination::File(p) => p.display().to_string(),
        }
    }
}

/// Refuses `-o -` for a command that writes images.
pub fn refuse_stdout(path: &Path, what: &str) -> Result<()> {
    if path.as_os_str() == STDOUT_NAME {
        bail!("-o -: {what} is written to a file only (standard output is for the CSV of `points` and `grid`)");
    }
    Ok(())
}

/// Checks an output file: a usable name, a new path or a writable regular
/// file (see `skyband_image::target`), none of `inputs`.
pub fn check_file(path: &Path, inputs: &[PathBuf]) -> Result<()> {
    if let Some(name) = path.file_name() {
        if name.len() > MAX_FILE_NAME_BYTES {
            bail!(
                "{}: the file name is {} bytes long, more than the {MAX_FILE_NAME_BYTES} a file system takes",
                path.display(),
                name.len()
            );
        }
    }
    check_output(path, inputs)?;
    Ok(())
}

/// Refuses a file name whose extension is none of `allowed` (lower case).
pub fn require_extension(path: &Path, allowed: &[&str], expected: &str) -> Result<()> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext {
        Some(e) if allowed.contains(&e.as_str()) => Ok(()),
        _ => bail!("{}: expected {expected}", path.display()),
    }
}

/// The file beside `output` named by its stem and `suffix` (`out.csv`,
/// `.json` → `out.json`).
pub fn sibling(output: &Path, suffix: &str) -> PathBuf {
    let stem = output
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "grid".into());
    output.with_file_name(format!("{stem}{suffix}"))
}

/// A grid name made safe for a file name.
pub fn safe_name(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}
