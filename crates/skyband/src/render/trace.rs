//! Primary rays: what each image sample sees, and everything about it that
//! is cheap to know exactly (the sky's luminance, direct sun with its shadow
//! ray, glass in front); the diffuse illuminance comes later, from
//! [`super::interpolate`].
//!
//! Every surface sample carries a *surface key*: the plane and material it
//! lies on. Coplanar triangles of one material share a key, so the smooth
//! illuminance field can be interpolated across the triangle edges of a
//! face but never across an edge between faces. The ground, an infinite
//! plane at z = 0 with the scene's ground reflectance, has its own key.
//!
//! ```toml
//! [ground]
//! reflectance = 0.25     # the ground plane z = 0 as seen in images
//! [materials.pane]
//! kind = "glass"         # seen through, scaled by its transmittance
//! transmittance = 0.8
//! ```

use crate::math;
use std::collections::HashMap;

use glam::DVec3;

use crate::geometry::MaterialKind;
use crate::{Evaluator, Scene};

/// Nothing (outside a fisheye's circle, below the horizon under ground).
pub const KEY_NONE: u32 = 0;
/// The sky.
pub const KEY_SKY: u32 = 1;
/// The sun's disc.
pub const KEY_SUN: u32 = 2;
/// The ground plane z = 0.
pub const KEY_GROUND: u32 = 3;
/// First key of the triangle planes.
pub const KEY_FIRST_PLANE: u32 = 4;

/// Angular radius of the sun's disc, degrees (0.533° diameter; Radiance
/// gendaymtx / gendaylit, docs/formulas.md §3.3).
pub const SUN_RADIUS_DEG: f64 = 0.2665;
/// Most glass layers a primary ray passes through before it gives up.
const MAX_GLASS_LAYERS: usize = 8;
/// Step past a glass hit before tracing on, relative to the ray length (m/m).
const GLASS_STEP: f64 = 1e-7;
/// A surface hit no farther than this fraction beyond the ground plane's
/// hit lies on the ground (the two distances of a floor at z = 0 differ by
/// rounding only), and is what the ray sees.
const ON_GROUND_REL: f64 = 1e-9;
/// Quantisation of plane normals and offsets for surface keys (unit normal
/// components to 1e-6, offsets to 0.1 mm).
const NORMAL_QUANTUM: f64 = 1e-6;
const OFFSET_QUANTUM_M: f64 = 1e-4;

/// A plane of the scene: unit normal and offset (n·x = d).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    pub normal: DVec3,
    pub offset: f64,
}

/// Surface keys of the scene's triangles.
#[derive(Clone, Debug)]
pub struct SurfaceKeys {
    /// Key of each triangle.
    pub triangle_key: Vec<u32>,
    /// Plane of each key (index = key; keys below [`KEY_FIRST_PLANE`] hold
    /// the ground plane).
    pub planes: Vec<Plane>,
}

impl SurfaceKeys {
    pub fn new(scene: &Scene) -> Self {
        let ground = Plane {
            normal: DVec3::Z,
            offset: 0.0,
        };
        let mut planes = vec![ground; KEY_FIRST_PLANE as usize];
        let mut map: HashMap<(i64, i64, i64, i64, u32), u32> = HashMap::new();
        let mut triangle_key = Vec::with_capacity(scene.triangles().len());
        for t in scene.triangles() {
            let mut n = t.normal();
            // Canonical orientation: the largest component positive.
            let big = if n.x.abs() >= n.y.abs() && n.x.abs() >= n.z.abs() {
                n.x
            } else if n.y.abs() >= n.z.abs() {
                n.y
            } else {
                n.z
            };
            if big < 0.0 {
                n = -n;
            }
            let d = n.dot(t.vertices[0]);
            let q = |v: f64, step: f64| (v / step).round() as i64;
            let k = (
                q(n.x, NORMAL_QUANTUM),
                q(n.y, NORMAL_QUANTUM),
                q(n.z, NORMAL_QUANTUM),
                q(d, OFFSET_QUANTUM_M),
                t.material,
            );
            let next = planes.len() as u32;
            let key = *map.entry(k).or_insert_with(|| {
                planes.push(Plane {
                    normal: n,
                    offset: d,
                });
                next
            });
            triangle_key.push(key);
        }
        Self {
            triangle_key,
            planes,
        }
    }
}

/// What one image sample sees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub key: u32,
    /// The surface point (surface keys only).
    pub point: DVec3,
    /// Its normal, facing the camera.
    pub normal: DVec3,
    /// Reflectance of the surface, per channel.
    pub reflectance: [f64; 3],
    /// Transmittance of the glass passed on the way, per channel.
    pub through: [f64; 3],
    /// Luminance seen directly: the sky, the sun's disc, glass reflections (cd/m²).
    pub emitted: [f64; 3],
    /// Direct sun at the point, after its shadow ray (lux).
    pub sun_lux: f64,
}

impl Sample {
    pub fn is_surface(&self) -> bool {
        self.key >= KEY_GROUND
    }

    /// The sample's luminance given the diffuse illuminance at its point.
    #[inline]
    pub fn luminance(&self, diffuse_lux: f64) -> [f64; 3] {
        let mut out = self.emitted;
        if self.is_surface() {
            let e = (diffuse_lux + self.sun_lux) / std::f64::consts::PI;
            for (c, o) in out.iter_mut().enumerate() {
                *o += self.through[c] * self.reflectance[c] * e;
            }
        }
        out
    }
}

