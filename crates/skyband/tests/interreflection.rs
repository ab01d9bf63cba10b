//! Interreflection against references the code did not produce: the flux
//! balance of a closed box (CIE 171:2006 case 5.8, docs/formulas.md §7.4),
//! closure and reciprocity of the kernel's form factors, convergence as
//! patches shrink, and the split-flux average daylight factor (docs/formulas.md §9) as a
//! loose bound. Then the target of docs/validation.md — default settings give work-plane
//! daylight factors within 1 % of a much finer solution computed here — the
//! same bits at any thread count, and dark insides of closed shells.

mod common;

use std::f64::consts::PI;

use glam::DVec3;
use skyband::bands::BandSettings;
use skyband::geometry::Material;
use skyband::radiosity::neighbourhoods::Neighbourhoods;
use skyband::radiosity::Radiosity;
use skyband::sky::{Normalisation, Sky, SkyModel};
use skyband::Settings;

fn overcast() -> Sky {
    Sky::new(
        SkyModel::cie_overcast(),
        Normalisation::ZenithLuminance(10_000.0),
        None,
    )
    .unwrap()
}

/// A closed cube [0, s]³ of one reflectance.
fn cube(s: f64, rho: f64) -> common::Lit {
    let mut b = common::lit(overcast());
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
        let rad = Radiosity::solve_with(
            &scene.scene,
            &scene.daylight,
            Some(0.5),
            BandSettings::default(),
            &direct,
        );
        let (m, e0) = (rad.exitance(), rad.direct());
        let (mut sum, mut area, mut direct_sum) = (0.0, 0.0, 0.0);
        for (p, node) in rad.nodes().iter().enumerate() {
            let patch_area = node.area_m2;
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
    let evaluator = scene.evaluator();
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
        evaluator.surface_samples(p, n, &mut samples);
        let total: f64 = samples.iter().map(|s| s.weight).sum();
        assert!((total - PI).abs() < 1e-6 * PI, "{p}: {total}");
    }
}

