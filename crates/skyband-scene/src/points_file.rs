//! Points files: the CSV that `skyband points` reads.
//!
//! ```text
//! x,y,z,nx,ny,nz,label
//! 2.0,2.0,0.85,0,0,1,desk
//! ```
//!
//! A header row with at least `x,y,z,nx,ny,nz` (metres; the normal need not
//! be unit length, it is normalised), in any order; other columns are kept
//! for pass-through. Cells are trimmed; lines starting with `#` are
//! comments. The file is read within [`Limits::input_bytes`] and its rows
//! within [`Limits::points`]. Every error names the file and its 1-based
//! line.

use std::path::{Path, PathBuf};

use glam::DVec3;

use crate::echo::shorten;
use crate::limits::{Limits, POINTS};

/// Input columns that locate a point, in order.
pub const INPUT_COLUMNS: [&str; 6] = ["x", "y", "z", "nx", "ny", "nz"];

/// Points read from a CSV file, with the rows kept for pass-through.
#[derive(Clone, Debug, PartialEq)]
pub struct PointsFile {
    pub headers: Vec<String>,
    pub rows: Vec<Vec<String>>,
    /// (position, unit normal) per row.
    pub points: Vec<(DVec3, DVec3)>,
}

/// What is wrong with a points file, at a 1-based line where there is one.
#[derive(Debug, thiserror::Error)]
#[error("{}{}: {message}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct PointsFileError {
    pub path: PathBuf,
    pub line: Option<usize>,
    pub message: String,
}

/// Reads the points file at `path`.
pub fn read_points_file(path: &Path, limits: &Limits) -> Result<PointsFile, PointsFileError> {
    let bytes = limits.read_file(path).map_err(|e| PointsFileError {
        path: path.to_path_buf(),
        line: None,
        message: format!("cannot read points file: {e}"),
    })?;
    parse_points(&bytes, path, limits)
}

/// Reads a points file from its bytes; `path` names it in errors.
pub fn parse_points(
    bytes: &[u8],
    path: &Path,
    limits: &Limits,
) -> Result<PointsFile, PointsFileError> {
    let err = |line: Option<usize>, message: String| PointsFileError {
        path: path.to_path_buf(),
        line,
        message,
    };
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        err(Some(line), format!("not UTF-8 text ({e})"))
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let headers: Vec<String> = reader
        .headers()
        .map_err(|e| err(Some(1), format!("cannot read the header row: {e}")))?
        .iter()
        .map(str::to_string)
        .collect();
    let mut index = [0usize; 6];
    for (k, name) in INPUT_COLUMNS.iter().enumerate() {
        index[k] = headers.iter().position(|h| h == name).ok_or_else(|| {
            err(
                Some(1),
                format!("missing column `{name}` (need x,y,z,nx,ny,nz)"),
            )
        })?;
    }
    let mut file = PointsFile {
        headers,
        rows: Vec::new(),
        points: Vec::new(),
    };
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map(|p| p.line() as usize);
            err(line, format!("malformed CSV row: {e}"))
        })?;
        let line = record.position().map(|p| p.line() as usize);
        let mut v = [0.0f64; 6];
        for (k, &i) in index.iter().enumerate() {
            let cell = record.get(i).unwrap_or("");
            let column = INPUT_COLUMNS[k];
            let x: f64 = cell.parse().map_err(|_| {
                err(
                    line,
                    format!("column `{column}`: `{}` is not a number", shorten(cell)),
                )
            })?;
            if !x.is_finite() {
                return Err(err(
                    line,
                    format!("column `{column}`: `{cell}` is not finite"),
                ));
            }
            v[k] = x;
        }
        let n = DVec3::new(v[3], v[4], v[5]);
        let unit = skyband::geometry::unit_direction(n)
            .ok_or_else(|| err(line, "the normal (nx, ny, nz) is zero".into()))?;
        if file.points.len() as u64 >= limits.points {
            return Err(err(
                line,
                limits
                    .check(POINTS, f64::INFINITY, "the file has")
                    .err()
                    .unwrap_or_default(),
            ));
        }
        file.points.push((DVec3::new(v[0], v[1], v[2]), unit));
        file.rows.push(record.iter().map(str::to_string).collect());
    }
    if file.points.is_empty() {
        return Err(err(
            None,
            "no points (the file has a header but no rows)".into(),
        ));
    }
    Ok(file)
}
