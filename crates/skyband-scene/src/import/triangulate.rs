//! Triangulation of planar polygons, convex or not, and of polygons with
//! holes, by ear clipping (Meisters 1975, "Polygons have ears", Amer.
//! Math. Monthly 82(6)). Holes are first joined to the outer boundary by a
//! bridge (a pair of coincident edges) from each hole's vertex furthest
//! along one axis to the nearest boundary vertex it can see (Eberly,
//! "Triangulation by Ear Clipping", Geometric Tools, 2008).
//!
//! Ears are searched from the second vertex on, so that a convex polygon
//! gives the fan `(0, 1, 2), (0, 2, 3), ...`, the same triangles as an OBJ
//! face or a `[[polygon]]` table.

use glam::{DVec2, DVec3};

/// Relative tolerance of the turn and containment tests, times the
/// squared size of the polygon (well above f64 rounding, well below any
/// drawn feature).
const AREA_TOLERANCE: f64 = 1e-12;

/// Newell's normal of a closed polygon; its length is twice the area.
pub(crate) fn newell_normal(vertices: &[DVec3]) -> DVec3 {
    (0..vertices.len()).fold(DVec3::ZERO, |n, j| {
        let (a, b) = (vertices[j], vertices[(j + 1) % vertices.len()]);
        n + DVec3::new(
            (a.y - b.y) * (a.z + b.z),
            (a.z - b.z) * (a.x + b.x),
            (a.x - b.x) * (a.y + b.y),
        )
    })
}

/// The polygon's vertices in 2-D, dropping the axis the normal is most
/// along, so that a polygon counter-clockwise about `normal` stays
/// counter-clockwise (positive area).
fn project(vertices: &[DVec3], normal: DVec3) -> Vec<DVec2> {
    let a = normal.abs();
    let axes: fn(DVec3) -> DVec2 = if a.z >= a.x && a.z >= a.y {
        if normal.z >= 0.0 {
            |p| DVec2::new(p.x, p.y)
        } else {
            |p| DVec2::new(p.y, p.x)
        }
    } else if a.x >= a.y {
        if normal.x >= 0.0 {
            |p| DVec2::new(p.y, p.z)
        } else {
            |p| DVec2::new(p.z, p.y)
        }
    } else if normal.y >= 0.0 {
        |p| DVec2::new(p.z, p.x)
    } else {
        |p| DVec2::new(p.x, p.z)
    };
    vertices.iter().map(|&p| axes(p)).collect()
}

fn cross(o: DVec2, a: DVec2, b: DVec2) -> f64 {
    (a - o).perp_dot(b - o)
}

/// Triangles (as vertex indices) of a simple planar polygon, convex or not.
/// A polygon of zero area gives its fan (the engine drops degenerate
/// triangles and says so). `Err` when no ear can be found: the polygon
/// crosses itself.
pub(crate) fn triangulate(vertices: &[DVec3]) -> Result<Vec<[usize; 3]>, String> {
    let n = vertices.len();
    if n < 3 {
        return Err(format!("a polygon needs at least 3 vertices, got {n}"));
    }
    let normal = newell_normal(vertices);
    if normal.length() == 0.0 || n == 3 {
        return Ok((1..n - 1).map(|j| [0, j, j + 1]).collect());
    }
    ear_clip(&project(vertices, normal), (0..n).collect())
}

