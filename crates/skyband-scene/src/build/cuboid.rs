//! `[[box]]`: an axis-aligned box, its 12 outward triangles.

use glam::DVec3;
use skyband::geometry::{Aabb, MaterialId};

use super::materials::Materials;
use super::{Ctx, Result};
use crate::schema::BoxTable;

impl Ctx<'_> {
    pub(super) fn cuboid(
        &self,
        t: &BoxTable,
        key: &str,
        materials: &Materials,
    ) -> Result<Vec<([DVec3; 3], MaterialId)>> {
        let id = self.material_id(materials, &t.material, &format!("{key}.material"))?;
        let lo = self.point(&t.min, &format!("{key}.min"))?;
        let hi = self.point(&t.max, &format!("{key}.max"))?;
        if !(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z) {
            return Err(self.invalid(
                &t.max.span(),
                &format!("{key}.max"),
                format!(
                    "max {:?} must exceed min {:?} on every axis",
                    t.max.get_ref(),
                    t.min.get_ref()
                ),
            ));
        }
        Ok(Aabb { min: lo, max: hi }
            .triangles()
            .into_iter()
            .map(|t| (t, id))
            .collect())
    }
}
