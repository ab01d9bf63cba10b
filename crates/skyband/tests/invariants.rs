//! Invariants of the kernel (docs/validation.md, "Invariants") and checks against an independent
//! brute-force hemisphere quadrature written here.

mod common;

use std::f64::consts::PI;

use glam::{DMat3, DVec3};
use skyband::geometry::Material;
use skyband::sky::{Normalisation, Sky, SkyModel};
use skyband::sun::{Sun, SunPosition};
use skyband::{SceneBuilder, Settings};

fn sky(model: SkyModel) -> Sky {
    Sky::new(model, Normalisation::ZenithLuminance(1000.0), None).unwrap()
}

/// Brute-force E = ∫ L(ω) max(0, ω·N) dω over the whole sphere of an
/// unobstructed site: midpoint rule in (polar angle about N, azimuth), sky
/// above the horizon, uniform ground of luminance `lg` below.
fn brute_force(sky: &Sky, lg: f64, n: DVec3, steps: usize) -> f64 {
    let t = if n.z.abs() < 0.9 {
        DVec3::Z.cross(n).normalize()
    } else {
        DVec3::X
    };
    let u = n.cross(t);
    let (nt, np) = (steps, 2 * steps);
    let (dt, dp) = (0.5 * PI / nt as f64, 2.0 * PI / np as f64);
    let mut e = 0.0;
    for i in 0..nt {
        let th = (i as f64 + 0.5) * dt;
        for j in 0..np {
            let ph = (j as f64 + 0.5) * dp;
            let w = n * th.cos() + (t * ph.cos() + u * ph.sin()) * th.sin();
            let l = if w.z > 0.0 {
                sky.luminance_cd_m2(w)
            } else {
                lg
            };
            e += l * th.cos() * th.sin() * dt * dp;
        }
    }
    e
}

#[test]
fn general_skies_on_tilted_planes_match_brute_force() {
    let sun = SunPosition::new(35.0, 135.0);
    for t in [3u8, 7, 12, 15] {
        let model = SkyModel::cie_general(t, sun).unwrap();
        let s = Sky::new(model, Normalisation::ZenithLuminance(1000.0), None).unwrap();
        let mut b = common::lit(s.clone());
        b.ground_reflectance(0.25);
        let scene = b.build().unwrap();
        let lg = scene.evaluator().ground_luminance_cd_m2();
        for (tilt, az) in [(0.0, 0.0), (60.0, 200.0), (90.0, 135.0), (120.0, 10.0)] {
            let (tr, ar) = (f64::to_radians(tilt), f64::to_radians(az));
            let n = DVec3::new(ar.sin() * tr.sin(), ar.cos() * tr.sin(), tr.cos());
            let got = scene.illuminance(DVec3::ZERO, n).sky_lux;
            let want = brute_force(&s, lg, n, 600);
            assert!(
                (got - want).abs() <= 2e-4 * want,
                "type {t} tilt {tilt} az {az}: {got} vs {want}"
            );
        }
    }
}

fn rotated_room(b: &mut SceneBuilder, rot: DMat3, shift: DVec3) {
    let mut tmp = common::lit(sky(SkyModel::uniform()));
    common::room_5_11(&mut tmp, [1.0, 3.0, 1.0, 2.0]);
    let m = b.material(Material::opaque("black", 0.0));
    for t in tmp.build().unwrap().triangles() {
        b.triangle(t.vertices.map(|v| rot * v + shift), m);
    }
}

#[test]
fn rotating_and_translating_scene_and_sky_together_changes_nothing() {
    let theta = 37.0f64;
    // Rotating the world by +θ about Z (counter-clockwise seen from above)
    // turns azimuths (clockwise from north) by −θ.
    let rot = DMat3::from_rotation_z(theta.to_radians());
    let shift = DVec3::new(12.5, -7.25, 0.0);
    let sun = SunPosition::new(40.0, 160.0);
    let sun_r = SunPosition::new(40.0, 160.0 - theta);
    let mk = |s: SunPosition| {
        Sky::new(
            SkyModel::cie_general(12, s).unwrap(),
            Normalisation::ZenithLuminance(1000.0),
            None,
        )
        .unwrap()
    };
    let mut a = common::lit(mk(sun));
    a.ground_reflectance(0.3);
    rotated_room(&mut a, DMat3::IDENTITY, DVec3::ZERO);
    let a = a.build().unwrap();
    let mut b = common::lit(mk(sun_r));
    b.ground_reflectance(0.3);
    rotated_room(&mut b, rot, shift);
    let b = b.build().unwrap();
    for (_, p, n) in common::points_5_11() {
        let ea = a.illuminance(p, n).daylight_factor;
        let eb = b.illuminance(rot * p + shift, rot * n).daylight_factor;
        // Horizontal points keep X = east, so the bands do not turn with the
        // scene: the two agree to the kernel's quadrature tolerance (1e-5 of
        // E_h, i.e. 0.001 percentage points), not bit for bit.
        assert!((ea - eb).abs() <= 1e-3, "{p}: {ea} vs {eb}");
    }
}

