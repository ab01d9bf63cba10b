//! The ground as it is lit, against references the code did not produce
//! (docs/validation.md, "The lit ground"):
//!
//! * a long black wall under a uniform sky: the ground in front of it sees
//!   the fraction (1 + cos ε)/2 of the sky, ε the elevation of the wall's
//!   top (the configuration factor of an infinite strip), so a point on the
//!   wall receives from the ground a one-dimensional integral computed here
//!   by Gauss–Legendre quadrature — and with the sun behind the wall, the
//!   same with the wall's shadow on the ground;
//! * a white furnace: a white box on white ground under a uniform sky of
//!   luminance L is lit by πL everywhere, whatever it sees;
//! * a black ground reflects nothing, lit or uniform;
//! * `GroundModel::Uniform` gives the uniform plane's ground light.

mod common;

use std::f64::consts::PI;

use common::quadrature::{gauss_legendre, inverse_square_squared};
use glam::DVec3;
use skyband::geometry::Material;
use skyband::radiosity::Radiosity;
use skyband::sky::{Normalisation, Sky, SkyModel};
use skyband::sun::{Sun, SunPosition};
use skyband::{bands::BandSettings, Daylight, Evaluator, GroundModel, Scene};

const SKY_LUMINANCE: f64 = 1000.0;
const WALL_HEIGHT_M: f64 = 10.0;
const WALL_LENGTH_M: f64 = 200.0;
const GROUND_RHO: f64 = 0.5;

fn uniform_sky() -> Sky {
    Sky::new(
        SkyModel::uniform(),
        Normalisation::ZenithLuminance(SKY_LUMINANCE),
        None,
    )
    .unwrap()
}

/// A black wall in the plane x = 0, along y, standing on the ground.
fn wall() -> Scene {
    let mut b = Scene::builder();
    let black = b.material(Material::opaque("black", 0.0));
    common::rect(
        &mut b,
        DVec3::new(0.0, -WALL_LENGTH_M / 2.0, 0.0),
        DVec3::new(0.0, WALL_LENGTH_M / 2.0, WALL_HEIGHT_M),
        black,
    );
    b.ground_reflectance(GROUND_RHO);
    b.build().unwrap()
}

/// ∫₀^∞ f(x) dx by Gauss–Legendre on x = h tan θ, θ ∈ [0, π/2) split at
/// `breaks` (the shadow's edge), 64 nodes per piece.
fn integrate_to_infinity(h: f64, breaks: &[f64], f: impl Fn(f64) -> f64) -> f64 {
    let mut cuts = vec![0.0];
    cuts.extend(breaks.iter().map(|&x| (x / h).atan()));
    cuts.push(PI / 2.0);
    let (nodes, weights) = gauss_legendre(64);
    let mut total = 0.0;
    for w in cuts.windows(2) {
        let (a, b) = (w[0], w[1]);
        for (t, wt) in nodes.iter().zip(&weights) {
            let theta = 0.5 * (a + b) + 0.5 * (b - a) * t;
            let x = h * theta.tan();
            let dx = h / theta.cos().powi(2);
            total += 0.5 * (b - a) * wt * f(x) * dx;
        }
    }
    total
}

/// Illuminance from the ground at height `h` on the wall, facing +x, when
/// the ground at distance x in front has luminance `l(x)` (independent of
/// y): ∫ L cos θ_r cos θ_g / d² dA with the y integral done in closed form,
/// ∫ dy / (x² + y² + h²)² = π / (2 (x² + h²)^{3/2}).
fn ground_on_wall(h: f64, breaks: &[f64], l: impl Fn(f64) -> f64) -> f64 {
    integrate_to_infinity(h, breaks, |x| {
        l(x) * x * h * PI / (2.0 * (x * x + h * h).powf(1.5))
    })
}

/// The fraction of a uniform sky that a ground point x in front of an
/// infinite wall of height H sees: (1 + cos ε) / 2, tan ε = H / x.
fn sky_fraction(x: f64) -> f64 {
    0.5 * (1.0 + x / x.hypot(WALL_HEIGHT_M))
}

/// The interreflection of `scene` under `daylight` with the default patches
/// and bands, the ground as `model` says.
fn solve(scene: &Scene, daylight: &Daylight, model: GroundModel) -> Radiosity {
    Radiosity::solve(
        scene,
        daylight,
        None,
        BandSettings::default(),
        model,
        &|_, _| {},
    )
}

