//! Self checks of the reference against closed forms and the brute-force quadrature.
//!
//! Each `self_check_*` panics on failure and returns the worst relative error it saw.

use super::brute::{brute_force, BruteOptions};
use super::{
    cosine_solid_angles, cosine_solid_angles_exact, illuminance, illuminance_detailed,
    illuminance_uniform, Opening, Options, Parts,
};
use glam::DVec3;
use std::f64::consts::PI;

// ---------------------------------------------------------------------------------------------
// Closed forms (configuration factors, Howell's catalogue).
// ---------------------------------------------------------------------------------------------

/// Parallel rectangle, element under a corner of an a×b rectangle at height c: F with x=a/c,
/// y=b/c. Odd in x and in y, so it superposes over signed corners.
pub fn cf_parallel_corner(x: f64, y: f64) -> f64 {
    let sx = (1.0 + x * x).sqrt();
    let sy = (1.0 + y * y).sqrt();
    (x / sx * (y / sx).atan() + y / sy * (x / sy).atan()) / (2.0 * PI)
}

/// Parallel rectangle [x1,x2]×[y1,y2] (coordinates in its plane relative to the foot of the
/// perpendicular from the element) at distance c.
pub fn cf_parallel_rect(x1: f64, x2: f64, y1: f64, y2: f64, c: f64) -> f64 {
    let g = |x: f64, y: f64| cf_parallel_corner(x / c, y / c);
    g(x2, y2) - g(x1, y2) - g(x2, y1) + g(x1, y1)
}

/// Perpendicular rectangle, one edge in the element's plane, corner at the foot: width W
/// (along that edge), height H (away from the element's plane), distance D; X = W/D, Y = H/D.
/// Odd in X.
pub fn cf_perpendicular_corner(x: f64, y: f64) -> f64 {
    let s = (1.0 + y * y).sqrt();
    (x.atan() - (x / s).atan() / s) / (2.0 * PI)
}

/// Perpendicular rectangle spanning [x1,x2] along the element's plane and [h1,h2] (h ≥ 0)
/// away from it, at distance d.
pub fn cf_perpendicular_rect(x1: f64, x2: f64, h1: f64, h2: f64, d: f64) -> f64 {
    let h = |x: f64, y: f64| cf_perpendicular_corner(x / d, y / d);
    h(x2, h2) - h(x1, h2) - h(x2, h1) + h(x1, h1)
}

// ---------------------------------------------------------------------------------------------
// Scene helpers.
// ---------------------------------------------------------------------------------------------

/// Horizontal rectangle at height z.
pub fn rect_xy(x1: f64, x2: f64, y1: f64, y2: f64, z: f64) -> Vec<DVec3> {
    vec![
        DVec3::new(x1, y1, z),
        DVec3::new(x2, y1, z),
        DVec3::new(x2, y2, z),
        DVec3::new(x1, y2, z),
    ]
}

/// Vertical rectangle in the plane y = const.
pub fn rect_xz(x1: f64, x2: f64, y: f64, z1: f64, z2: f64) -> Vec<DVec3> {
    vec![
        DVec3::new(x1, y, z1),
        DVec3::new(x2, y, z1),
        DVec3::new(x2, y, z2),
        DVec3::new(x1, y, z2),
    ]
}

/// Vertical rectangle in the plane x = const.
pub fn rect_yz(x: f64, y1: f64, y2: f64, z1: f64, z2: f64) -> Vec<DVec3> {
    vec![
        DVec3::new(x, y1, z1),
        DVec3::new(x, y2, z1),
        DVec3::new(x, y2, z2),
        DVec3::new(x, y1, z2),
    ]
}

/// A smooth, clearly non-uniform test sky.
pub fn smooth_sky(w: DVec3) -> f64 {
    1.0 + 2.0 * w.z + 3.0 * w.x * w.x
}

/// CIE standard overcast sky, zenith luminance `lz`: L = lz (1 + 2 sin h)/3.
pub fn cie_overcast(lz: f64) -> impl Fn(DVec3) -> f64 {
    move |w: DVec3| lz * (1.0 + 2.0 * w.z) / 3.0
}

/// The standard test window: 2 m × 1.5 m in the wall plane y = 3, sill at 0.8 m.
pub fn standard_window() -> Vec<DVec3> {
    rect_xz(-1.0, 1.0, 3.0, 0.8, 2.3)
}

