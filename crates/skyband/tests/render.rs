//! Images against references the renderer did not produce: the camera
//! against hand-computed projections, flat and tilted faces against the
//! closed forms of docs/formulas.md §1.2, a box's sun shadow against its
//! geometry, the interpolation against exact evaluation at every sample,
//! and the same bits at any thread count.

mod common;

use std::f64::consts::PI;

use glam::DVec3;
use skyband::geometry::Material;
use skyband::render::{render, Camera, Projection, RenderSettings, Rendered};
use skyband::sky::{Normalisation, Sky, SkyModel};
use skyband::sun::{Sun, SunPosition};
use skyband::SceneBuilder;

fn no_progress() -> impl Fn(skyband::render::Stage, usize) + Sync {
    |_, _| {}
}

fn uniform(l: f64) -> Sky {
    Sky::new(SkyModel::uniform(), Normalisation::ZenithLuminance(l), None).unwrap()
}

fn overcast(lz: f64) -> Sky {
    Sky::new(
        SkyModel::cie_overcast(),
        Normalisation::ZenithLuminance(lz),
        None,
    )
    .unwrap()
}

/// The 12 triangles of the box [lo, hi].
fn add_box(b: &mut SceneBuilder, lo: DVec3, hi: DVec3, m: u32) {
    for t in common::box_triangles(lo, hi) {
        b.triangle(t, m);
    }
}

/// The horizontal square [−half, half]² at height z, facing up.
fn square(b: &mut SceneBuilder, half: f64, z: f64, m: u32) {
    let corner = |x: f64, y: f64| DVec3::new(x * half, y * half, z);
    b.triangle([corner(-1.0, -1.0), corner(1.0, -1.0), corner(1.0, 1.0)], m);
    b.triangle([corner(-1.0, -1.0), corner(1.0, 1.0), corner(-1.0, 1.0)], m);
}

fn run(scene: &common::Lit, camera: &Camera, settings: &RenderSettings) -> Rendered {
    render(&scene.evaluator(), camera, settings, &no_progress()).unwrap()
}

#[test]
fn camera_maps_world_points_to_their_pixels() {
    // Perspective at the origin looking north, 90° across 200 px: tan 45° = 1
    // at the image edge, 100 px per unit of tangent.
    let cam = Camera::new(
        DVec3::ZERO,
        DVec3::Y,
        DVec3::Z,
        90.0,
        200,
        100,
        Projection::Perspective,
    )
    .unwrap();
    let close = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9;
    assert!(close(
        cam.project(DVec3::new(0.0, 5.0, 0.0)).unwrap(),
        (100.0, 50.0)
    ));
    assert!(close(
        cam.project(DVec3::new(1.0, 1.0, 0.0)).unwrap(),
        (200.0, 50.0)
    ));
    assert!(close(
        cam.project(DVec3::new(-0.5, 2.0, 0.5)).unwrap(),
        (75.0, 25.0)
    ));
    assert!(cam.project(DVec3::new(0.0, -1.0, 0.0)).is_none());
    // Vertical field: 2 atan(tan 45° · 100/200).
    assert!((cam.vertical_fov_deg() - 2.0 * 0.5f64.atan().to_degrees()).abs() < 1e-12);

    // Angular fisheye of 180° looking up, north up: the horizon on the
    // inscribed circle, altitude 45° half-way, east on the left.
    let fish = Camera::new(
        DVec3::ZERO,
        DVec3::Z,
        DVec3::Y,
        180.0,
        100,
        100,
        Projection::Fisheye,
    )
    .unwrap();
    assert!(close(fish.project(DVec3::Z).unwrap(), (50.0, 50.0)));
    assert!(close(
        fish.project(DVec3::new(0.0, 1.0, 1.0)).unwrap(),
        (50.0, 25.0)
    ));
    assert!(close(
        fish.project(DVec3::new(1.0, 0.0, 1.0)).unwrap(),
        (25.0, 50.0)
    ));
    assert!(close(
        fish.project(DVec3::new(0.0, -1.0, 0.0)).unwrap(),
        (50.0, 100.0)
    ));
}

#[test]
fn white_plane_under_uniform_sky_renders_as_rho_l() {
    // A horizontal plane sees the whole sky: E = πL, so it shows ρL.
    let l = 1234.0;
    let rho = 0.8;
    let mut b = common::lit(uniform(l));
    let m = b.material(Material::opaque("white", rho));
    square(&mut b, 1.0e4, 1.0, m);
    let scene = b.build().unwrap();
    let cam = Camera::new(
        DVec3::new(0.0, 0.0, 20.0),
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::Y,
        60.0,
        24,
        16,
        Projection::Perspective,
    )
    .unwrap();
    let out = run(&scene, &cam, &RenderSettings::default());
    for p in &out.image.pixels {
        for c in p {
            assert!((*c as f64 / (rho * l) - 1.0).abs() < 1e-5, "{p:?}");
        }
    }

    // The bare ground (ρ_g = 0.3) the same way.
    let mut b = common::lit(uniform(l));
    b.ground_reflectance(0.3);
    let scene = b.build().unwrap();
    let out = run(&scene, &cam, &RenderSettings::default());
    for p in &out.image.pixels {
        assert!((p[1] as f64 / (0.3 * l) - 1.0).abs() < 1e-5, "{p:?}");
    }
}

