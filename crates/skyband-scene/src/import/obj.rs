//! Wavefront OBJ import.
//!
//! Positions, faces and `usemtl` names, and the `mtllib` files that define
//! those names (read by [`super::mtl`]): their `Kd` is the reflectance of a
//! material the scene file does not define; a scene `[materials.NAME]`
//! always wins, and a `usemtl` works the same with or without an MTL file.
//!
//! The file is read in two steps:
//!
//! 1. A line scanner checks every line that matters (`v`, `f`, `usemtl`) and
//!    reports problems with their 1-based line: malformed or non-finite
//!    vertices, bad face indices, empty `usemtl`. It also records, for every
//!    `usemtl` name that is used by a face, the line of its first `usemtl`, and
//!    the line of the first face with no `usemtl` in force. From what it read
//!    it writes a *canonical* copy of the file: `v x y z` with the checked
//!    numbers (w already divided out), `f i j k ...` with absolute position
//!    indices only, `usemtl NAME`, and nothing else (no texture coordinates,
//!    normals, vertex colours, lines, points or groups, which skyband does not
//!    use and which could otherwise fail the load).
//! 2. [`tobj`] loads the canonical copy, and each polygon of more than three
//!    vertices is cut into triangles by ear clipping
//!    ([`super::triangulate`]: a convex face gives its fan, a concave one
//!    triangles that stay inside it). A
//!    synthetic `mtllib` line at its top makes tobj's material loader return one
//!    empty material per `usemtl` name seen, so every face's material id maps
//!    back to its `usemtl` name, whether or not the original file had an
//!    `mtllib` (tobj on its own forgets `usemtl` names it finds in no MTL
//!    file).

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

use glam::DVec3;

use super::triangulate::triangulate;
use super::{mtl, ImportProblem, Imported, Place};

/// What a checked OBJ file holds.
#[derive(Debug, Default)]
pub(crate) struct ObjData {
    /// Triangles by the `usemtl` name in force (`None`: no `usemtl` yet).
    pub groups: Vec<(Option<String>, Vec<[DVec3; 3]>)>,
    /// Each `usemtl` name that applies to at least one face, with the line of
    /// the first `usemtl` of that name that a face follows; in file order.
    pub used_materials: Vec<(String, usize)>,
    /// Line of the first face that has no `usemtl` in force.
    pub first_face_without_material: Option<usize>,
    /// Faces with at least three vertices.
    pub face_count: usize,
    /// Faces (or `l`/`p` elements) with fewer than three vertices, skipped.
    pub skipped_elements: usize,
    /// The `mtllib` statements: (line, the rest of the line).
    pub mtllibs: Vec<(usize, String)>,
}

/// A problem in an OBJ file, at a 1-based line where it can be told.
#[derive(Debug, PartialEq)]
pub(crate) struct ObjProblem {
    pub line: Option<usize>,
    pub message: String,
}

impl ObjProblem {
    fn at(line: usize, message: impl Into<String>) -> Self {
        Self {
            line: Some(line),
            message: message.into(),
        }
    }
}

/// The name of the synthetic material library given to tobj.
const USEMTL_LIBRARY: &str = "<skyband usemtl names>";