/// Overhang at the head of the standard window, 0.8 m deep, 0.5 m wider on each side.
pub fn standard_overhang() -> Vec<DVec3> {
    rect_xy(-1.5, 1.5, 3.0, 3.8, 2.3)
}

/// Named test scenes: (name, p, n, opening, ground luminance).
pub fn test_scenes() -> Vec<(&'static str, DVec3, DVec3, Opening, f64)> {
    let win = standard_window();
    let ovh = standard_overhang();
    let fin_l = rect_yz(-1.1, 3.0, 3.5, 0.8, 2.3);
    let fin_r = rect_yz(1.1, 3.0, 3.5, 0.5, 2.6);
    // Thick wall: inner face y = 2.7, outer face (the opening) y = 3.
    let reveals = vec![
        rect_xy(-1.0, 1.0, 2.7, 3.0, 2.3),
        rect_xy(-1.0, 1.0, 2.7, 3.0, 0.8),
        rect_yz(-1.0, 2.7, 3.0, 0.8, 2.3),
        rect_yz(1.0, 2.7, 3.0, 0.8, 2.3),
    ];
    let mut with_reveals = reveals.clone();
    with_reveals.push(ovh.clone());
    // A rotated, tilted (roof-like) opening with an oblique occluder.
    let rot = |v: DVec3| {
        let (s, c) = (0.4f64.sin(), 0.4f64.cos());
        let v = DVec3::new(c * v.x - s * v.y, s * v.x + c * v.y, v.z);
        // tilt about the x axis
        let (s2, c2) = (0.5f64.sin(), 0.5f64.cos());
        DVec3::new(v.x, c2 * v.y - s2 * v.z, s2 * v.y + c2 * v.z) + DVec3::new(0.2, 0.5, 3.0)
    };
    let skylight: Vec<DVec3> = vec![
        DVec3::new(-0.7, -0.5, 0.0),
        DVec3::new(0.9, -0.5, 0.0),
        DVec3::new(0.9, 0.6, 0.0),
        DVec3::new(-0.7, 0.6, 0.0),
    ]
    .into_iter()
    .map(rot)
    .collect();
    // Planar convex quadrilateral in an oblique plane above the skylight, and a triangle.
    let (c, e1, e2) = (
        DVec3::new(0.1, 0.5, 4.4),
        DVec3::new(0.7, 0.3, -0.1),
        DVec3::new(0.2, 0.6, 0.3),
    );
    let oblique: Vec<DVec3> = [(-1.0, -1.0), (1.0, -0.8), (0.9, 1.0), (-0.8, 0.9)]
        .iter()
        .map(|(a, b)| c + e1 * *a + e2 * *b)
        .collect();
    let tri = vec![
        DVec3::new(-1.0, -0.5, 3.9),
        DVec3::new(-0.2, -0.6, 4.1),
        DVec3::new(-0.5, 0.4, 4.0),
    ];
    vec![
        (
            "plain",
            DVec3::new(0.3, 0.0, 1.0),
            DVec3::Y,
            Opening {
                polygon: win.clone(),
                occluders: vec![],
            },
            0.6,
        ),
        (
            "overhang",
            DVec3::new(0.3, 0.0, 1.0),
            DVec3::Y,
            Opening {
                polygon: win.clone(),
                occluders: vec![ovh.clone()],
            },
            0.6,
        ),
        (
            "overhang+fins",
            DVec3::new(-0.4, 0.5, 1.2),
            DVec3::Y,
            Opening {
                polygon: win.clone(),
                occluders: vec![ovh.clone(), fin_l.clone(), fin_r.clone()],
            },
            0.6,
        ),
        (
            "reveals+overhang",
            DVec3::new(0.6, 0.2, 1.3),
            DVec3::Y,
            Opening {
                polygon: win.clone(),
                occluders: with_reveals.clone(),
            },
            0.6,
        ),
        (
            "tilted normal (half behind)",
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(1.0, 0.05, 0.3).normalize(),
            Opening {
                polygon: win.clone(),
                occluders: vec![ovh.clone()],
            },
            0.6,
        ),
        (
            "workplane up, reveals",
            DVec3::new(0.5, 1.0, 0.85),
            DVec3::Z,
            Opening {
                polygon: win.clone(),
                occluders: with_reveals,
            },
            0.6,
        ),
        (
            "skylight oblique",
            DVec3::new(0.1, 0.3, 0.8),
            DVec3::new(0.2, -0.1, 1.0).normalize(),
            Opening {
                polygon: skylight,
                occluders: vec![oblique, tri],
            },
            0.6,
        ),
        (
            "overlapping fins",
            DVec3::new(0.2, 0.0, 1.6),
            DVec3::new(0.3, 1.0, -0.2).normalize(),
            Opening {
                polygon: win.clone(),
                occluders: vec![
                    rect_yz(0.3, 3.0, 4.0, 0.0, 3.0),
                    rect_yz(0.5, 3.0, 4.0, 1.0, 3.0),
                    rect_xz(0.1, 0.7, 3.6, 1.2, 2.0),
                ],
            },
            0.6,
        ),
        (
            "side wall crossing P's plane",
            DVec3::new(0.0, 0.0, 1.5),
            DVec3::new(0.0, 1.0, 0.1).normalize(),
            Opening {
                polygon: win,
                occluders: vec![rect_yz(0.5, -1.0, 3.0, 0.0, 2.8), ovh],
            },
            0.6,
        ),
    ]
}