#[test]
fn a_closed_box_receives_no_sky() {
    let mut b = common::lit(sky(SkyModel::cie_overcast()));
    b.ground_reflectance(0.3);
    common::room_5_11(&mut b, [0.0, 0.0, 0.0, 0.0]);
    let scene = b.build().unwrap();
    for (_, p, n) in common::points_5_11() {
        let e = scene.illuminance(p, n);
        assert_eq!((e.sky_lux, e.ground_lux), (0.0, 0.0), "{p}");
    }
}

fn obstacles(b: &mut SceneBuilder) {
    let m = b.material(Material::opaque("block", 0.4));
    for k in 0..12 {
        let f = k as f64;
        let c = DVec3::new((f * 2.3).sin() * 15.0, (f * 1.7).cos() * 15.0, 0.0);
        let h = 3.0 + (k % 4) as f64 * 4.0;
        let (lo, hi) = (c - DVec3::new(2.0, 1.5, 0.0), c + DVec3::new(2.0, 1.5, h));
        common::rect(b, DVec3::new(lo.x, lo.y, hi.z), hi, m);
        common::rect(b, lo, DVec3::new(hi.x, lo.y, hi.z), m);
        common::rect(b, DVec3::new(lo.x, hi.y, lo.z), hi, m);
        common::rect(b, lo, DVec3::new(lo.x, hi.y, hi.z), m);
        common::rect(b, DVec3::new(hi.x, lo.y, lo.z), hi, m);
    }
}

#[test]
fn no_point_gets_more_sky_than_unobstructed() {
    let sun = SunPosition::new(25.0, 220.0);
    let model = SkyModel::cie_general(11, sun).unwrap();
    let open = {
        let mut b = common::lit(sky(model.clone()));
        b.ground_reflectance(0.2);
        b.build().unwrap()
    };
    let mut b = common::lit(sky(model));
    b.ground_reflectance(0.2);
    obstacles(&mut b);
    let scene = b.build().unwrap();
    let mut blocked_somewhere = false;
    for k in 0..60 {
        let f = k as f64;
        let p = DVec3::new(
            (f * 0.77).sin() * 20.0,
            (f * 0.53).cos() * 20.0,
            (k % 3) as f64 * 1.3,
        );
        let n = DVec3::new((f * 1.3).sin(), (f * 0.9).cos(), (f * 0.4).sin()).normalize();
        let (e, e0) = (scene.illuminance(p, n), open.illuminance(p, n));
        assert!(
            e.sky_lux <= e0.sky_lux * (1.0 + 1e-9) + 1e-9,
            "{p} {n}: {} > {}",
            e.sky_lux,
            e0.sky_lux
        );
        blocked_somewhere |= e.sky_lux < 0.99 * e0.sky_lux;
    }
    assert!(blocked_somewhere, "the obstacles should block some points");
}

/// Plain bands (no refinement) converge slowly as their number grows; the
/// refinement reaches the exact value with the default bands.
#[test]
fn errors_fall_as_bands_and_depth_grow() {
    // 5.11 point N under the uniform sky: exact 4.128 % (docs/formulas.md §6), recomputed
    // here from the closed form of the perpendicular factor.
    let f = |w: f64, h: f64| {
        let (x, y) = (w / 0.25, h / 0.25);
        let s = (1.0 + y * y).sqrt();
        (x.atan() - (x / s).atan() / s) / (2.0 * PI)
    };
    let exact = 100.0 * 2.0 * (f(1.0, 2.0) - f(1.0, 1.0));
    let df = |bands: u32, depth: u32| {
        let mut b = common::lit(sky(SkyModel::uniform()));
        b.ground_reflectance(0.0);
        let mut st = Settings::default();
        st.bands.base_bands = bands;
        st.bands.max_depth = depth;
        b.settings(st);
        common::room_5_11(&mut b, [1.0, 3.0, 1.0, 2.0]);
        b.build()
            .unwrap()
            .illuminance(DVec3::new(2.0, 0.25, 0.0), DVec3::Z)
            .daylight_factor
    };
    let plain: Vec<f64> = [16, 64, 256, 1024]
        .iter()
        .map(|&n| (df(n, 0) - exact).abs())
        .collect();
    for w in plain.windows(2) {
        assert!(w[1] < w[0], "plain-band errors should fall: {plain:?}");
    }
    assert!(
        plain[0] > 0.1,
        "plain bands should be visibly wrong here: {plain:?}"
    );
    let refined = (df(32, 8) - exact).abs();
    assert!(
        refined < 1e-4 && refined < plain[3] / 100.0,
        "refined {refined} vs plain {plain:?}"
    );
}

