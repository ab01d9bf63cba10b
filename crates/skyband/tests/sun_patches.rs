//! A patch of sun on a room's surfaces, seen by points across the room,
//! with the default settings against settings refined far beyond them (96
//! base bands, 10 bisections, a tolerance of 1e-6, for the points and the
//! form factors alike): the patch is a sharp-edged source much brighter
//! than the sky, and its edges are no triangle's edges, so the defaults
//! only converge if the planes are told apart by the shadows' edges they
//! cross and split at their corners (docs/method.md, "Sun patches"). The
//! room is CIE 171's 5.11 with a wall outside, under the ISO general sky of
//! type 8 and a sun at 45° altitude from 261° (the patch on the floor and
//! the side wall by the window). Before the shadows' edges were in the
//! signatures, the back wall's upper points were 6 % low and the ceiling
//! near it 7.7 %.

mod common;

use skyband::sky::{Normalisation, Sky, SkyModel};
use skyband::sun::{Sun, SunPosition};
use skyband::{Daylight, Evaluator, Settings};

/// CIE 171's 1 % accuracy target (docs/validation.md, "Accuracy
/// targets"), for the points on the back wall, the work plane and the
/// floor ...
const RELATIVE: f64 = 0.01;
/// ... and twice it for those on the ceiling, most of whose light is the
/// room's reflected light: the form factors' preset (48 base bands under
/// sun, 2 bisections) leaves it up to 1.5 % low at the ceiling near the
/// back wall (measured: with the form factors refined and the points at
/// the defaults, every point is within 0.13 %; the other way round, that
/// point stays 1.56 % low).
const CEILING_RELATIVE: f64 = 0.02;

#[test]
fn a_patch_of_sun_seen_across_a_room_is_converged_with_the_defaults() {
    let scene = common::room_5_11_obstructed();
    let sun = SunPosition::new(45.0, 261.0);
    let model = SkyModel::cie_general(8, sun).unwrap();
    let sky = Sky::new(model, Normalisation::ZenithLuminance(5000.0), Some(sun)).unwrap();
    let daylight = Daylight::new(
        sky,
        Some(Sun {
            position: sun,
            direct_normal_illuminance_lux: 60_000.0,
        }),
    );
    let points: Vec<_> = common::points_5_11()
        .into_iter()
        .map(|(_, p, n)| (p, n))
        .collect();
    let fine = Settings {
        bands: common::converged_bands(),
        ..Settings::default()
    };
    let totals = |settings: &Settings| -> Vec<f64> {
        let radiosity = settings.solve_interreflection(&scene, &daylight, &|_, _| {});
        let evaluator = Evaluator::new(&scene, &daylight)
            .with_bands(settings.bands)
            .with_interreflection(radiosity.as_ref());
        points
            .iter()
            .map(|&(p, n)| evaluator.illuminance(p, n).total_lux)
            .collect()
    };
    let (got, want) = (totals(&Settings::default()), totals(&fine));
    let mut worst: f64 = 0.0;
    for (k, ((&(p, n), g), w)) in points.iter().zip(&got).zip(&want).enumerate() {
        let rel = (g - w).abs() / w;
        worst = worst.max(rel);
        let allowed = if n.z < 0.0 {
            CEILING_RELATIVE
        } else {
            RELATIVE
        };
        assert!(
            rel <= allowed,
            "point {k} {p} (normal {n}): {g} lux with the defaults against {w} ({:+.2} %)",
            100.0 * (g / w - 1.0)
        );
    }
    eprintln!("largest difference {:.3} %", 100.0 * worst);
}
