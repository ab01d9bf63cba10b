//! Radiance materials as skyband materials. The rules and their sources
//! are in `docs/imports.md`:
//!
//! - `plastic`, `metal` (5 reals: red green blue specularity roughness):
//!   Radiance's diffuse reflectance is (1 − specularity) × colour (its
//!   `m_normal.c`: rdiff = 1 − trans − rspec, scaled by the material
//!   colour). skyband keeps that diffuse part; the specular part is dropped
//!   with a warning.
//! - `trans` (7 reals: ... transmissivity, transmitted specularity):
//!   treated as opaque with the same diffuse reflectance, where Radiance's
//!   transmitted part trans = transmissivity × (1 − specularity) is taken
//!   off too; a warning says that what it transmits is lost.
//! - `glass` (3 or 4 reals: transmissivities red green blue, optional
//!   refractive index n): Radiance gives *transmissivity* t, the part that
//!   survives one pass through the pane; the measured *transmittance* T
//!   counts the inter-reflections between the two faces:
//!   T = t (1 − R)² / (1 − R² t²), with R = ((n − 1)/(n + 1))² the
//!   normal-incidence Fresnel reflectance of one face (n = 1.52 unless
//!   given). This is the inverse of Radiance's documented conversion
//!   tn = (√(0.8402528435 + 0.0072522239 Tn²) − 0.9166530661) / 0.0036261119 / Tn
//!   (its reference manual, `glass`), whose constants are (1 − R)⁴, 4R²,
//!   (1 − R)² and 2R² for n = 1.52.
//!
//! Every colour becomes one grey value the way Radiance computes a
//! brightness: 0.265 R + 0.670 G + 0.065 B (`bright()` in its `color.h`,
//! the luminance row of its standard RGB primaries), since Radiance's RGB
//! is not the Rec. 709 RGB of the rest of skyband.

use skyband::geometry::Material;

use super::lexer::Primitive;

/// Radiance's luminance weights of its standard RGB primaries (CIE xy
/// red 0.640, 0.330; green 0.290, 0.600; blue 0.150, 0.060; white
/// 0.3333, 0.3333), `CIE_rf`, `CIE_gf`, `CIE_bf` in Radiance's `color.h`.
pub(crate) const RADIANCE_GREY_WEIGHTS: [f64; 3] = [0.265_074_126, 0.670_114_631, 0.064_811_243];

/// Refractive index of Radiance's `glass` when none is given.
pub(crate) const RADIANCE_GLASS_INDEX: f64 = 1.52;

/// Radiance's grey value of an RGB triple; a grey triple is its own value
/// (the weights add up to 1), returned as given so that `0.5 0.5 0.5` is
/// exactly 0.5.
pub(crate) fn grey(rgb: [f64; 3]) -> f64 {
    if rgb[0] == rgb[1] && rgb[1] == rgb[2] {
        return rgb[0];
    }
    rgb.iter()
        .zip(RADIANCE_GREY_WEIGHTS)
        .map(|(c, w)| c * w)
        .sum()
}

/// Normal-incidence transmittance of a pane of transmissivity `t` and
/// refractive index `n` (see the module doc).
pub(crate) fn transmittance_of_transmissivity(t: f64, n: f64) -> f64 {
    let r = ((n - 1.0) / (n + 1.0)).powi(2);
    t * (1.0 - r).powi(2) / (1.0 - r * r * t * t)
}

/// What a material primitive becomes.
pub(crate) struct Converted {
    pub material: Material,
    /// A note for the user (what was dropped), if any.
    pub warning: Option<String>,
}

/// The material types skyband reads.
pub(crate) const SUPPORTED: &[&str] = &["plastic", "metal", "trans", "glass"];

/// Converts a `plastic`, `metal`, `trans` or `glass` primitive.
pub(crate) fn convert(p: &Primitive) -> Result<Converted, String> {
    let expect = |counts: &[usize]| -> Result<(), String> {
        if !p.strings.is_empty() || !p.integers.is_empty() || !counts.contains(&p.reals.len()) {
            let want: Vec<String> = counts.iter().map(|c| format!("0 0 {c}")).collect();
            return Err(format!(
                "{} {} needs the arguments {} (got {} {} {})",
                p.kind,
                p.identifier,
                want.join(" or "),
                p.strings.len(),
                p.integers.len(),
                p.reals.len()
            ));
        }
        Ok(())
    };
    let colour = |r: &[f64]| [r[0], r[1], r[2]];
    match p.kind.as_str() {
        "plastic" | "metal" => {
            expect(&[5])?;
            let spec = p.reals[3];
            diffuse(p, colour(&p.reals), spec, 0.0)
        }
        "trans" => {
            expect(&[7])?;
            let spec = p.reals[3];
            let trans = p.reals[5] * (1.0 - spec);
            let mut c = diffuse(p, colour(&p.reals), spec, trans)?;
            let note = format!(
                "trans {}: treated as opaque: its transmitted part ({:.3} of the light) is lost",
                p.identifier, trans
            );
            c.warning = Some(match c.warning {
                Some(w) => format!("{note}; {w}"),
                None => note,
            });
            Ok(c)
        }
        "glass" => {
            expect(&[3, 4])?;
            glass(p)
        }
        other => Err(format!("material type {other} is not supported")),
    }
}