#[test]
fn sun_shadow_of_a_box_falls_where_the_geometry_says() {
    let mut b = common::lit(sky(SkyModel::uniform()));
    let m = b.material(Material::opaque("block", 0.5));
    // Box x, y ∈ [−1, 1], height 3; sun from the south at 45°: the shadow
    // reaches 3 m north of the box's north face (y from 1 to 4).
    let (lo, hi) = (DVec3::new(-1.0, -1.0, 0.0), DVec3::new(1.0, 1.0, 3.0));
    common::rect(&mut b, DVec3::new(lo.x, lo.y, hi.z), hi, m);
    common::rect(&mut b, lo, DVec3::new(hi.x, lo.y, hi.z), m);
    common::rect(&mut b, DVec3::new(lo.x, hi.y, lo.z), hi, m);
    common::rect(&mut b, lo, DVec3::new(lo.x, hi.y, hi.z), m);
    common::rect(&mut b, DVec3::new(hi.x, lo.y, lo.z), hi, m);
    b.sun(Some(Sun {
        position: SunPosition::new(45.0, 180.0),
        direct_normal_illuminance_lux: 80_000.0,
    }));
    let scene = b.build().unwrap();
    let lit = 80_000.0 * 45f64.to_radians().sin();
    for (p, want) in [
        (DVec3::new(0.0, 1.5, 0.0), 0.0),
        (DVec3::new(0.9, 3.9, 0.0), 0.0),
        (DVec3::new(0.0, 4.1, 0.0), lit),
        (DVec3::new(1.1, 2.0, 0.0), lit),
        (DVec3::new(0.0, -1.5, 0.0), lit),
    ] {
        let got = scene.illuminance(p, DVec3::Z).sun_lux;
        assert!((got - want).abs() < 1e-6, "{p}: {got} vs {want}");
    }
    // The south face is lit at normal incidence cos 45°, the north face not.
    let south = scene
        .illuminance(DVec3::new(0.0, -1.0, 1.5), -DVec3::Y)
        .sun_lux;
    assert!((south - lit).abs() < 1e-6);
    assert_eq!(
        scene
            .illuminance(DVec3::new(0.0, 1.0, 1.5), DVec3::Y)
            .sun_lux,
        0.0
    );
}

/// The obstacle scene under a CIE general sky, with occlusion culling on or
/// off in its settings.
fn culling_scene(cull: bool) -> common::Lit {
    let sun = SunPosition::new(30.0, 200.0);
    let mut b = common::lit(sky(SkyModel::cie_general(12, sun).unwrap()));
    b.ground_reflectance(0.2);
    obstacles(&mut b);
    let mut st = Settings::default();
    st.bands.occlusion_culling = cull;
    b.settings(st);
    b.build().unwrap()
}

/// 40 points among the obstacles, at four heights, with varied normals.
fn culling_points() -> impl Iterator<Item = (DVec3, DVec3)> {
    (0..40).map(|k| {
        let f = k as f64;
        let p = DVec3::new(
            (f * 0.71).sin() * 18.0,
            (f * 0.37).cos() * 18.0,
            (k % 4) as f64,
        );
        let n = DVec3::new((f * 1.1).sin(), (f * 0.7).cos(), 0.6).normalize();
        (p, n)
    })
}

#[test]
fn occlusion_culling_changes_nothing_beyond_the_tolerance() {
    let (on, off) = (culling_scene(true), culling_scene(false));
    assert!(
        on.triangles().len() >= 64,
        "culling must be active for this test"
    );
    for (p, n) in culling_points() {
        let (a, b) = (on.illuminance(p, n), off.illuminance(p, n));
        // Hidden geometry no longer asks for extra bands, so the refinement
        // can differ; both stay within half the 0.02-percentage-point
        // acceptance of the issue (1e-4 of E_h) of each other.
        let eh = on.sky().horizontal_illuminance_lux();
        let diff = (a.sky_lux - b.sky_lux).abs();
        assert!(diff <= 1e-4 * eh, "{p}: {a:?} vs {b:?}");
    }
}