fn rel_err(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale.abs().max(1e-300)
}

/// Closed-form configuration factors (parallel and perpendicular rectangles, superposed over
/// corners), through both the closed-form path and the subdivision path (L ≡ const).
/// Tolerance 1e-12 relative.
pub fn self_check_closed_forms() -> f64 {
    let mut worst: f64 = 0.0;
    let mut check = |name: &str,
                     p: DVec3,
                     n: DVec3,
                     w: Vec<DVec3>,
                     ls: f64,
                     lg: f64,
                     exp: Parts| {
        for rev in [false, true] {
            let mut poly = w.clone();
            if rev {
                poly.reverse();
            }
            let o = Opening {
                polygon: poly,
                occluders: vec![],
            };
            let u = illuminance_uniform(p, n, &o, ls, lg);
            let s = illuminance(p, n, &o, &|_| ls, lg);
            let scale = exp.sky_lux + exp.ground_lux;
            for (what, got) in [("uniform", u), ("subdivision", s)] {
                let e = rel_err(got.sky_lux, exp.sky_lux, scale).max(rel_err(
                    got.ground_lux,
                    exp.ground_lux,
                    scale,
                ));
                worst = worst.max(e);
                assert!(e < 1e-12, "closed form {name} ({what}, reversed={rev}): got {got:?}, expected {exp:?}, rel err {e:e}");
            }
        }
    };
    // Huge horizontal opening 1 m above an upward point: E -> πL (its truncation exactly).
    let big = 5e3;
    let e_big = PI * 2.0 * cf_parallel_rect(-big, big, -big, big, 1.0);
    assert!(
        (2.0 * PI - e_big) / (2.0 * PI) < 1e-6,
        "huge opening truncation {e_big}"
    );
    check(
        "huge horizontal",
        DVec3::ZERO,
        DVec3::Z,
        rect_xy(-big, big, -big, big, 1.0),
        2.0,
        0.0,
        Parts {
            sky_lux: e_big,
            ground_lux: 0.0,
        },
    );
    // Parallel, off-centre, point under the footprint.
    let e = PI * 3.0 * cf_parallel_rect(0.1, 2.1, -0.1, 1.4, 3.0);
    check(
        "parallel under",
        DVec3::new(0.2, -0.3, 0.5),
        DVec3::Z,
        rect_xy(0.3, 2.3, -0.4, 1.1, 3.5),
        3.0,
        0.0,
        Parts {
            sky_lux: e,
            ground_lux: 0.0,
        },
    );
    // Parallel, point outside the footprint.
    let e = PI * cf_parallel_rect(1.3, 3.3, -2.4, -0.9, 3.5);
    check(
        "parallel outside",
        DVec3::new(-1.0, 2.0, 0.0),
        DVec3::Z,
        rect_xy(0.3, 2.3, -0.4, 1.1, 3.5),
        1.0,
        0.0,
        Parts {
            sky_lux: e,
            ground_lux: 0.0,
        },
    );
    // Opening below a downward-facing point: ground only.
    let e = PI * 0.3 * cf_parallel_rect(-1.0, 2.0, -0.5, 1.5, 2.0);
    check(
        "parallel ground",
        DVec3::new(0.0, 0.0, 2.0),
        -DVec3::Z,
        rect_xy(-1.0, 2.0, -0.5, 1.5, 0.0),
        5.0,
        0.3,
        Parts {
            sky_lux: 0.0,
            ground_lux: e,
        },
    );
    // Perpendicular: floor point, vertical window above its plane.
    let e = PI * cf_perpendicular_rect(-1.0, 1.5, 0.2, 1.7, 2.0);
    check(
        "perpendicular",
        DVec3::ZERO,
        DVec3::Z,
        rect_xz(-1.0, 1.5, 2.0, 0.2, 1.7),
        1.0,
        0.4,
        Parts {
            sky_lux: e,
            ground_lux: 0.0,
        },
    );
    // Perpendicular with the window reaching below the point's plane (cut by n·ω > 0).
    let e = PI * cf_perpendicular_rect(-1.0, 1.5, 0.0, 1.7, 2.0);
    check(
        "perpendicular cut",
        DVec3::ZERO,
        DVec3::Z,
        rect_xz(-1.0, 1.5, 2.0, -0.8, 1.7),
        1.0,
        0.4,
        Parts {
            sky_lux: e,
            ground_lux: 0.0,
        },
    );
    // Vertical parallel window spanning the point's height: sky above, ground below.
    let (ls, lg) = (2.0, 0.7);
    let sky = PI * ls * cf_parallel_rect(-1.2, 0.8, 0.0, 1.1, 3.0);
    let gnd = PI * lg * cf_parallel_rect(-1.2, 0.8, -0.6, 0.0, 3.0);
    check(
        "vertical split",
        DVec3::new(0.0, 0.0, 1.0),
        DVec3::Y,
        rect_xz(-1.2, 0.8, 3.0, 0.4, 2.1),
        ls,
        lg,
        Parts {
            sky_lux: sky,
            ground_lux: gnd,
        },
    );
    // Sideways normal (+X) on a vertical window in y = D: cut by x ≥ 0 and split at z = 0.
    let d = 2.5;
    let sky = PI * ls * cf_perpendicular_corner(1.3 / d, 1.5 / d);
    let gnd = PI * lg * cf_perpendicular_corner(0.9 / d, 1.5 / d);
    check(
        "perpendicular sideways split",
        DVec3::ZERO,
        DVec3::X,
        rect_xz(-1.0, 1.5, d, -0.9, 1.3),
        ls,
        lg,
        Parts {
            sky_lux: sky,
            ground_lux: gnd,
        },
    );
    // Sky + ground = whole window when L_sky = L_g.
    let (o, p) = (
        Opening {
            polygon: rect_xz(-1.2, 0.8, 3.0, 0.4, 2.1),
            occluders: vec![],
        },
        DVec3::new(0.0, 0.0, 1.0),
    );
    let whole = PI * 1.5 * cf_parallel_rect(-1.2, 0.8, -0.6, 1.1, 3.0);
    let s = illuminance(p, DVec3::Y, &o, &|_| 1.5, 1.5);
    let e = rel_err(s.total(), whole, whole);
    worst = worst.max(e);
    assert!(e < 1e-12, "sky + ground {s:?} vs whole {whole}");
    worst
}