fn ear_clip(points: &[DVec2], mut ring: Vec<usize>) -> Result<Vec<[usize; 3]>, String> {
    let (lo, hi) = points.iter().fold(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    let eps = AREA_TOLERANCE * (hi - lo).length_squared();
    let mut out = Vec::with_capacity(ring.len().saturating_sub(2));
    while ring.len() > 3 {
        let m = ring.len();
        let ear = (1..=m).map(|k| k % m).find(|&k| {
            let (a, b, c) = (ring[(k + m - 1) % m], ring[k], ring[(k + 1) % m]);
            is_ear(points, &ring, a, b, c, eps)
        });
        let Some(k) = ear else {
            return Err(
                "the polygon crosses itself (no vertex can be cut off as a triangle)".to_owned(),
            );
        };
        out.push([ring[(k + m - 1) % m], ring[k], ring[(k + 1) % m]]);
        ring.remove(k);
    }
    out.push([ring[0], ring[1], ring[2]]);
    Ok(out)
}

/// `b` is a convex (or straight) corner and no other vertex lies inside the
/// triangle `a b c`.
fn is_ear(points: &[DVec2], ring: &[usize], a: usize, b: usize, c: usize, eps: f64) -> bool {
    let (pa, pb, pc) = (points[a], points[b], points[c]);
    if cross(pa, pb, pc) < -eps {
        return false;
    }
    ring.iter().all(|&i| {
        let p = points[i];
        if i == a || i == b || i == c || p == pa || p == pb || p == pc {
            return true;
        }
        !(cross(pa, pb, p) > eps && cross(pb, pc, p) > eps && cross(pc, pa, p) > eps)
    })
}

/// Triangles of a planar polygon with holes, as vertices. The outer
/// boundary sets the face's orientation; holes may run either way.
pub(crate) fn triangulate_with_holes(
    outer: &[DVec3],
    holes: &[Vec<DVec3>],
) -> Result<Vec<[DVec3; 3]>, String> {
    if holes.is_empty() {
        let tris = triangulate(outer)?;
        return Ok(tris.iter().map(|t| t.map(|i| outer[i])).collect());
    }
    let normal = newell_normal(outer);
    if normal.length() == 0.0 {
        return Err("the outer boundary has zero area".to_owned());
    }
    let mut vertices: Vec<DVec3> = outer.to_vec();
    let mut ring: Vec<usize> = (0..outer.len()).collect();
    let mut hole_rings = Vec::new();
    for hole in holes {
        if hole.len() < 3 {
            return Err(format!(
                "a hole needs at least 3 vertices, got {}",
                hole.len()
            ));
        }
        let start = vertices.len();
        vertices.extend(hole.iter().copied());
        let mut h: Vec<usize> = (start..vertices.len()).collect();
        // Holes run against the boundary.
        if newell_normal(hole).dot(normal) > 0.0 {
            h.reverse();
        }
        hole_rings.push(h);
    }
    let points = project(&vertices, normal);
    // Bridge the holes in order of their furthest x, as Eberly does, so that
    // no bridge crosses a hole not yet joined.
    let max_x = |h: &Vec<usize>| h.iter().map(|&i| points[i].x).fold(f64::MIN, f64::max);
    hole_rings.sort_by(|a, b| max_x(b).total_cmp(&max_x(a)));
    for (j, hole) in hole_rings.iter().enumerate() {
        ring = bridge(&points, ring, hole, &hole_rings[j + 1..])?;
    }
    let tris = ear_clip(&points, ring)?;
    Ok(tris.iter().map(|t| t.map(|i| vertices[i])).collect())
}

/// Joins `hole` into `ring` through the nearest ring vertex that its
/// right-most vertex sees (no edge of the ring or of the holes still to
/// come crosses the bridge).
fn bridge(
    points: &[DVec2],
    ring: Vec<usize>,
    hole: &[usize],
    later: &[Vec<usize>],
) -> Result<Vec<usize>, String> {
    let hk = (0..hole.len())
        .max_by(|&a, &b| points[hole[a]].x.total_cmp(&points[hole[b]].x))
        .unwrap_or(0);
    let h = points[hole[hk]];
    let edges = |r: &[usize]| -> Vec<(usize, usize)> {
        (0..r.len()).map(|i| (r[i], r[(i + 1) % r.len()])).collect()
    };
    let mut blocking = edges(&ring);
    blocking.extend(edges(hole));
    for l in later {
        blocking.extend(edges(l));
    }
    let mut candidates: Vec<usize> = (0..ring.len()).collect();
    candidates.sort_by(|&a, &b| {
        (points[ring[a]] - h)
            .length_squared()
            .total_cmp(&(points[ring[b]] - h).length_squared())
    });
    let visible = candidates.into_iter().find(|&k| {
        let v = ring[k];
        blocking.iter().all(|&(e0, e1)| {
            e0 == v || e1 == v || e0 == hole[hk] || e1 == hole[hk] || {
                !segments_cross(h, points[v], points[e0], points[e1])
            }
        })
    });
    let Some(k) = visible else {
        return Err("a hole is not inside the boundary".to_owned());
    };
    let mut out = Vec::with_capacity(ring.len() + hole.len() + 2);
    out.extend_from_slice(&ring[..=k]);
    out.extend((0..=hole.len()).map(|i| hole[(hk + i) % hole.len()]));
    out.extend_from_slice(&ring[k..]);
    Ok(out)
}

/// The open segments `p q` and `a b` cross or touch.
fn segments_cross(p: DVec2, q: DVec2, a: DVec2, b: DVec2) -> bool {
    let d1 = cross(a, b, p);
    let d2 = cross(a, b, q);
    let d3 = cross(p, q, a);
    let d4 = cross(p, q, b);
    (d1 * d2 <= 0.0) && (d3 * d4 <= 0.0) && !(d1 == 0.0 && d2 == 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(t: &[DVec3; 3]) -> f64 {
        0.5 * (t[1] - t[0]).cross(t[2] - t[0]).length()
    }

    fn v(x: f64, y: f64) -> DVec3 {
        DVec3::new(x, y, 0.0)
    }

    #[test]
    fn convex_polygons_give_the_fan() {
        let square = [
            v(0.0, 0.0),
            v(1.0, 0.0),
            v(1.0, 1.0),
            v(0.0, 1.0),
            v(-0.5, 0.5),
        ];
        assert_eq!(
            triangulate(&square).unwrap(),
            [[0, 1, 2], [0, 2, 3], [0, 3, 4]]
        );
    }

    #[test]
    fn concave_polygon_area_is_kept_and_triangles_stay_inside() {
        // An L of area 3 (three unit squares) whose reflex corner is vertex 3;
        // a fan from vertex 0 would leave the outline.
        let l = [
            v(0.0, 0.0),
            v(2.0, 0.0),
            v(2.0, 1.0),
            v(1.0, 1.0),
            v(1.0, 2.0),
            v(0.0, 2.0),
        ];
        let tris = triangulate(&l).unwrap();
        assert_eq!(tris.len(), 4);
        let total: f64 = tris.iter().map(|t| area(&t.map(|i| l[i]))).sum();
        assert!((total - 3.0).abs() < 1e-12, "{total}");
        for t in &tris {
            let c = t.iter().fold(DVec3::ZERO, |s, &i| s + l[i]) / 3.0;
            assert!(!(c.x > 1.0 && c.y > 1.0), "centroid {c} outside the L");
            // Same orientation as the outline (counter-clockwise about +z).
            let [a, b, cc] = t.map(|i| l[i]);
            assert!((b - a).cross(cc - a).z > 0.0);
        }
    }

    #[test]
    fn zero_area_polygon_gives_its_fan() {
        // A bow tie's Newell area is zero: its fan comes back, for the
        // engine to drop as degenerate.
        let bow = [v(0.0, 0.0), v(1.0, 1.0), v(1.0, 0.0), v(0.0, 1.0)];
        assert_eq!(triangulate(&bow).unwrap(), [[0, 1, 2], [0, 2, 3]]);
    }

    #[test]
    fn hole_is_left_open() {
        // A 4 x 3 wall with a 2 x 1 window: 12 - 2 = 10 m².
        let wall = [v(0.0, 0.0), v(4.0, 0.0), v(4.0, 3.0), v(0.0, 3.0)];
        let window = vec![v(1.0, 1.0), v(3.0, 1.0), v(3.0, 2.0), v(1.0, 2.0)];
        let tris = triangulate_with_holes(&wall, &[window]).unwrap();
        let total: f64 = tris.iter().map(area).sum();
        assert!((total - 10.0).abs() < 1e-12, "{total}");
        for t in &tris {
            let c = (t[0] + t[1] + t[2]) / 3.0;
            assert!(
                !(c.x > 1.0 && c.x < 3.0 && c.y > 1.0 && c.y < 2.0),
                "triangle {t:?} covers the window"
            );
        }
    }

    #[test]
    fn two_holes() {
        let wall = [v(0.0, 0.0), v(10.0, 0.0), v(10.0, 3.0), v(0.0, 3.0)];
        let a = vec![v(1.0, 1.0), v(3.0, 1.0), v(3.0, 2.0), v(1.0, 2.0)];
        let b = vec![v(6.0, 1.0), v(6.0, 2.0), v(8.0, 2.0), v(8.0, 1.0)];
        let tris = triangulate_with_holes(&wall, &[a, b]).unwrap();
        let total: f64 = tris.iter().map(area).sum();
        assert!((total - 26.0).abs() < 1e-12, "{total}");
    }
}