/// Prints `got` against `reference` and holds it to `tolerance` (relative).
fn assert_close(what: &str, got: f64, reference: f64, tolerance: f64) {
    eprintln!(
        "{what}: lit {got:.3} reference {reference:.3} ({:+.3} %)",
        100.0 * (got / reference - 1.0)
    );
    assert!(
        (got / reference - 1.0).abs() < tolerance,
        "{what}: {got} vs {reference}"
    );
}

fn ground_lux_on_wall(scene: &Scene, daylight: &Daylight, ground: GroundModel, h: f64) -> f64 {
    let rad = solve(scene, daylight, ground);
    Evaluator::new(scene, daylight)
        .with_interreflection(Some(&rad))
        .illuminance(DVec3::new(0.0, 0.0, h), DVec3::X)
        .ground_lux
}

#[test]
fn the_ground_in_front_of_a_wall_is_shadowed_by_it() {
    let scene = wall();
    let daylight = Daylight::new(uniform_sky(), None);
    let sky_lux = PI * SKY_LUMINANCE;
    for h in [0.5, 1.5, 4.0] {
        let lit = ground_lux_on_wall(&scene, &daylight, GroundModel::Lit, h);
        let reference = ground_on_wall(h, &[WALL_HEIGHT_M], |x| {
            GROUND_RHO * sky_lux * sky_fraction(x) / PI
        });
        let uniform = ground_lux_on_wall(&scene, &daylight, GroundModel::Uniform, h);
        let plane = GROUND_RHO * sky_lux / PI * PI / 2.0;
        assert!((uniform / plane - 1.0).abs() < 1e-6, "{uniform} vs {plane}");
        assert!(reference < 0.9 * plane, "the wall's shadow matters");
        // The target of docs/validation.md for overcast skies: 1 %.
        assert_close(&format!("h {h}"), lit, reference, 0.01);
    }
}

#[test]
fn the_ground_in_the_walls_sun_shadow_is_dark() {
    let scene = wall();
    let altitude: f64 = 30.0;
    // The sun in the west, behind the wall (which faces east, +x).
    let sun = Sun {
        position: SunPosition::new(altitude, 270.0),
        direct_normal_illuminance_lux: 50_000.0,
    };
    let daylight = Daylight::new(uniform_sky(), Some(sun));
    let sun_lux = 50_000.0 * altitude.to_radians().sin();
    let shadow_m = WALL_HEIGHT_M / altitude.to_radians().tan();
    let sky_lux = PI * SKY_LUMINANCE;
    for h in [0.5, 1.5, 4.0] {
        let lit = ground_lux_on_wall(&scene, &daylight, GroundModel::Lit, h);
        let reference = ground_on_wall(h, &[WALL_HEIGHT_M, shadow_m], |x| {
            let sun = if x > shadow_m { sun_lux } else { 0.0 };
            GROUND_RHO * (sky_lux * sky_fraction(x) + sun) / PI
        });
        let plane = GROUND_RHO * (sky_lux + sun_lux) / 2.0;
        assert!(reference < 0.8 * plane, "the wall's shadow matters");
        // The target of docs/validation.md with sun: 2 %.
        assert_close(&format!("h {h}, sun"), lit, reference, 0.02);
    }
}

/// Fins standing on the ground in front of a wall: the finned façade of
/// `tests/interreflection.rs`, all black (fins 0.4 m wide and 0.8 m deep,
/// 1.3 m apart, 9 m high).
const FIN_DEPTH_M: f64 = 0.8;
const FIN_WIDTH_M: f64 = 0.4;
const FIN_PITCH_M: f64 = 1.7;
const FIN_FIRST_X_M: f64 = 0.8;

fn black_fins() -> Scene {
    let mut b = Scene::builder();
    let black = b.material(Material::opaque("black", 0.0));
    common::cuboid(&mut b, DVec3::ZERO, DVec3::new(12.0, 8.0, 9.0), black);
    for k in 0..7 {
        let x = FIN_FIRST_X_M + FIN_PITCH_M * k as f64;
        let (lo, hi) = (
            DVec3::new(x, -FIN_DEPTH_M, 0.0),
            DVec3::new(x + FIN_WIDTH_M, 0.0, 9.0),
        );
        common::cuboid(&mut b, lo, hi, black);
    }
    b.ground_reflectance(GROUND_RHO);
    b.build().unwrap()
}