/// Traces primary rays through a scene.
pub struct Tracer<'a> {
    pub evaluator: &'a Evaluator<'a>,
    pub keys: &'a SurfaceKeys,
    sun_dir: Option<DVec3>,
    sun_luminance: f64,
    cos_sun_radius: f64,
    ground_luminance: f64,
}

impl<'a> Tracer<'a> {
    pub fn new(evaluator: &'a Evaluator<'a>, keys: &'a SurfaceKeys) -> Self {
        let cos_sun_radius = math::cos(SUN_RADIUS_DEG.to_radians());
        let (sun_dir, sun_luminance) = match evaluator.daylight().sun() {
            Some(s) if s.position.altitude_deg > 0.0 && s.direct_normal_illuminance_lux > 0.0 => {
                let omega = 2.0 * std::f64::consts::PI * (1.0 - cos_sun_radius);
                (
                    Some(s.position.direction()),
                    s.direct_normal_illuminance_lux / omega,
                )
            }
            _ => (None, 0.0),
        };
        Self {
            evaluator,
            keys,
            sun_dir,
            sun_luminance,
            cos_sun_radius,
            ground_luminance: evaluator.ground_luminance_cd_m2(),
        }
    }

    /// Luminance of the open sky (and the sun's disc) in direction `dir`
    /// (unit), and whether that is the sun.
    #[inline]
    pub fn sky(&self, dir: DVec3) -> (f64, bool) {
        let mut l = self.evaluator.daylight().sky().luminance_cd_m2(dir);
        let mut sun = false;
        if let Some(s) = self.sun_dir {
            if dir.dot(s) >= self.cos_sun_radius {
                l += self.sun_luminance;
                sun = true;
            }
        }
        (l, sun)
    }

    /// What the ray `origin + t·dir` sees; `dir` need not be unit length.
    pub fn trace(&self, origin: DVec3, dir: DVec3) -> Sample {
        let scene = self.evaluator.scene();
        let len = dir.length();
        let unit = dir / len;
        let mut through = [1.0f64; 3];
        let mut emitted = [0.0f64; 3];
        let mut o = origin;
        for _ in 0..MAX_GLASS_LAYERS {
            let hit = scene
                .bvh()
                .closest_hit(scene.triangles(), o, dir, f64::INFINITY);
            let ground_t = (o.z > 0.0 && dir.z < 0.0).then(|| -o.z / dir.z);
            let take_ground = match (hit, ground_t) {
                (_, None) => false,
                (None, Some(_)) => true,
                // A surface on the ground plane (a floor at z = 0) lies on
                // the ground and is what the ray sees, however the two
                // distances round.
                (Some(h), Some(g)) => g < h.t * (1.0 - ON_GROUND_REL),
            };
            if take_ground {
                let g = ground_t.expect("checked");
                let mut p = o + dir * g;
                p.z = 0.0;
                return Sample {
                    key: KEY_GROUND,
                    point: p,
                    normal: DVec3::Z,
                    reflectance: [scene.ground_reflectance(); 3],
                    through,
                    emitted,
                    sun_lux: self.evaluator.direct_sun_lux(p, DVec3::Z),
                };
            }
            let Some(h) = hit else {
                // Open sky, or nothing below the horizon from under the ground.
                let (key, l) = if unit.z > 0.0 {
                    let (l, sun) = self.sky(unit);
                    (if sun { KEY_SUN } else { KEY_SKY }, l)
                } else {
                    (KEY_NONE, 0.0)
                };
                for c in 0..3 {
                    emitted[c] += through[c] * l;
                }
                return Sample {
                    key,
                    point: DVec3::ZERO,
                    normal: DVec3::Z,
                    reflectance: [0.0; 3],
                    through,
                    emitted,
                    sun_lux: 0.0,
                };
            };
            let tri = &scene.triangles()[h.triangle as usize];
            let material = &scene.materials()[tri.material as usize];
            let mut n = tri.normal();
            if n.dot(dir) > 0.0 {
                n = -n;
            }
            let p = o + dir * h.t;
            match material.kind {
                MaterialKind::Glass {
                    normal_transmittance,
                } => {
                    // Specular reflection of the open sky or ground (not
                    // traced further), then on through the pane.
                    let mirror = unit - n * (2.0 * unit.dot(n));
                    let env = if mirror.z > 0.0 {
                        self.evaluator.daylight().sky().luminance_cd_m2(mirror)
                    } else {
                        self.ground_luminance
                    };
                    for c in 0..3 {
                        emitted[c] += through[c] * material.reflectance_rgb[c] * env;
                        through[c] *= normal_transmittance;
                    }
                    o = p + dir * GLASS_STEP;
                    continue;
                }
                _ => {
                    return Sample {
                        key: self.keys.triangle_key[h.triangle as usize],
                        point: p,
                        normal: n,
                        reflectance: material.reflectance_rgb,
                        through,
                        emitted,
                        sun_lux: self.evaluator.direct_sun_lux(p, n),
                    };
                }
            }
        }
        Sample {
            key: KEY_NONE,
            point: DVec3::ZERO,
            normal: DVec3::Z,
            reflectance: [0.0; 3],
            through,
            emitted,
            sun_lux: 0.0,
        }
    }
}
