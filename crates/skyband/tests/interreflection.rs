//! Interreflection against references the code did not produce: the flux
//! balance of a closed box (CIE 171:2006 case 5.8, reference sheet §7),
//! closure and reciprocity of the kernel's form factors, convergence as
//! patches shrink, and the split-flux average daylight factor (sheet §9) as a
//! loose bound.

mod common;

use std::f64::consts::PI;

use glam::DVec3;
use skyband::bands::{surface_samples, Scratch};
use skyband::geometry::Material;
use skyband::radiosity::Radiosity;
use skyband::sky::{Normalisation, Sky, SkyModel};
use skyband::{Scene, Settings};

fn overcast() -> Sky {
    Sky::new(
        SkyModel::cie_overcast(),
        Normalisation::ZenithLuminance(10_000.0),
        None,
    )
    .unwrap()
}

/// A closed cube [0, s]³ of one reflectance.
fn cube(s: f64, rho: f64) -> Scene {
    let mut b = Scene::builder(overcast());
    let m = b.material(Material::opaque("white", rho));
    for (lo, hi) in [
        (DVec3::new(0.0, 0.0, 0.0), DVec3::new(s, s, 0.0)),
        (DVec3::new(0.0, 0.0, s), DVec3::new(s, s, s)),
        (DVec3::new(0.0, 0.0, 0.0), DVec3::new(s, 0.0, s)),
        (DVec3::new(0.0, s, 0.0), DVec3::new(s, s, s)),
        (DVec3::new(0.0, 0.0, 0.0), DVec3::new(0.0, s, s)),
        (DVec3::new(s, 0.0, 0.0), DVec3::new(s, s, s)),
    ] {
        common::rect(&mut b, lo, hi, m);
    }
    b.build().unwrap()
}

/// CIE 171 case 5.8: 4 × 4 × 4 m cube, isotropic 10 000 lm at the centre.
/// Flux balance: mean indirect illuminance = ρΦ / (S (1 − ρ)), S = 96 m².
#[test]
fn closed_box_flux_balance() {
    let (side, flux) = (4.0, 10_000.0);
    let centre = DVec3::splat(side / 2.0);
    let intensity = flux / (4.0 * PI);
    // Direct illuminance from the point source on the inside faces only.
    let direct = move |p: DVec3, n: DVec3, _: f64| {
        let d = centre - p;
        let c = d.normalize().dot(n);
        if c > 0.0 {
            intensity * c / d.length_squared()
        } else {
            0.0
        }
    };
    for (rho, want) in [(0.2, 26.0), (0.5, 104.0), (0.8, 417.0)] {
        let scene = cube(side, rho);
        let rad = Radiosity::solve_with(&scene, 0.5, &direct);
        let (m, e0, areas) = (rad.exitance(), rad.direct(), rad.areas());
        let (mut sum, mut area, mut direct_sum) = (0.0, 0.0, 0.0);
        for (p, &patch_area) in areas.iter().enumerate().take(rad.patch_count()) {
            for side_ in 0..2 {
                let i = 2 * p + side_;
                // Inside sides receive the source; outside sides get nothing.
                if e0[i] > 0.0 {
                    sum += (m[i] / rho - e0[i]) * patch_area;
                    direct_sum += e0[i] * patch_area;
                    area += patch_area;
                }
            }
        }
        assert!((area - 96.0).abs() < 1e-9, "inside area {area}");
        // The direct flux on the walls is Φ (flux balance of the source).
        assert!(
            (direct_sum - flux).abs() < 0.01 * flux,
            "direct flux {direct_sum}"
        );
        let exact = rho * direct_sum / (area * (1.0 - rho));
        let mean = sum / area;
        assert!(
            (mean - exact).abs() < 0.01 * exact,
            "ρ = {rho}: {mean} vs {exact}"
        );
        // CIE 171's table value (computed with Φ exactly): 26.0, 104.0, 417.0 lx.
        assert!(
            (mean - want).abs() < 0.015 * want,
            "ρ = {rho}: {mean} vs CIE {want}"
        );
    }
}

/// From inside a closed room every direction sees a surface: the weights of
/// the kernel's surface samples sum to π (closure, row sums of 1).
#[test]
fn form_factors_close_in_a_closed_room() {
    let scene = cube(4.0, 0.5);
    let mut scratch = Scratch::default();
    for (p, n) in [
        (DVec3::new(1.0, 2.0, 0.0), DVec3::Z),
        (DVec3::new(0.0, 1.3, 2.2), DVec3::X),
        (DVec3::new(3.1, 4.0, 0.7), -DVec3::Y),
        (
            DVec3::new(2.0, 2.0, 2.0),
            DVec3::new(0.3, -0.4, 0.8).normalize(),
        ),
    ] {
        let mut samples = Vec::new();
        surface_samples(&scene, p, n, &mut samples, &mut scratch);
        let total: f64 = samples.iter().map(|s| s.weight).sum();
        assert!((total - PI).abs() < 1e-6 * PI, "{p}: {total}");
    }
}

