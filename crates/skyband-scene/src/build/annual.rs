//! `[annual]`: the occupied hours of annual metrics.

use toml::Spanned;

use super::{Ctx, Result};
use crate::schema::AnnualTable;
use crate::AnnualSpec;

/// Hours of the day, for `occupied_hours`.
const HOURS_OF_DAY: std::ops::RangeInclusive<i64> = 0..=24;

impl Ctx<'_> {
    pub(super) fn annual_table(&self, table: Option<&Spanned<AnnualTable>>) -> Result<AnnualSpec> {
        let mut spec = AnnualSpec::default();
        let Some(hours) = table.and_then(|t| t.get_ref().occupied_hours.as_ref()) else {
            return Ok(spec);
        };
        let key = "annual.occupied_hours";
        let [start, end] = hours.get_ref().as_slice() else {
            return Err(self.invalid(
                &hours.span(),
                key,
                "expected [start, end], two whole hours of local standard time",
            ));
        };
        let (s, e) = (
            self.integer(start, key, HOURS_OF_DAY)?,
            self.integer(end, key, HOURS_OF_DAY)?,
        );
        if s >= e {
            return Err(self.invalid(
                &hours.span(),
                key,
                format!("the start ({s}) must come before the end ({e})"),
            ));
        }
        spec.occupied_hours = (s as u32, e as u32);
        Ok(spec)
    }
}
