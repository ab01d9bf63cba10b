//! Neighbourhoods: what sets the default size of the interreflection's
//! patches and the extent of the lit ground's grid (docs/method.md, "Patch
//! sizes").
//!
//! A *group* is geometry that touches: triangles whose boxes meet, taken
//! transitively (a building with its fins and canopies, a room with the
//! furniture standing in it). Two groups are *neighbours* when one comes
//! within the other's own diagonal of it, close enough to shade or light
//! it on the scale of its size; a *neighbourhood* is a set of groups
//! linked by neighbours, and its box their boxes' union. The default patch
//! size of a neighbourhood's surfaces is
//! [`DEFAULT_PATCH_FRACTION_OF_DIAGONAL`] of that box's diagonal, and the
//! lit ground is modelled about each neighbourhood's footprint. A scene
//! that is one neighbourhood (a building with its garden walls and the
//! blocks around it) gets a tenth of its own diagonal everywhere, as
//! always; an object far away no longer coarsens a room's patches nor
//! stretches the ground's fine grid out to it.

use std::collections::HashMap;

use glam::DVec3;
use rayon::prelude::*;

use crate::geometry::bvh::Aabb;
use crate::sets::Sets;
use crate::Scene;

/// Default patch size (the node spacing of the base cells) as a fraction of
/// the diagonal of a surface's neighbourhood: 0.78 m in the 6 × 4 × 3 m
/// furnished office, where it keeps the work-plane daylight factors within
/// 1 % of the converged values (`tests/interreflection.rs`).
pub const DEFAULT_PATCH_FRACTION_OF_DIAGONAL: f64 = 0.1;
/// Triangles whose boxes come within this fraction of the larger box's
/// diagonal touch (rounding in exported coordinates leaves such gaps).
const TOUCH_FRACTION: f64 = 1e-6;
/// The smallest default patch size (m): a guard for specks of geometry.
const MIN_PATCH_SIZE_M: f64 = 1e-3;

/// A neighbourhood's box and the patch size its surfaces get.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Neighbourhood {
    pub lo_m: DVec3,
    pub hi_m: DVec3,
    pub patch_size_m: f64,
}

/// The neighbourhoods of a scene and which one each triangle belongs to.
#[derive(Clone, Debug, Default)]
pub struct Neighbourhoods {
    of_triangle: Vec<u32>,
    list: Vec<Neighbourhood>,
}

impl Neighbourhoods {
    /// The neighbourhoods of `scene`; every patch is `given_patch_size_m`
    /// when it is given, else sized by its neighbourhood.
    pub fn new(scene: &Scene, given_patch_size_m: Option<f64>) -> Neighbourhoods {
        let boxes: Vec<Aabb> = scene.triangles().iter().map(Aabb::of_triangle).collect();
        let group = groups(scene, &boxes);
        let n_groups = group.iter().map(|&g| g as usize + 1).max().unwrap_or(0);
        let mut group_box = vec![Aabb::EMPTY; n_groups];
        for (b, &g) in boxes.iter().zip(&group) {
            group_box[g as usize].grow(b);
        }
        let near: Vec<Vec<u32>> = (0..n_groups)
            .into_par_iter()
            .map(|g| groups_within_reach(scene, &boxes, &group, &group_box, g))
            .collect();
        let mut sets = Sets::new(n_groups);
        for (g, others) in near.iter().enumerate() {
            for &o in others {
                sets.join(g, o as usize);
            }
        }
        let mut hoods = vec![Aabb::EMPTY; n_groups];
        for (g, b) in group_box.iter().enumerate() {
            hoods[sets.find(g)].grow(b);
        }
        let hoods: Vec<Aabb> = (0..n_groups).map(|g| hoods[sets.find(g)]).collect();
        let mut index: HashMap<[u64; 6], u32> = HashMap::new();
        let mut list = Vec::new();
        let of_group: Vec<u32> = hoods
            .iter()
            .map(|h| {
                let key = [h.min, h.max].map(|v| v.to_array().map(f64::to_bits));
                let key = [
                    key[0][0], key[0][1], key[0][2], key[1][0], key[1][1], key[1][2],
                ];
                *index.entry(key).or_insert_with(|| {
                    let diagonal_m = (h.max - h.min).length();
                    list.push(Neighbourhood {
                        lo_m: h.min,
                        hi_m: h.max,
                        patch_size_m: given_patch_size_m.unwrap_or(
                            (DEFAULT_PATCH_FRACTION_OF_DIAGONAL * diagonal_m).max(MIN_PATCH_SIZE_M),
                        ),
                    });
                    list.len() as u32 - 1
                })
            })
            .collect();
        Neighbourhoods {
            of_triangle: group.iter().map(|&g| of_group[g as usize]).collect(),
            list,
        }
    }