#[test]
fn a_floor_on_the_ground_plane_is_seen_not_the_ground() {
    // A floor at z = 0 (ρ 0.6 on ground of ρ 0.2): the ray meets both at
    // the same distance, up to rounding, and must see the floor at every
    // pixel. Before, about half the pixels showed the ground in streaks.
    let l = 1000.0;
    let mut b = common::lit(uniform(l));
    b.ground_reflectance(0.2);
    let m = b.material(Material::opaque("floor", 0.6));
    square(&mut b, 50.0, 0.0, m);
    let scene = b.build().unwrap();
    let cam = Camera::new(
        DVec3::new(0.3, -3.1, 4.2),
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::Z,
        60.0,
        48,
        32,
        Projection::Perspective,
    )
    .unwrap();
    let out = run(&scene, &cam, &RenderSettings::default());
    // E = πL on the open floor (it sees the sky only): luminance ρL.
    for p in &out.image.pixels {
        assert!((p[1] as f64 / (0.6 * l) - 1.0).abs() < 1e-5, "{p:?}");
    }
}

#[test]
fn tilted_face_matches_the_closed_form() {
    // A plane tilted β = 30° facing south (normal (0, −sin β, cos β)) under
    // the CIE overcast sky, with ground light: docs/formulas.md §1.2, §11
    // E = Lz [π(1 + cos β)/6 + 4((π − β) cos β + sin β)/9] + ρ_g E_gh (1 − cos β)/2.
    let lz = 2000.0;
    let rho_g = 0.2;
    let rho = 0.6;
    let beta = 30f64.to_radians();
    let mut b = common::lit(overcast(lz));
    b.ground_reflectance(rho_g);
    let m = b.material(Material::opaque("face", rho));
    // Spans x ∈ [−500, 500] and rises from the ground northwards.
    let up = DVec3::new(0.0, beta.cos(), beta.sin()) * 400.0;
    let a = DVec3::new(-500.0, -10.0, 0.0);
    let bb = DVec3::new(500.0, -10.0, 0.0);
    b.triangle([a, bb, bb + up], m);
    b.triangle([a, bb + up, a + up], m);
    let scene = b.build().unwrap();
    let target = a.lerp(bb, 0.5) + up * 0.02;
    let cam = Camera::new(
        target + DVec3::new(0.0, -12.0, 6.0),
        target,
        DVec3::Z,
        30.0,
        16,
        12,
        Projection::Perspective,
    )
    .unwrap();
    let out = run(&scene, &cam, &RenderSettings::default());
    let e_gh = 7.0 * PI / 9.0 * lz;
    let e = lz
        * (PI * (1.0 + beta.cos()) / 6.0 + 4.0 * ((PI - beta) * beta.cos() + beta.sin()) / 9.0)
        + rho_g * e_gh * (1.0 - beta.cos()) / 2.0;
    let expected = rho / PI * e;
    let got = out.image.luminance(8, 6);
    assert!((got / expected - 1.0).abs() < 1e-4, "{got} vs {expected}");
}

/// A 2 × 2 × 4 m box under the sun from the south at 45°: its shadow on the
/// ground covers x ∈ [0, 2], y ∈ [2, 6] (the top edge at 4 m casts 4 m).
fn shadow_scene() -> common::Lit {
    let mut b = common::lit(overcast(3000.0));
    let m = b.material(Material::opaque("box", 0.5));
    add_box(&mut b, DVec3::ZERO, DVec3::new(2.0, 2.0, 4.0), m);
    b.sun(Some(Sun {
        position: SunPosition::new(45.0, 180.0),
        direct_normal_illuminance_lux: 60_000.0,
    }));
    b.build().unwrap()
}