/// L ≡ 1 through the subdivision path reproduces Lambert's closed form (with occluders, i.e.
/// through the boolean operations and earcut). Tolerance 1e-12 relative.
pub fn self_check_subdivision_uniform() -> f64 {
    let mut worst: f64 = 0.0;
    for (name, p, n, o, _) in test_scenes() {
        let u = illuminance_uniform(p, n, &o, 1.0, 0.0);
        let r = illuminance_detailed(p, n, &o, &|_| 1.0, 0.0, &Options::default());
        let e = rel_err(r.parts.sky_lux, u.sky_lux, u.sky_lux);
        worst = worst.max(e);
        assert!(
            e < 1e-12,
            "{name}: subdivision {} vs Lambert {} (rel {e:e})",
            r.parts.sky_lux,
            u.sky_lux
        );
        assert!(r.converged, "{name}: not converged for a constant sky");
    }
    worst
}

/// Occluder limit cases: full cover gives 0, an occluder wholly behind P (or outside the
/// cone of view) changes nothing, an overhang reduces E.
pub fn self_check_occluder_limits() -> f64 {
    let p = DVec3::new(0.3, 0.0, 1.0);
    let n = DVec3::Y;
    let win = standard_window();
    let sky = cie_overcast(1000.0);
    let plain_o = Opening {
        polygon: win.clone(),
        occluders: vec![],
    };
    let plain = illuminance(p, n, &plain_o, &sky, 200.0);
    let plain_u = illuminance_uniform(p, n, &plain_o, 1000.0, 200.0);
    assert!(plain.sky_lux > 0.0 && plain.ground_lux > 0.0);
    let mut worst: f64 = 0.0;
    let covers = [
        ("cover beyond", rect_xz(-5.0, 5.0, 3.5, -5.0, 8.0)),
        ("cover between", rect_xz(-1.0, 1.0, 1.5, 0.0, 2.0)),
        ("cover at the opening", win.clone()),
    ];
    for (name, c) in covers {
        let o = Opening {
            polygon: win.clone(),
            occluders: vec![c],
        };
        let r = illuminance(p, n, &o, &sky, 200.0);
        let u = illuminance_uniform(p, n, &o, 1000.0, 200.0);
        let e = (r.total().abs() + u.total().abs()) / plain.total();
        worst = worst.max(e);
        assert!(e < 1e-9, "{name}: {r:?} / {u:?} should be 0");
    }
    let unchanged = [
        ("behind P", rect_xz(-5.0, 5.0, -1.0, -5.0, 8.0)),
        ("ceiling out of view", rect_xy(-3.0, 3.0, -2.0, 1.0, 3.0)),
        ("in P's plane", rect_xz(-2.0, 2.0, 0.0, -1.0, 3.0)),
    ];
    for (name, c) in unchanged {
        let o = Opening {
            polygon: win.clone(),
            occluders: vec![c],
        };
        let r = illuminance(p, n, &o, &sky, 200.0);
        let u = illuminance_uniform(p, n, &o, 1000.0, 200.0);
        let e = rel_err(r.sky_lux, plain.sky_lux, plain.total())
            .max(rel_err(r.ground_lux, plain.ground_lux, plain.total()))
            .max(rel_err(u.total(), plain_u.total(), plain_u.total()));
        worst = worst.max(e);
        assert!(e < 1e-12, "{name}: {r:?} vs {plain:?}");
    }
    let o = Opening {
        polygon: win.clone(),
        occluders: vec![standard_overhang()],
    };
    let r = illuminance(p, n, &o, &sky, 200.0);
    assert!(
        r.sky_lux < 0.9 * plain.sky_lux,
        "overhang should reduce the sky part: {r:?} vs {plain:?}"
    );
    assert!(
        (r.ground_lux - plain.ground_lux).abs() < 1e-12 * plain.total(),
        "overhang above P should not change the ground part"
    );
    worst
}

