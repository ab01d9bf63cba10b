//! Radiance scene files (`.rad`): `polygon` surfaces with `plastic`,
//! `metal`, `trans` and `glass` materials, `alias` (with `void` or
//! `inherit`), `#` comments. Everything else is refused with an error
//! naming its line, or, where leaving it out cannot change the geometry
//! (an unused material of another type, a pattern on a material), read
//! with a warning. Light sources and skies (gensky and gendaylit output:
//! `skyfunc`, `glow`, `light`, `source`) are refused: the sky is the scene
//! file's `[sky]` and `[sun]`. See `docs/imports.md`.

mod lexer;
mod material;

pub(crate) use lexer::Primitive;
pub(crate) use material::convert as convert_material;

use std::collections::HashMap;

use glam::DVec3;
use skyband::geometry::Material;

use super::triangulate::triangulate;
use super::{FileMaterial, ImportProblem, Imported, Place};

/// Material types of Radiance that skyband does not read.
const OTHER_MATERIALS: &[&str] = &[
    "mirror",
    "prism1",
    "prism2",
    "dielectric",
    "interface",
    "plasfunc",
    "metfunc",
    "transfunc",
    "BRTDfunc",
    "plasdata",
    "metdata",
    "transdata",
    "antimatter",
    "mist",
    "BSDF",
    "aBSDF",
    "ashik2",
    "WGMDfunc",
];
/// Emitting materials and the `source` surface: light sources and skies.
const LIGHTS: &[&str] = &["light", "glow", "illum", "spotlight", "source"];
/// Patterns and textures (modifiers of materials).
const PATTERNS: &[&str] = &[
    "brightfunc",
    "colorfunc",
    "brightdata",
    "colordata",
    "brighttext",
    "colortext",
    "colorpict",
    "texfunc",
    "texdata",
    "mixfunc",
    "mixdata",
    "mixpict",
    "mixtext",
    "specfunc",
    "specdata",
    "specpict",
];
/// Surfaces other than `polygon`.
const OTHER_SURFACES: &[&str] = &[
    "sphere", "bubble", "cone", "cup", "cylinder", "tube", "ring",
];
/// The `.cal` files of Radiance's sky generators.
const SKY_CAL_FILES: &[&str] = &["skybright.cal", "perezlum.cal", "perezlum_c.cal"];

/// What an identifier names.
enum Def {
    Material(Material),
    Unsupported { kind: String, used: bool },
    Pattern,
}

struct Reader {
    defs: HashMap<String, (Def, usize)>,
    out: Imported,
    /// Notes of the material being defined.
    pending_notes: Vec<(Place, String)>,
}

/// Reads a Radiance scene file.
pub(crate) fn read(bytes: &[u8]) -> Result<Imported, ImportProblem> {
    let text = String::from_utf8_lossy(bytes);
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let mut r = Reader {
        defs: HashMap::new(),
        out: Imported::default(),
        pending_notes: Vec::new(),
    };
    for p in lexer::primitives(text)? {
        r.primitive(&p)?;
    }
    let mut unused: Vec<(usize, String)> = r
        .defs
        .iter()
        .filter_map(|(name, (def, line))| match def {
            Def::Unsupported { kind, used: false } => Some((
                *line,
                format!(
                    "{kind} {name}: material type not supported; it is not used, so it is left out"
                ),
            )),
            _ => None,
        })
        .collect();
    unused.sort();
    r.out
        .warnings
        .extend(unused.into_iter().map(|(l, w)| (Place::Line(l), w)));
    Ok(r.out)
}

impl Reader {
    fn primitive(&mut self, p: &Primitive) -> Result<(), ImportProblem> {
        let kind = p.kind.as_str();
        let err = |m: String| ImportProblem::line(p.line, m);
        if is_sky(p) || LIGHTS.contains(&kind) {
            return Err(err(format!(
                "{kind} {}: light sources and skies (gensky or gendaylit output: skyfunc, glow, light, source) are not read; \
                 give the sky in the scene file's [sky] and [sun] tables and leave these lines out",
                p.identifier
            )));
        }
        match kind {
            "polygon" => self.polygon(p),
            "alias" => self.alias(p),
            "mesh" | "instance" => Err(err(format!(
                "{kind} {}: compiled {} files are not read; name the source geometry (OBJ or Radiance) in a [[mesh]] instead",
                p.identifier,
                if kind == "mesh" { "mesh (.rtm)" } else { "octree (.oct)" }
            ))),
            k if OTHER_SURFACES.contains(&k) => Err(err(format!(
                "{k} {}: only polygon surfaces are read; convert it to polygons (or to an OBJ mesh)",
                p.identifier
            ))),
            k if material::SUPPORTED.contains(&k) => self.material(p),
            k if OTHER_MATERIALS.contains(&k) => {
                self.define(p, Def::Unsupported { kind: k.to_owned(), used: false })
            }
            k if PATTERNS.contains(&k) => self.define(p, Def::Pattern),
            other => Err(err(format!(
                "unknown primitive type {other:?} (identifier {})",
                p.identifier
            ))),
        }
    }

    fn define(&mut self, p: &Primitive, def: Def) -> Result<(), ImportProblem> {
        self.defs.insert(p.identifier.clone(), (def, p.line));
        Ok(())
    }