    /// The patch size (m) of scene triangle `triangle`'s surface.
    pub fn patch_size_m(&self, triangle: usize) -> f64 {
        self.list[self.of_triangle[triangle] as usize].patch_size_m
    }

    /// The distinct neighbourhoods, in the order of their first triangle.
    pub fn list(&self) -> &[Neighbourhood] {
        &self.list
    }
}

/// Whether boxes `a` and `b` come within `gap` of each other.
fn within(a: &Aabb, b: &Aabb, gap: f64) -> bool {
    !((a.max + gap).cmplt(b.min).any() || (a.min - gap).cmpgt(b.max).any())
}

fn diagonal(b: &Aabb) -> f64 {
    (b.max - b.min).length()
}

/// The group of every triangle, numbered in the order of the groups' first
/// triangles.
fn groups(scene: &Scene, boxes: &[Aabb]) -> Vec<u32> {
    let pairs: Vec<(u32, u32)> = (0..boxes.len())
        .into_par_iter()
        .flat_map_iter(|i| {
            let b = boxes[i];
            // A pair is met at least from the larger triangle's search,
            // which reaches the larger gap.
            let gap = TOUCH_FRACTION * diagonal(&b);
            let mut found = Vec::new();
            scene
                .bvh()
                .for_each_overlapping(b.min - gap, b.max + gap, |leaf| {
                    for &j in leaf {
                        let c = &boxes[j as usize];
                        let gap = TOUCH_FRACTION * diagonal(&b).max(diagonal(c));
                        if j as usize != i && within(&b, c, gap) {
                            found.push((i.min(j as usize) as u32, i.max(j as usize) as u32));
                        }
                    }
                    false
                });
            found
        })
        .collect();
    let mut sets = Sets::new(boxes.len());
    for (i, j) in pairs {
        sets.join(i as usize, j as usize);
    }
    let mut number: HashMap<usize, u32> = HashMap::new();
    (0..boxes.len())
        .map(|i| {
            let root = sets.find(i);
            let next = number.len() as u32;
            *number.entry(root).or_insert(next)
        })
        .collect()
}

/// The groups other than `g` that come within `g`'s diagonal of it.
fn groups_within_reach(
    scene: &Scene,
    boxes: &[Aabb],
    group: &[u32],
    group_box: &[Aabb],
    g: usize,
) -> Vec<u32> {
    let own = group_box[g];
    let reach = diagonal(&own);
    let mut found = Vec::new();
    scene
        .bvh()
        .for_each_overlapping(own.min - reach, own.max + reach, |leaf| {
            for &j in leaf {
                let other = group[j as usize];
                if other as usize != g && within(&own, &boxes[j as usize], reach) {
                    found.push(other);
                }
            }
            false
        });
    found.sort_unstable();
    found.dedup();
    found
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(boxes: &[(DVec3, DVec3)]) -> Scene {
        let mut b = Scene::builder();
        let m = b.material(crate::geometry::Material::opaque("grey", 0.5));
        for &(lo, hi) in boxes {
            for t in crate::geometry::mesh::cuboid(lo, hi) {
                b.triangle(t, m);
            }
        }
        b.build().unwrap()
    }

    #[test]
    fn a_far_object_does_not_change_a_buildings_patches() {
        let house = (DVec3::ZERO, DVec3::new(8.0, 6.0, 3.0));
        let alone = Neighbourhoods::new(&scene(&[house]), None);
        let far = (DVec3::splat(400.0), DVec3::splat(401.0));
        let both = Neighbourhoods::new(&scene(&[house, far]), None);
        let diag = (house.1 - house.0).length();
        assert_eq!(alone.patch_size_m(0), 0.1 * diag);
        assert_eq!(both.patch_size_m(0), 0.1 * diag);
        assert_eq!(both.patch_size_m(12), 0.1 * 3f64.sqrt());
        assert_eq!(both.list().len(), 2);
    }

    #[test]
    fn near_groups_share_a_neighbourhood_and_touching_ones_are_one_group() {
        // A shed 2 m from the house (within the house's diagonal) and a
        // porch touching it: one neighbourhood, the union's box.
        let house = (DVec3::ZERO, DVec3::new(8.0, 6.0, 3.0));
        let porch = (DVec3::new(8.0, 0.0, 0.0), DVec3::new(10.0, 2.0, 2.0));
        let shed = (DVec3::new(12.0, 0.0, 0.0), DVec3::new(14.0, 2.0, 2.0));
        let s = scene(&[house, porch, shed]);
        let hoods = Neighbourhoods::new(&s, None);
        let union = (DVec3::new(14.0, 6.0, 3.0)).length();
        assert_eq!(hoods.patch_size_m(0), 0.1 * union);
        assert_eq!(hoods.patch_size_m(12), 0.1 * union);
        assert_eq!(hoods.list().len(), 1);
        assert_eq!(Neighbourhoods::new(&s, Some(0.5)).patch_size_m(30), 0.5);
    }
}