/// Subdivision and closed form against the brute-force ray-test quadrature, on all
/// [`test_scenes`], for a smooth non-uniform sky, a CIE overcast sky and a uniform one.
/// Tolerance 1e-6 relative to the total for the default (extrapolated) scheme, 1e-5 for the
/// plain scheme, 1e-7 for the closed form (achieved: ~1e-8, ~3e-7 and ~1.5e-9).
pub fn self_check_brute_force() -> f64 {
    let mut worst: f64 = 0.0;
    let bo = BruteOptions::default();
    let cie = cie_overcast(1.0);
    for (name, p, n, o, lg) in test_scenes() {
        for (sky_name, sky) in [
            ("smooth", &smooth_sky as &dyn Fn(DVec3) -> f64),
            ("cie", &cie as &dyn Fn(DVec3) -> f64),
        ] {
            let r = illuminance_detailed(p, n, &o, sky, lg, &Options::default());
            let b = brute_force(p, n, &o, sky, lg, &bo);
            let scale = b.total();
            assert!(scale > 0.0, "{name}: nothing visible");
            let e = rel_err(r.parts.sky_lux, b.sky_lux, scale).max(rel_err(
                r.parts.ground_lux,
                b.ground_lux,
                scale,
            ));
            worst = worst.max(e);
            assert!(r.converged, "{name}/{sky_name}: not converged: {r:?}");
            assert!(
                e < 1e-6,
                "{name}/{sky_name}: reference {:?} vs brute force {b:?} (rel {e:e})",
                r.parts
            );
            if sky_name == "smooth" && (name == "overhang" || name == "skylight oblique") {
                // The plain (non-extrapolated) one-point scheme too.
                let opt = Options {
                    extrapolate: false,
                    ..Options::default()
                };
                let r = illuminance_detailed(p, n, &o, sky, lg, &opt);
                let e = rel_err(r.parts.sky_lux, b.sky_lux, scale).max(rel_err(
                    r.parts.ground_lux,
                    b.ground_lux,
                    scale,
                ));
                worst = worst.max(e);
                assert!(r.converged, "{name}/{sky_name}/plain: not converged: {r:?}");
                assert!(
                    e < 1e-5,
                    "{name}/{sky_name}/plain: reference {:?} vs brute force {b:?} (rel {e:e})",
                    r.parts
                );
            }
        }
        let u = illuminance_uniform(p, n, &o, 1.3, lg);
        let b = brute_force(p, n, &o, &|_| 1.3, lg, &bo);
        let e = rel_err(u.sky_lux, b.sky_lux, b.total()).max(rel_err(
            u.ground_lux,
            b.ground_lux,
            b.total(),
        ));
        worst = worst.max(e);
        assert!(
            e < 1e-7,
            "{name}/uniform: closed form {u:?} vs brute force {b:?} (rel {e:e})"
        );
    }
    worst
}