    /// A material's own modifier: `void`, or a pattern (ignored, with a warning).
    fn material_modifier(&mut self, p: &Primitive) -> Result<(), ImportProblem> {
        if p.modifier == "void" {
            return Ok(());
        }
        match self.defs.get(&p.modifier) {
            Some((Def::Pattern, _)) => {
                self.pending_notes.push((
                    Place::Line(p.line),
                    format!(
                        "{} {}: pattern {} ignored (the material's plain colour is used)",
                        p.kind, p.identifier, p.modifier
                    ),
                ));
                Ok(())
            }
            Some(_) => Err(ImportProblem::line(
                p.line,
                format!(
                    "{} {}: modifier {} is a material: a material's modifier must be void or a pattern",
                    p.kind, p.identifier, p.modifier
                ),
            )),
            None => Err(self.undefined(p)),
        }
    }

    fn undefined(&self, p: &Primitive) -> ImportProblem {
        ImportProblem::line(
            p.line,
            format!(
                "{} {}: modifier {:?} is not defined before it is used",
                p.kind, p.identifier, p.modifier
            ),
        )
    }

    fn material(&mut self, p: &Primitive) -> Result<(), ImportProblem> {
        self.material_modifier(p)?;
        let c = material::convert(p).map_err(|m| ImportProblem::line(p.line, m))?;
        if let Some(w) = c.warning {
            self.pending_notes.push((Place::Line(p.line), w));
        }
        self.add_material(p, c.material)
    }

    fn add_material(&mut self, p: &Primitive, m: Material) -> Result<(), ImportProblem> {
        // A later definition replaces an earlier one, as in Radiance.
        self.out.materials.retain(|old| old.material.name != m.name);
        self.out.materials.push(FileMaterial {
            material: m.clone(),
            origin: format!("line {}", p.line),
            notes: std::mem::take(&mut self.pending_notes),
        });
        self.define(p, Def::Material(m))
    }

    /// `MOD alias NEW REF`: NEW is REF's material (with `void`, `inherit` or
    /// a pattern as MOD, all the same to skyband).
    fn alias(&mut self, p: &Primitive) -> Result<(), ImportProblem> {
        let reference = p.alias_of.clone().unwrap_or_default();
        let def = match self.defs.get(&reference) {
            Some((Def::Material(m), _)) => Def::Material(Material {
                name: p.identifier.clone(),
                ..m.clone()
            }),
            Some((Def::Unsupported { kind, .. }, _)) => Def::Unsupported {
                kind: kind.clone(),
                used: false,
            },
            Some((Def::Pattern, _)) => Def::Pattern,
            None => {
                return Err(ImportProblem::line(
                    p.line,
                    format!(
                        "alias {}: {reference:?} is not defined before it is used",
                        p.identifier
                    ),
                ))
            }
        };
        match def {
            Def::Material(m) => self.add_material(p, m),
            other => self.define(p, other),
        }
    }

    fn polygon(&mut self, p: &Primitive) -> Result<(), ImportProblem> {
        let err = |m: String| ImportProblem::line(p.line, m);
        let name = match self.defs.get_mut(&p.modifier) {
            Some((Def::Material(m), _)) => m.name.clone(),
            Some((Def::Unsupported { kind, used }, line)) => {
                *used = true;
                return Err(err(format!(
                    "polygon {}: its material {} (line {line}) is of type {kind}, which skyband does not read \
                     (supported: plastic, metal, trans, glass; or define [materials.{}] in the scene)",
                    p.identifier, p.modifier, p.modifier
                )));
            }
            Some((Def::Pattern, _)) => {
                return Err(err(format!(
                    "polygon {}: modifier {} is a pattern, not a material",
                    p.identifier, p.modifier
                )))
            }
            None if p.modifier == "void" => {
                return Err(err(format!(
                    "polygon {}: modifier void gives it no material",
                    p.identifier
                )))
            }
            None => return Err(self.undefined(p)),
        };
        if !p.strings.is_empty()
            || !p.integers.is_empty()
            || !p.reals.len().is_multiple_of(3)
            || p.reals.len() < 9
        {
            return Err(err(format!(
                "polygon {}: needs the arguments 0 0 3N with N >= 3 vertices (got {} {} {})",
                p.identifier,
                p.strings.len(),
                p.integers.len(),
                p.reals.len()
            )));
        }
        let vertices: Vec<DVec3> = p
            .reals
            .chunks_exact(3)
            .map(|c| DVec3::new(c[0], c[1], c[2]))
            .collect();
        let tris =
            triangulate(&vertices).map_err(|m| err(format!("polygon {}: {m}", p.identifier)))?;
        self.out.face_count += 1;
        self.out.note_use(Some(&name), Place::Line(p.line));
        self.out.push(
            Some(name),
            tris.iter().map(|t| t.map(|i| vertices[i])).collect(),
        );
        Ok(())
    }
}

/// gensky and gendaylit's sky pattern: `void brightfunc skyfunc 2 skybr
/// skybright.cal ...` (or `perezlum.cal`).
fn is_sky(p: &Primitive) -> bool {
    PATTERNS.contains(&p.kind.as_str())
        && (p.identifier == "skyfunc"
            || p.strings
                .iter()
                .any(|s| SKY_CAL_FILES.contains(&s.as_str())))
}
