//! Parts of faces inside or against other solids.
//!
//! Models let solids touch and run through each other: a façade's fins
//! stand against its wall and pass through its balcony slabs, a shelf's
//! sides run into the wall, a cabinet's back lies against it. A face's
//! part inside another solid, or pressed against one of its faces, is never
//! seen and gets no light. Elements laid across it would have nodes there
//! that get no light and pull their neighbours' quadratics down (on the
//! fig. 8 building the light the bays between the fins reflect came out
//! half of its converged value), and a small face taken as one value at its
//! centre was dark altogether when that centre fell inside a slab.
//!
//! A point of a face is *buried* on one side when rays from it on that
//! side first meet a closed shell other than its own from that shell's
//! inside ([`crate::geometry::closed`]). The rays leave in fixed directions tilted
//! off the normal; any of them saying so counts, so that a point on another
//! solid's face (the fin's side along the slab's underside) is buried too.
//!
//! * A grid region ([`super::regions`]) that other solids' faces cross or
//!   touch takes the lines where they do as grid lines (those along its
//!   grid's directions), and its slabs whose middle is buried on every
//!   side that can be lit are left out. A region buried all over gets no
//!   elements ([`RegionShape::Buried`]).
//! * A constant element is taken at the point nearest its centre that is
//!   not buried.
//!
//! See docs/method.md, "Solids that touch or overlap".

use glam::DVec3;

use super::patches::{Element, Elements};
use super::regions::{cut_grid, Cuts, Region, RegionShape};
use crate::bands::SURFACE_OFFSET_M;
use crate::geometry::closed::Shell;
use crate::geometry::Triangle;
use crate::Scene;

/// The probe rays' tilts off the normal along the face's two tangents:
/// four directions on each side, none in a coordinate plane of the
/// tangent frame (axis-aligned models are the rule, and a ray along a face
/// would graze it).
const PROBE_TILTS: [(f64, f64); 4] = [(0.61, 0.37), (-0.37, 0.61), (-0.61, -0.37), (0.37, -0.61)];
/// Candidate points of a constant element's triangle: its barycentric grid
/// of this many steps per edge, the boundary left out (10 points).
const CANDIDATE_STEPS: u32 = 6;
/// A triangle's vertex lies in a region's plane within this fraction of
/// the region's size (coordinates written to about six digits).
const PLANE_RELATIVE: f64 = 1e-6;

/// The scene's closed shells, for the burial test.
pub struct Solids<'a> {
    scene: &'a Scene,
    shells: &'a [Option<Shell>],
}

impl<'a> Solids<'a> {
    pub fn new(scene: &'a Scene, shells: &'a [Option<Shell>]) -> Solids<'a> {
        Solids { scene, shells }
    }

    /// Whether `p`, a point of scene triangle `own` in a plane with unit
    /// normal `normal`, is buried on the side `side` faces.
    fn buried_side(&self, p: DVec3, own: u32, normal: DVec3, side: DVec3) -> bool {
        let own_shell = self.shells[own as usize].map(|s| s.id);
        let (t1, t2) = tangents(normal);
        PROBE_TILTS.iter().any(|&(a, b)| {
            let d = (side + t1 * a + t2 * b).normalize();
            self.inside_other(p, d, own_shell)
        })
    }

    /// Whether `p` is buried on every side that can be lit: the side of
    /// unit normal `lit`, or both sides when `lit` is `None`.
    pub fn buried(&self, p: DVec3, own: u32, normal: DVec3, lit: Option<DVec3>) -> bool {
        match lit {
            Some(n) => self.buried_side(p, own, normal, n),
            None => {
                self.buried_side(p, own, normal, normal)
                    && self.buried_side(p, own, normal, -normal)
            }
        }
    }

    /// Whether the ray from `p` along `d` first meets a closed shell other
    /// than `own_shell` from its inside.
    fn inside_other(&self, p: DVec3, d: DVec3, own_shell: Option<u32>) -> bool {
        let tris = self.scene.triangles();
        let origin = p + d * SURFACE_OFFSET_M;
        let Some(hit) = self.scene.bvh().closest_hit(tris, origin, d, f64::INFINITY) else {
            return false;
        };
        let Some(shell) = self.shells[hit.triangle as usize] else {
            return false;
        };
        if Some(shell.id) == own_shell {
            return false;
        }
        let hits_front = d.dot(tris[hit.triangle as usize].cross()) < 0.0;
        hits_front == shell.front_is_inside
    }

    /// Re-grids the grid regions that other closed solids cross or touch
    /// (see the module docs). `lit_normal[r]` is the unit normal of the
    /// one side of region `r` that can be lit, or `None` when both can.
    pub fn cut_regions(&self, regions: &mut [Region], lit_normal: &[Option<DVec3>]) {
        let tris = self.scene.triangles();
        for (region, &lit) in regions.iter_mut().zip(lit_normal) {
            if !matches!(region.shape, RegionShape::Grid(_)) {
                continue;
            }
            let (segments, crossing) = self.crossings(region);
            if segments.is_empty() {
                continue;
            }
            let own = region.triangles[0];
            let normal = tris[own as usize].normal();
            let buried = |p: DVec3| self.buried(p, own, normal, lit);
            let cuts = Cuts {
                segments: &segments,
                triangles: crossing,
                buried: &buried,
            };
            if let Some(g) = cut_grid(tris, region, cuts) {
                region.shape = if g.inside.iter().any(|&x| x) {
                    RegionShape::Grid(g)
                } else {
                    RegionShape::Buried
                };
            }
        }
    }

    /// The segments along which triangles of other closed shells cross or
    /// lie in the plane of `region`, within its bounding box, and how many
    /// triangles gave them.
    fn crossings(&self, region: &Region) -> (Vec<[DVec3; 2]>, usize) {
        let tris = self.scene.triangles();
        let first = &tris[region.triangles[0] as usize];
        let own_shell = self.shells[region.triangles[0] as usize].map(|s| s.id);
        let (lo, hi) = region.triangles.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), &t| {
                let v = tris[t as usize].vertices;
                (
                    lo.min(v[0]).min(v[1]).min(v[2]),
                    hi.max(v[0]).max(v[1]).max(v[2]),
                )
            },
        );
        let eps = PLANE_RELATIVE * (hi - lo).length();
        let (o, n) = (first.vertices[0], first.normal());
        let mut found: Vec<u32> = Vec::new();
        self.scene.bvh().for_each_overlapping(
            lo - DVec3::splat(eps),
            hi + DVec3::splat(eps),
            |leaf| {
                found.extend(leaf.iter().copied().filter(|&t| {
                    let shell = self.shells[t as usize].map(|s| s.id);
                    shell.is_some() && shell != own_shell
                }));
                false
            },
        );
        found.sort_unstable();
        let mut segments = Vec::new();
        let mut crossing = 0;
        for t in found {
            let before = segments.len();
            plane_cut(&tris[t as usize], o, n, eps, &mut segments);
            crossing += usize::from(segments.len() > before);
        }
        (segments, crossing)
    }
}