/// Degenerate configurations (edge-on occluders, P in an occluder's plane or at its vertex,
/// the horizon through a window edge, duplicated and collinear vertices, duplicated occluders)
/// against the brute force (1e-6) and the obvious exact answers.
pub fn self_check_degenerate() -> f64 {
    let mut worst: f64 = 0.0;
    let bo = BruteOptions::default();
    let win = standard_window();
    let ovh = standard_overhang();
    let mut pentagon = win.clone();
    pentagon.insert(1, DVec3::new(0.0, 3.0, 0.8)); // collinear extra vertex on the sill
    pentagon.insert(3, pentagon[2]); // duplicated vertex
    let reveals = vec![
        rect_xy(-1.0, 1.0, 2.7, 3.0, 2.3),
        rect_xy(-1.0, 1.0, 2.7, 3.0, 0.8),
        rect_yz(-1.0, 2.7, 3.0, 0.8, 2.3),
        rect_yz(1.0, 2.7, 3.0, 0.8, 2.3),
    ];
    let cases: Vec<(&str, DVec3, DVec3, Opening)> = vec![
        (
            "horizon through the sill",
            DVec3::new(0.2, 0.0, 0.8),
            DVec3::Y,
            Opening {
                polygon: win.clone(),
                occluders: vec![ovh.clone()],
            },
        ),
        (
            "horizon through the head",
            DVec3::new(0.2, 0.0, 2.3),
            DVec3::Y,
            Opening {
                polygon: win.clone(),
                occluders: vec![ovh.clone()],
            },
        ),
        (
            "P in the head reveal's plane",
            DVec3::new(0.2, 0.5, 2.3),
            DVec3::Y,
            Opening {
                polygon: win.clone(),
                occluders: reveals.clone(),
            },
        ),
        (
            "P in a fin's plane",
            DVec3::new(1.1, 0.5, 1.2),
            DVec3::Y,
            Opening {
                polygon: win.clone(),
                occluders: vec![rect_yz(1.1, 3.0, 3.5, 0.8, 2.3), ovh.clone()],
            },
        ),
        (
            "occluder vertex at P",
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::Y,
            Opening {
                polygon: win.clone(),
                occluders: vec![vec![
                    DVec3::new(0.0, 0.0, 1.0),
                    DVec3::new(1.0, 3.0, 1.2),
                    DVec3::new(0.4, 3.0, 2.4),
                ]],
            },
        ),
        (
            "surface plane through a window edge",
            DVec3::new(-1.0, 0.5, 1.2),
            DVec3::X,
            Opening {
                polygon: win.clone(),
                occluders: vec![ovh.clone()],
            },
        ),
        (
            "collinear and duplicated vertices",
            DVec3::new(0.3, 0.0, 1.0),
            DVec3::new(0.2, 1.0, 0.4).normalize(),
            Opening {
                polygon: pentagon,
                occluders: vec![ovh.clone(), ovh.clone()],
            },
        ),
        (
            "occluder edge on the window edge",
            DVec3::new(0.3, 0.0, 1.0),
            DVec3::Y,
            Opening {
                polygon: win.clone(),
                occluders: vec![rect_xz(-1.0, 0.0, 3.0, 0.8, 2.3)],
            },
        ),
    ];
    for (name, p, n, o) in cases {
        for sky in [&smooth_sky as &dyn Fn(DVec3) -> f64, &|_: DVec3| 1.0] {
            let r = illuminance_detailed(p, n, &o, sky, 0.5, &Options::default());
            let b = brute_force(p, n, &o, sky, 0.5, &bo);
            let scale = b.total();
            assert!(scale > 0.0, "{name}: nothing visible");
            let e = rel_err(r.parts.sky_lux, b.sky_lux, scale).max(rel_err(
                r.parts.ground_lux,
                b.ground_lux,
                scale,
            ));
            worst = worst.max(e);
            assert!(
                r.converged && e < 1e-6,
                "{name}: reference {r:?} vs brute force {b:?} (rel {e:e})"
            );
        }
    }
    // Exact answers: horizon through the sill -> no ground; P in a fin's plane -> the fin is
    // edge-on and changes nothing; an occluder covering the left half halves a centred view.
    let o = Opening {
        polygon: win.clone(),
        occluders: vec![],
    };
    let g = illuminance_uniform(DVec3::new(0.2, 0.0, 0.8), DVec3::Y, &o, 1.0, 1.0);
    assert!(
        g.ground_lux == 0.0 && g.sky_lux > 0.0,
        "horizon through the sill: {g:?}"
    );
    let p = DVec3::new(1.1, 0.5, 1.2);
    let fin = Opening {
        polygon: win.clone(),
        occluders: vec![rect_yz(1.1, 3.0, 3.5, 0.0, 3.0)],
    };
    let (a, b) = (
        illuminance_uniform(p, DVec3::Y, &fin, 1.0, 0.5),
        illuminance_uniform(p, DVec3::Y, &o, 1.0, 0.5),
    );
    worst = worst.max(rel_err(a.total(), b.total(), b.total()));
    assert!(
        rel_err(a.total(), b.total(), b.total()) < 1e-12,
        "edge-on fin: {a:?} vs {b:?}"
    );
    let p = DVec3::new(0.0, 0.0, 1.55);
    let half = Opening {
        polygon: win.clone(),
        occluders: vec![rect_xz(-1.0, 0.0, 3.0, 0.8, 2.3)],
    };
    let (a, b) = (
        illuminance_uniform(p, DVec3::Y, &half, 1.0, 1.0),
        illuminance_uniform(p, DVec3::Y, &o, 1.0, 1.0),
    );
    let e = rel_err(2.0 * a.total(), b.total(), b.total());
    worst = worst.max(e);
    assert!(e < 1e-7, "half cover: {a:?} vs {b:?}");
    worst
}