#[test]
fn box_sun_shadow_falls_where_the_geometry_says() {
    let scene = shadow_scene();
    let cam = Camera::new(
        DVec3::new(1.0, 3.0, 60.0),
        DVec3::new(1.0, 3.0, 0.0),
        DVec3::Y,
        20.0,
        64,
        64,
        Projection::Perspective,
    )
    .unwrap();
    let out = run(&scene, &cam, &RenderSettings::default());
    let rho_g = scene.scene.ground_reflectance();
    let sun_h = 60_000.0 * 45f64.to_radians().sin();
    let mut checked = 0;
    for y in 0..64 {
        for x in 0..64 {
            // Where the pixel centre's ray meets the ground.
            let d = cam.ray(x as f64 + 0.5, y as f64 + 0.5).unwrap();
            let p = cam.position + d * (-cam.position.z / d.z);
            let inside_box = (0.0..=2.0).contains(&p.x) && (0.0..=2.0).contains(&p.y);
            let margin = 0.25; // stay clear of the edges (pixels there are mixed)
            let in_shadow =
                p.x > margin && p.x < 2.0 - margin && p.y > 2.0 + margin && p.y < 6.0 - margin;
            let lit = p.x < -margin || p.x > 2.0 + margin || p.y < -margin || p.y > 6.0 + margin;
            if inside_box || !(in_shadow || lit) {
                continue;
            }
            // Remove the diffuse part (exact here) and what is left is sun.
            let e_d = scene.illuminance(p, DVec3::Z).sky_lux;
            let sun = out.image.luminance(x, y) * PI / rho_g - e_d;
            if in_shadow {
                assert!(sun.abs() < 0.02 * e_d, "({x},{y}) {p:?}: sun {sun}");
            } else {
                assert!(
                    (sun / sun_h - 1.0).abs() < 0.02,
                    "({x},{y}) {p:?}: sun {sun}"
                );
            }
            checked += 1;
        }
    }
    assert!(checked > 1000);
}

/// Pixels on the box's shadow edges show the sunlit share of their area:
/// each pixel's sun (its luminance less the diffuse part, over the full
/// sun) against the lit fraction of its footprint on the ground, from a
/// 64 × 64 grid of rays through the pixel (a box filter, as a path tracer
/// averages). With n × n stratified samples a straight edge is placed with
/// a spread of at most 1/(2 n^1.5) (n strata cut, each a Bernoulli's spread
/// of at most 1/2 over n² samples; 0.41/n^1.5 on average over where the
/// edge falls): the RMS over the edge pixels is held to that bound.
#[test]
fn shadow_edge_pixels_show_their_sunlit_share() {
    let scene = shadow_scene();
    let size = 256;
    let cam = Camera::new(
        DVec3::new(1.0, 3.0, 60.0),
        DVec3::new(1.0, 3.0, 0.0),
        DVec3::Y,
        20.0,
        size,
        size,
        Projection::Perspective,
    )
    .unwrap();
    let out = run(&scene, &cam, &RenderSettings::default());
    let rho_g = scene.scene.ground_reflectance();
    let sun_h = 60_000.0 * 45f64.to_radians().sin();
    let on_ground = |x: f64, y: f64| {
        let d = cam.ray(x, y).unwrap();
        cam.position + d * (-cam.position.z / d.z)
    };
    // The shadow: the footprint and the top cast 4 m north, x ∈ [0, 2],
    // y ∈ [0, 6]; only its edges away from the box and the corners.
    let shaded = |p: DVec3| (0.0..=2.0).contains(&p.x) && (0.0..=6.0).contains(&p.y);
    let clear = |p: DVec3| p.y > 2.5 && p.y < 5.5 || p.y > 5.5 && p.x > 0.5 && p.x < 1.5;
    let grid = 64;
    let (mut se, mut count) = (0.0, 0);
    for y in 0..size {
        for x in 0..size {
            let corners = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]
                .map(|(a, b)| on_ground(x as f64 + a, y as f64 + b));
            let lit = corners.iter().filter(|p| !shaded(**p)).count();
            if !(1..4).contains(&lit) || !corners.iter().all(|p| clear(*p)) {
                continue;
            }
            let lit_share = (0..grid * grid)
                .filter(|k| {
                    let (a, b) = ((k % grid) as f64 + 0.5, (k / grid) as f64 + 0.5);
                    !shaded(on_ground(
                        x as f64 + a / grid as f64,
                        y as f64 + b / grid as f64,
                    ))
                })
                .count() as f64
                / (grid * grid) as f64;
            let centre = on_ground(x as f64 + 0.5, y as f64 + 0.5);
            let e_d = scene.illuminance(centre, DVec3::Z).sky_lux;
            let sun = out.image.luminance(x, y) * PI / rho_g - e_d;
            se += (sun / sun_h - lit_share).powi(2);
            count += 1;
        }
    }
    // The 8 × 8 samples docs/method.md promises a shadow's edge (4 × 4 give
    // 0.062 here).
    let n: f64 = 8.0;
    let rms = (se / count as f64).sqrt();
    let bound = 0.5 / n.powf(1.5);
    eprintln!("{count} edge pixels: lit share RMS {rms:.4} (bound {bound:.4})");
    assert!(count > 80, "{count} edge pixels");
    assert!(rms < bound, "lit share RMS {rms} over {count} pixels");
}