/// The ground light on the wall at `p` (facing −y, between the fins whose
/// inner faces are at x = `left` and `right`) when the ground's luminance
/// is ρ_g E_sky / π, E_sky the kernel's own sky illuminance at each ground
/// point (the scene is black: nothing else lights the ground), integrated
/// here in polar coordinates about the point's foot: ∫ cos φ ∫ L h r² /
/// (r² + h²)² dr dφ, φ from −y. In plan a sight line is hidden beyond the
/// first fin it meets (the fins are taller than the point), so the seen
/// ground ends at a fin's face within the fins' depth and is open beyond
/// it; the pieces split where that changes.
fn ground_between_fins(e: &Evaluator<'_>, p: DVec3, (left, right): (f64, f64)) -> f64 {
    let (h, depth) = (p.z, FIN_DEPTH_M + p.y);
    let (a_left, a_right) = (
        -((p.x - left) / depth).atan(),
        ((right - p.x) / depth).atan(),
    );
    let luminance = |r: f64, phi: f64| {
        let q = DVec3::new(p.x + r * phi.sin(), p.y - r * phi.cos(), 0.0);
        GROUND_RHO * e.illuminance(q, DVec3::Z).sky_lux / PI
    };
    let (nodes, weights) = gauss_legendre(24);
    let gl = |a: f64, b: f64, f: &dyn Fn(f64) -> f64| -> f64 {
        let half = 0.5 * (b - a);
        nodes
            .iter()
            .zip(&weights)
            .map(|(t, w)| half * w * f(0.5 * (a + b) + half * t))
            .sum()
    };
    // ∫ L h r² / (r² + h²)² dr over [r₀, r₁], on r = h tan θ.
    let radial = |phi: f64, r0: f64, r1: f64| {
        gl((r0 / h).atan(), (r1 / h).atan(), &|theta| {
            let r = h * theta.tan();
            luminance(r, phi) * theta.sin().powi(2)
        })
    };
    let side = |phi: f64| {
        let to_fin = if phi > 0.0 { right - p.x } else { p.x - left };
        phi.cos() * radial(phi, 0.0, to_fin / phi.sin().abs())
    };
    let front = |phi: f64| {
        let out = depth / phi.cos();
        phi.cos() * (radial(phi, 0.0, out) + radial(phi, out, f64::INFINITY))
    };
    gl(-PI / 2.0, a_left, &side) + gl(a_left, a_right, &front) + gl(a_right, PI / 2.0, &side)
}

/// The ground between and in front of a façade's fins, in their shadows:
/// its light on the wall's lowest metre against the quadrature above. The
/// ground's cells are split near the fins (measured within 0.25 %); with
/// the unsplit grid, cells 0.87 m across, the points were 1.4–10.9 % high.
/// The reference converges to 0.001 % from 16 to 48 nodes a piece.
#[test]
fn the_ground_between_fins_lights_the_wall_as_its_sky_says() {
    let scene = black_fins();
    let daylight = Daylight::new(uniform_sky(), None);
    let rad = solve(&scene, &daylight, GroundModel::Lit);
    let plain = Evaluator::new(&scene, &daylight);
    let lit = Evaluator::new(&scene, &daylight).with_interreflection(Some(&rad));
    let left = FIN_FIRST_X_M + 2.0 * FIN_PITCH_M + FIN_WIDTH_M;
    let right = left + FIN_PITCH_M - FIN_WIDTH_M;
    for (x, h) in [(0.5, 0.3), (0.5, 1.0), (0.2, 0.3), (0.8, 0.6)] {
        let p = DVec3::new(left + x * (right - left), -0.01, h);
        let got = lit.illuminance(p, -DVec3::Y).ground_lux;
        let reference = ground_between_fins(&plain, p, (left, right));
        // The target of docs/validation.md for overcast skies: 1 %.
        // The target of docs/validation.md for overcast skies: 1 %.
        assert_close(&format!("{p}"), got, reference, 0.01);
    }
}

