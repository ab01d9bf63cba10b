//! Honeybee model JSON (`.hbjson`, the Ladybug Tools model schema): the
//! rooms' faces, their apertures (glazing) and doors, indoor and outdoor
//! shades, orphaned faces, apertures, doors and shades, and the sensor
//! grids of the model's radiance properties. Units follow the model's
//! `units` key (Meters, Millimeters, Centimeters, Feet, Inches; metres
//! when absent). See `docs/imports.md` for every rule.
//!
//! A face's `geometry` is a Face3D (`boundary`, optional `holes`); a face
//! with apertures or doors has them cut out of it (Honeybee draws them in
//! the plane of their parent face), the way Honeybee's own Radiance export
//! punches them.
//!
//! Materials, in order of precedence: the object's own radiance
//! `modifier` (Plastic and Metal as diffuse with Radiance's rules, Glass
//! with Radiance's transmissivity-to-transmittance conversion); for an
//! aperture or glass door, its energy construction's visible transmittance
//! (a simple glazing system's `vt`, or the product of its glazing layers'
//! `visible_transmittance`); otherwise Honeybee's generic modifier for the
//! object's type (`generic_wall_0.50`, `generic_exterior_window_vis_0.64`,
//! ...). Air boundaries are openings. Room modifier sets are not read (a
//! warning says so). A scene `[materials.NAME]` overrides any of them.

use glam::DVec3;
use serde_json::Value;
use skyband::analysis::{Grid, GridLayout};
use skyband::geometry::Material;

use super::radiance::{convert_material, Primitive};
use super::triangulate::triangulate_with_holes;
use super::{FileMaterial, ImportProblem, Imported, Place};

/// Honeybee's generic materials (honeybee-radiance, `lib/modifiers`, the
/// generic visible modifier set): name and reflectance, or transmittance
/// for the windows.
const GENERIC_WALL: (&str, f64) = ("generic_wall_0.50", 0.5);
const GENERIC_FLOOR: (&str, f64) = ("generic_floor_0.20", 0.2);
const GENERIC_CEILING: (&str, f64) = ("generic_ceiling_0.80", 0.8);
const GENERIC_DOOR: (&str, f64) = ("generic_opaque_door_0.50", 0.5);
const GENERIC_INTERIOR_SHADE: (&str, f64) = ("generic_interior_shade_0.50", 0.5);
const GENERIC_EXTERIOR_SHADE: (&str, f64) = ("generic_exterior_shade_0.35", 0.35);
const GENERIC_CONTEXT: (&str, f64) = ("generic_context_0.20", 0.2);
const GENERIC_EXTERIOR_WINDOW: (&str, f64) = ("generic_exterior_window_vis_0.64", 0.64);
const GENERIC_INTERIOR_WINDOW: (&str, f64) = ("generic_interior_window_vis_0.88", 0.88);
const AIR_BOUNDARY: &str = "air_boundary";

/// Metres per model unit (the international inch and foot are exact).
fn metres_per_unit(units: &str) -> Option<f64> {
    match units {
        "Meters" => Some(1.0),
        "Millimeters" => Some(0.001),
        "Centimeters" => Some(0.01),
        "Feet" => Some(0.3048),
        "Inches" => Some(0.0254),
        _ => None,
    }
}

/// What kind of object a surface is, for its default material.
#[derive(Clone, Copy, PartialEq)]
enum Role {
    Face,
    Aperture,
    Door,
    IndoorShade,
    OutdoorShade,
    ContextShade,
}

struct Reader<'m> {
    model: &'m Value,
    scale: f64,
    out: Imported,
}

/// Reads a Honeybee model.
pub(crate) fn read(bytes: &[u8]) -> Result<Imported, ImportProblem> {
    let model: Value = serde_json::from_slice(bytes)
        .map_err(|e| ImportProblem::line(e.line().max(1), format!("malformed JSON: {e}")))?;
    if model["type"] != "Model" {
        return Err(ImportProblem::path(
            "type",
            "not a Honeybee model (expected \"type\": \"Model\")",
        ));
    }
    let units = model["units"].as_str().unwrap_or("Meters");
    let scale = metres_per_unit(units).ok_or_else(|| {
        ImportProblem::path("units", format!("unknown units {units:?} (expected Meters, Millimeters, Centimeters, Feet or Inches)"))
    })?;
    let mut r = Reader {
        model: &model,
        scale,
        out: Imported::default(),
    };
    for (i, room) in array(&model["rooms"]).iter().enumerate() {
        r.room(room, &format!("rooms[{i}]"))?;
    }
    for (key, role) in [
        ("orphaned_faces", Role::Face),
        ("orphaned_apertures", Role::Aperture),
        ("orphaned_doors", Role::Door),
        ("orphaned_shades", Role::ContextShade),
    ] {
        for (i, obj) in array(&model[key]).iter().enumerate() {
            let at = format!("{key}[{i}]");
            if role == Role::Face {
                r.face(obj, &at)?;
            } else {
                r.surface(obj, &at, role, false, &[])?;
            }
        }
    }
    r.sensor_grids()?;
    Ok(r.out)
}

