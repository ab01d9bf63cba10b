//! Glare on synthetic luminance maps against the closed forms: a uniform
//! field (Ev = πL, no source), a disc straight ahead (Ev and the source's
//! solid angle in closed form), a disc off the line of sight (Guth's
//! index), the sun inside a bright window (a source of its own), and the
//! grouping of sources by angle.

use glam::DVec3;
use skyband::analysis::glare::{
    evaluate, position_index, GlareSettings, ViewFrame, DGP_C1, DGP_C2, DGP_C3, DGP_EV_EXPONENT,
};
use skyband::render::{Camera, Projection};
use std::f64::consts::PI;

/// The square 180° fisheye looking north (+Y), head up (+Z).
fn camera(n: u32) -> Camera {
    Camera::new(
        DVec3::ZERO,
        DVec3::Y,
        DVec3::Z,
        180.0,
        n,
        n,
        Projection::Fisheye,
    )
    .unwrap()
}

/// Luminance per pixel: `background`, and `value` within `radius_deg` of
/// each disc centre.
fn map(cam: &Camera, background: f64, discs: &[(DVec3, f64, f64)]) -> Vec<f64> {
    let n = cam.width as usize;
    let mut out = vec![background; n * n];
    for (i, l) in out.iter_mut().enumerate() {
        let d = cam.fisheye_direction((i % n) as f64 + 0.5, (i / n) as f64 + 0.5);
        for &(c, radius_deg, value) in discs {
            if d.dot(c.normalize()) >= radius_deg.to_radians().cos() {
                *l = value;
            }
        }
    }
    out
}

fn formula(ev: f64, sources: &[(f64, f64, f64)]) -> f64 {
    let sum: f64 = sources.iter().map(|&(l, w, p)| l * l * w / (p * p)).sum();
    DGP_C1 * ev + DGP_C2 * (1.0 + sum / ev.powf(DGP_EV_EXPONENT)).log10() + DGP_C3
}

#[test]
fn a_uniform_field_has_no_source_and_ev_of_pi_l() {
    let cam = camera(400);
    for l in [100.0, 500.0, 1999.0] {
        let g = evaluate(&cam, &map(&cam, l, &[]), &GlareSettings::default()).unwrap();
        // The rim pixels, half in the hemisphere, are the error: O(1/n).
        assert!(
            (g.vertical_illuminance_lux / (PI * l) - 1.0).abs() < 1e-3,
            "{g:?}"
        );
        assert!(g.sources.is_empty());
        assert!((g.dgp - (DGP_C1 * PI * l + DGP_C3)).abs() < 1e-4);
    }
}

#[test]
fn a_disc_straight_ahead_gives_the_closed_form() {
    // Radius ρ: solid angle 2π(1 − cos ρ); its part of Ev (L − Lb) π sin²ρ.
    let cam = camera(800);
    let (lb, ls, rho) = (400.0, 30_000.0, 10f64.to_radians());
    let g = evaluate(
        &cam,
        &map(&cam, lb, &[(DVec3::Y, 10.0, ls)]),
        &GlareSettings::default(),
    )
    .unwrap();
    let omega = 2.0 * PI * (1.0 - rho.cos());
    let ev = PI * lb + (ls - lb) * PI * rho.sin().powi(2);
    assert_eq!(g.sources.len(), 1);
    let s = g.sources[0];
    // The disc's edge is drawn in pixels of 0.225°: its area to ~1 %.
    assert!(
        (s.solid_angle_sr / omega - 1.0).abs() < 0.01,
        "{} vs {omega}",
        s.solid_angle_sr
    );
    assert!((s.luminance_cd_m2 - ls).abs() < 1e-6 * ls);
    assert!((s.position_index - 1.0).abs() < 1e-3);
    assert!((g.vertical_illuminance_lux / ev - 1.0).abs() < 0.01);
    // 1 % in ω and Ev moves DGP by far less than 0.002.
    assert!(
        (g.dgp - formula(ev, &[(ls, omega, 1.0)])).abs() < 0.002,
        "{}",
        g.dgp
    );
}

#[test]
fn a_disc_off_the_line_of_sight_is_weighted_by_its_position_index() {
    let cam = camera(800);
    let view = ViewFrame {
        forward: DVec3::Y,
        up: DVec3::Z,
    };
    for (centre, radius) in [
        (DVec3::new(0.0, 1.0, 0.5), 6.0),  // above: Guth, τ = 0
        (DVec3::new(0.6, 1.0, 0.0), 6.0),  // beside: Guth, τ = 90°
        (DVec3::new(0.0, 1.0, -0.5), 6.0), // below: Iwata
    ] {
        let (lb, ls) = (300.0, 20_000.0);
        let g = evaluate(
            &cam,
            &map(&cam, lb, &[(centre, radius, ls)]),
            &GlareSettings::default(),
        )
        .unwrap();
        assert_eq!(g.sources.len(), 1, "{centre}");
        let s = g.sources[0];
        let p = position_index(&view, centre.normalize());
        // The centre of the disc's solid angle in the image lies within a
        // fraction of a degree of its centre direction.
        assert!(
            s.direction.dot(centre.normalize()) > 0.5f64.to_radians().cos(),
            "{centre}"
        );
        assert!(
            (s.position_index / p - 1.0).abs() < 0.01,
            "{centre}: {} vs {p}",
            s.position_index
        );
        let omega = 2.0 * PI * (1.0 - radius.to_radians().cos());
        let ev = g.vertical_illuminance_lux;
        assert!(
            (g.dgp - formula(ev, &[(ls, omega, p)])).abs() < 0.002,
            "{centre}"
        );
        assert!(p > 1.2, "{centre}: off the line of sight glares less");
    }
}

#[test]
fn the_sun_in_a_bright_window_is_a_source_of_its_own() {
    let cam = camera(400);
    let window = (DVec3::new(0.3, 1.0, 0.2), 20.0, 5_000.0);
    let sun = (DVec3::new(0.3, 1.0, 0.2), 1.0, 1e8);
    let g = evaluate(
        &cam,
        &map(&cam, 200.0, &[window, sun]),
        &GlareSettings::default(),
    )
    .unwrap();
    assert_eq!(g.sources.len(), 2, "{:?}", g.sources);
    let has = |l: f64| {
        g.sources
            .iter()
            .any(|s| (s.luminance_cd_m2 / l - 1.0).abs() < 1e-9)
    };
    assert!(has(1e8) && has(5_000.0), "{:?}", g.sources);
    assert_eq!(g.dgp, 1.0, "the sun in view: DGP saturates");
}

#[test]
fn sources_closer_than_the_merge_angle_are_one() {
    let cam = camera(400);
    let disc = |az_deg: f64| {
        let a = az_deg.to_radians();
        (DVec3::new(a.sin(), a.cos(), 0.0), 1.5, 10_000.0)
    };
    // Edges 3° apart (within 0.1 rad = 5.7°): one source; 15° apart: two.
    let one = evaluate(
        &cam,
        &map(&cam, 100.0, &[disc(0.0), disc(6.0)]),
        &GlareSettings::default(),
    )
    .unwrap();
    assert_eq!(one.sources.len(), 1);
    let two = evaluate(
        &cam,
        &map(&cam, 100.0, &[disc(0.0), disc(18.0)]),
        &GlareSettings::default(),
    )
    .unwrap();
    assert_eq!(two.sources.len(), 2);
}