/// A_i F_ij = A_j F_ji for two small patches far apart (point-to-area form
/// factors from the kernel, tolerance from the patches' size over distance).
#[test]
fn form_factors_are_reciprocal() {
    let mut b = common::lit(overcast());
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
    let evaluator = scene.evaluator();
    let factor = |p: DVec3, n: DVec3, target: [u32; 2]| {
        let mut samples = Vec::new();
        evaluator.surface_samples(p, n, &mut samples);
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

fn room(rho: f64, patch: Option<f64>) -> common::Lit {
    let mut b = common::lit(overcast());
    b.ground_reflectance(0.2);
    b.settings(Settings {
        interreflection: true,
        patch_size_m: patch,
        ..Settings::default()
    });
    common::room_5_11_grey(&mut b, [1.0, 3.0, 1.0, 2.0], rho);
    b.build().unwrap()
}

/// What a far object may change: a 1 m box 400 m away subtends at most
/// 1 m² / (400 m)² ≈ 6e-6 sr from the room, so it blocks or sends at most
/// that fraction of a point's light (ω/π ≈ 2e-6); allowed ten times that.
const FAR_OBJECT_EFFECT: f64 = 2e-5;

/// The CIE 171 room under the overcast sky with the default settings,
/// alone and with a 1 m box 400 m away: the same light at the work plane
/// and on the façade (which sees the lit ground) within the box's solid
/// angle. When the patches and the ground's grid were sized by the scene's
/// diagonal, the box gave the room 56 m patches and the ground's 0.6 m lines
/// spanned the 400 m: here the reflected light came out 11.5 % high, and
/// on `examples/room` 30 % high in 16 times the time.
#[test]
fn a_far_object_changes_nothing_in_a_room() {
    let with_box = |far: bool| {
        let mut b = common::lit(overcast());
        b.ground_reflectance(0.2);
        b.settings(Settings::default());
        common::room_5_11_grey(&mut b, [1.0, 3.0, 1.0, 2.0], 0.5);
        if far {
            let m = b.material(Material::opaque("far", 0.5));
            common::cuboid(&mut b, DVec3::splat(400.0), DVec3::splat(401.0), m);
        }
        b.build().unwrap()
    };
    let mut pts: Vec<(DVec3, DVec3)> = work_plane().into_iter().map(|p| (p, DVec3::Z)).collect();
    pts.extend([0.5, 1.5, 2.5].map(|z| (DVec3::new(0.5, -0.01, z), -DVec3::Y)));
    let (alone, far) = (with_box(false), with_box(true));
    let a = alone.illuminance_many(&pts, &|_| {});
    let b = far.illuminance_many(&pts, &|_| {});
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        let e = y.total_lux / x.total_lux - 1.0;
        eprintln!(
            "{:?}: {:.3} vs {:.3} lux, reflected {:.3} vs {:.3}",
            pts[k].0, x.total_lux, y.total_lux, x.interreflected_lux, y.interreflected_lux
        );
        assert!(e.abs() < FAR_OBJECT_EFFECT, "{:?}: {:+.2e}", pts[k].0, e);
        assert!(x.ground_lux > 0.0 || pts[k].1 == DVec3::Z);
    }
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

/// Below this (percentage points) a change between patch sizes is at the
/// accuracy of the form factors' quadrature (the rows' preset is coarser
/// than a point's), where the changes no longer need to fall.
const PATCH_CHANGE_FLOOR_PP: f64 = 0.005;

/// Daylight factors converge as patches shrink (differences fall, down to
/// [`PATCH_CHANGE_FLOOR_PP`]).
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
    assert!(d2 < d1 || d2 < PATCH_CHANGE_FLOOR_PP, "{d1} then {d2}");
    assert!(d1 < 0.1, "{d1} pp between 1 m and 0.5 m patches");
    // Interreflection adds light: more than the sky component alone.
    let bare = room(0.0, Some(0.5));
    for (k, p) in work_plane().iter().enumerate() {
        assert!(dfs[2][k] > bare.illuminance(*p, DVec3::Z).daylight_factor);
    }
}

/// BRE average daylight factor (Crisp & Littlefair, docs/formulas.md §9.1):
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
    for (p, node) in rad.nodes().iter().enumerate() {
        let inside = if node.normal.dot(centre - node.point) > 0.0 {
            0
        } else {
            1
        };
        let e = rad.exitance()[2 * p + inside] / rho;
        flux += e * node.area_m2;
        area += node.area_m2;
    }
    assert!((area - 78.0).abs() < 1e-9, "surface area {area}");
    let mean_df = 100.0 * flux / area / eh;
    let r_mean: f64 = rho * 78.0 / 80.0;
    let adf = 2.0 * 90.0 / (80.0 * (1.0 - r_mean * r_mean));
    eprintln!("surface-mean DF {mean_df:.3} % vs ADF {adf:.3} %");
    assert!(
        mean_df > 0.7 * adf && mean_df < 1.3 * adf,
        "mean DF {mean_df} vs ADF {adf}"
    );
}

/// A scene under the overcast sky on ground of ρ 0.2 with interreflection,
/// with or without explicit patch size and band settings.
fn interreflecting(
    patch: Option<f64>,
    bands: Option<BandSettings>,
    geometry: impl FnOnce(&mut skyband::SceneBuilder),
) -> common::Lit {
    let mut b = common::lit(overcast());
    b.ground_reflectance(0.2);
    b.settings(Settings {
        interreflection: true,
        patch_size_m: patch,
        bands: bands.unwrap_or_default(),
        ..Settings::default()
    });
    geometry(&mut b);
    b.build().unwrap()
}

/// The bands of the much finer reference solutions.
fn fine_bands() -> BandSettings {
    BandSettings {
        base_bands: 48,
        max_depth: 9,
        ..BandSettings::default()
    }
}

/// The furnished office of the kernel benchmarks.
fn office(patch: Option<f64>, bands: Option<BandSettings>) -> common::Lit {
    interreflecting(patch, bands, common::furnished_room)
}