/// A white box on white ground under a uniform sky: everything has the
/// sky's luminance, so every point receives πL from every direction.
#[test]
fn a_white_furnace_is_lit_by_pi_l_everywhere() {
    let mut b = Scene::builder();
    let white = b.material(Material::opaque("white", 1.0));
    common::cuboid(
        &mut b,
        DVec3::new(-3.0, -2.0, 0.0),
        DVec3::new(3.0, 2.0, 5.0),
        white,
    );
    b.ground_reflectance(1.0);
    let scene = b.build().unwrap();
    let daylight = Daylight::new(uniform_sky(), None);
    let rad = solve(&scene, &daylight, GroundModel::Lit);
    assert!(rad.ground().is_some_and(|g| g.len() > 100));
    let e = Evaluator::new(&scene, &daylight).with_interreflection(Some(&rad));
    let expected = PI * SKY_LUMINANCE;
    let points = [
        (DVec3::new(3.0, 0.0, 0.2), DVec3::X),
        (DVec3::new(0.0, -2.0, 2.5), -DVec3::Y),
        (DVec3::new(-3.0, 1.9, 0.05), -DVec3::X),
        (DVec3::new(4.0, 0.0, 0.0), DVec3::Z),
        (DVec3::new(3.05, 2.05, 0.0), DVec3::Z),
        (DVec3::new(0.0, 0.0, 5.0), DVec3::Z),
    ];
    for (p, n) in points {
        let got = e.illuminance(p, n).sky_lux;
        eprintln!(
            "{p} {n}: {got:.3} ({:+.4} %)",
            100.0 * (got / expected - 1.0)
        );
        // The form-factor preset's tolerance, amplified by the bounces of a
        // white scene; 0.5 % is the meshing target of docs/validation.md.
        assert!(
            (got / expected - 1.0).abs() < 0.005,
            "{p}: {got} vs {expected}"
        );
    }
}

#[test]
fn a_black_ground_reflects_nothing_lit_or_uniform() {
    let mut b = Scene::builder();
    let grey = b.material(Material::opaque("grey", 0.5));
    common::cuboid(&mut b, DVec3::ZERO, DVec3::new(4.0, 4.0, 4.0), grey);
    b.ground_reflectance(0.0);
    let scene = b.build().unwrap();
    let daylight = Daylight::new(uniform_sky(), None);
    for model in [GroundModel::Lit, GroundModel::Uniform] {
        let rad = solve(&scene, &daylight, model);
        let e = Evaluator::new(&scene, &daylight).with_interreflection(Some(&rad));
        let got = e.illuminance(DVec3::new(4.0, 2.0, 1.0), DVec3::X);
        assert_eq!(got.ground_lux, 0.0, "{model:?}");
    }
}

/// A black scene under a faint sky and a sun, and a point (position,
/// normal) that receives the sunlit ground alone, with its reference.
struct SunOnGround {
    scene: Scene,
    sun: Sun,
    faint: Sky,
    point: (DVec3, DVec3),
    reference_lux: f64,
}

impl SunOnGround {
    /// What the point receives from the ground, single-instant.
    fn single_instant_lux(&self) -> f64 {
        let daylight = Daylight::new(self.faint.clone(), Some(self.sun));
        ground_lux_at(&self.scene, &daylight, self.point.0, self.point.1)
    }

    /// What the point receives in that hour from annual coefficients (the
    /// sun's own reaches none of the cases' points).
    fn hourly_lux(&self) -> f64 {
        use skyband::annual::{Coefficients, HourLight};
        let light = HourLight {
            sky: Some(self.faint.clone()),
            sun: Some(self.sun),
        };
        let settings = skyband::Settings::default();
        let c = Coefficients::compute(&self.scene, &[self.point], &settings, &|_, _| {});
        c.hourly(&self.scene, std::slice::from_ref(&light), &|_| {})
            .total_lux[0] as f64
    }
}

/// A uniform sky too faint to matter beside the sun.
fn faint_sky() -> Sky {
    Sky::new(
        SkyModel::uniform(),
        Normalisation::ZenithLuminance(1e-3),
        None,
    )
    .unwrap()
}

/// A sun at `position` of 60,000 lx direct normal.
fn strong_sun(position: SunPosition) -> Sun {
    Sun {
        position,
        direct_normal_illuminance_lux: 60_000.0,
    }
}