/// The `geo`-based visible regions against the exact convex decomposition (no snapping), and
/// the exact decomposition against the brute force, on the test scenes.
/// Tolerances: geo vs exact 1e-7 of the unobstructed opening; exact vs brute force 1e-9.
pub fn self_check_regions_exact() -> f64 {
    let mut worst: f64 = 0.0;
    let bo = BruteOptions::default();
    for (name, p, n, o, _) in test_scenes() {
        let free = Opening {
            polygon: o.polygon.clone(),
            occluders: vec![],
        };
        let (fs, fg) = cosine_solid_angles_exact(p, n, &free);
        let (gs, gg) = cosine_solid_angles(p, n, &o);
        let (es, eg) = cosine_solid_angles_exact(p, n, &o);
        let e = ((gs - es).abs() + (gg - eg).abs()) / (fs + fg);
        worst = worst.max(e);
        assert!(e < 1e-7, "{name}: geo ({gs}, {gg}) vs exact ({es}, {eg})");
        // Ground luminance 1 and sky 1: the brute force's sky/ground split is checked elsewhere.
        let b = brute_force(p, n, &o, &|_| 1.0, 0.37, &bo);
        let e = (b.sky_lux - es).abs().max((b.ground_lux - 0.37 * eg).abs()) / b.total();
        worst = worst.max(e);
        assert!(
            e < 1e-9,
            "{name}: exact ({es}, {eg}) vs brute force {b:?} (rel {e:e})"
        );
    }
    worst
}

/// Every self check; returns the worst relative error of each.
pub fn self_check_all() -> [(&'static str, f64); 6] {
    super::brute::self_check_quadrature_rules();
    [
        ("closed_forms", self_check_closed_forms()),
        ("subdivision_uniform", self_check_subdivision_uniform()),
        ("occluder_limits", self_check_occluder_limits()),
        ("brute_force", self_check_brute_force()),
        ("degenerate", self_check_degenerate()),
        ("regions_exact", self_check_regions_exact()),
    ]
}
