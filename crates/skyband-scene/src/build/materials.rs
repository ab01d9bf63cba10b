//! `[materials.*]`: opaque, glass and opening materials by name, and the
//! name-to-id table the geometry tables look their `material` up in.

use std::collections::{BTreeMap, HashMap};
use std::ops::Range;

use skyband::geometry::{Material, MaterialId, MaterialKind};
use toml::Spanned;

use super::{Ctx, Result};
use crate::locate::key_segment;
use crate::schema::MaterialTable;

const MATERIAL_KINDS: &str = "opaque, glass, opening";

/// The scene's materials by name.
pub(super) struct Materials {
    pub(super) ids: HashMap<String, MaterialId>,
    pub(super) kinds: Vec<MaterialKind>,
}

impl Materials {
    /// "unknown material "x" (defined: a, b)".
    pub(super) fn unknown(&self, name: &str, context: &str) -> String {
        let mut defined: Vec<&str> = self.ids.keys().map(String::as_str).collect();
        defined.sort_unstable();
        if defined.is_empty() {
            format!("unknown material {name:?}{context} (the scene defines no [materials.*])")
        } else {
            format!(
                "unknown material {name:?}{context} (define [materials.{}]; defined: {})",
                key_segment(name),
                defined.join(", ")
            )
        }
    }
}

impl Ctx<'_> {
    pub(super) fn materials(
        &self,
        tables: &BTreeMap<String, Spanned<MaterialTable>>,
    ) -> Result<Vec<Material>> {
        let mut out = Vec::with_capacity(tables.len());
        for (name, table) in tables {
            out.push(self.material(name, table)?);
        }
        Ok(out)
    }

    /// The id of the material `name` (a `material = "NAME"` key at `key`).
    pub(super) fn material_id(
        &self,
        materials: &Materials,
        name: &Spanned<String>,
        key: &str,
    ) -> Result<MaterialId> {
        materials
            .ids
            .get(name.get_ref())
            .copied()
            .ok_or_else(|| self.invalid(&name.span(), key, materials.unknown(name.get_ref(), "")))
    }

    fn material(&self, name: &str, table: &Spanned<MaterialTable>) -> Result<Material> {
        let key = format!("materials.{}", key_segment(name));
        let t = table.get_ref();
        let kind = match &t.kind {
            None => "opaque",
            Some(k) => match k.get_ref().as_str() {
                kind @ ("opaque" | "glass" | "opening") => kind,
                other => {
                    return Err(self.invalid(
                        &k.span(),
                        &format!("{key}.kind"),
                        format!(
                            "unknown material kind {other:?} (expected one of: {MATERIAL_KINDS})"
                        ),
                    ))
                }
            },
        };
        let reflectance = self.material_reflectance(t, &key)?;
        match kind {
            "glass" => self.glass_material(name, table, &key, reflectance),
            "opening" => self.opening_material(name, t, &key),
            _ => self.opaque_material(name, table, &key, reflectance),
        }
    }

    /// `reflectance`, each component checked to lie in [0, 1].
    fn material_reflectance(&self, t: &MaterialTable, key: &str) -> Result<Option<[f64; 3]>> {
        let Some(r) = &t.reflectance else {
            return Ok(None);
        };
        let rgb = r.get_ref().rgb();
        if let Some(bad) = rgb
            .iter()
            .find(|c| !(c.is_finite() && (0.0..=1.0).contains(*c)))
        {
            return Err(self.invalid(
                &r.span(),
                &format!("{key}.reflectance"),
                format!("reflectance {bad} is outside [0, 1]"),
            ));
        }
        Ok(Some(rgb))
    }

    /// An error at `KEY.k` when a key that does not apply is present.
    fn material_key_not_allowed(
        &self,
        span: Option<Range<usize>>,
        key: &str,
        k: &str,
        why: &str,
    ) -> Result<()> {
        match span {
            Some(span) => Err(self.invalid(&span, &format!("{key}.{k}"), why.to_owned())),
            None => Ok(()),
        }
    }

    fn glass_material(
        &self,
        name: &str,
        table: &Spanned<MaterialTable>,
        key: &str,
        reflectance: Option<[f64; 3]>,
    ) -> Result<Material> {
        let t = table.get_ref();
        let Some(tau) = &t.transmittance else {
            return Err(self.invalid(
                &table.span(),
                &format!("{key}.transmittance"),
                "missing: kind = \"glass\" needs a normal-incidence transmittance in (0, 1]",
            ));
        };
        let tau = self.number(
            tau,
            &format!("{key}.transmittance"),
            |t| t > 0.0 && t <= 1.0,
            "a transmittance in (0, 1]",
        )?;
        let mut m = Material::glass(name, tau);
        if let Some(rgb) = reflectance {
            m.reflectance_rgb = rgb;
        }
        Ok(m)
    }

    fn opening_material(&self, name: &str, t: &MaterialTable, key: &str) -> Result<Material> {
        self.material_key_not_allowed(
            t.reflectance.as_ref().map(|r| r.span()),
            key,
            "reflectance",
            "an opening is a hole: it has no reflectance",
        )?;
        self.material_key_not_allowed(
            t.transmittance.as_ref().map(|r| r.span()),
            key,
            "transmittance",
            "an opening is a hole: it has no transmittance",
        )?;
        Ok(Material::opening(name))
    }

    fn opaque_material(
        &self,
        name: &str,
        table: &Spanned<MaterialTable>,
        key: &str,
        reflectance: Option<[f64; 3]>,
    ) -> Result<Material> {
        let t = table.get_ref();
        self.material_key_not_allowed(
            t.transmittance.as_ref().map(|r| r.span()),
            key,
            "transmittance",
            "only glass has a transmittance (add kind = \"glass\")",
        )?;
        let Some(rgb) = reflectance else {
            return Err(self.invalid(
                &table.span(),
                &format!("{key}.reflectance"),
                "missing: an opaque material needs a reflectance in [0, 1] (or [r, g, b])",
            ));
        };
        let mut m = Material::opaque(name, 0.0);
        m.reflectance_rgb = rgb;
        Ok(m)
    }
}
