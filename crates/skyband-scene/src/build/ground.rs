//! `[ground]`: the ground's reflectance and how it is lit.

use skyband::scene::DEFAULT_GROUND_REFLECTANCE;
use skyband::GroundModel;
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

    /// `[ground] model`: `"lit"` (the default) or `"uniform"`.
    pub(super) fn ground_model(&self, table: Option<&Spanned<GroundTable>>) -> Result<GroundModel> {
        let Some(m) = table.and_then(|g| g.get_ref().model.as_ref()) else {
            return Ok(GroundModel::default());
        };
        match m.get_ref().as_str() {
            "lit" => Ok(GroundModel::Lit),
            "uniform" => Ok(GroundModel::Uniform),
            other => Err(self.invalid(
                &m.span(),
                "ground.model",
                format!("unknown ground model {other:?} (expected one of: lit, uniform)"),
            )),
        }
    }
}