/// The work-plane points of the office that are out in the room: not inside
/// the shelf or the cabinet, nor within 10 cm of them.
fn office_points() -> Vec<(DVec3, DVec3)> {
    let clear = |p: DVec3, lo: DVec3, hi: DVec3| {
        p.x < lo.x - 0.1 || p.x > hi.x + 0.1 || p.y < lo.y - 0.1 || p.y > hi.y + 0.1
    };
    common::furnished_grid()
        .into_iter()
        .filter(|&(p, _)| {
            clear(p, DVec3::new(0.3, 3.6, 0.0), DVec3::new(2.3, 3.95, 2.0))
                && clear(p, DVec3::new(5.6, 0.5, 0.0), DVec3::new(5.95, 2.5, 1.2))
        })
        .collect()
}

/// With default settings the work-plane daylight factors of the
/// furnished office (an opening, grey surfaces, furniture) are converged to
/// better than 1 % — against a solution with half the patch size, half again
/// as many bands in the final gather and the form factors, and one more
/// bisection, computed here.
#[test]
fn default_daylight_factors_are_within_one_percent_of_a_much_finer_solution() {
    let pts = office_points();
    assert_eq!(pts.len(), 87);
    let t0 = std::time::Instant::now();
    let default = office(None, None);
    let h = Neighbourhoods::new(&default.scene, None).patch_size_m(0);
    let fine = office(Some(h / 2.0), Some(fine_bands()));
    eprintln!(
        "default: {} nodes; reference: {} nodes ({:.1} s)",
        default.radiosity().unwrap().node_count(),
        fine.radiosity().unwrap().node_count(),
        t0.elapsed().as_secs_f64()
    );
    let a = default.illuminance_many(&pts, &|_| {});
    let b = fine.illuminance_many(&pts, &|_| {});
    let mut worst: f64 = 0.0;
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        let e = x.daylight_factor / y.daylight_factor - 1.0;
        worst = worst.max(e.abs());
        assert!(
            e.abs() < 0.01,
            "{:?}: DF {} vs {} ({:+.2} %)",
            pts[k].0,
            x.daylight_factor,
            y.daylight_factor,
            100.0 * e
        );
    }
    eprintln!("worst difference {:.2} %", 100.0 * worst);
    // The corner point next to the window wall the issue measured.
    let e0 = a[0].daylight_factor / b[0].daylight_factor - 1.0;
    assert!(
        e0.abs() < 0.01,
        "{} vs {}",
        a[0].daylight_factor,
        b[0].daylight_factor
    );
}

/// The solve is the same bits on one thread as on several.
#[test]
fn the_solution_does_not_depend_on_the_thread_count() {
    let solve = |threads: usize| {
        common::on_threads(threads, || {
            let scene = office(Some(1.2), None);
            let rad = scene.radiosity().unwrap();
            let df: Vec<u64> = scene
                .illuminance_many(&common::furnished_grid(), &|_| {})
                .iter()
                .map(|e| e.daylight_factor.to_bits())
                .collect();
            let m: Vec<u64> = rad.exitance().iter().map(|x| x.to_bits()).collect();
            (m, df)
        })
    };
    let one = solve(1);
    assert!(one.0.iter().any(|&x| x != 0));
    assert_eq!(one, solve(3));
}

/// The insides of closed shells (the cabinet, the shelf, the desk legs) get
/// no daylight: they are left dark, and a point inside one sees nothing.
#[test]
fn closed_shells_are_dark_inside() {
    let scene = office(Some(1.2), None);
    let rad = scene.radiosity().unwrap();
    let inside = rad.nodes().iter().filter(|n| n.inside.is_some()).count();
    assert!(inside > 100, "{inside} nodes on closed shells");
    for (p, node) in rad.nodes().iter().enumerate() {
        if let Some(side) = node.inside {
            assert_eq!(rad.exitance()[2 * p + side as usize], 0.0);
            assert_eq!(rad.direct()[2 * p + side as usize], 0.0);
        }
    }
    // Inside the cabinet.
    let e = scene.illuminance(DVec3::new(5.8, 1.5, 0.6), DVec3::Z);
    assert_eq!(e.sky_lux, 0.0);
}