/// A black room (CIE 171's 4 × 4 × 3 m box with a 2 × 1 m opening, sill
/// 1 m, in its south wall) under a high sun from the north: the box's
/// shadow covers the ground in front of the opening but for a strip, and
/// a ceiling point sees that strip through the opening. The sky is
/// negligible, so the point receives the sunlit ground alone: computed
/// here in closed form across (the x integral of 1/d⁴) and by
/// Gauss–Legendre along y, split where the shadow and the opening's
/// outline cross.
fn window_strip() -> SunOnGround {
    let mut b = Scene::builder();
    b.ground_reflectance(0.2);
    common::room_5_11(&mut b, [1.0, 3.0, 1.0, 2.0]);
    let scene = b.build().unwrap();
    let position = SunPosition::new(65.0, 353.0);
    let sun = strong_sun(position);
    let faint = faint_sky();
    // The ground point (x, y, 0) is seen through the opening (x 1–3, z 1–2
    // in the plane y = 0) for y ∈ [−1.5, −0.375] and |x − 2| ≤ t with
    // t = (0.75 − y) / 0.75; the box's shadow is the hull of its footprint
    // and its top cast along the sun, offset (sx, sy).
    let d = position.direction();
    let (sx, sy) = (-3.0 * d.x / d.z, -3.0 * d.y / d.z);
    let lum = 0.2 * sun.horizontal_illuminance_lux() / PI;
    let row = |y: f64| {
        let t = (0.75 - y) / 0.75;
        let (x0, x1) = (2.0 - t, 2.0 + t);
        let a2 = (y - 0.75).powi(2) + 9.0;
        let mut seen = inverse_square_squared(a2, x0 - 2.0, x1 - 2.0);
        if y > sy {
            // Shadowed between the west wall's shadow, slanting from the
            // box's corner (0, 0) to the top corner's (sx, sy), and the
            // east one, x = 4 + sx (the top's east edge cast along the sun).
            let (s0, s1) = (y / sy * sx, 4.0 + sx);
            let (c0, c1) = (s0.max(x0), s1.min(x1));
            if c1 > c0 {
                seen -= inverse_square_squared(a2, c0 - 2.0, c1 - 2.0);
            }
        }
        lum * 9.0 * seen
    };
    let (nodes, weights) = gauss_legendre(64);
    let mut reference_lux = 0.0;
    for (lo, hi) in [(-1.5, sy), (sy, -0.375)] {
        for (t, w) in nodes.iter().zip(&weights) {
            reference_lux += 0.5 * (hi - lo) * w * row(0.5 * (lo + hi) + 0.5 * (hi - lo) * t);
        }
    }
    SunOnGround {
        scene,
        sun,
        faint,
        point: (DVec3::new(2.0, 0.75, 3.0), -DVec3::Z),
        reference_lux,
    }
}

#[test]
fn sunlit_ground_seen_through_a_window_matches_a_quadrature() {
    let case = window_strip();
    let got = case.single_instant_lux();
    let reference = case.reference_lux;
    let daylight = Daylight::new(case.faint.clone(), Some(case.sun));
    let (p, n) = case.point;
    let plane = Evaluator::new(&case.scene, &daylight)
        .illuminance(p, n)
        .ground_lux;
    assert!(reference < 0.3 * plane, "the box's shadow matters");
    // The target of docs/validation.md with sun: 2 %.
    assert_close("through the window", got, reference, 0.02);
}

/// The same hour from annual coefficients: the sunlit strip a sensor sees
/// is placed by the hourly product's parts of the ground's cells, the
/// sensor's samples spread over their patches (docs/annual.md, "The lit
/// ground"). Measured 0.73 % low; 1.2 % with 8 × 8 sub-cells by shadow
/// rays and the samples' patches 4 × 4 points, 2.0 % with finer parts and
/// patches but the gather row's bilinear sun taken at the samples' points.
#[test]
fn the_hourly_product_sees_the_sunlit_strip_too() {
    let case = window_strip();
    assert_close(
        "hourly product",
        case.hourly_lux(),
        case.reference_lux,
        0.01,
    );
}

