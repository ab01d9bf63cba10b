//! Which cells have other surfaces close in front of them: a wall meeting
//! the floor, a cabinet standing a few centimetres from a wall, a desk leg on
//! the floor. The exitance there changes over the distance to that surface
//! (the light is cut off), so such cells are split until they are small
//! against it.

use glam::DVec3;

use crate::geometry::{MaterialKind, Triangle};
use crate::Scene;

/// Closest distance from `p` to triangle `t` (Ericson, *Real-Time Collision
/// Detection*, §5.1.5).
pub fn point_triangle_distance(p: DVec3, [a, b, c]: [DVec3; 3]) -> f64 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return ap.length();
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return bp.length();
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (p - (a + ab * v)).length();
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return cp.length();
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (p - (a + ac * w)).length();
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (p - (b + (c - b) * w)).length();
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    (p - (a + ab * v + ac * w)).length()
}

/// Segments shorter than this squared length (m²) are points (Ericson §5.1.9).
const DEGENERATE_SEGMENT_M2: f64 = 1e-30;
/// Off a cell's plane by more than this counts as in front of it (metres).
const IN_FRONT_M: f64 = 1e-7;

/// Closest distance between segments p1q1 and p2q2 (Ericson §5.1.9).
pub fn segment_distance(p1: DVec3, q1: DVec3, p2: DVec3, q2: DVec3) -> f64 {
    let (d1, d2, r) = (q1 - p1, q2 - p2, p1 - p2);
    let (a, e, f) = (d1.dot(d1), d2.dot(d2), d2.dot(r));
    let eps = DEGENERATE_SEGMENT_M2;
    let (s, t);
    if a <= eps && e <= eps {
        return r.length();
    }
    if a <= eps {
        s = 0.0;
        t = (f / e).clamp(0.0, 1.0);
    } else {
        let c = d1.dot(r);
        if e <= eps {
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else {
            let b = d1.dot(d2);
            let denom = a * e - b * b;
            let s0 = if denom > eps {
                ((b * f - c * e) / denom).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let t0 = (b * s0 + f) / e;
            if t0 < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            } else {
                t = t0;
                s = s0;
            }
        }
    }
    ((p1 + d1 * s) - (p2 + d2 * t)).length()
}

/// Whether segment pq crosses triangle t (its boundary included). Points
/// within [`IN_FRONT_M`] of the triangle's plane are on it, and a crossing
/// within that distance outside an edge is on the edge, so that the answer
/// does not hang on rounding where a cell's edge lies in another surface's
/// plane or ends on its edge (a wall on a floor, an overhang on a wall): a
/// segment lying in the plane does not cross it.
fn segment_crosses(p: DVec3, q: DVec3, t: [DVec3; 3]) -> bool {
    let Some(n) = (t[1] - t[0]).cross(t[2] - t[0]).try_normalize() else {
        return false;
    };
    let snap = |d: f64| if d.abs() <= IN_FRONT_M { 0.0 } else { d };
    let (dp, dq) = (snap(n.dot(p - t[0])), snap(n.dot(q - t[0])));
    if (dp > 0.0 && dq > 0.0) || (dp < 0.0 && dq < 0.0) || dp == dq {
        return false;
    }
    let x = p + (q - p) * (dp / (dp - dq));
    let inside = |a: DVec3, b: DVec3| {
        let along = b - a;
        n.dot(along.cross(x - a)) >= -IN_FRONT_M * along.length()
    };
    inside(t[0], t[1]) && inside(t[1], t[2]) && inside(t[2], t[0])
}

/// Closest distance between segment pq and triangle t.
pub fn segment_triangle_distance(p: DVec3, q: DVec3, t: [DVec3; 3]) -> f64 {
    if segment_crosses(p, q, t) {
        return 0.0;
    }
    let mut d = point_triangle_distance(p, t).min(point_triangle_distance(q, t));
    for k in 0..3 {
        d = d.min(segment_distance(p, q, t[k], t[(k + 1) % 3]));
    }
    d
}

/// Closest distance between two triangles (0 when they touch or cross).
pub fn triangle_distance(a: [DVec3; 3], b: [DVec3; 3]) -> f64 {
    for k in 0..3 {
        if segment_crosses(a[k], a[(k + 1) % 3], b) || segment_crosses(b[k], b[(k + 1) % 3], a) {
            return 0.0;
        }
    }
    let mut d = f64::INFINITY;
    for k in 0..3 {
        d = d
            .min(point_triangle_distance(a[k], b))
            .min(point_triangle_distance(b[k], a));
        for l in 0..3 {
            d = d.min(segment_distance(a[k], a[(k + 1) % 3], b[l], b[(l + 1) % 3]));
        }
    }
    d
}

/// Opaque triangles other than `own`, off the cell's plane and part of a
/// surface at least `widths.0` and less than `widths.1` wide (`widths_m`,
/// per triangle), that cross
/// the cell `cell` (normal `normal`) or whose outline comes within `radius`
/// of it on one of its `lit` sides (0: towards `normal`, 1: away from it):
/// (one touches the cell, one's outline is near without touching).
///
/// The outline is the straight runs of its surface's outline that a
/// triangle's edges lie on (`outline`, per triangle and edge; a rectangle's
/// diagonal is none, a tiled wall's edge is one run however it was cut) and
/// the line where it crosses the cell: the light changes across those, not
/// across the middle of a cabinet standing in front of a wall.
pub fn neighbours_within(
    scene: &Scene,
    outline: &[[Option<[DVec3; 2]>; 3]],
    widths_m: &[f64],
    own: &[u32],
    cell: [DVec3; 3],
    normal: DVec3,
    lit: [bool; 2],
    radius: f64,
    (min_width, max_width): (f64, f64),
) -> (bool, bool) {
    let (mut touching, mut near) = (false, false);
    let tris: &[Triangle] = scene.triangles();
    let materials = scene.materials();
    let lo = cell[0].min(cell[1]).min(cell[2]) - DVec3::splat(radius);
    let hi = cell[0].max(cell[1]).max(cell[2]) + DVec3::splat(radius);
    let origin = cell[0];
    // Off the plane by more than this counts as in front (metres).
    let eps = IN_FRONT_M;
    scene.bvh().for_each_overlapping(lo, hi, |leaf| {
        for &ti in leaf {
            let t = &tris[ti as usize];
            if own.contains(&ti)
                || !matches!(materials[t.material as usize].kind, MaterialKind::Opaque)
            {
                continue;
            }
            let width = widths_m[ti as usize];
            if width < min_width || width >= max_width {
                continue;
            }
            let v = t.vertices;
            let heights = v.map(|p| normal.dot(p - origin));
            let front = (lit[0] && heights.iter().any(|&h| h > eps))
                || (lit[1] && heights.iter().any(|&h| h < -eps));
            if !front {
                continue;
            }
            // Crossing the cell touches it; each outline run is near or
            // touches on its own (a window's head under the overhang it
            // holds up is near, however the wall was cut).
            for k in 0..3 {
                touching = touching || segment_crosses(cell[k], cell[(k + 1) % 3], v);
                if let Some([a, b]) = outline[ti as usize][k] {
                    let d = segment_triangle_distance(a, b, cell);
                    let touch = TOUCH_FRACTION * radius;
                    if d < radius && d > touch {
                        near = true;
                        return true;
                    }
                    touching |= d <= touch;
                }
            }
        }
        false
    });
    (touching, near)
}

/// An outline closer to a cell than this fraction of the near radius
/// touches it (3e-7 m at a 1 m cell: rounding, not a gap), in proportion
/// so that a scaled copy of a scene splits the same cells.
const TOUCH_FRACTION: f64 = 1e-6;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_between_simple_triangles() {
        let floor = [
            DVec3::ZERO,
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ];
        // Parallel, 0.3 above.
        let above = floor.map(|p| p + DVec3::new(0.0, 0.0, 0.3));
        assert!((triangle_distance(floor, above) - 0.3).abs() < 1e-12);
        // A wall standing on the floor's hypotenuse edge... touches it.
        let wall = [
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(0.5, 0.5, 2.0),
        ];
        assert_eq!(triangle_distance(floor, wall), 0.0);
        // A post through the middle of the floor crosses it.
        let post = [
            DVec3::new(0.2, 0.2, -1.0),
            DVec3::new(0.3, 0.2, -1.0),
            DVec3::new(0.25, 0.2, 1.0),
        ];
        assert_eq!(triangle_distance(floor, post), 0.0);
        // Edge to edge, skew: 0.5 apart.
        let skew = [
            DVec3::new(2.0, -1.0, 0.5),
            DVec3::new(2.0, 1.0, 0.5),
            DVec3::new(3.0, 0.0, 0.5),
        ];
        assert!((triangle_distance(floor, skew) - (1.0f64 + 0.25).sqrt()).abs() < 1e-12);
    }
}