/// A block 12 × 8 × 9 m (ρ 0.6) with seven fins on its south face (0.4 m
/// wide, 0.8 m deep, full height, ρ 0.7) on ground of ρ 0.2.
fn finned_facade(patch: Option<f64>, bands: Option<BandSettings>) -> common::Lit {
    interreflecting(patch, bands, |b| {
        let wall = b.material(Material::opaque("wall", 0.6));
        let fin = b.material(Material::opaque("fin", 0.7));
        common::cuboid(b, DVec3::ZERO, DVec3::new(12.0, 8.0, 9.0), wall);
        for k in 0..7 {
            let x = 0.8 + 1.7 * k as f64;
            common::cuboid(
                b,
                DVec3::new(x, -0.8, 0.0),
                DVec3::new(x + 0.4, 0.0, 9.0),
                fin,
            );
        }
    })
}

/// The light reflected onto a façade between fins (the fins' sides and the
/// wall lighting each other) with default settings, against a solution
/// with a quarter of the patch size and finer bands computed here: within
/// 1 % of the illuminance, the validation target for overcast skies (the
/// reflected part is 15–30 % of it there). Measured 0.18 %; 1.18 % at the
/// points 0.3 m up before the lit ground's cells were split near the fins.
#[test]
fn a_facade_between_fins_gets_its_reflected_light_with_the_defaults() {
    let default = finned_facade(None, None);
    let h = Neighbourhoods::new(&default.scene, None).patch_size_m(0);
    let fine = finned_facade(Some(h / 4.0), Some(fine_bands()));
    let mut pts = Vec::new();
    for k in 0..6 {
        let x = 0.8 + 1.7 * k as f64 + 0.4 + 0.65;
        for z in [0.3, 1.5, 4.5, 8.0] {
            pts.push((DVec3::new(x + 0.1 * (k % 3) as f64, -0.01, z), -DVec3::Y));
        }
    }
    let a = default.illuminance_many(&pts, &|_| {});
    let b = fine.illuminance_many(&pts, &|_| {});
    let mut worst: f64 = 0.0;
    for (k, (x, y)) in a.iter().zip(&b).enumerate() {
        let e = x.total_lux / y.total_lux - 1.0;
        eprintln!(
            "{:?}: {:.1} vs {:.1} lux, reflected {:.1} vs {:.1} ({:+.2} %)",
            pts[k].0,
            x.total_lux,
            y.total_lux,
            x.interreflected_lux,
            y.interreflected_lux,
            100.0 * e
        );
        worst = worst.max(e.abs());
    }
    eprintln!(
        "default {} nodes, fine {} nodes; worst {:.2} %",
        default.radiosity().unwrap().node_count(),
        fine.radiosity().unwrap().node_count(),
        100.0 * worst
    );
    assert!(worst < 0.01, "worst {worst}");
}