/// Reads the text of an OBJ file.
pub(crate) fn read_obj(text: &str) -> Result<ObjData, ObjProblem> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let scan = scan(text)?;
    let mut data = ObjData {
        used_materials: scan.used_materials,
        first_face_without_material: scan.first_face_without_material,
        face_count: scan.face_count,
        skipped_elements: scan.skipped_elements,
        mtllibs: scan.mtllibs,
        groups: Vec::new(),
    };
    if scan.face_count == 0 {
        return Ok(data);
    }

    let materials: Vec<tobj::Material> = scan
        .usemtl_names
        .iter()
        .map(|name| tobj::Material {
            name: name.clone(),
            ..Default::default()
        })
        .collect();
    let map: HashMap<String, usize> = scan
        .usemtl_names
        .iter()
        .enumerate()
        .map(|(i, name)| (name.clone(), i))
        .collect();
    let options = tobj::LoadOptions {
        triangulate: false,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    let (models, loaded_materials) =
        tobj::load_obj_buf(&mut scan.canonical.as_bytes(), &options, |path: &Path| {
            if path == Path::new(USEMTL_LIBRARY) {
                Ok((materials.clone(), map.clone()))
            } else {
                Ok((Vec::new(), HashMap::new()))
            }
        })
        .map_err(|e| ObjProblem {
            line: None,
            message: format!("OBJ import failed: {e}"),
        })?;
    let loaded_materials = loaded_materials.unwrap_or_default();

    let mut face = 0;
    for model in models {
        let mesh = &model.mesh;
        if mesh.indices.is_empty() {
            continue;
        }
        let name = match mesh.material_id {
            Some(id) => Some(
                loaded_materials
                    .get(id)
                    .map(|m| m.name.clone())
                    .ok_or_else(|| ObjProblem {
                        line: None,
                        message: format!("OBJ import gave an unknown material id {id}"),
                    })?,
            ),
            None => None,
        };
        let vertex = |i: u32| -> Result<DVec3, ObjProblem> {
            let i = i as usize;
            match mesh.positions.get(3 * i..3 * i + 3) {
                Some(p) => Ok(DVec3::new(p[0], p[1], p[2])),
                None => Err(ObjProblem {
                    line: None,
                    message: format!("OBJ import gave an out-of-range vertex index {i}"),
                }),
            }
        };
        let mut triangles = Vec::with_capacity(mesh.indices.len() / 3);
        // tobj lists no arities when every face is a triangle.
        let arities: Vec<u32> = if mesh.face_arities.is_empty() {
            vec![3; mesh.indices.len() / 3]
        } else {
            mesh.face_arities.clone()
        };
        let mut start = 0;
        for n in arities {
            let corners = mesh.indices[start..start + n as usize]
                .iter()
                .map(|&i| vertex(i))
                .collect::<Result<Vec<DVec3>, _>>()?;
            start += n as usize;
            let line = scan.face_lines.get(face).copied();
            face += 1;
            let cut = triangulate(&corners).map_err(|message| ObjProblem {
                line,
                message: format!("face of {n} vertices: {message}"),
            })?;
            triangles.extend(
                cut.into_iter()
                    .map(|[a, b, c]| [corners[a], corners[b], corners[c]]),
            );
        }
        match data.groups.last_mut() {
            Some((last, tris)) if *last == name => tris.extend(triangles),
            _ => data.groups.push((name, triangles)),
        }
    }
    Ok(data)
}

