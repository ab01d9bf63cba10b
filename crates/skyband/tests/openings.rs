//! Sky components of rectangular openings against the exact configuration
//! factors and CIE-overcast closed forms of docs/formulas.md §6 (Howell B-3,
//! Tregenza & Sharples 2.31/3.14/3.15 and the overcast forms derived there),
//! evaluated here independently by superposition of corner rectangles.
//!
//! The point sits on the floor of a closed box whose only opening is the
//! rectangle, so everything it receives comes through the opening. Openings
//! seen low over the horizon from deep in a room are included: there plain
//! bands are worst, and the defaults must hold the same accuracy.

mod common;

use std::f64::consts::PI;

use glam::DVec3;
use skyband::geometry::Material;
use skyband::sky::{Normalisation, Sky, SkyModel};

/// Perpendicular configuration factor (docs/formulas.md §6): element at the origin,
/// rectangle W × H in the plane at distance D, one edge of length W in the
/// element's plane, extending H along the normal, corner at the foot.
fn f_perp(w: f64, h: f64, d: f64) -> f64 {
    let (x, y) = (w / d, h / d);
    let s = (1.0 + y * y).sqrt();
    (x.atan() - (x / s).atan() / s) / (2.0 * PI)
}

/// CIE overcast sky component of the same corner rectangle (docs/formulas.md §6).
fn sc_overcast_vertical(w: f64, h: f64, d: f64) -> f64 {
    let r = (d * d + h * h + w * w).sqrt();
    3.0 / (7.0 * PI)
        * (PI * f_perp(w, h, d)
            + (2.0 / 3.0) * ((w * h / (d * r)).atan() - d * h * w / ((d * d + h * h) * r)))
}

/// Parallel configuration factor (Howell B-3, docs/formulas.md §6): rectangle a × b at
/// height c, one corner above the element.
fn f_par(a: f64, b: f64, c: f64) -> f64 {
    let (x, y) = (a / c, b / c);
    let (sx, sy) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
    (x / sx * (y / sx).atan() + y / sy * (x / sy).atan()) / (2.0 * PI)
}

fn sc_overcast_horizontal(a: f64, b: f64, c: f64) -> f64 {
    let r = (a * a + b * b + c * c).sqrt();
    3.0 / (7.0 * PI)
        * (PI * f_par(a, b, c)
            + (2.0 / 3.0)
                * ((a * b / (c * r)).atan()
                    + a * b * c * (a * a + b * b + 2.0 * c * c)
                        / ((a * a + c * c) * (b * b + c * c) * r)))
}

/// Corner-rectangle superposition over [u0, u1] × [v0, v1] of a function odd
/// in each coordinate.
fn superpose(f: &dyn Fn(f64, f64) -> f64, u0: f64, u1: f64, v0: f64, v1: f64) -> f64 {
    let g = |u: f64, v: f64| u.signum() * v.signum() * f(u.abs(), v.abs());
    g(u1, v1) - g(u0, v1) - g(u1, v0) + g(u0, v0)
}

/// Daylight factor (%) through the opening `hole` = [x0, x1, z0, z1] in the
/// wall at distance `d`, from the closed forms by superposition.
fn vertical_reference(model: &SkyModel, d: f64, [x0, x1, z0, z1]: [f64; 4]) -> f64 {
    100.0
        * match model {
            SkyModel::Uniform => superpose(&|w, h| f_perp(w, h, d), x0, x1, z0, z1),
            _ => superpose(&|w, h| sc_overcast_vertical(w, h, d), x0, x1, z0, z1),
        }
}

fn sky(model: SkyModel) -> Sky {
    Sky::new(model, Normalisation::ZenithLuminance(1000.0), None).unwrap()
}

/// Closed box x ∈ [−3, 3], y ∈ [−3, d], z ∈ [0, 3] with an opening in the
/// wall y = d over x ∈ [x0, x1], z ∈ [z0, z1]; the point is at the origin.
fn window_scene(model: SkyModel, d: f64, hole: [f64; 4], depth_behind: f64) -> common::Lit {
    let mut b = common::lit(sky(model));
    b.ground_reflectance(0.0);
    let m = b.material(Material::opaque("black", 0.0));
    let (x0, x1, y0, z1) = (-3.0, 3.0, -depth_behind, 3.0);
    common::rect(&mut b, DVec3::new(x0, y0, 0.0), DVec3::new(x1, d, 0.0), m);
    common::rect(&mut b, DVec3::new(x0, y0, z1), DVec3::new(x1, d, z1), m);
    common::rect(&mut b, DVec3::new(x0, y0, 0.0), DVec3::new(x1, y0, z1), m);
    common::rect(&mut b, DVec3::new(x0, y0, 0.0), DVec3::new(x0, d, z1), m);
    common::rect(&mut b, DVec3::new(x1, y0, 0.0), DVec3::new(x1, d, z1), m);
    common::rect_with_hole(&mut b, (0, 2, 1), d, [x0, x1, 0.0, z1], hole, m);
    b.build().unwrap()
}