fn ground_lux_at(scene: &Scene, daylight: &Daylight, p: DVec3, n: DVec3) -> f64 {
    let rad = solve(scene, daylight, GroundModel::Lit);
    Evaluator::new(scene, daylight)
        .with_interreflection(Some(&rad))
        .illuminance(p, n)
        .ground_lux
}

/// The configuration factor from a horizontal point to a parallel
/// rectangle a × b above it at height c, the point under one corner.
fn corner_rectangle_factor(a: f64, b: f64, c: f64) -> f64 {
    let (x, y) = (a / c, b / c);
    let (sx, sy) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
    (x / sx * (y / sx).atan() + y / sy * (x / sy).atan()) / (2.0 * PI)
}

/// A closed courtyard: black walls 6 m high around a 10 × 10 m square of
/// ground, under a uniform sky. The ground at (x, y) sees the sky through
/// the open square above (four corner rectangles), so its luminance is
/// ρ_g L F(x, y); a point 2 m up looking down sees only that ground (and the
/// black walls): a 2-D integral done here by Gauss–Legendre. Nothing of the
/// bright ground outside may leak in.
#[test]
fn a_closed_courtyard_ground_sees_only_its_own_sky() {
    const HALF: f64 = 5.0;
    const HEIGHT: f64 = 6.0;
    let mut b = Scene::builder();
    let black = b.material(Material::opaque("black", 0.0));
    for (lo, hi) in [
        (
            DVec3::new(-HALF, -HALF, 0.0),
            DVec3::new(HALF, -HALF, HEIGHT),
        ),
        (DVec3::new(-HALF, HALF, 0.0), DVec3::new(HALF, HALF, HEIGHT)),
        (
            DVec3::new(-HALF, -HALF, 0.0),
            DVec3::new(-HALF, HALF, HEIGHT),
        ),
        (DVec3::new(HALF, -HALF, 0.0), DVec3::new(HALF, HALF, HEIGHT)),
    ] {
        common::rect(&mut b, lo, hi, black);
    }
    b.ground_reflectance(GROUND_RHO);
    let scene = b.build().unwrap();
    let daylight = Daylight::new(uniform_sky(), None);
    let sky_seen = |x: f64, y: f64| {
        let (a0, a1, b0, b1) = (x + HALF, HALF - x, y + HALF, HALF - y);
        [(a0, b0), (a0, b1), (a1, b0), (a1, b1)]
            .iter()
            .map(|&(a, b)| corner_rectangle_factor(a, b, HEIGHT))
            .sum::<f64>()
    };
    let (nodes, weights) = gauss_legendre(48);
    for (px, py, h) in [(0.5, 0.3, 2.0), (3.5, -4.0, 0.5), (4.8, 4.8, 1.0)] {
        // Split at the point's foot, where 1/d⁴ peaks.
        let mut reference = 0.0;
        for (x0, x1) in [(-HALF, px), (px, HALF)] {
            for (y0, y1) in [(-HALF, py), (py, HALF)] {
                for (tx, wx) in nodes.iter().zip(&weights) {
                    let x = 0.5 * (x0 + x1) + 0.5 * (x1 - x0) * tx;
                    for (ty, wy) in nodes.iter().zip(&weights) {
                        let y = 0.5 * (y0 + y1) + 0.5 * (y1 - y0) * ty;
                        let d2 = (x - px).powi(2) + (y - py).powi(2) + h * h;
                        let lum = GROUND_RHO * SKY_LUMINANCE * sky_seen(x, y);
                        reference +=
                            0.25 * (x1 - x0) * (y1 - y0) * wx * wy * lum * h * h / (d2 * d2);
                    }
                }
            }
        }
        let got = ground_lux_at(&scene, &daylight, DVec3::new(px, py, h), -DVec3::Z);
        assert_close(&format!("({px}, {py}, {h})"), got, reference, 0.01);
    }
}