/// A sun patch on a room's floor reflects the same light whatever the size
/// of the elements: where a shadow's edge crosses a cell, the final gather
/// and every node's gather take the exact sun there, not its interpolation
/// between the nodes. The CIE 171 room (grey, ρ 0.5) with a wall outside,
/// sun at 56° from 230°: the default patches (1.3 m here, a tenth of the
/// scene's diagonal) and 0.25 m patches give every point's total within 3 %
/// (measured 1.6 %). With the nodes' interpolated sun alone the two differed
/// by up to 22 %, and the default was 20 % high on the ceiling.
#[test]
fn a_sun_patch_reflects_the_same_light_whatever_the_patch_size() {
    use skyband::sun::{Sun, SunPosition};
    use skyband::{Daylight, Evaluator};
    let scene = common::room_5_11_obstructed();
    let position = SunPosition::new(56.0, 230.0);
    let sky = Sky::new(
        SkyModel::cie_clear(position),
        Normalisation::ZenithLuminance(4000.0),
        Some(position),
    )
    .unwrap();
    let sun = Sun {
        position,
        direct_normal_illuminance_lux: 70_000.0,
    };
    let daylight = Daylight::new(sky, Some(sun));
    let totals = |patch_size_m: Option<f64>| {
        let settings = Settings {
            patch_size_m,
            ..Settings::default()
        };
        let radiosity = settings.solve_interreflection(&scene, &daylight, &|_, _| {});
        let evaluator = Evaluator::new(&scene, &daylight).with_interreflection(radiosity.as_ref());
        common::points_5_11()
            .into_iter()
            .map(|(name, p, n)| (name, evaluator.illuminance(p, n)))
            .collect::<Vec<_>>()
    };
    let (coarse, fine) = (totals(None), totals(Some(0.25)));
    let reflected = fine
        .iter()
        .filter(|(_, f)| f.interreflected_lux > 0.5 * f.total_lux);
    assert!(
        reflected.count() > fine.len() / 2,
        "most points are lit mainly by reflection"
    );
    let mut worst: f64 = 0.0;
    for ((name, c), (_, f)) in coarse.iter().zip(&fine) {
        let d = (c.total_lux - f.total_lux).abs() / f.total_lux;
        worst = worst.max(d);
        assert!(
            d < 0.03,
            "{name}: {} lx with the default patches, {} lx with 0.25 m",
            c.total_lux,
            f.total_lux
        );
    }
    eprintln!(
        "worst difference between patch sizes: {:.2} %",
        100.0 * worst
    );
}

/// A block with two fins standing against its face and running through a
/// balcony slab (separate boxes that touch and overlap, as models have
/// them), on a uniform ground under the overcast sky.
fn overlapping_solids(patch: Option<f64>) -> common::Lit {
    let mut b = common::lit(overcast());
    b.ground_reflectance(0.2);
    b.settings(Settings {
        interreflection: true,
        patch_size_m: patch,
        ground: skyband::GroundModel::Uniform,
        ..Settings::default()
    });
    let wall = b.material(Material::opaque("wall", 0.6));
    let fin = b.material(Material::opaque("fin", 0.7));
    let slab = b.material(Material::opaque("slab", 0.6));
    common::cuboid(&mut b, DVec3::ZERO, DVec3::new(6.0, 4.0, 6.0), wall);
    for x in [1.5, 4.2] {
        common::cuboid(
            &mut b,
            DVec3::new(x, -0.8, 0.0),
            DVec3::new(x + 0.3, 0.0, 6.0),
            fin,
        );
    }
    common::cuboid(
        &mut b,
        DVec3::new(0.0, -1.2, 3.0),
        DVec3::new(6.0, 0.0, 3.2),
        slab,
    );
    b.build().unwrap()
}

/// Out of doors on a uniform ground every point that can be lit sees some
/// sky or ground, so no node of the interreflection may get no direct light
/// at all. Nodes inside another solid, or under a face pressed against it,
/// did: the fins' sides where the slab runs through them, the wall behind
/// the fins (docs/method.md, "Solids that touch or overlap"). Their
/// elements now leave those parts out, at the default patch size and at a
/// finer one.
#[test]
fn no_node_lies_inside_another_solid() {
    for patch in [None, Some(0.4)] {
        let scene = overlapping_solids(patch);
        let rad = scene.radiosity().unwrap();
        let direct = rad.direct();
        let mut dark = Vec::new();
        for (k, node) in rad.nodes().iter().enumerate() {
            for side in 0..2u8 {
                if node.inside != Some(side) && direct[2 * k + side as usize] <= 0.0 {
                    dark.push((node.point, side));
                }
            }
        }
        assert!(
            dark.is_empty(),
            "patch {patch:?}: {} of {} node sides get no light, e.g. {:?}",
            dark.len(),
            2 * rad.nodes().len(),
            &dark[..dark.len().min(4)]
        );
    }
}