/// Relative RMS difference of two renders over the pixels that show
/// surfaces in both.
fn rms_relative(a: &Rendered, b: &Rendered) -> (f64, f64, usize) {
    let (mut se, mut sum, mut n, mut max) = (0.0, 0.0, 0usize, 0.0f64);
    for i in 0..a.image.pixels.len() {
        if a.surface_fraction[i] < 1.0 || b.surface_fraction[i] < 1.0 {
            continue;
        }
        let (la, lb) = (
            skyband::render::film::luminance(a.image.pixels[i]),
            skyband::render::film::luminance(b.image.pixels[i]),
        );
        se += (la - lb).powi(2);
        sum += lb;
        n += 1;
        max = max.max((la - lb).abs() / lb.max(1e-9));
    }
    ((se / n as f64).sqrt() / (sum / n as f64), max, n)
}

fn street_scene(sky: Sky, sun: Option<Sun>) -> common::Lit {
    let mut b = common::lit(sky);
    let m = b.material(Material::opaque("wall", 0.5));
    let n = b.material(Material::opaque("roof", 0.3));
    add_box(
        &mut b,
        DVec3::new(-8.0, 2.0, 0.0),
        DVec3::new(-2.0, 10.0, 9.0),
        m,
    );
    add_box(
        &mut b,
        DVec3::new(3.0, 4.0, 0.0),
        DVec3::new(9.0, 8.0, 5.0),
        m,
    );
    add_box(
        &mut b,
        DVec3::new(3.0, 4.0, 5.0),
        DVec3::new(5.0, 8.0, 6.0),
        n,
    );
    add_box(
        &mut b,
        DVec3::new(-1.0, 12.0, 0.0),
        DVec3::new(1.0, 13.0, 3.0),
        n,
    );
    b.sun(sun);
    b.build().unwrap()
}

fn street_camera(w: u32, h: u32) -> Camera {
    Camera::new(
        DVec3::new(4.0, -18.0, 7.0),
        DVec3::new(0.0, 6.0, 2.0),
        DVec3::Z,
        60.0,
        w,
        h,
        Projection::Perspective,
    )
    .unwrap()
}

#[test]
fn interpolation_stays_within_one_percent_of_exact_evaluation() {
    let sun = SunPosition::new(35.0, 150.0);
    let cases = [
        ("overcast", street_scene(overcast(4000.0), None)),
        (
            "clear with sun",
            street_scene(
                Sky::new(
                    SkyModel::cie_clear(sun),
                    Normalisation::ZenithLuminance(3000.0),
                    None,
                )
                .unwrap(),
                Some(Sun {
                    position: sun,
                    direct_normal_illuminance_lux: 70_000.0,
                }),
            ),
        ),
    ];
    let cam = street_camera(96, 64);
    for (name, scene) in cases {
        let fast = run(&scene, &cam, &RenderSettings::default());
        let exact = run(
            &scene,
            &cam,
            &RenderSettings {
                exact: true,
                ..RenderSettings::default()
            },
        );
        let (rms, max, n) = rms_relative(&fast, &exact);
        eprintln!(
            "{name}: rms {rms:.5}, max {max:.4} over {n} px; evaluations {} vs {}",
            fast.stats.evaluations, exact.stats.evaluations
        );
        assert!(rms < 0.01, "{name}: rms {rms}");
        assert!(fast.stats.evaluations * 2 < exact.stats.evaluations);
    }
}

#[test]
fn same_bits_at_any_thread_count() {
    let sun = SunPosition::new(35.0, 150.0);
    let scene = street_scene(
        overcast(4000.0),
        Some(Sun {
            position: sun,
            direct_normal_illuminance_lux: 70_000.0,
        }),
    );
    let cam = street_camera(48, 32);
    let one = common::on_threads(1, || run(&scene, &cam, &RenderSettings::default()));
    let three = common::on_threads(3, || run(&scene, &cam, &RenderSettings::default()));
    let bits = |r: &Rendered| {
        r.image
            .pixels
            .iter()
            .flat_map(|p| p.map(f32::to_bits))
            .collect::<Vec<u32>>()
    };
    assert_eq!(bits(&one), bits(&three));
    assert_eq!(one.stats, three.stats);
}

#[test]
fn bad_settings_are_errors() {
    let scene = common::lit(uniform(1000.0)).build().unwrap();
    let cam = street_camera(4, 4);
    for s in [
        RenderSettings {
            samples: 0,
            ..Default::default()
        },
        RenderSettings {
            interpolation_tolerance: f64::NAN,
            ..Default::default()
        },
    ] {
        assert!(render(&scene.evaluator(), &cam, &s, &no_progress()).is_err());
    }
}
