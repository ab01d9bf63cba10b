//! Helpers shared by the command-line tests.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `skyband` binary under test with `args`.
pub fn skyband(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_skyband"))
        .args(args)
        .output()
        .expect("run skyband")
}

/// The repository's root folder.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}
