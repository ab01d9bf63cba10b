//! Interreflection between surfaces (design §1, "Interreflection").
//!
//! Surfaces are cut into patches ([`patches`]), each with one exitance per
//! side (surfaces are two-sided). The form factors come from the same band
//! kernel: at a patch centre, [`crate::bands::surface_samples`] lists the
//! surface points seen with their quadrature weights, which are summed per
//! patch side seen. The system `M = ρ (E₀ + F M / π)` — E₀ the direct
//! illuminance from sky, ground and sun — is solved by Gauss–Seidel until the
//! largest change is below [`SOLVER_TOLERANCE`] of the largest exitance (not a
//! fixed number of bounces). A final gather at any point then reads the
//! exitance of the surface seen, at the position seen, interpolated smoothly
//! over the patch grid, so images show no patch facets.
//!
//! ```toml
//! [settings]
//! interreflection = true
//! patch_size = 0.5        # metres, optional (default: scene diagonal / 10)
//! ```

pub mod patches;

use glam::DVec3;
use rayon::prelude::*;

use crate::bands::{surface_samples_with, BandSettings, Scratch, SurfaceLuminance};
use crate::geometry::MaterialKind;
use crate::Scene;
use patches::{barycentric, Subdivision};

/// Gauss–Seidel stops when no exitance changes by more than this fraction
/// of the largest exitance.
pub const SOLVER_TOLERANCE: f64 = 1e-9;
/// Safety limit on solver sweeps (reached only with reflectances near 1).
pub const SOLVER_MAX_SWEEPS: usize = 10_000;
/// Default patch size as a fraction of the scene's bounding-box diagonal.
pub const DEFAULT_PATCH_FRACTION_OF_DIAGONAL: f64 = 0.1;
/// Base bands of the kernel runs that give form factors and direct light.
const FORM_FACTOR_BASE_BANDS: u32 = 16;
/// Refinement depth of those runs.
const FORM_FACTOR_MAX_DEPTH: u32 = 3;
/// Most divisions per triangle edge.
const MAX_DIVISIONS: u32 = 64;

/// A solved interreflection: exitance (lm/m²) per patch side.
#[derive(Clone, Debug, Default)]
pub struct Radiosity {
    subdivisions: Vec<Subdivision>,
    /// Luminous reflectance per triangle (0 for glass).
    reflectance: Vec<f64>,
    /// Exitance per patch side: index 2·patch + side (0 front, 1 back).
    exitance: Vec<f64>,
    /// Direct illuminance E₀ per patch side.
    direct: Vec<f64>,
    /// Interpolation nodes per triangle side: offset into `node_values`.
    node_offsets: Vec<u32>,
    node_values: Vec<f64>,
    /// Patch areas (m²), per patch.
    areas: Vec<f64>,
    /// The scene's triangles, to locate points seen on them.
    triangles: Vec<crate::geometry::Triangle>,
    pub sweeps: usize,
}

/// One row of the form-factor matrix: (patch side, weight) with
/// `E_i = Σ weight · M_j / π`.
type Row = Vec<(u32, f64)>;

