//! Patches: each triangle is cut into k² similar sub-triangles on a regular
//! barycentric grid (k from the patch size), each with one radiosity per side.
//! Values are read back smoothly: at the grid nodes as the mean of the patches
//! around them, then interpolated linearly over the sub-triangle.

use glam::DVec3;

use crate::geometry::Triangle;

/// The regular subdivision of one triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Subdivision {
    /// Divisions per edge.
    pub k: u32,
    /// Index of the triangle's first patch in the scene-wide patch list.
    pub first: u32,
}

impl Subdivision {
    pub fn patch_count(&self) -> u32 {
        self.k * self.k
    }

    /// Local patch index of the up triangle at grid cell (i, j), i + j < k.
    fn up(&self, i: u32, j: u32) -> u32 {
        // Row i holds k − i up triangles and k − i − 1 down triangles.
        let row_start: u32 = (0..i).map(|r| 2 * (self.k - r) - 1).sum();
        row_start + 2 * j
    }

    /// Local patch index of the down triangle at grid cell (i, j), i + j < k − 1.
    fn down(&self, i: u32, j: u32) -> u32 {
        self.up(i, j) + 1
    }

    /// Barycentric coordinates (u, v) of grid node (i, j).
    fn node(&self, i: u32, j: u32) -> (f64, f64) {
        (i as f64 / self.k as f64, j as f64 / self.k as f64)
    }

    /// The three grid nodes of every local patch, in local patch order.
    pub fn patches(&self) -> Vec<[(u32, u32); 3]> {
        let mut out = Vec::with_capacity(self.patch_count() as usize);
        for i in 0..self.k {
            for j in 0..self.k - i {
                out.push([(i, j), (i + 1, j), (i, j + 1)]);
                if i + j + 1 < self.k {
                    out.push([(i + 1, j), (i + 1, j + 1), (i, j + 1)]);
                }
            }
        }
        out
    }

    /// Centre (world) and area of each local patch.
    pub fn geometry(&self, t: &Triangle) -> Vec<(DVec3, f64)> {
        let area = t.area_m2() / self.patch_count() as f64;
        self.patches()
            .iter()
            .map(|nodes| {
                let c = nodes
                    .iter()
                    .fold(DVec3::ZERO, |acc, &(i, j)| acc + self.world(t, i, j))
                    / 3.0;
                (c, area)
            })
            .collect()
    }

    fn world(&self, t: &Triangle, i: u32, j: u32) -> DVec3 {
        let (u, v) = self.node(i, j);
        let [a, b, c] = t.vertices;
        a + (b - a) * u + (c - a) * v
    }

    /// The local patch containing barycentric (u, v), with the point's
    /// barycentric weights over that patch's three nodes.
    pub fn locate(&self, u: f64, v: f64) -> (u32, [(u32, u32); 3], [f64; 3]) {
        let k = self.k as f64;
        let (x, y) = ((u * k).clamp(0.0, k), (v * k).clamp(0.0, k));
        let mut i = (x.floor() as u32).min(self.k - 1);
        let mut j = (y.floor() as u32).min(self.k - 1);
        // On the hypotenuse (x + y = k) the cell may fall outside: pull it back.
        while i + j > self.k - 1 {
            if i > 0 {
                i -= 1;
            } else {
                j -= 1;
            }
        }
        let (fx, fy) = (x - i as f64, y - j as f64);
        if fx + fy <= 1.0 || i + j + 1 >= self.k {
            let w = [1.0 - fx - fy, fx, fy];
            (self.up(i, j), [(i, j), (i + 1, j), (i, j + 1)], w)
        } else {
            // Down triangle with corners (i+1, j), (i+1, j+1), (i, j+1).
            let w = [1.0 - fy, fx + fy - 1.0, 1.0 - fx];
            (self.down(i, j), [(i + 1, j), (i + 1, j + 1), (i, j + 1)], w)
        }
    }
}

/// Barycentric (u, v) of `p` on triangle `t` (weights of vertices 1 and 2).
pub fn barycentric(t: &Triangle, p: DVec3) -> (f64, f64) {
    let [a, b, c] = t.vertices;
    let (e1, e2, d) = (b - a, c - a, p - a);
    let (d11, d12, d22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
    let (d1, d2) = (d.dot(e1), d.dot(e2));
    let den = d11 * d22 - d12 * d12;
    if den <= 0.0 {
        return (0.0, 0.0);
    }
    ((d22 * d1 - d12 * d2) / den, (d11 * d2 - d12 * d1) / den)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locate_finds_the_patch_whose_nodes_contain_the_point() {
        let s = Subdivision { k: 4, first: 0 };
        let patches = s.patches();
        assert_eq!(patches.len(), 16);
        for a in 0..40 {
            for b in 0..40 - a {
                let (u, v) = (a as f64 / 40.0 + 0.003, b as f64 / 40.0 + 0.001);
                if u + v > 1.0 {
                    continue;
                }
                let (idx, nodes, w) = s.locate(u, v);
                assert_eq!(patches[idx as usize], nodes);
                let (pu, pv) = nodes.iter().zip(w).fold((0.0, 0.0), |acc, (&(i, j), w)| {
                    (acc.0 + w * i as f64 / 4.0, acc.1 + w * j as f64 / 4.0)
                });
                assert!((pu - u).abs() < 1e-12 && (pv - v).abs() < 1e-12, "{u} {v}");
                assert!(w.iter().all(|&x| x >= -1e-12));
            }
        }
    }
}
