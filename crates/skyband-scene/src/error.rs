//! [`SceneFileError`]: everything that can be wrong with a scene file, each
//! naming the file, the 1-based line and the key path it is about.

use std::fmt;
use std::path::{Path, PathBuf};

use skyband::sky::SkyError;
use skyband::SceneError;

/// An error in a scene file or in a file it refers to.
///
/// Every variant names the scene file (as it was given, see
/// [`SceneFileError::file`]); all but [`Read`](Self::Read) and
/// [`Empty`](Self::Empty) also name a 1-based line of it and the dotted key
/// path of the entry concerned (`sky.model`, `materials.wall.reflectance`,
/// `mesh[1].file`). Errors inside an OBJ file also name that file and, where
/// there is one, its line. The `Display` form starts with `FILE:LINE: KEY:`,
/// the way compilers report errors, e.g.
///
/// ```text
/// room.toml:12: sky.model: unknown sky model "cie-foggy" (expected one of: uniform, cie-overcast, cie-clear, cie-general, blend, perez)
/// ```
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SceneFileError {
    /// The scene file could not be read (it does not exist, is unreadable,
    /// or is not UTF-8).
    #[error("{}: cannot read scene file: {source}", path.display())]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },

    /// A `SKYBAND_MAX_*` environment variable does not hold a limit
    /// (see [`crate::limits`]).
    #[error("{}: {source}", path.display())]
    Limits {
        path: PathBuf,
        #[source]
        source: crate::limits::LimitError,
    },

    /// The scene file holds no tables or keys at all (whitespace and comments only).
    #[error("{}: empty scene file (a scene needs at least a [sky] table)", path.display())]
    Empty { path: PathBuf },

    /// The file is not valid TOML. `key` is the key path where the parser
    /// stopped, when it can be told.
    #[error("{}:{line}:{column}: {}malformed TOML: {message}", file.display(), KeyPrefix(key.as_deref()))]
    Syntax {
        file: PathBuf,
        line: usize,
        column: usize,
        key: Option<String>,
        message: String,
    },

    /// The file is valid TOML but breaks the schema: an unknown key, a value
    /// of the wrong type, a missing or out-of-range value, an unknown
    /// material or sky model, contradictory keys.
    #[error("{}:{line}: {key}: {message}", file.display())]
    Invalid {
        file: PathBuf,
        line: usize,
        key: String,
        message: String,
    },

    /// A `[[mesh]]` refers to a geometry file (OBJ, Radiance, glTF, HBJSON)
    /// that cannot be read. `obj` is the resolved path (relative paths are
    /// taken from the scene file's folder); `format` names its kind (`OBJ`).
    #[error("{}:{line}: {key}: cannot read {format} file {}: {source}", file.display(), obj.display())]
    ObjRead {
        file: PathBuf,
        line: usize,
        key: String,
        obj: PathBuf,
        format: &'static str,
        #[source]
        source: std::io::Error,
    },

    /// Something is wrong inside a geometry file (OBJ, Radiance, glTF,
    /// HBJSON): a malformed or non-finite vertex, a bad face index, a
    /// material name that neither the scene nor the file defines, faces
    /// without a material and no default material, an unsupported
    /// construct. `obj_line` is the file's 1-based line (text formats; JSON
    /// formats name a path such as `meshes[0].primitives[1]` in the
    /// message); `line` and `key` locate the `[[mesh]]` entry in the scene
    /// file.
    #[error("{}{}: {message} ({key} at {}:{line})", obj.display(), LineSuffix(*obj_line), file.display())]
    Obj {
        file: PathBuf,
        line: usize,
        key: String,
        obj: PathBuf,
        obj_line: Option<usize>,
        message: String,
    },

    /// The engine refused the sky; `line` is that of the `[sky]` table.
    #[error("{}:{line}: {key}: {source}", file.display())]
    Sky {
        file: PathBuf,
        line: usize,
        key: String,
        #[source]
        source: SkyError,
    },

    /// The engine refused the scene. `line` and `key` locate the table the
    /// error is about (the `[[mesh]]`, `[[polygon]]` or `[[box]]` of a bad
    /// triangle, `[ground]`), where it can be told.
    #[error("{}{}: {}{source}", file.display(), LineSuffix(*line), KeyPrefix(key.as_deref()))]
    Engine {
        file: PathBuf,
        line: Option<usize>,
        key: Option<String>,
        #[source]
        source: SceneError,
    },
}

impl SceneFileError {
    /// The scene file the error is about, as it was given.
    pub fn file(&self) -> &Path {
        match self {
            Self::Read { path, .. } | Self::Empty { path } | Self::Limits { path, .. } => path,
            Self::Syntax { file, .. }
            | Self::Invalid { file, .. }
            | Self::ObjRead { file, .. }
            | Self::Obj { file, .. }
            | Self::Sky { file, .. }
            | Self::Engine { file, .. } => file,
        }
    }

    /// The 1-based line of the scene file, where there is one.
    pub fn line(&self) -> Option<usize> {
        match self {
            Self::Read { .. } | Self::Empty { .. } | Self::Limits { .. } => None,
            Self::Syntax { line, .. }
            | Self::Invalid { line, .. }
            | Self::ObjRead { line, .. }
            | Self::Obj { line, .. }
            | Self::Sky { line, .. } => Some(*line),
            Self::Engine { line, .. } => *line,
        }
    }

    /// The dotted key path (`mesh[1].file`), where there is one.
    pub fn key(&self) -> Option<&str> {
        match self {
            Self::Read { .. } | Self::Empty { .. } | Self::Limits { .. } => None,
            Self::Syntax { key, .. } | Self::Engine { key, .. } => key.as_deref(),
            Self::Invalid { key, .. }
            | Self::ObjRead { key, .. }
            | Self::Obj { key, .. }
            | Self::Sky { key, .. } => Some(key),
        }
    }

    /// The OBJ file concerned (resolved path), for errors about one.
    pub fn obj_file(&self) -> Option<&Path> {
        match self {
            Self::ObjRead { obj, .. } | Self::Obj { obj, .. } => Some(obj),
            _ => None,
        }
    }

    /// The 1-based line of the OBJ file, for errors inside one.
    pub fn obj_line(&self) -> Option<usize> {
        match self {
            Self::Obj { obj_line, .. } => *obj_line,
            _ => None,
        }
    }
}

/// Formats `:LINE` or nothing.
struct LineSuffix(Option<usize>);

impl fmt::Display for LineSuffix {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(line) => write!(f, ":{line}"),
            None => Ok(()),
        }
    }
}

/// Formats `KEY: ` or nothing.
struct KeyPrefix<'a>(Option<&'a str>);

impl fmt::Display for KeyPrefix<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(key) => write!(f, "{key}: "),
            None => Ok(()),
        }
    }
}
