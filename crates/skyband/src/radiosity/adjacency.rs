//! Which leaf cells touch: those that share a grid point (docs/annual.md,
//! "Sun patches on surfaces": a viewer's samples can pass over a small
//! cell between two of its sample planes, and the cells beside the ones it
//! sampled are where to look for it).

use super::patches::Elements;

/// For each leaf cell, the other leaves that share a grid point with it.
pub(crate) struct LeafNeighbours {
    /// Leaf l's neighbours are `list[start[l]..start[l + 1]]` (indexed by
    /// cell; empty for cells that are not leaves).
    start: Vec<u32>,
    list: Vec<u32>,
}

impl LeafNeighbours {
    pub fn new(elements: &Elements) -> LeafNeighbours {
        let leaves = elements.leaves();
        let mut by_point: Vec<Vec<u32>> = vec![Vec::new(); elements.points.len()];
        for &leaf in &leaves {
            for &q in elements.leaf_points(leaf) {
                by_point[q as usize].push(leaf);
            }
        }
        let mut per_leaf: Vec<Vec<u32>> = vec![Vec::new(); elements.cell_count()];
        for &leaf in &leaves {
            let mut near: Vec<u32> = elements
                .leaf_points(leaf)
                .iter()
                .flat_map(|&q| by_point[q as usize].iter().copied())
                .filter(|&other| other != leaf)
                .collect();
            near.sort_unstable();
            near.dedup();
            per_leaf[leaf as usize] = near;
        }
        let mut start = Vec::with_capacity(per_leaf.len() + 1);
        let mut list = Vec::new();
        start.push(0);
        for near in per_leaf {
            list.extend(near);
            start.push(list.len() as u32);
        }
        LeafNeighbours { start, list }
    }

    /// The leaves that share a grid point with `leaf`, ascending.
    pub fn of(&self, leaf: u32) -> impl Iterator<Item = u32> + '_ {
        let (a, b) = (self.start[leaf as usize], self.start[leaf as usize + 1]);
        self.list[a as usize..b as usize].iter().copied()
    }
}
