//! Limits on what a scene and its files may ask for, checked before the
//! memory is allocated (see `docs/reliability.md`).
//!
//! A scene can pass every range check and still ask for more than a
//! computer has: a 65535 × 65535 camera is 4.3 billion pixels, a grid of
//! spacing 1e-9 m has 10¹⁸ points, `/dev/zero` given as a mesh never ends.
//! Each such size is estimated from the scene before anything is built and
//! refused above a named limit, with a message that gives the size, the
//! limit and the environment variable that raises it:
//!
//! | limit | default | environment variable |
//! |---|---|---|
//! | bytes of one input file (scene, OBJ, points CSV) | 256 MiB | `SKYBAND_MAX_INPUT_BYTES` |
//! | triangles of a scene | 10 000 000 | `SKYBAND_MAX_TRIANGLES` |
//! | calculation points (a scene's grids; a points file) | 10 000 000 | `SKYBAND_MAX_POINTS` |
//! | pixels of an image | 33 177 600 (7680 × 4320) | `SKYBAND_MAX_PIXELS` |
//! | interreflection base cells (explicit `patch_size`) | 1 000 000 | `SKYBAND_MAX_PATCHES` |

use std::cell::{Cell, RefCell};
use std::io::{self, Read};
use std::path::{Path, PathBuf};

/// One named limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limit {
    /// What is counted, plural ("triangles").
    pub what: &'static str,
    /// The environment variable that sets it.
    pub variable: &'static str,
    pub default: u64,
}

/// Bytes of one input file. 256 MiB holds an OBJ of about five million
/// triangles; reading that much takes a fraction of a second, so a device
/// such as `/dev/zero` fails fast.
pub const INPUT_BYTES: Limit = Limit {
    what: "bytes",
    variable: "SKYBAND_MAX_INPUT_BYTES",
    default: 256 << 20,
};
/// Triangles of a scene (its BVH takes of the order of 200 bytes each).
pub const TRIANGLES: Limit = Limit {
    what: "triangles",
    variable: "SKYBAND_MAX_TRIANGLES",
    default: 10_000_000,
};
/// Calculation points: all `[[grid]]`s of a scene together, or the rows of
/// a points file.
pub const POINTS: Limit = Limit {
    what: "points",
    variable: "SKYBAND_MAX_POINTS",
    default: 10_000_000,
};
/// Pixels of an image (the 8K UHD size, 7680 × 4320).
pub const PIXELS: Limit = Limit {
    what: "pixels",
    variable: "SKYBAND_MAX_PIXELS",
    default: 7680 * 4320,
};
/// Base cells of the interreflection elements when `[settings] patch_size`
/// is given (estimated per triangle as in `skyband::radiosity::patches`:
/// ⌈longest edge / (2 · patch size)⌉², at most 64² per triangle).
pub const PATCHES: Limit = Limit {
    what: "interreflection base cells",
    variable: "SKYBAND_MAX_PATCHES",
    default: 1_000_000,
};

/// Every limit, in the order of the table above.
pub const ALL: [Limit; 5] = [INPUT_BYTES, TRIANGLES, POINTS, PIXELS, PATCHES];

/// Most base cells along an element's side (as `skyband::radiosity`).
const MAX_CELLS_PER_SIDE: f64 = 64.0;

/// The limits in force.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    pub input_bytes: u64,
    pub triangles: u64,
    pub points: u64,
    pub pixels: u64,
    pub patches: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            input_bytes: INPUT_BYTES.default,
            triangles: TRIANGLES.default,
            points: POINTS.default,
            pixels: PIXELS.default,
            patches: PATCHES.default,
        }
    }
}

/// An environment variable that does not hold a limit.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("environment variable {variable}={value:?} is not a whole number ≥ 1")]
pub struct LimitError {
    pub variable: &'static str,
    pub value: String,
}

impl Limits {
    /// The defaults, with any `SKYBAND_MAX_*` variable set in the environment.
    pub fn from_env() -> Result<Limits, LimitError> {
        Self::from_lookup(|name| std::env::var(name).ok())
    }

    /// As [`Self::from_env`], with the variables looked up by `get`.
    pub fn from_lookup(get: impl Fn(&str) -> Option<String>) -> Result<Limits, LimitError> {
        let value = |l: Limit| -> Result<u64, LimitError> {
            let Some(text) = get(l.variable) else {
                return Ok(l.default);
            };
            let digits: String = text.trim().chars().filter(|&c| c != '_').collect();
            match digits.parse::<u64>() {
                Ok(v) if v >= 1 => Ok(v),
                _ => Err(LimitError {
                    variable: l.variable,
                    value: crate::echo::shorten(&text),
                }),
            }
        };
        Ok(Limits {
            input_bytes: value(INPUT_BYTES)?,
            triangles: value(TRIANGLES)?,
            points: value(POINTS)?,
            pixels: value(PIXELS)?,
            patches: value(PATCHES)?,
        })
    }

    /// The value in force of the limit `l` (one of [`ALL`]).
    pub fn value(&self, l: Limit) -> u64 {
        [
            self.input_bytes,
            self.triangles,
            self.points,
            self.pixels,
            self.patches,
        ][ALL.iter().position(|&k| k == l).unwrap_or(0)]
    }

    /// `Ok` when `size` (of `what`, e.g. "the image has") is within `l`;
    /// else the message that says the size, the limit and how to raise it.
    pub fn check(&self, l: Limit, size: f64, what: &str) -> Result<(), String> {
        let limit = self.value(l);
        if size <= limit as f64 {
            Ok(())
        } else {
            Err(over_message(l, limit, size, what))
        }
    }

