//! `[ground]`: the ground's reflectance.

use skyband::scene::DEFAULT_GROUND_REFLECTANCE;
use toml::Spanned;

use super::{Ctx, Result};
use crate::schema::GroundTable;

impl Ctx<'_> {
    pub(super) fn ground_reflectance(&self, table: Option<&Spanned<GroundTable>>) -> Result<f64> {
        match table.and_then(|g| g.get_ref().reflectance.as_ref()) {
            Some(r) => self.number(
                r,
                "ground.reflectance",
                |r| (0.0..=1.0).contains(&r),
                "a reflectance in [0, 1]",
            ),
            None => Ok(DEFAULT_GROUND_REFLECTANCE),
        }
    }
}