fn array(v: &Value) -> &[Value] {
    v.as_array().map_or(&[], Vec::as_slice)
}

impl Reader<'_> {
    fn room(&mut self, room: &Value, at: &str) -> Result<(), ImportProblem> {
        if let Some(set) = room["properties"]["radiance"]["modifier_set"].as_str() {
            self.out.warnings.push((
                Place::Path(at.to_owned()),
                format!("modifier set {set:?} not read: faces without their own modifier get Honeybee's generic materials"),
            ));
        }
        for (i, face) in array(&room["faces"]).iter().enumerate() {
            self.face(face, &format!("{at}.faces[{i}]"))?;
        }
        for (key, role) in [
            ("indoor_shades", Role::IndoorShade),
            ("outdoor_shades", Role::OutdoorShade),
        ] {
            for (i, s) in array(&room[key]).iter().enumerate() {
                self.surface(s, &format!("{at}.{key}[{i}]"), role, false, &[])?;
            }
        }
        Ok(())
    }

    /// A face, with its apertures and doors cut out and added, and its shades.
    fn face(&mut self, face: &Value, at: &str) -> Result<(), ImportProblem> {
        let mut cut = Vec::new();
        for key in ["apertures", "doors"] {
            for (i, sub) in array(&face[key]).iter().enumerate() {
                cut.push(self.boundary(&sub["geometry"], &format!("{at}.{key}[{i}].geometry"))?);
            }
        }
        let exterior = face["boundary_condition"]["type"] == "Outdoors";
        self.surface(face, at, Role::Face, exterior, &cut)?;
        for (key, role) in [("apertures", Role::Aperture), ("doors", Role::Door)] {
            for (i, sub) in array(&face[key]).iter().enumerate() {
                let exterior = sub["boundary_condition"]["type"] != "Surface";
                self.surface(sub, &format!("{at}.{key}[{i}]"), role, exterior, &[])?;
            }
        }
        for (key, role) in [
            ("indoor_shades", Role::IndoorShade),
            ("outdoor_shades", Role::OutdoorShade),
        ] {
            for (i, s) in array(&face[key]).iter().enumerate() {
                self.surface(s, &format!("{at}.{key}[{i}]"), role, false, &[])?;
            }
        }
        Ok(())
    }

    /// A polygon as points in metres.
    fn points(&self, v: &Value, at: &str) -> Result<Vec<DVec3>, ImportProblem> {
        let pts = v
            .as_array()
            .ok_or_else(|| ImportProblem::path(at, "expected a list of [x, y, z] points"))?;
        pts.iter()
            .enumerate()
            .map(|(j, p)| {
                let c: Vec<f64> = array(p).iter().filter_map(Value::as_f64).collect();
                if c.len() != 3 || !c.iter().all(|x| x.is_finite()) {
                    return Err(ImportProblem::path(
                        format!("{at}[{j}]"),
                        "expected [x, y, z] numbers",
                    ));
                }
                Ok(DVec3::new(c[0], c[1], c[2]) * self.scale)
            })
            .collect()
    }

    fn boundary(&self, geometry: &Value, at: &str) -> Result<Vec<DVec3>, ImportProblem> {
        if geometry["type"] != "Face3D" {
            return Err(ImportProblem::path(at, "expected a Face3D geometry"));
        }
        self.points(&geometry["boundary"], &format!("{at}.boundary"))
    }

    /// Adds one planar object's triangles (minus `cut`) under its material.
    fn surface(
        &mut self,
        obj: &Value,
        at: &str,
        role: Role,
        exterior: bool,
        cut: &[Vec<DVec3>],
    ) -> Result<(), ImportProblem> {
        let g_at = format!("{at}.geometry");
        let outer = self.boundary(&obj["geometry"], &g_at)?;
        let mut holes = Vec::new();
        for (k, h) in array(&obj["geometry"]["holes"]).iter().enumerate() {
            holes.push(self.points(h, &format!("{g_at}.holes[{k}]"))?);
        }
        holes.extend(cut.iter().cloned());
        let triangles =
            triangulate_with_holes(&outer, &holes).map_err(|m| ImportProblem::path(&g_at, m))?;
        let name = self.material(obj, at, role, exterior)?;
        self.out.face_count += 1;
        self.out.note_use(Some(&name), Place::Path(at.to_owned()));
        self.out.push(Some(name), triangles);
        Ok(())
    }

    /// The material name of an object, its definition added to the file's materials.
    fn material(
        &mut self,
        obj: &Value,
        at: &str,
        role: Role,
        exterior: bool,
    ) -> Result<String, ImportProblem> {
        let radiance = &obj["properties"]["radiance"];
        if let Some(id) = radiance["modifier"].as_str() {
            return self.modifier(id, &format!("{at}.properties.radiance.modifier"));
        }
        let glazed = role == Role::Aperture || (role == Role::Door && obj["is_glass"] == true);
        if glazed {
            if let Some(c) = obj["properties"]["energy"]["construction"].as_str() {
                if let Some(tau) = self.construction_vt(c) {
                    self.define(
                        Material::glass(c, tau),
                        format!("construction {c}"),
                        Vec::new(),
                    )?;
                    return Ok(c.to_owned());
                }
            }
            let (name, tau) = if exterior {
                GENERIC_EXTERIOR_WINDOW
            } else {
                GENERIC_INTERIOR_WINDOW
            };
            self.define(
                Material::glass(name, tau),
                "Honeybee default".to_owned(),
                Vec::new(),
            )?;
            return Ok(name.to_owned());
        }
        if role == Role::Face && obj["face_type"] == "AirBoundary" {
            self.define(
                Material::opening(AIR_BOUNDARY),
                "Honeybee air boundary".to_owned(),
                Vec::new(),
            )?;
            return Ok(AIR_BOUNDARY.to_owned());
        }
        let (name, rho) = match role {
            Role::Face => match obj["face_type"].as_str() {
                Some("Floor") => GENERIC_FLOOR,
                Some("RoofCeiling") => GENERIC_CEILING,
                _ => GENERIC_WALL,
            },
            Role::Door => GENERIC_DOOR,
            Role::IndoorShade => GENERIC_INTERIOR_SHADE,
            Role::OutdoorShade => GENERIC_EXTERIOR_SHADE,
            Role::ContextShade | Role::Aperture => GENERIC_CONTEXT,
        };
        self.define(
            Material::opaque(name, rho),
            "Honeybee default".to_owned(),
            Vec::new(),
        )?;
        Ok(name.to_owned())
    }

    /// A radiance modifier of the model by identifier.
    fn modifier(&mut self, id: &str, at: &str) -> Result<String, ImportProblem> {
        let modifiers = array(&self.model["properties"]["radiance"]["modifiers"]);
        let Some((i, m)) = modifiers
            .iter()
            .enumerate()
            .find(|(_, m)| m["identifier"] == id)
        else {
            return Err(ImportProblem::path(
                at,
                format!("modifier {id:?} is not in properties.radiance.modifiers"),
            ));
        };
        let m_at = format!("properties.radiance.modifiers[{i}]");
        let converted = convert_modifier(m).map_err(|e| ImportProblem::path(&m_at, e))?;
        let notes = converted
            .1
            .into_iter()
            .map(|w| (Place::Path(m_at.clone()), w))
            .collect();
        self.define(converted.0, m_at, notes)?;
        Ok(id.to_owned())
    }

    /// Visible transmittance of a window construction, from its materials.
    fn construction_vt(&self, id: &str) -> Option<f64> {
        let energy = &self.model["properties"]["energy"];
        let c = array(&energy["constructions"])
            .iter()
            .find(|c| c["identifier"] == id)?;
        let mut vt = 1.0;
        let mut any = false;
        for layer in array(&c["materials"]) {
            let m = array(&energy["materials"])
                .iter()
                .find(|m| m["identifier"] == *layer)?;
            let t = match m["type"].as_str()? {
                "EnergyWindowMaterialSimpleGlazSys" => m["vt"].as_f64()?,
                "EnergyWindowMaterialGlazing" => m["visible_transmittance"].as_f64()?,
                _ => continue,
            };
            vt *= t;
            any = true;
        }
        (any && vt > 0.0 && vt <= 1.0).then_some(vt)
    }

    fn define(
        &mut self,
        material: Material,
        origin: String,
        notes: Vec<(Place, String)>,
    ) -> Result<(), ImportProblem> {
        if let Some(old) = self
            .out
            .materials
            .iter()
            .find(|m| m.material.name == material.name)
        {
            if old.material != material {
                return Err(ImportProblem::path(
                    origin,
                    format!(
                        "material {:?} is defined twice, differently ({})",
                        material.name, old.origin
                    ),
                ));
            }
            return Ok(());
        }
        self.out.materials.push(FileMaterial {
            material,
            origin,
            notes,
        });
        Ok(())
    }

    /// `properties.radiance.sensor_grids`: each sensor's `pos` and `dir`.
    fn sensor_grids(&mut self) -> Result<(), ImportProblem> {
        for (i, g) in array(&self.model["properties"]["radiance"]["sensor_grids"])
            .iter()
            .enumerate()
        {
            let at = format!("properties.radiance.sensor_grids[{i}]");
            let name = g["identifier"]
                .as_str()
                .ok_or_else(|| ImportProblem::path(&at, "a sensor grid needs an identifier"))?;
            let mut points = Vec::new();
            for (j, s) in array(&g["sensors"]).iter().enumerate() {
                let s_at = format!("{at}.sensors[{j}]");
                let xyz = |k: &str| -> Result<DVec3, ImportProblem> {
                    let c: Vec<f64> = array(&s[k]).iter().filter_map(Value::as_f64).collect();
                    if c.len() != 3 || !c.iter().all(|x| x.is_finite()) {
                        return Err(ImportProblem::path(
                            format!("{s_at}.{k}"),
                            "expected [x, y, z] numbers",
                        ));
                    }
                    Ok(DVec3::new(c[0], c[1], c[2]))
                };
                let dir = skyband::geometry::unit_direction(xyz("dir")?).ok_or_else(|| {
                    ImportProblem::path(format!("{s_at}.dir"), "the direction is zero")
                })?;
                points.push((xyz("pos")? * self.scale, dir));
            }
            if points.is_empty() {
                return Err(ImportProblem::path(&at, "a sensor grid without sensors"));
            }
            self.out.grids.push(Grid {
                name: name.to_owned(),
                layout: GridLayout::Points(points),
            });
        }
        Ok(())
    }
}