/// A_i F_ij = A_j F_ji for two small patches far apart (point-to-area form
/// factors from the kernel, tolerance from the patches' size over distance).
#[test]
fn form_factors_are_reciprocal() {
    let mut b = Scene::builder(overcast());
    let m = b.material(Material::opaque("grey", 0.5));
    // Two 0.2 × 0.2 m squares 3 m apart, tilted differently.
    let a_lo = DVec3::new(0.0, 0.0, 0.0);
    common::rect(&mut b, a_lo, DVec3::new(0.2, 0.2, 0.0), m);
    common::rect(
        &mut b,
        DVec3::new(0.5, 3.0, 1.0),
        DVec3::new(0.7, 3.0, 1.2),
        m,
    );
    let scene = b.build().unwrap();
    let mut scratch = Scratch::default();
    let mut factor = |p: DVec3, n: DVec3, target: [u32; 2]| {
        let mut samples = Vec::new();
        surface_samples(&scene, p, n, &mut samples, &mut scratch);
        samples
            .iter()
            .filter(|s| target.contains(&s.triangle))
            .map(|s| s.weight)
            .sum::<f64>()
            / PI
    };
    let f_ab = factor(DVec3::new(0.1, 0.1, 0.0), DVec3::Z, [2, 3]);
    let f_ba = factor(DVec3::new(0.6, 3.0, 1.1), -DVec3::Y, [0, 1]);
    let area = 0.04;
    // Exact for infinitesimal patches: cos θ_a cos θ_b A / (π d²).
    let d = DVec3::new(0.5, 2.9, 1.1);
    let exact = d.normalize().dot(DVec3::Z) * d.normalize().dot(DVec3::Y) * area
        / (PI * d.length_squared());
    assert!(
        (area * f_ab - area * f_ba).abs() < 0.02 * area * f_ab,
        "{f_ab} vs {f_ba}"
    );
    assert!((f_ab - exact).abs() < 0.02 * exact, "{f_ab} vs {exact}");
}

fn room(rho: f64, patch: Option<f64>) -> Scene {
    let mut b = Scene::builder(overcast());
    b.ground_reflectance(0.2);
    b.settings(Settings {
        interreflection: true,
        patch_size_m: patch,
        ..Settings::default()
    });
    common::room_5_11_grey(&mut b, [1.0, 3.0, 1.0, 2.0], rho);
    b.build().unwrap()
}

fn work_plane() -> Vec<DVec3> {
    let mut v = Vec::new();
    for i in 0..4 {
        for j in 0..4 {
            v.push(DVec3::new(0.5 + i as f64, 0.5 + j as f64, 0.85));
        }
    }
    v
}

/// Daylight factors converge as patches shrink (differences fall).
#[test]
fn daylight_factors_converge_as_patches_shrink() {
    let sizes = [1.0, 0.5, 0.3];
    let dfs: Vec<Vec<f64>> = sizes
        .iter()
        .map(|&s| {
            let scene = room(0.5, Some(s));
            work_plane()
                .iter()
                .map(|&p| scene.illuminance(p, DVec3::Z).daylight_factor)
                .collect()
        })
        .collect();
    let diff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    let (d1, d2) = (diff(&dfs[0], &dfs[1]), diff(&dfs[1], &dfs[2]));
    eprintln!("max change 1→0.5 m: {d1:.4} pp, 0.5→0.3 m: {d2:.4} pp");
    assert!(d2 < d1, "{d1} then {d2}");
    // Interreflection adds light: more than the sky component alone.
    let bare = room(0.0, Some(0.5));
    for (k, p) in work_plane().iter().enumerate() {
        assert!(dfs[2][k] > bare.illuminance(*p, DVec3::Z).daylight_factor);
    }
}

/// BRE average daylight factor (Crisp & Littlefair, reference sheet §9):
/// ADF = T·A_w·θ·M / (A (1 − R²)), the mean over the room's surfaces; for the
/// 4 × 4 × 3 m room with the 2 × 1 m unglazed window (T = 1), θ = 90°, M = 1,
/// R = 0.5 (the window counted in A, as the formula asks, with R over the
/// 78 m² of grey surface and the window at 0): 2·90 / (80 · (1 − R²)).
/// A loose sanity bound (the formula treats the room as an integrating
/// sphere): the area-weighted mean daylight factor of the inside surfaces.
#[test]
fn mean_daylight_factor_is_near_the_average_daylight_factor_formula() {
    let rho = 0.5;
    let scene = room(rho, None);
    let rad = scene.radiosity().unwrap();
    let eh = scene.sky().horizontal_illuminance_lux();
    let centre = DVec3::new(2.0, 2.0, 1.5);
    let (mut flux, mut area) = (0.0, 0.0);
    let tris = scene.triangles();
    // Patch centres in the order the solver numbers them.
    let mut p = 0;
    for t in tris {
        let [a, b, c] = t.vertices;
        let longest = (b - a).length().max((c - b).length()).max((a - c).length());
        let k = (longest / Radiosity::default_patch_size(&scene))
            .ceil()
            .max(1.0) as usize;
        let n = t.normal();
        let inside = if n.dot(centre - t.centroid()) > 0.0 {
            0
        } else {
            1
        };
        for _ in 0..k * k {
            let e = rad.exitance()[2 * p + inside] / rho;
            flux += e * rad.areas()[p];
            area += rad.areas()[p];
            p += 1;
        }
    }
    assert_eq!(p, rad.patch_count());
    let mean_df = 100.0 * flux / area / eh;
    let r_mean: f64 = rho * 78.0 / 80.0;
    let adf = 2.0 * 90.0 / (80.0 * (1.0 - r_mean * r_mean));
    eprintln!("surface-mean DF {mean_df:.3} % vs ADF {adf:.3} %");
    assert!(
        mean_df > 0.7 * adf && mean_df < 1.3 * adf,
        "mean DF {mean_df} vs ADF {adf}"
    );
}