    /// Refuses an image of `width` × `height` over the pixel limit; `what`
    /// names what set the size (the options, the keys).
    pub fn check_pixels(&self, width: u32, height: u32, what: &str) -> Result<(), String> {
        self.check(
            PIXELS,
            width as f64 * height as f64,
            &format!("{what}: the image of {width} × {height} has"),
        )
    }

    /// Reads the file at `path`, refusing one of more than
    /// [`Limits::input_bytes`] (the size of a regular file is checked before
    /// reading; a device or pipe is read up to the limit and then refused).
    pub fn read_file(&self, path: &Path) -> io::Result<Vec<u8>> {
        let file = std::fs::File::open(path)?;
        let meta = file.metadata()?;
        if meta.is_dir() {
            return Err(io::Error::other("it is a directory"));
        }
        let limit = self.input_bytes;
        let too_large = |size: f64| {
            io::Error::new(
                io::ErrorKind::FileTooLarge,
                over_message(INPUT_BYTES, limit, size, "the file has"),
            )
        };
        if meta.is_file() && meta.len() > limit {
            return Err(too_large(meta.len() as f64));
        }
        let capacity = if meta.is_file() { meta.len() } else { 0 };
        let mut bytes = Vec::with_capacity(capacity.min(limit) as usize);
        file.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
        if bytes.len() as u64 > limit {
            return Err(io::Error::new(
                io::ErrorKind::FileTooLarge,
                over_message(INPUT_BYTES, limit, f64::INFINITY, "the file has"),
            ));
        }
        Ok(bytes)
    }

    /// [`Self::read_file`], as UTF-8 text.
    pub fn read_text(&self, path: &Path) -> io::Result<String> {
        let bytes = self.read_file(path)?;
        String::from_utf8(bytes)
            .map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e.utf8_error()))
    }
}

fn over_message(l: Limit, limit: u64, size: f64, what: &str) -> String {
    let size = if size.is_finite() {
        format!("{size:.0}")
    } else {
        format!("more than {limit}")
    };
    format!(
        "{what} {size} {}, above the limit of {limit} (set the environment variable {}=N to raise it)",
        l.what, l.variable
    )
}

/// Points of a rectangle grid, estimated without building it: per side
/// ⌈(length − 2 · margin) / spacing⌉ (at least 1), 0 when the margins
/// leave nothing (as `skyband::analysis::Grid`). Laying the grid out also
/// makes the list of cell centres along each side, even when the other side
/// has none, so the estimate is the larger of the product and either side.
pub fn rectangle_points(size: [f64; 2], spacing_m: f64, margin_m: f64) -> f64 {
    let sides = size.map(|length| {
        let usable = length - 2.0 * margin_m;
        if usable > 0.0 {
            (usable / spacing_m).ceil().max(1.0)
        } else {
            0.0
        }
    });
    (sides[0] * sides[1]).max(sides[0]).max(sides[1])
}

/// Triangles the faces of an OBJ text make once fan-triangulated (a face
/// of n vertices gives n − 2), counted without parsing the numbers.
pub fn obj_triangles(text: &str) -> f64 {
    text.lines()
        .filter_map(|l| {
            l.trim_start()
                .strip_prefix('f')
                .filter(|rest| rest.starts_with(char::is_whitespace))
        })
        .map(|rest| rest.split_whitespace().count().saturating_sub(2) as f64)
        .sum()
}

/// Interreflection base cells of a triangle at `patch_size_m`.
pub fn triangle_cells(vertices: &[glam::DVec3; 3], patch_size_m: f64) -> f64 {
    let [a, b, c] = *vertices;
    let longest = (b - a).length().max((c - b).length()).max((a - c).length());
    let per_side = (longest / (2.0 * patch_size_m))
        .ceil()
        .clamp(1.0, MAX_CELLS_PER_SIDE);
    if per_side.is_finite() {
        per_side * per_side
    } else {
        MAX_CELLS_PER_SIDE * MAX_CELLS_PER_SIDE
    }
}

/// What one scene load has read and asked for so far: the input files (for
/// the callers that must not write over them) and running totals checked
/// against the limits.
#[derive(Debug, Default)]
pub(crate) struct LoadGuard {
    pub limits: Limits,
    inputs: RefCell<Vec<PathBuf>>,
    triangles: Cell<f64>,
    points: Cell<f64>,
}

impl LoadGuard {
    pub fn new(limits: Limits) -> Self {
        LoadGuard {
            limits,
            ..LoadGuard::default()
        }
    }

    /// Reads an input file (recorded in [`Self::into_inputs`]) within the
    /// byte limit.
    pub fn read(&self, path: &Path) -> io::Result<Vec<u8>> {
        self.inputs.borrow_mut().push(path.to_path_buf());
        self.limits.read_file(path)
    }

    /// [`Self::read`] as UTF-8 text.
    pub fn read_text(&self, path: &Path) -> io::Result<String> {
        let bytes = self.read(path)?;
        String::from_utf8(bytes)
            .map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e.utf8_error()))
    }

    /// Adds `n` triangles (`what`: where they come from) to the running total.
    pub fn add_triangles(&self, n: f64, what: &str) -> Result<(), String> {
        let total = self.triangles.get() + n;
        self.triangles.set(total);
        self.limits
            .check(TRIANGLES, total, &format!("the scene has, with {what},"))
    }

    /// Adds `n` calculation points (`what`: the grid) to the running total.
    pub fn add_points(&self, n: f64, what: &str) -> Result<(), String> {
        let total = self.points.get() + n;
        self.points.set(total);
        self.limits.check(
            POINTS,
            total,
            &format!("the scene's grids have, with {what},"),
        )
    }

    /// The files read so far, in order (taken out).
    pub fn take_inputs(&self) -> Vec<PathBuf> {
        self.inputs.take()
    }
}
