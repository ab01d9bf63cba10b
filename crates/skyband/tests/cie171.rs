//! CIE 171:2006 daylight test cases 5.9 and 5.11 (unglazed openings, all 16
//! skies, every point) against the independently recomputed values of
//! `data/cie171-daylight-recomputed.json` (the project's recomputed
//! reference values; see docs/formulas.md §7), with default settings.
//!
//! Acceptance: within 1 % of the recomputed value or 0.02 percentage points,
//! whichever is larger, at every point.

mod common;

use glam::DVec3;
use serde_json::Value;
use skyband::sky::{Normalisation, Sky, SkyModel};
use skyband::sun::SunPosition;
use skyband::SceneBuilder;

const SUN_ALTITUDE_DEG: f64 = 60.0;

fn reference() -> Value {
    let text = include_str!("data/cie171-daylight-recomputed.json");
    serde_json::from_str(text).unwrap()
}

fn sky_of_type(t: u8, sun: SunPosition) -> Sky {
    let model = if t == 16 {
        SkyModel::cie_overcast()
    } else {
        SkyModel::cie_general(t, sun).unwrap()
    };
    Sky::new(model, Normalisation::ZenithLuminance(1000.0), Some(sun)).unwrap()
}

/// Runs one case; returns the worst (error / allowance) ratio and a report.
fn check_case(
    case: &str,
    opening: &str,
    sun_azimuth_deg: f64,
    ground: f64,
    build: &dyn Fn(&mut SceneBuilder),
    points: &[(String, DVec3, DVec3)],
) -> (f64, String) {
    let data = reference();
    let computed = &data[case][opening]["computed"];
    let sun = SunPosition::new(SUN_ALTITUDE_DEG, sun_azimuth_deg);
    let mut worst = (0.0, String::new());
    let mut report = String::new();
    for t in 1..=16u8 {
        let mut b = common::lit(sky_of_type(t, sun));
        b.ground_reflectance(ground);
        build(&mut b);
        let scene = b.build().unwrap();
        for (name, p, n) in points {
            let Some(want) = computed[t.to_string()][name].as_f64() else {
                continue;
            };
            let got = scene.illuminance(*p, *n).daylight_factor;
            let allowance = (0.01 * want).max(0.02);
            let ratio = (got - want).abs() / allowance;
            if ratio > 1.0 {
                report += &format!(
                    "{case} {opening} type {t} point {name}: got {got:.4} want {want:.4}\n"
                );
            }
            if ratio > worst.0 {
                worst = (
                    ratio,
                    format!("type {t} point {name}: got {got:.4} want {want:.4}"),
                );
            }
        }
    }
    eprintln!(
        "{case} {opening}: worst error/allowance {:.3} at {}",
        worst.0, worst.1
    );
    (worst.0, report)
}

#[test]
fn case_5_9_roof_openings() {
    // The y = 0 wall is the north wall: the sun is towards +Y (azimuth 0°).
    for (opening, size) in [("1x1", 1.0), ("4x4", 4.0)] {
        let (worst, report) = check_case(
            "5.9",
            opening,
            0.0,
            0.0,
            &|b| common::room_5_9(b, size),
            &common::points_5_9(),
        );
        assert!(worst <= 1.0, "{report}");
    }
}

/// Case 5.10: glazed roof openings (two Fresnel interfaces, n = 1.52,
/// τ(0) = 0.88; the model of the recomputed reference, docs/formulas.md §10). A looser
/// 2 % would do; the same acceptance as the unglazed cases holds.
#[test]
fn case_5_10_glazed_roof_openings() {
    for (opening, size) in [("1x1", 1.0), ("4x4", 4.0)] {
        let (worst, report) = check_case(
            "5.10",
            opening,
            0.0,
            0.0,
            &|b| common::room_5_10(b, size),
            &common::points_5_9(),
        );
        assert!(worst <= 1.0, "{report}");
    }
}

#[test]
fn case_5_11_facade_openings() {
    // The opening faces the sun: the wall y = 0 faces −Y, azimuth 180°.
    for (opening, hole) in [("2x1", [1.0, 3.0, 1.0, 2.0]), ("4x3", [0.0, 4.0, 0.0, 3.0])] {
        let (worst, report) = check_case(
            "5.11",
            opening,
            180.0,
            0.30,
            &|b| common::room_5_11(b, hole),
            &common::points_5_11(),
        );
        assert!(worst <= 1.0, "{report}");
    }
}
