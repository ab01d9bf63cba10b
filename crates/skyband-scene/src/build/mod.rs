//! From the TOML text to a [`LoadedScene`]: parse, deserialise, check every
//! value against its range, read geometry files, and build the engine scene.
//!
//! One module per scene table, mirroring [`crate::schema`]: `sky`, `sun`,
//! `site`, `materials`, `mesh`, `polygon`, `cuboid` (`[[box]]`), `grid`,
//! `camera`, `render`, `settings`; `scene` puts them together and `values`
//! holds the checks every table uses (numbers in range, points, messages
//! with their line).

mod annual;
mod camera;
mod cuboid;
mod grid;
mod ground;
mod materials;
mod mesh;
mod orientation;
mod polygon;
mod render;
mod scene;
mod settings;
mod site;
mod sizes;
mod sky;
mod sun;
mod values;
mod views;

use std::path::Path;

use serde::Deserialize;
use toml::de::{DeTable, Deserializer};

use crate::error::SceneFileError;
use crate::limits::LoadGuard;
use crate::locate::{key_path_at, line_col, line_of};
use crate::schema::SceneFile;
use crate::{LoadOptions, LoadedScene};

pub(crate) fn parse(
    text: &str,
    file: &Path,
    base_dir: &Path,
    options: &LoadOptions,
) -> Result<LoadedScene, SceneFileError> {
    // A byte-order mark is on line 1 and shifts no line number.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let root = DeTable::parse(text).map_err(|e| syntax_error(text, file, &e))?;
    if root.get_ref().is_empty() {
        return Err(SceneFileError::Empty {
            path: file.to_path_buf(),
        });
    }
    let scene_file = SceneFile::deserialize(Deserializer::from(root.clone())).map_err(|e| {
        let offset = e.span().map_or(0, |s| s.start);
        SceneFileError::Invalid {
            file: file.to_path_buf(),
            line: line_of(text, offset),
            key: key_path_at(root.get_ref(), offset).unwrap_or_else(|| "(top level)".to_owned()),
            message: schema_message(e.message()),
        }
    })?;
    let mut ctx = Ctx {
        text,
        file,
        base_dir,
        warnings: Vec::new(),
        guard: LoadGuard::new(options.limits),
        options: *options,
    };
    ctx.scene(&scene_file)
}

fn syntax_error(text: &str, file: &Path, e: &toml::de::Error) -> SceneFileError {
    let offset = e.span().map_or(0, |s| s.start);
    let (line, column) = line_col(text, offset);
    // Parse again with recovery to name the key where the parser stopped.
    let (partial, _) = DeTable::parse_recoverable(text);
    SceneFileError::Syntax {
        file: file.to_path_buf(),
        line,
        column,
        key: key_path_at(partial.get_ref(), offset),
        message: e.message().to_owned(),
    }
}

/// serde says "field"; a scene file has keys.
fn schema_message(message: &str) -> String {
    if let Some(rest) = message.strip_prefix("unknown field") {
        format!("unknown key{rest}")
    } else if let Some(rest) = message.strip_prefix("missing field") {
        format!("missing key{rest}")
    } else {
        message.to_owned()
    }
}

/// The state of one load: the scene file's text (for line numbers), its
/// name, the folder relative paths start from, and the warnings so far.
struct Ctx<'a> {
    text: &'a str,
    file: &'a Path,
    base_dir: &'a Path,
    warnings: Vec<String>,
    /// Files read and sizes asked for, against the limits (`crate::limits`).
    guard: LoadGuard,
    options: LoadOptions,
}

type Result<T, E = SceneFileError> = std::result::Result<T, E>;