/// Acceptance of the issue: 1 % or 0.02 percentage points, whichever is larger.
fn assert_df(got: f64, want: f64, what: &str) {
    let allowance = (0.01 * want).max(0.02);
    assert!(
        (got - want).abs() <= allowance,
        "{what}: got {got:.4} % want {want:.4} %"
    );
}

#[test]
fn sheet_spot_values() {
    // docs/formulas.md §6: vertical 2 × 1 m window, sill 1 m, floor point 0.25 m from the
    // glass (5.11 point N): uniform 4.128 %, overcast 5.037 %.
    let f = |w, h| f_perp(w, h, 0.25);
    let uni = 100.0 * superpose(&f, -1.0, 1.0, 1.0, 2.0);
    assert!((uni - 4.128).abs() < 5e-4, "{uni}");
    let o = |w, h| sc_overcast_vertical(w, h, 0.25);
    assert!((100.0 * superpose(&o, -1.0, 1.0, 1.0, 2.0) - 5.037).abs() < 5e-4);
}

#[test]
fn vertical_openings_match_closed_forms() {
    let cases = [
        // (distance to the wall, hole [x0, x1, z0, z1])
        (0.25, [-1.0, 1.0, 1.0, 2.0]),
        (1.0, [-0.5, 1.5, 0.5, 2.5]),
        (2.0, [0.3, 2.0, 0.0, 1.2]),
        (3.7, [-2.0, 2.0, 0.8, 2.2]),
    ];
    for (d, hole) in cases {
        for model in [SkyModel::uniform(), SkyModel::cie_overcast()] {
            let scene = window_scene(model.clone(), d, hole, 3.0);
            let got = scene.illuminance(DVec3::ZERO, DVec3::Z).daylight_factor;
            let want = vertical_reference(&model, d, hole);
            assert_df(got, want, &format!("{model:?} d={d} hole={hole:?}"));
        }
    }
}

/// Windows seen low over the horizon from deep in a long room (elevations of
/// a few degrees): the worst case for plain bands.
#[test]
fn low_openings_keep_the_accuracy() {
    for d in [6.0, 12.0, 25.0, 40.0] {
        let hole = [-1.0, 1.0, 0.9, 2.1];
        for model in [SkyModel::uniform(), SkyModel::cie_overcast()] {
            let scene = window_scene(model.clone(), d, hole, 1.0);
            let got = scene.illuminance(DVec3::ZERO, DVec3::Z).daylight_factor;
            let want = vertical_reference(&model, d, hole);
            // Far tighter than the acceptance: the bands are split exactly at
            // the window's edges, so only quadrature error remains (measured
            // ~1e-6 relative); plain bands are off by tens of percent here.
            assert_df(got, want, &format!("{model:?} d={d}"));
            assert!(
                (got - want).abs() <= 1e-4 * want,
                "{model:?} d={d}: got {got:.6} want {want:.6}"
            );
        }
    }
}

#[test]
fn roof_openings_match_closed_forms() {
    // docs/formulas.md §6 spot values: 1 × 1 m opening at 3 m, floor point 0.25 m off
    // centre: uniform 3.367 %, overcast 4.294 %; 4 × 4 m, point G: 26.795 %, 31.347 %.
    let spot = [
        (1.0, DVec3::new(2.0, 1.75, 0.0), 3.367, 4.294),
        (4.0, DVec3::new(2.0, 0.25, 0.0), 26.795, 31.347),
    ];
    for (size, p, uni, ovc) in spot {
        let (h0, h1) = (2.0 - size / 2.0, 2.0 + size / 2.0);
        let ref_u = 100.0
            * superpose(
                &|a, b| f_par(a, b, 3.0),
                h0 - p.x,
                h1 - p.x,
                h0 - p.y,
                h1 - p.y,
            );
        let ref_o = 100.0
            * superpose(
                &|a, b| sc_overcast_horizontal(a, b, 3.0),
                h0 - p.x,
                h1 - p.x,
                h0 - p.y,
                h1 - p.y,
            );
        assert!(
            (ref_u - uni).abs() < 5e-4 && (ref_o - ovc).abs() < 5e-4,
            "{ref_u} {ref_o}"
        );
        for (model, want) in [
            (SkyModel::uniform(), ref_u),
            (SkyModel::cie_overcast(), ref_o),
        ] {
            let mut b = common::lit(sky(model.clone()));
            common::room_5_9(&mut b, size);
            let got = b.build().unwrap().illuminance(p, DVec3::Z).daylight_factor;
            assert_df(got, want, &format!("{model:?} roof {size}"));
        }
    }
}
