//! Surface materials: Lambertian reflectance, glazing, and openings.

/// Index of a material in the scene's material table.
pub type MaterialId = u32;

/// What a surface does to light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MaterialKind {
    /// Opaque Lambertian surface (blocks sky, reflects `reflectance`).
    Opaque,
    /// Glazing with a normal-incidence transmittance; sees through to what
    /// lies behind, scaled by the transmittance.
    Glass { normal_transmittance: f64 },
    /// An explicit hole: the triangles are dropped from the scene.
    Opening,
}

/// A named material.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    /// Diffuse reflectance per channel (r, g, b), each in [0, 1].
    pub reflectance_rgb: [f64; 3],
    pub kind: MaterialKind,
}

impl Material {
    pub fn opaque(name: impl Into<String>, reflectance: f64) -> Self {
        Self {
            name: name.into(),
            reflectance_rgb: [reflectance; 3],
            kind: MaterialKind::Opaque,
        }
    }

    pub fn glass(name: impl Into<String>, normal_transmittance: f64) -> Self {
        Self {
            name: name.into(),
            reflectance_rgb: [0.08; 3],
            kind: MaterialKind::Glass {
                normal_transmittance,
            },
        }
    }

    pub fn opening(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            reflectance_rgb: [0.0; 3],
            kind: MaterialKind::Opening,
        }
    }

    /// Luminous (photopic, Rec. 709 weights) reflectance of an RGB reflectance.
    pub fn reflectance_luminous(&self) -> f64 {
        let [r, g, b] = self.reflectance_rgb;
        // Rec. ITU-R BT.709 luminance weights.
        0.2126 * r + 0.7152 * g + 0.0722 * b
    }
}