/// A Honeybee radiance modifier (`Plastic`, `Metal`, `Glass`) as the
/// Radiance primitive it stands for, converted by Radiance's rules.
fn convert_modifier(m: &Value) -> Result<(Material, Vec<String>), String> {
    let id = m["identifier"].as_str().unwrap_or("").to_owned();
    let num = |k: &str| -> Result<f64, String> {
        m[k].as_f64()
            .ok_or_else(|| format!("{id}: missing number {k}"))
    };
    let (kind, reals) = match m["type"].as_str().unwrap_or("") {
        t @ ("Plastic" | "Metal") => (
            t.to_ascii_lowercase(),
            vec![
                num("r_reflectance")?,
                num("g_reflectance")?,
                num("b_reflectance")?,
                m["specularity"].as_f64().unwrap_or(0.0),
                m["roughness"].as_f64().unwrap_or(0.0),
            ],
        ),
        "Glass" => {
            let mut r = vec![num("r_transmissivity")?, num("g_transmissivity")?, num("b_transmissivity")?];
            if let Some(n) = m["refraction_index"].as_f64() {
                r.push(n);
            }
            ("glass".to_owned(), r)
        }
        other => {
            return Err(format!(
                "{id}: modifier type {other:?} is not read (Plastic, Metal and Glass are; or define [materials.{id}] in the scene)"
            ))
        }
    };
    let p = Primitive {
        line: 0,
        modifier: "void".to_owned(),
        kind,
        identifier: id,
        strings: Vec::new(),
        integers: Vec::new(),
        reals,
        alias_of: None,
    };
    let c = convert_material(&p)?;
    Ok((c.material, c.warning.into_iter().collect()))
}
