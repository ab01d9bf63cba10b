//! `[settings]`: interreflection and the expert band settings.

use skyband::bands::BandSettings;
use skyband::Settings;

use super::{Ctx, Result};
use crate::schema::SettingsTable;

/// Limits of the expert band settings (far beyond any useful value; they keep
/// a typo from asking for days of computation).
const BANDS: std::ops::RangeInclusive<i64> = 1..=65_536;
const REFINEMENT_DEPTH: std::ops::RangeInclusive<i64> = 0..=20;

impl Ctx<'_> {
    pub(super) fn settings(&self, t: &SettingsTable) -> Result<Settings> {
        let mut settings = Settings::default();
        if let Some(on) = t.interreflection {
            settings.interreflection = on;
        }
        let mut bands = BandSettings::default();
        if let Some(n) = &t.bands {
            bands.base_bands = self.integer(n, "settings.bands", BANDS)? as u32;
        }
        if let Some(d) = &t.refinement_depth {
            bands.max_depth =
                self.integer(d, "settings.refinement_depth", REFINEMENT_DEPTH)? as u32;
        }
        if let Some(p) = &t.patch_size {
            settings.patch_size_m = Some(self.number(
                p,
                "settings.patch_size",
                |x| x > 0.0,
                "a length in metres > 0",
            )?);
        }
        settings.bands = bands;
        Ok(settings)
    }
}