/// Reads an OBJ file and the MTL files its `mtllib` statements name
/// (relative to the OBJ file's folder).
pub(crate) fn read(bytes: &[u8], path: &Path) -> Result<Imported, ImportProblem> {
    // OBJ files are ASCII in practice; stray Latin-1 in comments or names
    // should not stop the load.
    let text = String::from_utf8_lossy(bytes);
    let data = read_obj(&text).map_err(|p| ImportProblem {
        place: p.line.map_or(Place::File, Place::Line),
        message: p.message,
    })?;
    let mut out = Imported {
        used_materials: data
            .used_materials
            .iter()
            .map(|(n, l)| (n.clone(), Place::Line(*l)))
            .collect(),
        first_face_without_material: data.first_face_without_material.map(Place::Line),
        face_count: data.face_count,
        skipped_elements: data.skipped_elements,
        ..Default::default()
    };
    for (name, triangles) in data.groups {
        out.push(name, triangles);
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    for (line, names) in &data.mtllibs {
        for file in mtl::library_files(dir, names) {
            mtl::read_library(&dir.join(&file), *line, &mut out);
        }
    }
    Ok(out)
}

/// `text` up to a `#` that starts a word (a comment); a `#` inside a word,
/// as in a material name `glass#2`, is kept.
fn strip_comment(text: &str) -> &str {
    let mut previous_is_space = true;
    for (i, c) in text.char_indices() {
        if c == '#' && previous_is_space {
            return &text[..i];
        }
        previous_is_space = c.is_whitespace();
    }
    text
}

/// What the line scanner found.
struct Scan {
    canonical: String,
    usemtl_names: Vec<String>,
    used_materials: Vec<(String, usize)>,
    first_face_without_material: Option<usize>,
    face_count: usize,
    /// The line of every face of three or more vertices, in file order.
    face_lines: Vec<usize>,
    skipped_elements: usize,
    mtllibs: Vec<(usize, String)>,
}

/// The line scanner's state.
struct Scanner {
    canonical: String,
    vertex_count: usize,
    usemtl_names: Vec<String>,
    usemtl_index: HashMap<String, usize>,
    /// The usemtl in force: (index into usemtl_names, its line).
    current: Option<(usize, usize)>,
    /// First used line per name.
    used: Vec<Option<usize>>,
    first_face_without_material: Option<usize>,
    face_count: usize,
    skipped_elements: usize,
    /// (line, largest 0-based position index) of every face, to check
    /// forward references once all vertices are known.
    face_max_index: Vec<(usize, usize)>,
    mtllibs: Vec<(usize, String)>,
}

/// The statements of an OBJ file with the 1-based line each starts on: a
/// trailing backslash continues a statement on the next line.
fn statements(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut logical = String::new();
    let mut logical_start = 0;
    for (i, physical) in text.lines().enumerate() {
        if logical.is_empty() {
            logical_start = i + 1;
        }
        if let Some(head) = physical.strip_suffix('\\') {
            logical.push_str(head);
            logical.push(' ');
            continue;
        }
        logical.push_str(physical);
        out.push((logical_start, std::mem::take(&mut logical)));
    }
    out
}

fn scan(text: &str) -> Result<Scan, ObjProblem> {
    let mut canonical = String::with_capacity(text.len());
    let _ = writeln!(canonical, "mtllib {USEMTL_LIBRARY}");
    let mut s = Scanner {
        canonical,
        vertex_count: 0,
        usemtl_names: Vec::new(),
        usemtl_index: HashMap::new(),
        current: None,
        used: Vec::new(),
        first_face_without_material: None,
        face_count: 0,
        skipped_elements: 0,
        face_max_index: Vec::new(),
        mtllibs: Vec::new(),
    };
    for (line_no, statement) in statements(text) {
        let statement = strip_comment(&statement);
        let mut words = statement.split_whitespace();
        match words.next() {
            Some("v") => s.vertex(line_no, words.collect())?,
            Some("f") => s.face(line_no, words)?,
            Some("usemtl") => s.usemtl(line_no, statement)?,
            Some("l") | Some("p") => s.skipped_elements += 1,
            Some("mtllib") => s.mtllibs.push((
                line_no,
                statement.trim_start()["mtllib".len()..].trim().to_owned(),
            )),
            _ => {}
        }
    }
    s.finish()
}

impl Scanner {
    /// `v x y z [w | r g b]`.
    fn vertex(&mut self, line_no: usize, numbers: Vec<&str>) -> Result<(), ObjProblem> {
        let parse = |s: &str| -> Result<f64, ObjProblem> {
            s.parse::<f64>().map_err(|_| {
                ObjProblem::at(line_no, format!("vertex coordinate {s:?} is not a number"))
            })
        };
        let mut p = match numbers.len() {
            3 | 4 | 6 => [parse(numbers[0])?, parse(numbers[1])?, parse(numbers[2])?],
            n => {
                return Err(ObjProblem::at(
                    line_no,
                    format!(
                    "vertex has {n} numbers (expected x y z, optionally followed by w or by r g b)"
                ),
                ))
            }
        };
        if numbers.len() == 4 {
            let w = parse(numbers[3])?;
            if w == 0.0 || !w.is_finite() {
                return Err(ObjProblem::at(
                    line_no,
                    format!("vertex weight w = {w} (must be finite and non-zero)"),
                ));
            }
            for c in &mut p {
                *c /= w;
            }
        }
        if let Some(bad) = p.iter().find(|c| !c.is_finite()) {
            return Err(ObjProblem::at(
                line_no,
                format!(
                    "vertex {} has a non-finite coordinate ({bad})",
                    self.vertex_count + 1
                ),
            ));
        }
        self.vertex_count += 1;
        // `{:?}` prints the shortest text that parses back to the same f64.
        let _ = writeln!(self.canonical, "v {:?} {:?} {:?}", p[0], p[1], p[2]);
        Ok(())
    }

    /// `f v1[/vt/vn] v2 ...`: position indices, resolved to 0-based.
    fn face<'w>(
        &mut self,
        line_no: usize,
        words: impl Iterator<Item = &'w str>,
    ) -> Result<(), ObjProblem> {
        let mut indices = Vec::new();
        for word in words {
            indices.push(self.face_index(line_no, word)?);
        }
        if indices.len() < 3 {
            self.skipped_elements += 1;
            return Ok(());
        }
        self.face_count += 1;
        self.face_max_index
            .push((line_no, indices.iter().copied().max().unwrap_or(0)));
        match self.current {
            Some((name, usemtl_line)) => {
                if self.used[name].is_none() {
                    self.used[name] = Some(usemtl_line);
                }
            }
            None => {
                self.first_face_without_material.get_or_insert(line_no);
            }
        }
        self.canonical.push('f');
        for index in indices {
            let _ = write!(self.canonical, " {}", index + 1);
        }
        self.canonical.push('\n');
        Ok(())
    }

    /// One face vertex's 0-based position index.
    fn face_index(&self, line_no: usize, word: &str) -> Result<usize, ObjProblem> {
        let position = word.split('/').next().unwrap_or("");
        let index: i64 = position.parse().map_err(|_| {
            ObjProblem::at(
                line_no,
                format!("face vertex {word:?} does not start with a vertex index"),
            )
        })?;
        let vertex_count = self.vertex_count;
        if index > 0 {
            Ok((index - 1) as usize)
        } else if index < 0 && index.unsigned_abs() as usize <= vertex_count {
            Ok(vertex_count - index.unsigned_abs() as usize)
        } else {
            Err(ObjProblem::at(
                line_no,
                format!(
                    "face vertex index {index} is out of range ({vertex_count} vertices so far; indices start at 1, negative ones count back)"
                ),
            ))
        }
    }

    /// `usemtl NAME` (the name may hold spaces).
    fn usemtl(&mut self, line_no: usize, statement: &str) -> Result<(), ObjProblem> {
        let name = statement.trim_start()["usemtl".len()..].trim();
        if name.is_empty() {
            return Err(ObjProblem::at(line_no, "usemtl without a material name"));
        }
        let index = match self.usemtl_index.get(name) {
            Some(&index) => index,
            None => {
                self.usemtl_names.push(name.to_owned());
                self.used.push(None);
                let index = self.usemtl_names.len() - 1;
                self.usemtl_index.insert(name.to_owned(), index);
                index
            }
        };
        self.current = Some((index, line_no));
        let _ = writeln!(self.canonical, "usemtl {name}");
        Ok(())
    }

    /// Checks forward references and lists the used materials in file order.
    fn finish(self) -> Result<Scan, ObjProblem> {
        let vertex_count = self.vertex_count;
        if let Some(&(line, index)) = self
            .face_max_index
            .iter()
            .find(|&&(_, max)| max >= vertex_count)
        {
            return Err(ObjProblem::at(
                line,
                format!(
                    "face vertex index {} is out of range (the file has {vertex_count} vertices)",
                    index + 1
                ),
            ));
        }
        let mut used_materials: Vec<(String, usize)> = self
            .usemtl_names
            .iter()
            .zip(&self.used)
            .filter_map(|(name, line)| line.map(|l| (name.clone(), l)))
            .collect();
        used_materials.sort_by_key(|&(_, line)| line);
        Ok(Scan {
            canonical: self.canonical,
            usemtl_names: self.usemtl_names,
            used_materials,
            first_face_without_material: self.first_face_without_material,
            face_count: self.face_count,
            face_lines: self.face_max_index.iter().map(|&(line, _)| line).collect(),
            skipped_elements: self.skipped_elements,
            mtllibs: self.mtllibs,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn usemtl_without_mtllib_keeps_names() {
        let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
                   usemtl floor\nf 1 2 3\nusemtl wall\nf 1 3 4\nusemtl floor\nf -4 -3 -1\n";
        let data = read_obj(obj).unwrap();
        let names: Vec<_> = data
            .groups
            .iter()
            .map(|(n, t)| (n.as_deref().unwrap(), t.len()))
            .collect();
        assert_eq!(names, [("floor", 1), ("wall", 1), ("floor", 1)]);
        assert_eq!(
            data.used_materials,
            [("floor".to_owned(), 5), ("wall".to_owned(), 7)]
        );
        assert_eq!(data.first_face_without_material, None);
    }

    #[test]
    fn polygons_are_fans_and_extra_data_is_ignored() {
        // Texture/normal indices that point nowhere, 1-D texture coordinates,
        // vertex colours on some vertices only, lines: none of it matters.
        let obj = "v 0 0 0 1 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nv 0 0 4 2\nvt 0.5\n\
                   o thing\nf 1/9/9 2/9/9 3/9/9 4/9/9\nl 1 2 3\nf 1 2\n";
        let data = read_obj(obj).unwrap();
        assert_eq!(data.face_count, 1);
        assert_eq!(data.skipped_elements, 2);
        assert_eq!(data.first_face_without_material, Some(8));
        let (name, tris) = &data.groups[0];
        assert!(name.is_none());
        assert_eq!(tris.len(), 2);
        assert_eq!(
            tris[1],
            [
                DVec3::ZERO,
                DVec3::new(2.0, 2.0, 0.0),
                DVec3::new(0.0, 2.0, 0.0)
            ]
        );
    }

    #[test]
    fn concave_faces_are_cut_inside_themselves() {
        // An L of area 3 (a 2 × 2 square without its top-right quarter),
        // listed from the reflex corner so that its fan would cover the
        // missing quarter and count area twice.
        let obj = "v 1 1 0\nv 1 2 0\nv 0 2 0\nv 0 0 0\nv 2 0 0\nv 2 1 0\nf 1 2 3 4 5 6\n";
        let data = read_obj(obj).unwrap();
        let tris = &data.groups[0].1;
        assert_eq!(tris.len(), 4);
        let area: f64 = tris
            .iter()
            .map(|[a, b, c]| 0.5 * (*b - *a).cross(*c - *a).length())
            .sum();
        assert!((area - 3.0).abs() < 1e-12, "area {area}");
        for [a, b, c] in tris {
            let m = (*a + *b + *c) / 3.0;
            assert!(!(m.x > 1.0 && m.y > 1.0), "a triangle outside the L: {m}");
        }
    }

    #[test]
    fn problems_name_their_line() {
        let bad = |obj: &str| read_obj(obj).unwrap_err();
        assert_eq!(bad("v 0 0 0\nv 1 nan 0\n").line, Some(2));
        assert_eq!(bad("v 0 0 0\n\nv 1 1e999 0\n").line, Some(3));
        assert_eq!(bad("v 0 0\n").line, Some(1));
        assert_eq!(bad("v 0 0 0 0\n").line, Some(1));
        assert_eq!(bad("v 0 0 0\nf 1 2 x\n").line, Some(2));
        assert_eq!(bad("v 0 0 0\nf 1 0 1\n").line, Some(2));
        assert_eq!(bad("v 0 0 0\nf 1 -2 1\n").line, Some(2));
        assert_eq!(
            bad("v 0 0 0\nv 0 0 0\nf 1 2 3\nv 0 0 0\nf 1 2 4\n").line,
            Some(5)
        );
        assert_eq!(bad("usemtl\n").line, Some(1));
    }

    #[test]
    fn byte_order_mark_and_crlf() {
        let obj = "\u{feff}v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nusemtl a b\r\nf 1 2 3\r\n";
        let data = read_obj(obj).unwrap();
        assert_eq!(data.used_materials, [("a b".to_owned(), 4)]);
        assert_eq!(data.groups[0].1.len(), 1);
    }

    #[test]
    fn forward_references_and_continuations() {
        let obj = "f 1 2 \\\n 3\nv 0 0 0\nv 1 0 0\nv 0 1 0 # comment\n";
        let data = read_obj(obj).unwrap();
        assert_eq!(data.face_count, 1);
        assert_eq!(data.first_face_without_material, Some(1));
        assert_eq!(data.groups[0].1.len(), 1);
    }
}
