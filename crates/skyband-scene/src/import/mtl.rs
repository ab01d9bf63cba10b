//! Wavefront MTL material libraries, as far as skyband uses them: `newmtl`
//! names, `Kd` (diffuse colour, taken as the reflectance of a material the
//! scene does not define) and `d` / `Tr` (dissolve and its complement
//! transparency, Tr = 1 − d: below full opacity the material may be glazing,
//! which an MTL file cannot say, so a warning asks for a scene
//! `[materials.NAME]` with `kind = "glass"`). Every other statement is
//! ignored. A missing or unreadable library, or a bad value in it, is no
//! error, since a scene file may define every material itself: a bad value
//! is a warning, and a material that is then missing is an error that
//! names the library that could not be read.
//! See `docs/imports.md`.

use std::path::{Path, PathBuf};

use skyband::geometry::Material;

use super::{FileMaterial, Imported, Place};

/// The files of an `mtllib` statement: the whole rest of the line when
/// such a file exists (a name with spaces), else its words.
pub(crate) fn library_files(dir: &Path, names: &str) -> Vec<PathBuf> {
    if names.is_empty() {
        return Vec::new();
    }
    if dir.join(names).is_file() {
        return vec![PathBuf::from(names)];
    }
    names.split_whitespace().map(PathBuf::from).collect()
}

/// One `newmtl` being read.
struct Entry {
    name: String,
    line: usize,
    kd: Option<[f64; 3]>,
    opacity: Option<(f64, &'static str)>,
}

/// Reads the library at `path` (named on the OBJ file's line `obj_line`)
/// into `out.materials`, with warnings for what cannot be used.
pub(crate) fn read_library(path: &Path, obj_line: usize, out: &mut Imported) {
    let text = match std::fs::read(path) {
        Ok(bytes) => String::from_utf8_lossy(&bytes).into_owned(),
        Err(e) => {
            out.unread_libraries
                .push(format!("line {obj_line}: mtllib {}: {e}", path.display()));
            return;
        }
    };
    let mut entries: Vec<Entry> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line_no = i + 1;
        let statement = line.split('#').next().unwrap_or("").trim();
        let mut words = statement.split_whitespace();
        let Some(keyword) = words.next() else {
            continue;
        };
        let rest: Vec<&str> = words.collect();
        let warn = |out: &mut Imported, m: String| {
            out.warnings.push((
                Place::Line(obj_line),
                format!("{}:{line_no}: {m}", path.display()),
            ));
        };
        if keyword == "newmtl" {
            entries.push(Entry {
                name: statement["newmtl".len()..].trim().to_owned(),
                line: line_no,
                kd: None,
                opacity: None,
            });
            continue;
        }
        let Some(entry) = entries.last_mut() else {
            continue;
        };
        match keyword {
            "Kd" => match numbers(&rest) {
                Some(v) if v.len() == 3 && v.iter().all(|c| (0.0..=1.0).contains(c)) => {
                    entry.kd = Some([v[0], v[1], v[2]]);
                }
                Some(v) if v.len() == 1 && (0.0..=1.0).contains(&v[0]) => {
                    entry.kd = Some([v[0]; 3])
                }
                _ => warn(
                    out,
                    format!(
                        "Kd of {}: `{}` is not a colour in [0, 1] (ignored)",
                        entry.name,
                        rest.join(" ")
                    ),
                ),
            },
            "d" | "Tr" => match numbers(&rest).as_deref() {
                Some([v]) if (0.0..=1.0).contains(v) => {
                    let opacity = if keyword == "d" { *v } else { 1.0 - *v };
                    entry.opacity = Some((opacity, if keyword == "d" { "d" } else { "Tr" }));
                }
                _ => warn(
                    out,
                    format!(
                        "{keyword} of {}: `{}` is not in [0, 1] (ignored)",
                        entry.name,
                        rest.join(" ")
                    ),
                ),
            },
            _ => {}
        }
    }
    for e in entries {
        add(path, e, out);
    }
}

fn numbers(words: &[&str]) -> Option<Vec<f64>> {
    words
        .iter()
        .map(|w| w.parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect()
}

fn add(path: &Path, e: Entry, out: &mut Imported) {
    let at = format!("{}:{}", path.display(), e.line);
    // Without Kd there is no reflectance: the scene must define it.
    let Some(kd) = e.kd else { return };
    let mut material = Material::opaque(e.name.clone(), 0.0);
    material.reflectance_rgb = kd;
    let mut notes = Vec::new();
    if let Some((opacity, key)) = e.opacity.filter(|(o, _)| *o < 1.0) {
        notes.push((Place::File, format!(
            "{at}: material {} is partly transparent ({key} gives opacity {opacity}): possibly glazing, \
             read as opaque with Kd as reflectance; define [materials.{}] kind = \"glass\" with its transmittance if it is",
            e.name, e.name
        )));
    }
    out.materials.retain(|m| m.material.name != e.name);
    out.materials.push(FileMaterial {
        material,
        origin: at,
        notes,
    });
}