impl Radiosity {
    /// The patch size used when the scene sets none.
    pub fn default_patch_size(scene: &Scene) -> f64 {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for t in scene.triangles() {
            for v in t.vertices {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        ((hi - lo).length() * DEFAULT_PATCH_FRACTION_OF_DIAGONAL).max(1e-3)
    }

    /// Solves the interreflection of `scene` with direct light from its sky,
    /// ground and sun.
    pub fn solve(scene: &Scene, patch_size_m: f64) -> Radiosity {
        Self::solve_with(scene, patch_size_m, &|_, _, parts_lux| parts_lux)
    }

    /// Solves with the direct illuminance given by `direct(point, normal,
    /// kernel_lux)`, where `kernel_lux` is what sky, ground and sun give there
    /// (used by tests to light a room by a point source instead).
    pub fn solve_with(
        scene: &Scene,
        patch_size_m: f64,
        direct: &(dyn Fn(DVec3, DVec3, f64) -> f64 + Sync),
    ) -> Radiosity {
        let tris = scene.triangles();
        let materials = scene.materials();
        let mut subdivisions = Vec::with_capacity(tris.len());
        let mut reflectance = Vec::with_capacity(tris.len());
        let mut first = 0u32;
        let mut centres = Vec::new();
        let mut areas = Vec::new();
        for t in tris {
            let m = &materials[t.material as usize];
            let opaque = matches!(m.kind, MaterialKind::Opaque);
            let [a, b, c] = t.vertices;
            let longest = (b - a).length().max((c - b).length()).max((a - c).length());
            let k = if opaque {
                ((longest / patch_size_m).ceil() as u32).clamp(1, MAX_DIVISIONS)
            } else {
                0
            };
            let sub = Subdivision { k, first };
            first += sub.patch_count();
            if k > 0 {
                for (c, area) in sub.geometry(t) {
                    centres.push((c, t.normal()));
                    areas.push(area);
                }
            }
            subdivisions.push(sub);
            reflectance.push(if opaque {
                m.reflectance_luminous()
            } else {
                0.0
            });
        }
        let mut rad = Radiosity {
            subdivisions,
            reflectance,
            areas,
            triangles: tris.to_vec(),
            ..Default::default()
        };
        let patch_count = centres.len();
        // Form factors need less precision than the final gather (they carry
        // the interreflected part only): fewer base bands, shallow refinement.
        let form_factor_bands = BandSettings {
            base_bands: FORM_FACTOR_BASE_BANDS,
            max_depth: FORM_FACTOR_MAX_DEPTH,
            ..scene.settings().bands
        };
        // Form factors and direct light, one kernel run per patch side.
        let rows: Vec<(f64, Row)> = (0..2 * patch_count)
            .into_par_iter()
            .map_init(
                || (Scratch::default(), Vec::new()),
                |(scratch, samples), ps| {
                    let (c, n) = centres[ps / 2];
                    let n = if ps % 2 == 0 { n } else { -n };
                    samples.clear();
                    let parts =
                        surface_samples_with(scene, c, n, form_factor_bands, samples, scratch);
                    let kernel = parts.sky_lux + parts.ground_lux + scene.direct_sun_lux(c, n);
                    let e0 = direct(c, n, kernel);
                    let mut row: Row = samples
                        .iter()
                        .filter_map(|s| {
                            rad.patch_side_at(s.triangle, s.point, s.direction)
                                .map(|j| (j, s.weight))
                        })
                        .collect();
                    row.sort_by_key(|e| e.0);
                    row.dedup_by(|a, b| {
                        if a.0 == b.0 {
                            b.1 += a.1;
                            true
                        } else {
                            false
                        }
                    });
                    (e0, row)
                },
            )
            .collect();
        rad.direct = rows.iter().map(|r| r.0).collect();
        let rho: Vec<f64> = (0..2 * patch_count)
            .map(|ps| rad.reflectance_of_patch(ps / 2))
            .collect();
        // Gauss–Seidel on M = ρ (E₀ + Σ F M / π).
        let mut m: Vec<f64> = (0..2 * patch_count)
            .map(|i| rho[i] * rad.direct[i])
            .collect();
        let inv_pi = 1.0 / std::f64::consts::PI;
        for sweep in 0..SOLVER_MAX_SWEEPS {
            let mut change: f64 = 0.0;
            let mut largest: f64 = 0.0;
            for i in 0..2 * patch_count {
                let gathered: f64 = rows[i].1.iter().map(|&(j, w)| w * m[j as usize]).sum();
                let new = rho[i] * (rad.direct[i] + gathered * inv_pi);
                change = change.max((new - m[i]).abs());
                largest = largest.max(new.abs());
                m[i] = new;
            }
            rad.sweeps = sweep + 1;
            if change <= SOLVER_TOLERANCE * largest {
                break;
            }
        }
        rad.exitance = m;
        rad.build_nodes();
        rad
    }

    fn reflectance_of_patch(&self, patch: usize) -> f64 {
        let t = self
            .subdivisions
            .partition_point(|s| (s.first + s.patch_count()) as usize <= patch);
        self.reflectance[t]
    }

    /// The patch side of triangle `tri` seen at `point` along `direction`.
    fn patch_side_at(&self, tri: u32, point: DVec3, direction: DVec3) -> Option<u32> {
        let sub = self.subdivisions[tri as usize];
        if sub.k == 0 {
            return None;
        }
        let t = &self.triangles[tri as usize];
        let (u, v) = barycentric(t, point);
        let (local, _, _) = sub.locate(u, v);
        let side = (direction.dot(t.normal()) > 0.0) as u32;
        Some(2 * (sub.first + local) + side)
    }

    fn build_nodes(&mut self) {
        self.node_offsets.clear();
        self.node_values.clear();
        for sub in self.subdivisions.clone() {
            self.node_offsets.push(self.node_values.len() as u32);
            if sub.k == 0 {
                continue;
            }
            let nodes = ((sub.k + 1) * (sub.k + 2) / 2) as usize;
            for side in 0..2 {
                let mut sum = vec![0.0; nodes];
                let mut count = vec![0u32; nodes];
                for (local, corners) in sub.patches().iter().enumerate() {
                    let value = self.exitance[(2 * (sub.first as usize + local)) + side];
                    for &(i, j) in corners {
                        let n = node_slot(sub.k, i, j);
                        sum[n] += value;
                        count[n] += 1;
                    }
                }
                self.node_values
                    .extend(sum.iter().zip(&count).map(|(s, &c)| s / c.max(1) as f64));
            }
        }
    }

    /// Exitance (lm/m²) of patch side `index` (2·patch + side).
    pub fn exitance(&self) -> &[f64] {
        &self.exitance
    }

    /// Direct illuminance (lux) of each patch side.
    pub fn direct(&self) -> &[f64] {
        &self.direct
    }

    /// Patch areas, m² (per patch, both sides share it).
    pub fn areas(&self) -> &[f64] {
        &self.areas
    }

    pub fn patch_count(&self) -> usize {
        self.areas.len()
    }
}

/// Position of grid node (i, j) in a triangle's node list (row i has k + 1 − i nodes).
fn node_slot(k: u32, i: u32, j: u32) -> usize {
    let row_start: u32 = (0..i).map(|r| k + 1 - r).sum();
    (row_start + j) as usize
}

impl SurfaceLuminance for Radiosity {
    fn luminance_cd_m2(&self, triangle: u32, point: DVec3, towards_viewer: DVec3) -> f64 {
        let sub = self.subdivisions[triangle as usize];
        if sub.k == 0 {
            return 0.0;
        }
        let t = &self.triangles[triangle as usize];
        let (u, v) = barycentric(t, point);
        let (_, nodes, w) = sub.locate(u, v);
        let side = (towards_viewer.dot(t.normal()) > 0.0) as usize;
        let count = ((sub.k + 1) * (sub.k + 2) / 2) as usize;
        let base = self.node_offsets[triangle as usize] as usize + side * count;
        let m: f64 = nodes
            .iter()
            .zip(w)
            .map(|(&(i, j), w)| w * self.node_values[base + node_slot(sub.k, i, j)])
            .sum();
        m / std::f64::consts::PI
    }
}
