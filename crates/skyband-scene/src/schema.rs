//! The typed serde schema of a scene file. Every table denies unknown keys;
//! values that are checked after deserialising are [`Spanned`] so that the
//! check can name their line. See `docs/scene-reference.md` for the meaning
//! of every key.

use std::collections::BTreeMap;
use std::fmt;

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::Deserialize;
use toml::Spanned;

pub(crate) type Vec3 = [f64; 3];

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SceneFile {
    pub sky: Option<Spanned<SkyTable>>,
    pub sun: Option<Spanned<SunTable>>,
    pub ground: Option<Spanned<GroundTable>>,
    #[serde(default)]
    pub materials: BTreeMap<String, Spanned<MaterialTable>>,
    #[serde(default)]
    pub mesh: Vec<Spanned<MeshTable>>,
    #[serde(default)]
    pub polygon: Vec<Spanned<PolygonTable>>,
    #[serde(default, rename = "box")]
    pub boxes: Vec<Spanned<BoxTable>>,
    pub settings: Option<Spanned<SettingsTable>>,
    pub camera: Option<Spanned<CameraTable>>,
    pub site: Option<Spanned<SiteTable>>,
    pub render: Option<Spanned<RenderTable>>,
    #[serde(default)]
    pub grid: Vec<Spanned<GridTable>>,
    pub annual: Option<Spanned<AnnualTable>>,
    #[serde(default)]
    pub view: Vec<Spanned<ViewTable>>,
    pub orientation: Option<Spanned<OrientationTable>>,
}

/// `[orientation]`: the file's up and north (see `model_frame.rs`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct OrientationTable {
    pub up: Option<Spanned<Vec3>>,
    pub north: Option<Spanned<Vec3>>,
}

/// `[[view]]`: an eye position and line of sight for `skyband glare`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ViewTable {
    pub name: Spanned<String>,
    pub position: Spanned<Vec3>,
    pub direction: Spanned<Vec3>,
    pub up: Option<Spanned<Vec3>>,
}

/// `[annual]`: settings of `skyband annual`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct AnnualTable {
    /// `[start, end]`, hours of local standard time.
    pub occupied_hours: Option<Spanned<Vec<Spanned<i64>>>>,
}

/// `[sky]`: a sky model and its absolute level.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SkyTable {
    pub model: Spanned<String>,
    #[serde(rename = "type")]
    pub sky_type: Option<Spanned<i64>>,
    pub zenith_luminance: Option<Spanned<f64>>,
    pub horizontal_illuminance: Option<Spanned<f64>>,
    pub weight: Option<Spanned<f64>>,
    pub first: Option<Spanned<Box<SkyModelTable>>>,
    pub second: Option<Spanned<Box<SkyModelTable>>>,
    // model = "perez" (see perez.rs).
    pub direct_normal_irradiance: Option<Spanned<f64>>,
    pub diffuse_horizontal_irradiance: Option<Spanned<f64>>,
    pub dew_point: Option<Spanned<f64>>,
    pub direct_normal_illuminance: Option<Spanned<f64>>,
    pub diffuse_horizontal_illuminance: Option<Spanned<f64>>,
    pub day_of_year: Option<Spanned<i64>>,
}

/// `[sky.first]`, `[sky.second]`: a relative sky model only (no level).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SkyModelTable {
    pub model: Spanned<String>,
    #[serde(rename = "type")]
    pub sky_type: Option<Spanned<i64>>,
    pub weight: Option<Spanned<f64>>,
    pub first: Option<Spanned<Box<SkyModelTable>>>,
    pub second: Option<Spanned<Box<SkyModelTable>>>,
}

/// The model keys shared by `[sky]` and its blend components.
pub(crate) struct SkyModelKeys<'a> {
    pub model: &'a Spanned<String>,
    pub sky_type: Option<&'a Spanned<i64>>,
    pub weight: Option<&'a Spanned<f64>>,
    pub first: Option<&'a Spanned<Box<SkyModelTable>>>,
    pub second: Option<&'a Spanned<Box<SkyModelTable>>>,
}

impl SkyTable {
    pub(crate) fn model_keys(&self) -> SkyModelKeys<'_> {
        SkyModelKeys {
            model: &self.model,
            sky_type: self.sky_type.as_ref(),
            weight: self.weight.as_ref(),
            first: self.first.as_ref(),
            second: self.second.as_ref(),
        }
    }
}

