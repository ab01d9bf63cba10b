//! Glare sources in a fisheye luminance image, found as evalglare finds
//! them by default (docs/glare.md, "Glare sources"): every pixel brighter
//! than a fixed threshold is a source pixel; source pixels closer than the
//! merge angle to one another belong to one source (single linkage); and
//! where pixels reach the peak luminance (the sun's disc), those of each
//! source form sources of their own, so that the sun is not averaged with
//! the sky around it.

use crate::math;
use std::collections::HashMap;

use glam::DVec3;

use super::pixels::Pixel;
use crate::sets::Sets;

/// The pixels of one glare source (its luminance, solid angle and centre
/// are summed in [`super::evaluate`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Cluster {
    /// Indices into the pixel list.
    pub members: Vec<usize>,
}

/// Groups `candidates` (indices into `pixels`) by single linkage: two
/// pixels whose directions are at most `angle_rad` apart are in one group.
/// Groups come in the order of their first pixel; members in index order.
pub fn single_linkage(pixels: &[Pixel], candidates: &[usize], angle_rad: f64) -> Vec<Cluster> {
    // Unit vectors at most `angle` apart are at most this far apart.
    let chord = 2.0 * math::sin(angle_rad / 2.0);
    let cos_angle = math::cos(angle_rad);
    let cell = |d: DVec3| -> [i64; 3] { (d / chord).floor().as_i64vec3().to_array() };
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    for (k, &i) in candidates.iter().enumerate() {
        grid.entry(cell(pixels[i].direction)).or_default().push(k);
    }
    let mut sets = Sets::new(candidates.len());
    for (k, &i) in candidates.iter().enumerate() {
        let d = pixels[i].direction;
        let c = cell(d);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let Some(bucket) = grid.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) else {
                        continue;
                    };
                    for &m in bucket {
                        if m > k && pixels[candidates[m]].direction.dot(d) >= cos_angle {
                            sets.join(k, m);
                        }
                    }
                }
            }
        }
    }
    let mut order: Vec<usize> = Vec::new();
    let mut groups: HashMap<usize, Vec<usize>> = HashMap::new();
    for (k, &i) in candidates.iter().enumerate() {
        let root = sets.find(k);
        let g = groups.entry(root).or_insert_with(|| {
            order.push(root);
            Vec::new()
        });
        g.push(i);
    }
    order
        .into_iter()
        .map(|r| Cluster {
            members: groups.remove(&r).unwrap_or_default(),
        })
        .collect()
}

/// The glare sources of an image: `luminance[p.index]` per pixel;
/// `threshold` and `peak` in cd/m², `merge_angle_rad` the linkage angle.
pub fn find_sources(
    pixels: &[Pixel],
    luminance: &[f64],
    threshold_cd_m2: f64,
    peak_cd_m2: f64,
    merge_angle_rad: f64,
) -> Vec<Cluster> {
    let bright: Vec<usize> = (0..pixels.len())
        .filter(|&k| luminance[pixels[k].index] > threshold_cd_m2)
        .collect();
    let mut out = Vec::new();
    for source in single_linkage(pixels, &bright, merge_angle_rad) {
        let (peaks, rest): (Vec<usize>, Vec<usize>) = source
            .members
            .iter()
            .partition(|&&k| luminance[pixels[k].index] >= peak_cd_m2);
        if !rest.is_empty() {
            out.push(Cluster { members: rest });
        }
        out.extend(single_linkage(pixels, &peaks, merge_angle_rad));
    }
    out
}