/// The segments where triangle `t` meets the plane through `o` with unit
/// normal `n`: its edges when it lies in the plane, else the chord where it
/// crosses it.
fn plane_cut(t: &Triangle, o: DVec3, n: DVec3, eps: f64, out: &mut Vec<[DVec3; 2]>) {
    let v = t.vertices;
    let d = v.map(|p| n.dot(p - o));
    let on = d.map(|x| x.abs() <= eps);
    if on.iter().all(|&x| x) {
        out.extend((0..3).map(|k| [v[k], v[(k + 1) % 3]]));
        return;
    }
    let mut ends: Vec<DVec3> = (0..3).filter(|&k| on[k]).map(|k| v[k]).collect();
    for k in 0..3 {
        let (a, b) = (k, (k + 1) % 3);
        if !on[a] && !on[b] && d[a] * d[b] < 0.0 {
            ends.push(v[a] + (v[b] - v[a]) * (d[a] / (d[a] - d[b])));
        }
    }
    if let [p, q] = ends[..] {
        out.push([p, q]);
    }
}

/// The unit normal of the one side that can be lit of a plane with
/// canonical normal `canon` whose side `inside` (0 faces `canon`) is
/// inside a closed shell, or `None` when both sides can be lit.
pub fn lit_normal(canon: DVec3, inside: Option<u8>) -> Option<DVec3> {
    inside.map(|side| if side == 0 { -canon } else { canon })
}

/// Two unit tangents of a plane with unit normal `n`.
fn tangents(n: DVec3) -> (DVec3, DVec3) {
    let helper = if n.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    let t1 = n.cross(helper).normalize();
    (t1, n.cross(t1))
}

/// Moves every constant element's point to the candidate nearest its
/// centre that is not buried (it stays put when none is free).
pub fn unbury_constants(elements: &mut Elements, solids: &Solids<'_>) {
    let tris = solids.scene.triangles();
    let mut members: std::collections::BTreeMap<u32, Vec<usize>> = Default::default();
    for (k, e) in elements.elements.iter().enumerate() {
        if let Element::Constant { point } = e {
            members.entry(*point).or_default().push(k);
        }
    }
    for (point, triangles) in members {
        let node = elements.points[point as usize];
        let lit = lit_normal(node.normal, node.inside);
        let own = node.triangle;
        if !solids.buried(node.point, own, node.normal, lit) {
            continue;
        }
        let centre = node.point;
        let mut candidates: Vec<DVec3> = triangles
            .iter()
            .flat_map(|&k| interior_points(tris[k].vertices))
            .collect();
        candidates.sort_by(|a, b| {
            (*a - centre)
                .length_squared()
                .total_cmp(&(*b - centre).length_squared())
        });
        if let Some(&p) = candidates
            .iter()
            .find(|&&p| !solids.buried(p, own, node.normal, lit))
        {
            elements.points[point as usize].point = p;
        }
    }
}

/// The inner points of a triangle's barycentric grid.
fn interior_points([a, b, c]: [DVec3; 3]) -> impl Iterator<Item = DVec3> {
    let n = CANDIDATE_STEPS;
    (1..n).flat_map(move |i| {
        (1..n - i).map(move |j| {
            let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
            a * (1.0 - u - v) + b * u + c * v
        })
    })
}