/// A shadow narrower than the nodes' spacing, wholly inside a floor cell,
/// is not lost: a black slat 8 cm wide, 3 m above a grey floor (ρ 0.5,
/// 20 × 20 m) under a sun at 60° from the west, its shadow 8 cm wide and
/// between the floor's nodes. A point 1.5 m above the floor, facing down,
/// sees the floor alone (the black ground beyond it): ρ E_sun,h / π over
/// the sunlit floor, that is ∫∫ h² / r⁴ dA over the floor less the shadow
/// (closed form across, Gauss–Legendre along). The sky is faint enough to
/// neglect. With the nodes' sun alone the shadow's 2.6 % share was lost.
#[test]
fn a_shadow_narrower_than_a_cell_is_not_lost() {
    use skyband::sun::{Sun, SunPosition};
    use skyband::{Daylight, Evaluator};
    let (floor_z, slat_z, rho) = (1.0, 4.0, 0.5);
    let (slat_x, slat_y) = ((-5.0, 5.0), (0.40, 0.48));
    let mut b = skyband::Scene::builder();
    let grey = b.material(Material::opaque("grey", rho));
    let black = b.material(Material::opaque("black", 0.0));
    let half = 10.0;
    common::rect(
        &mut b,
        DVec3::new(-half, -half, floor_z),
        DVec3::new(half, half, floor_z),
        grey,
    );
    common::rect(
        &mut b,
        DVec3::new(slat_x.0, slat_y.0, slat_z),
        DVec3::new(slat_x.1, slat_y.1, slat_z),
        black,
    );
    b.ground_reflectance(0.0);
    let scene = b.build().unwrap();
    let position = SunPosition::new(60.0, 270.0);
    let sun = Sun {
        position,
        direct_normal_illuminance_lux: 60_000.0,
    };
    let faint = Sky::new(
        SkyModel::uniform(),
        Normalisation::ZenithLuminance(1e-3),
        None,
    )
    .unwrap();
    let daylight = Daylight::new(faint, Some(sun));
    let radiosity = Settings::default().solve_interreflection(&scene, &daylight, &|_, _| {});
    let (p, h) = (DVec3::new(0.0, 0.44, floor_z + 1.5), 1.5);
    let got = Evaluator::new(&scene, &daylight)
        .with_interreflection(radiosity.as_ref())
        .illuminance(p, -DVec3::Z)
        .interreflected_lux;
    // ∫∫ h² / r⁴ over x0..x1 × y0..y1 about p.
    let view = |(x0, x1): (f64, f64), (y0, y1): (f64, f64)| {
        let (nodes, weights) = common::quadrature::gauss_legendre(64);
        nodes
            .iter()
            .zip(&weights)
            .map(|(t, w)| {
                let y = 0.5 * (y0 + y1) + 0.5 * (y1 - y0) * t - p.y;
                let across =
                    common::quadrature::inverse_square_squared(y * y + h * h, x0 - p.x, x1 - p.x);
                0.5 * (y1 - y0) * w * across
            })
            .sum::<f64>()
            * h
            * h
    };
    let d = position.direction();
    let shift = -(slat_z - floor_z) * d.x / d.z;
    let shadow = view((slat_x.0 + shift, slat_x.1 + shift), slat_y);
    let floor = view((-half, half), (-half, half));
    let lum = rho * sun.horizontal_illuminance_lux() / PI;
    let reference = lum * (floor - shadow);
    let share = shadow / floor;
    assert!(share > 0.02, "the shadow matters: {share}");
    let error = got / reference - 1.0;
    eprintln!(
        "under a thin shadow: {got:.2} lx, reference {reference:.2} lx ({:+.3} %; the shadow's share {:.2} %)",
        100.0 * error,
        100.0 * share
    );
    // Well inside the shadow's share: the exact sun, not a smear of it.
    assert!(error.abs() < 0.005, "{:+.3} %", 100.0 * error);
}
