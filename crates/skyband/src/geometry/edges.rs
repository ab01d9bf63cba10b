//! Free edges: the triangle edges that no other opaque triangle shares.
//!
//! Only across a free edge (the rim of an opening, the edge of a sheet, a
//! mesh boundary, or a T-junction, counted free to be safe) can something
//! farther, or the sky, show between two triangles that a sample line sees
//! one after the other. Edges inside a surface, shared by two of its
//! triangles, cannot open; the band kernel does not refine at them
//! (docs/method.md, "Adaptive bands").

use super::{Material, MaterialKind, Triangle};

/// An edge by the bits of its two end points, the smaller first.
type EdgeKey = ([u64; 3], [u64; 3]);

/// Bit `e` of a triangle's mask is set when its edge `e` (0: v0v1, 1: v1v2,
/// 2: v2v0) is free. Glass triangles have every edge free: light passes
/// through them.
pub fn free_edge_masks(triangles: &[Triangle], materials: &[Material]) -> Vec<u8> {
    let opaque = |t: &Triangle| {
        !matches!(
            materials.get(t.material as usize).map(|m| &m.kind),
            Some(MaterialKind::Glass { .. })
        )
    };
    let key = |t: &Triangle, e: usize| -> EdgeKey {
        let (a, b) = (t.vertices[e], t.vertices[(e + 1) % 3]);
        let (a, b) = (
            a.to_array().map(f64::to_bits),
            b.to_array().map(f64::to_bits),
        );
        if a <= b {
            (a, b)
        } else {
            (b, a)
        }
    };
    // Opaque edges sorted by their end points: equal keys are shared edges.
    let mut edges: Vec<(EdgeKey, u32)> = Vec::with_capacity(3 * triangles.len());
    for (i, t) in triangles.iter().enumerate() {
        if opaque(t) {
            for e in 0..3 {
                edges.push((key(t, e), (i as u32) << 2 | e as u32));
            }
        }
    }
    edges.sort_unstable();
    let mut masks: Vec<u8> = triangles
        .iter()
        .map(|t| if opaque(t) { 0 } else { 0b111 })
        .collect();
    let mut k = 0;
    while k < edges.len() {
        let run = edges[k..].iter().take_while(|e| e.0 == edges[k].0).count();
        if run == 1 {
            let id = edges[k].1;
            masks[(id >> 2) as usize] |= 1 << (id & 3);
        }
        k += run;
    }
    masks
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn a_quad_has_four_free_edges_and_a_shared_diagonal() {
        let m = [Material::opaque("m", 0.5)];
        let (a, b, c, d) = (DVec3::ZERO, DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::Y);
        let t = [Triangle::new(a, b, c, 0), Triangle::new(a, c, d, 0)];
        // First: v0v1 = ab free, v1v2 = bc free, v2v0 = ca shared.
        // Second: v0v1 = ac shared, v1v2 = cd free, v2v0 = da free.
        assert_eq!(free_edge_masks(&t, &m), vec![0b011, 0b110]);
        let glass = [Material::glass("g", 0.8)];
        assert_eq!(free_edge_masks(&t, &glass), vec![0b111, 0b111]);
    }
}