impl SkyModelTable {
    pub(crate) fn model_keys(&self) -> SkyModelKeys<'_> {
        SkyModelKeys {
            model: &self.model,
            sky_type: self.sky_type.as_ref(),
            weight: self.weight.as_ref(),
            first: self.first.as_ref(),
            second: self.second.as_ref(),
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SunTable {
    pub altitude: Option<Spanned<f64>>,
    pub azimuth: Option<Spanned<f64>>,
    pub direct_normal_illuminance: Option<Spanned<NumberOrWord>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct GroundTable {
    pub reflectance: Option<Spanned<f64>>,
    pub model: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MaterialTable {
    pub reflectance: Option<Spanned<Reflectance>>,
    pub kind: Option<Spanned<String>>,
    pub transmittance: Option<Spanned<f64>>,
}

/// `reflectance = 0.5` or `reflectance = [r, g, b]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Reflectance {
    Grey(f64),
    Rgb([f64; 3]),
}

impl Reflectance {
    pub(crate) fn rgb(self) -> [f64; 3] {
        match self {
            Self::Grey(r) => [r; 3],
            Self::Rgb(rgb) => rgb,
        }
    }
}

impl<'de> Deserialize<'de> for Reflectance {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ReflectanceVisitor;

        impl<'de> Visitor<'de> for ReflectanceVisitor {
            type Value = Reflectance;

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number or an [r, g, b] array of numbers")
            }

            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Reflectance, E> {
                Ok(Reflectance::Grey(v))
            }

            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Reflectance, E> {
                Ok(Reflectance::Grey(v as f64))
            }

            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Reflectance, E> {
                Ok(Reflectance::Grey(v as f64))
            }

            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Reflectance, A::Error> {
                let mut rgb = [0.0; 3];
                for (i, c) in rgb.iter_mut().enumerate() {
                    *c = seq.next_element::<f64>()?.ok_or_else(|| {
                        de::Error::invalid_length(i, &"an [r, g, b] array of 3 numbers")
                    })?;
                }
                let mut n = 3;
                while seq.next_element::<de::IgnoredAny>()?.is_some() {
                    n += 1;
                }
                if n != 3 {
                    return Err(de::Error::invalid_length(
                        n,
                        &"an [r, g, b] array of 3 numbers",
                    ));
                }
                Ok(Reflectance::Rgb(rgb))
            }
        }

        deserializer.deserialize_any(ReflectanceVisitor)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MeshTable {
    pub file: Spanned<String>,
    pub material: Option<Spanned<String>>,
    pub translate: Option<Spanned<Vec3>>,
    pub rotate_z: Option<Spanned<f64>>,
    pub scale: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct PolygonTable {
    pub vertices: Spanned<Vec<Spanned<Vec3>>>,
    pub material: Spanned<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct BoxTable {
    pub min: Spanned<Vec3>,
    pub max: Spanned<Vec3>,
    pub material: Spanned<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SettingsTable {
    pub interreflection: Option<bool>,
    pub bands: Option<Spanned<i64>>,
    pub refinement_depth: Option<Spanned<i64>>,
    pub patch_size: Option<Spanned<f64>>,
}

/// `[[grid]]`: a named sensor grid, a rectangle or a points file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct GridTable {
    pub name: Spanned<String>,
    pub origin: Option<Spanned<[f64; 2]>>,
    pub size: Option<Spanned<[f64; 2]>>,
    pub height: Option<Spanned<f64>>,
    pub spacing: Option<Spanned<f64>>,
    pub margin: Option<Spanned<f64>>,
    pub points: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CameraTable {
    pub position: Spanned<Vec3>,
    pub look_at: Spanned<Vec3>,
    pub up: Option<Spanned<Vec3>>,
    pub fov: Option<Spanned<f64>>,
    pub width: Option<Spanned<i64>>,
    pub height: Option<Spanned<i64>>,
    pub projection: Option<Spanned<String>>,
}

/// `[site]`: where and when (see `site.rs` and `docs/scene-reference.md`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SiteTable {
    pub latitude: Spanned<f64>,
    pub longitude: Spanned<f64>,
    pub elevation: Option<Spanned<f64>>,
    pub date_time: Option<Spanned<DateTimeValue>>,
    pub timezone: Option<Spanned<String>>,
    pub utc_offset: Option<Spanned<f64>>,
    pub pressure: Option<Spanned<f64>>,
    pub temperature: Option<Spanned<f64>>,
    pub delta_t: Option<Spanned<f64>>,
}

/// `[render]`: image settings for `skyband render`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RenderTable {
    pub samples: Option<Spanned<i64>>,
    pub exposure: Option<Spanned<NumberOrWord>>,
    pub tolerance: Option<Spanned<f64>>,
    pub belts: Option<bool>,
    pub belt_thresholds: Option<Spanned<Vec<f64>>>,
}

/// A TOML date-time (`2024-06-21T14:00:00+02:00`, unquoted) or the same
/// written as a string.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct DateTimeValue(pub toml::value::Datetime);

impl<'de> Deserialize<'de> for DateTimeValue {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct DateTimeVisitor;

        impl<'de> Visitor<'de> for DateTimeVisitor {
            type Value = DateTimeValue;

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a date-time such as 2024-06-21T14:00:00+02:00")
            }

            fn visit_str<E: de::Error>(self, v: &str) -> Result<DateTimeValue, E> {
                v.trim()
                    .parse()
                    .map(DateTimeValue)
                    .map_err(|e| E::custom(format!("{v:?} is not a date-time ({e})")))
            }

            fn visit_map<A: de::MapAccess<'de>>(self, map: A) -> Result<DateTimeValue, A::Error> {
                toml::value::Datetime::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(DateTimeValue)
            }
        }

        deserializer.deserialize_any(DateTimeVisitor)
    }
}

/// A number, or a word such as `"clear-sky"` or `"auto"`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum NumberOrWord {
    Number(f64),
    Word(String),
}

impl<'de> Deserialize<'de> for NumberOrWord {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct NumberOrWordVisitor;

        impl<'de> Visitor<'de> for NumberOrWordVisitor {
            type Value = NumberOrWord;

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a number or a string")
            }

            fn visit_f64<E: de::Error>(self, v: f64) -> Result<NumberOrWord, E> {
                Ok(NumberOrWord::Number(v))
            }

            fn visit_i64<E: de::Error>(self, v: i64) -> Result<NumberOrWord, E> {
                Ok(NumberOrWord::Number(v as f64))
            }

            fn visit_u64<E: de::Error>(self, v: u64) -> Result<NumberOrWord, E> {
                Ok(NumberOrWord::Number(v as f64))
            }

            fn visit_str<E: de::Error>(self, v: &str) -> Result<NumberOrWord, E> {
                Ok(NumberOrWord::Word(v.to_owned()))
            }
        }

        deserializer.deserialize_any(NumberOrWordVisitor)
    }
}
