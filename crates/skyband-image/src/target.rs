//! Where an output file may go (see `docs/reliability.md`).
//!
//! skyband writes a result only to a *new path* or over an existing
//! *regular file* that it may write. It refuses, before any work and again
//! just before the rename:
//!
//! * directories, devices (character and block), FIFOs and sockets;
//! * an existing file that is read-only (no write permission bit, or one the
//!   process may not open for writing): it stays as it was, never replaced;
//! * a path that is an input of the same run (the scene, its meshes, its
//!   points files, a weather file), compared by file identity (device and
//!   inode on Unix), so `./scene.toml`, `../x/scene.toml` and a hard or
//!   symbolic link to it are all the same file;
//! * a symbolic link that points nowhere.
//!
//! A symbolic link to a regular file is *followed*: the file it points to is
//! replaced (through a temporary file in that file's folder), the link
//! stays a link. The checks then apply to the file it points to.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use crate::ImageError;

/// Why an output path is refused.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Refusal {
    Directory,
    /// A character or block device.
    Device,
    Fifo,
    Socket,
    /// An existing file without write permission.
    ReadOnly,
    /// The output is this input of the run (the path as given).
    Input(PathBuf),
    /// A symbolic link whose target does not exist.
    DanglingLink,
}

impl std::fmt::Display for Refusal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        const REGULAR: &str = "skyband writes regular files only";
        match self {
            Self::Directory => write!(f, "it is a directory"),
            Self::Device => write!(f, "it is a device ({REGULAR})"),
            Self::Fifo => write!(
                f,
                "it is a FIFO ({REGULAR}; `-o -` writes CSV to standard output)"
            ),
            Self::Socket => write!(f, "it is a socket ({REGULAR})"),
            Self::ReadOnly => write!(
                f,
                "the file exists and is read-only (it is left as it is; remove it or make it writable)"
            ),
            Self::Input(input) => write!(
                f,
                "it is an input of this run ({}); write the result to another file",
                input.display()
            ),
            Self::DanglingLink => write!(f, "it is a symbolic link to a file that does not exist"),
        }
    }
}

/// A file's identity: device and inode on Unix, the canonical path elsewhere.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FileId(Identity);

#[cfg(unix)]
type Identity = (u64, u64);
#[cfg(not(unix))]
type Identity = PathBuf;

impl FileId {
    /// The identity of the existing file at `path` (links followed).
    pub fn of(path: &Path) -> io::Result<FileId> {
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            let m = fs::metadata(path)?;
            Ok(FileId((m.dev(), m.ino())))
        }
        #[cfg(not(unix))]
        {
            Ok(FileId(fs::canonicalize(path)?))
        }
    }
}

/// Checks that `path` may be written, and that it is none of `inputs`
/// (inputs that no longer exist are skipped). Returns the file to replace:
/// `path` itself, or the file a symbolic link at `path` points to. A new
/// path whose folder is missing (or not a folder) is
/// [`ImageError::Create`] with the system's error.
pub fn check_output(path: &Path, inputs: &[PathBuf]) -> Result<PathBuf, ImageError> {
    let refuse = |reason: Refusal| ImageError::Refused {
        path: path.to_path_buf(),
        reason,
    };
    let meta = match fs::symlink_metadata(path) {
        Ok(m) => m,
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            return match fs::read_dir(folder_of(path)) {
                Ok(_) => Ok(path.to_path_buf()),
                Err(source) => Err(ImageError::Create {
                    path: path.to_path_buf(),
                    source,
                }),
            };
        }
        Err(source) => {
            return Err(ImageError::Create {
                path: path.to_path_buf(),
                source,
            })
        }
    };
    let (target, meta) = if meta.file_type().is_symlink() {
        match (fs::canonicalize(path), fs::metadata(path)) {
            (Ok(t), Ok(m)) => (t, m),
            _ => return Err(refuse(Refusal::DanglingLink)),
        }
    } else {
        (path.to_path_buf(), meta)
    };
    if let Some(r) = kind_refusal(&meta) {
        return Err(refuse(r));
    }
    let id = FileId::of(&target).map_err(|source| ImageError::Create {
        path: path.to_path_buf(),
        source,
    })?;
    for input in inputs {
        if FileId::of(input).is_ok_and(|i| i == id) {
            return Err(refuse(Refusal::Input(input.clone())));
        }
    }
    if meta.permissions().readonly() || is_unwritable(&target) {
        return Err(refuse(Refusal::ReadOnly));
    }
    Ok(target)
}

/// The refusal for a file that is not a regular file.
fn kind_refusal(meta: &fs::Metadata) -> Option<Refusal> {
    let t = meta.file_type();
    if t.is_file() {
        return None;
    }
    if t.is_dir() {
        return Some(Refusal::Directory);
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return Some(Refusal::Fifo);
        }
        if t.is_socket() {
            return Some(Refusal::Socket);
        }
    }
    Some(Refusal::Device)
}

/// True when the existing regular file cannot be opened for writing (the
/// file is opened without truncation and closed again, so it is unchanged).
fn is_unwritable(path: &Path) -> bool {
    fs::OpenOptions::new()
        .write(true)
        .open(path)
        .is_err_and(|e| e.kind() == io::ErrorKind::PermissionDenied)
}

/// The folder `path` is in (`.` for a bare file name).
pub fn folder_of(path: &Path) -> PathBuf {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .to_path_buf()
}