/// Diffuse reflectance (1 − trans − spec) × colour, as grey.
fn diffuse(p: &Primitive, rgb: [f64; 3], spec: f64, trans: f64) -> Result<Converted, String> {
    if !(0.0..=1.0).contains(&spec) {
        return Err(format!(
            "{} {}: specularity {spec} is outside [0, 1]",
            p.kind, p.identifier
        ));
    }
    let reflectance = (1.0 - trans - spec) * grey(rgb);
    if !(0.0..=1.0).contains(&reflectance) {
        return Err(format!(
            "{} {}: diffuse reflectance {reflectance} is outside [0, 1]",
            p.kind, p.identifier
        ));
    }
    let warning = (spec > 0.0).then(|| {
        format!(
            "{} {}: specular part ({spec}) ignored; diffuse reflectance (1 - {spec}) x grey colour = {reflectance:.4}",
            p.kind, p.identifier
        )
    });
    Ok(Converted {
        material: Material::opaque(p.identifier.clone(), reflectance),
        warning,
    })
}

fn glass(p: &Primitive) -> Result<Converted, String> {
    let n = p.reals.get(3).copied().unwrap_or(RADIANCE_GLASS_INDEX);
    if n < 1.0 {
        return Err(format!(
            "glass {}: refractive index {n} is below 1",
            p.identifier
        ));
    }
    let mut t = [0.0; 3];
    for (k, c) in t.iter_mut().enumerate() {
        let tn = p.reals[k];
        if !(0.0..=1.0).contains(&tn) {
            return Err(format!(
                "glass {}: transmissivity {tn} is outside [0, 1]",
                p.identifier
            ));
        }
        *c = transmittance_of_transmissivity(tn, n);
    }
    let tau = grey(t);
    if tau <= 0.0 {
        return Err(format!(
            "glass {}: transmits nothing (use an opaque material)",
            p.identifier
        ));
    }
    Ok(Converted {
        material: Material::glass(p.identifier.clone(), tau),
        warning: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grey_weights_are_the_luminance_row_of_radiances_primaries() {
        // Y of each primary for an equal-energy white of Y = 1, from the
        // chromaticities alone (the standard derivation of an RGB -> XYZ
        // matrix), against the constants.
        let xy = [(0.640, 0.330), (0.290, 0.600), (0.150, 0.060)];
        // Radiance's white point is written 0.3333, 0.3333 in color.h.
        let (xw, yw) = (0.3333, 0.3333);
        let col = |(x, y): (f64, f64)| glam::DVec3::new(x / y, 1.0, (1.0 - x - y) / y);
        let m = glam::DMat3::from_cols(col(xy[0]), col(xy[1]), col(xy[2]));
        let white = glam::DVec3::new(xw / yw, 1.0, (1.0 - xw - yw) / yw);
        let s = m.inverse() * white;
        for (k, w) in RADIANCE_GREY_WEIGHTS.iter().enumerate() {
            assert!((s[k] - w).abs() < 1e-6, "{k}: {} vs {w}", s[k]);
        }
        assert!((RADIANCE_GREY_WEIGHTS.iter().sum::<f64>() - 1.0).abs() < 1e-8);
    }

    #[test]
    fn glass_conversion_inverts_radiances_formula() {
        // The reference manual's conversion from transmittance Tn to
        // transmissivity tn, written out here as published.
        let tn_of = |tt: f64| {
            ((0.8402528435 + 0.0072522239 * tt * tt).sqrt() - 0.9166530661) / 0.0036261119 / tt
        };
        // The published constants have 10 digits; near Tn = 0 the formula
        // subtracts nearly equal numbers, which leaves about 3e-7.
        for tt in [0.05, 0.3, 0.6, 0.88, 0.9] {
            let back = transmittance_of_transmissivity(tn_of(tt), RADIANCE_GLASS_INDEX);
            assert!((back - tt).abs() < 1e-6, "{tt} -> {back}");
        }
        // The manual's example: 88 % transmittance is 96 % transmissivity.
        assert!((tn_of(0.88) - 0.96).abs() < 0.005);
    }
}