/// The lit ground's solve and its shadow-edge splitting give the same bits
/// at any thread count.
#[test]
fn the_lit_ground_is_the_same_bits_at_any_thread_count() {
    let scene = wall();
    let sun = Sun {
        position: SunPosition::new(30.0, 250.0),
        direct_normal_illuminance_lux: 50_000.0,
    };
    let daylight = Daylight::new(uniform_sky(), Some(sun));
    let points: Vec<(DVec3, DVec3)> = (0..12)
        .map(|k| {
            (
                DVec3::new(0.0, -30.0 + 5.0 * k as f64, 0.3 + 0.3 * k as f64),
                DVec3::X,
            )
        })
        .collect();
    let run = |threads: usize| {
        common::on_threads(threads, || {
            let rad = solve(&scene, &daylight, GroundModel::Lit);
            let e = Evaluator::new(&scene, &daylight).with_interreflection(Some(&rad));
            let lux: Vec<u64> = e
                .illuminance_many(&points, &|_| {})
                .iter()
                .map(|i| i.total_lux.to_bits())
                .collect();
            let m: Vec<u64> = rad.exitance().iter().map(|x| x.to_bits()).collect();
            (m, lux)
        })
    };
    let one = run(1);
    assert!(one.0.iter().any(|&x| x != 0));
    assert_eq!(one, run(3));
}

/// A black plate 6 × 1 m held 3 m above the ground, its sun shadow a
/// 1 m strip, and two black poles 20 m high some 40 m away that make the
/// ground's cells 3.8 m across (half the default patch, a tenth of the
/// scene's diagonal): the strip lies inside cells whose corners can all be
/// in the sun. A point 1.5 m above
/// the ground facing down sees the ground alone (the plate is above its
/// horizon); the sky is negligible, so it receives ρ_g E_sun,h / π over the
/// sunlit ground, π times that over the whole plane less the strip's share,
/// ∫∫ h² / r⁴ dA (closed form across, Gauss–Legendre along). The poles'
/// shadows and their view from the point, 30 m off, are below 10⁻⁵ of it.
fn plate_shadow() -> SunOnGround {
    let mut b = Scene::builder();
    let black = b.material(Material::opaque("black", 0.0));
    let plate_z = 3.0;
    let (px, py) = ((-2.0, 4.0), (1.0, 2.0));
    common::rect(
        &mut b,
        DVec3::new(px.0, py.0, plate_z),
        DVec3::new(px.1, py.1, plate_z),
        black,
    );
    // Poles off both ends, so that the footprint's box (whose edges carry
    // grid lines) is not the plate's.
    for (x, y) in [(40.0, -15.0), (-30.0, 15.0)] {
        common::cuboid(
            &mut b,
            DVec3::new(x, y, 0.0),
            DVec3::new(x + 0.1, y + 0.1, 20.0),
            black,
        );
    }
    b.ground_reflectance(GROUND_RHO);
    let scene = b.build().unwrap();
    // The sun in the west: the shadow keeps the plate's width in y.
    let position = SunPosition::new(60.0, 270.0);
    let sun = strong_sun(position);
    let faint = faint_sky();
    let d = position.direction();
    let shift = -plate_z * d.x / d.z;
    let (x0, x1) = (px.0 + shift, px.1 + shift);
    let (p, h) = (DVec3::new(0.0, 1.5, 1.5), 1.5);
    let lum = GROUND_RHO * sun.horizontal_illuminance_lux() / PI;
    let (nodes, weights) = gauss_legendre(64);
    let strip: f64 = nodes
        .iter()
        .zip(&weights)
        .map(|(t, w)| {
            let y = 0.5 * (py.0 + py.1) + 0.5 * (py.1 - py.0) * t - p.y;
            0.5 * (py.1 - py.0) * w * inverse_square_squared(y * y + h * h, x0 - p.x, x1 - p.x)
        })
        .sum::<f64>()
        * h
        * h;
    assert!(strip > 0.1 * PI, "the strip matters: {}", strip / PI);
    SunOnGround {
        scene,
        sun,
        faint,
        point: (p, -DVec3::Z),
        reference_lux: lum * (PI - strip),
    }
}

#[test]
fn a_shadow_inside_a_ground_cell_is_not_lost() {
    let case = plate_shadow();
    let got = case.single_instant_lux();
    // The target of docs/validation.md with sun: 2 %.
    assert_close("under the plate's shadow", got, case.reference_lux, 0.02);
}

/// The same hour from annual coefficients: the hourly product's sub-cells
/// find the shadow between the cell's corners too.
#[test]
fn the_hourly_product_finds_the_shadow_inside_a_cell() {
    let case = plate_shadow();
    let got = case.hourly_lux();
    assert_close(
        "hourly, under the plate's shadow",
        got,
        case.reference_lux,
        0.02,
    );
}
