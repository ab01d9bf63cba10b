//! The Perez sky against the published formulas re-implemented here by
//! brute force (their coefficient tables kept as the text of the published
//! tables, parsed in the test), against computed test vectors, and against
//! an independent hemisphere quadrature.

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use glam::DVec3;
use skyband::sky::perez_efficacy::precipitable_water_cm;
use skyband::sky::{Perez, PerezInput, SkyError, SkyModel};
use skyband::sun::SunPosition;

/// Perez, Seals & Michalsky 1993 Table 1 with its erratum, as printed:
/// bin | a1..a4 | b1..b4 | c1..c4 | d1..d4 | e1..e4.
const LUMINANCE_TABLE: &str = "
| 1 | 1.3525 −0.2576 −0.2690 −1.4366 | −0.7670 0.0007 1.2734 −0.1233 | 2.8000 0.6004 1.2375 1.0000 | 1.8734 0.6297 0.9738 0.2809 | 0.0356 −0.1246 −0.5718 0.9938 |
| 2 | −1.2219 −0.7730 1.4148 1.1016 | −0.2054 0.0367 −3.9128 0.9156 | 6.9750 0.1774 6.4477 −0.1239 | −1.5798 −0.5081 −1.7812 0.1080 | 0.2624 0.0672 −0.2190 −0.4285 |
| 3 | −1.1000 −0.2515 0.8952 0.0156 | 0.2782 −0.1812 −4.5000 1.1766 | 24.7219 −13.0812 −37.7000 34.8438 | −5.0000 1.5218 3.9229 −2.6204 | −0.0156 0.1597 0.4199 −0.5562 |
| 4 | −0.5484 −0.6654 −0.2672 0.7117 | 0.7234 −0.6219 −5.6812 2.6297 | 33.3389 −18.3000 −62.2500 52.0781 | −3.5000 0.0016 1.1477 0.1062 | 0.4659 −0.3296 −0.0876 −0.0329 |
| 5 | −0.6000 −0.3566 −2.5000 2.3250 | 0.2937 0.0496 −5.6812 1.8415 | 21.0000 −4.7656 −21.5906 7.2492 | −3.5000 −0.1554 1.4062 0.3988 | 0.0032 0.0766 −0.0656 −0.1294 |
| 6 | −1.0156 −0.3670 1.0078 1.4051 | 0.2875 −0.5328 −3.8500 3.3750 | 14.0000 −0.9999 −7.1406 7.5469 | −3.4000 −0.1078 −1.0750 1.5702 | −0.0672 0.4016 0.3017 −0.4844 |
| 7 | −1.0000 0.0211 0.5025 −0.5119 | −0.3000 0.1922 0.7023 −1.6317 | 19.0000 −5.0000 1.2438 −1.9094 | −4.0000 0.0250 0.3844 0.2656 | 1.0468 −0.3788 −2.4517 1.4656 |
| 8 | −1.0500 0.0289 0.4260 0.3590 | −0.3250 0.1156 0.7781 0.0025 | 31.0625 −14.5000 −46.1148 55.3750 | −7.2312 0.4050 13.3500 0.6234 | 1.5000 −0.6426 1.8564 0.5636 |
";

/// Perez et al. 1990 efficacy coefficients, as printed: bin | global a..d |
/// diffuse a..d | direct a..d.
const EFFICACY_TABLE: &str = "
| 1 | 96.63, −0.47, 11.50, −9.16 | 97.24, −0.46, 12.00, −8.91 | 57.20, −4.55, −2.98, 117.12 |
| 2 | 107.54, 0.79, 1.79, −1.19 | 107.22, 1.15, 0.59, −3.95 | 98.99, −3.46, −1.21, 12.38 |
| 3 | 98.73, 0.70, 4.40, −6.95 | 104.97, 2.96, −5.53, −8.77 | 109.83, −4.90, −1.71, −8.81 |
| 4 | 92.72, 0.56, 8.36, −8.31 | 102.39, 5.59, −13.95, −13.90 | 110.34, −5.84, −1.99, −4.56 |
| 5 | 86.73, 0.98, 7.10, −10.94 | 100.71, 5.94, −22.75, −23.74 | 106.36, −3.97, −1.75, −6.16 |
| 6 | 88.34, 1.39, 6.06, −7.60 | 106.42, 3.83, −36.15, −28.83 | 107.19, −1.25, −1.51, −26.73 |
| 7 | 78.63, 1.47, 4.93, −11.37 | 141.88, 1.90, −53.24, −14.03 | 105.75, 0.77, −1.26, −34.44 |
| 8 | 99.65, 1.86, −4.46, −3.15 | 152.23, 0.35, −45.27, −7.98 | 101.18, 1.58, −1.10, −8.29 |
";

fn numbers(cell: &str) -> Vec<f64> {
    cell.replace('\u{2212}', "-")
        .split([' ', ','])
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().unwrap())
        .collect()
}

/// rows[bin-1][group] = coefficients.
fn table(text: &str) -> Vec<Vec<Vec<f64>>> {
    text.lines()
        .filter(|l| l.starts_with('|'))
        .map(|l| {
            l.split('|')
                .map(str::trim)
                .filter(|c| !c.is_empty())
                .skip(1)
                .map(numbers)
                .collect()
        })
        .collect()
}

/// The model written out from the formulas (no code shared with the engine).
struct Reference {
    z: f64,
    eps: f64,
    delta: f64,
    bin: usize,
    abcde: [f64; 5],
    sun: DVec3,
    kd: f64,
    kb: f64,
}

impl Reference {
    fn new(dni: f64, dhi: f64, sun_alt_deg: f64, sun_az_deg: f64, doy: f64, w_cm: f64) -> Self {
        let z = (90.0 - sun_alt_deg).to_radians();
        let zdeg = 90.0 - sun_alt_deg;
        let m = 1.0 / (z.cos() + 0.15 * (93.885 - zdeg).powf(-1.253));
        let g = 2.0 * PI * (doy - 1.0) / 365.0;
        let e0 = 1.00011
            + 0.034221 * g.cos()
            + 0.00128 * g.sin()
            + 0.000719 * (2.0 * g).cos()
            + 0.000077 * (2.0 * g).sin();
        let eps = (((dhi + dni) / dhi + 1.041 * z.powi(3)) / (1.0 + 1.041 * z.powi(3))).min(11.9);
        let delta = (dhi * m / (1367.0 * e0)).clamp(0.01, 0.6);
        let bounds = [1.065, 1.23, 1.5, 1.95, 2.8, 4.5, 6.2];
        let bin = 1 + bounds.iter().filter(|&&b| eps >= b).count();
        let t = &table(LUMINANCE_TABLE)[bin - 1];
        let dl = if eps > 1.065 && eps < 2.8 {
            delta.max(0.2)
        } else {
            delta
        };
        let lin = |k: &Vec<f64>| k[0] + k[1] * z + dl * (k[2] + k[3] * z);
        let mut p = [lin(&t[0]), lin(&t[1]), lin(&t[2]), lin(&t[3]), lin(&t[4])];
        if bin == 1 {
            p[2] = (dl * (t[2][0] + t[2][1] * z)).powf(t[2][2]).exp() - t[2][3];
            p[3] = -(dl * (t[3][0] + t[3][1] * z)).exp() + t[3][2] + dl * t[3][3];
        }
        let e = &table(EFFICACY_TABLE)[bin - 1];
        let kd = e[1][0] + e[1][1] * w_cm + e[1][2] * z.cos() + e[1][3] * delta.ln();
        let kb = (e[2][0] + e[2][1] * w_cm + e[2][2] * (5.73 * z - 5.0).exp() + e[2][3] * delta)
            .max(0.0);
        Reference {
            z,
            eps,
            delta,
            bin,
            abcde: p,
            sun: SunPosition::new(sun_alt_deg, sun_az_deg).direction(),
            kd,
            kb,
        }
    }

    /// lv at unit direction `d` (acos for the angles: plain, not clever).
    fn lv(&self, d: DVec3) -> f64 {
        let [a, b, c, dd, e] = self.abcde;
        let zeta = d.z.clamp(-1.0, 1.0).acos();
        let gamma = d.dot(self.sun).clamp(-1.0, 1.0).acos();
        ((1.0 + a * (b / zeta.cos().max(0.01)).exp())
            * (1.0 + c * (dd * gamma).exp() + e * gamma.cos().powi(2)))
        .max(0.0)
    }

    fn lv_zenith(&self) -> f64 {
        self.lv(DVec3::Z)
    }
}

/// ∫ f(ω) cos ζ dω over the hemisphere by a product Gauss–Legendre rule in
/// (ζ, φ − φs), with panel edges at the sun's zenith angle and azimuth and
/// graded towards the sun: independent of the engine's sun-centred rule.
fn hemisphere_integral(sun_zenith: f64, sun_az_rad: f64, f: impl Fn(DVec3) -> f64) -> f64 {
    let gl = gauss(10);
    let graded = |lo: f64, hi: f64, at_lo: bool, n: usize| -> Vec<(f64, f64)> {
        // n panels, geometric towards the sun end.
        let mut edges = vec![0.0];
        let mut w = 1.0;
        let mut total = 0.0;
        let mut widths = Vec::new();
        for _ in 0..n {
            widths.push(w);
            total += w;
            w *= 1.35;
        }
        let mut x = 0.0;
        for wi in &widths {
            x += wi / total;
            edges.push(x);
        }
        edges
            .windows(2)
            .map(|e| {
                if at_lo {
                    (lo + (hi - lo) * e[0], lo + (hi - lo) * e[1])
                } else {
                    (hi - (hi - lo) * e[1], hi - (hi - lo) * e[0])
                }
            })
            .collect()
    };
    let mut zeta_panels = Vec::new();
    if sun_zenith > 1e-9 {
        zeta_panels.extend(graded(0.0, sun_zenith, false, 30));
    }
    if sun_zenith < FRAC_PI_2 - 1e-9 {
        zeta_panels.extend(graded(sun_zenith, FRAC_PI_2, true, 30));
    }
    // Towards the horizon: extra panels where cos ζ is small.
    let mut phi_panels = graded(0.0, PI, true, 40);
    phi_panels.extend(graded(PI, 2.0 * PI, false, 40));
    let mut sum = 0.0;
    for &(z0, z1) in &zeta_panels {
        for (xz, wz) in gl.iter() {
            let zeta = 0.5 * (z0 + z1) + 0.5 * (z1 - z0) * xz;
            let wzeta = 0.5 * (z1 - z0) * wz;
            let (s, c) = zeta.sin_cos();
            for &(p0, p1) in &phi_panels {
                for (xp, wp) in gl.iter() {
                    let phi = sun_az_rad + 0.5 * (p0 + p1) + 0.5 * (p1 - p0) * xp;
                    let wphi = 0.5 * (p1 - p0) * wp;
                    let d = DVec3::new(phi.sin() * s, phi.cos() * s, c);
                    sum += wzeta * wphi * f(d) * c * s;
                }
            }
        }
    }
    sum
}

/// Gauss–Legendre nodes and weights on [−1, 1] (the tests' own rule).
fn gauss(n: usize) -> Vec<(f64, f64)> {
    let (x, w) = common::quadrature::gauss_legendre(n);
    x.into_iter().zip(w).collect()
}

fn perez(dni: f64, dhi: f64, alt: f64, az: f64, doy: u16, dew: Option<f64>) -> Perez {
    Perez::new(
        SunPosition::new(alt, az),
        doy,
        PerezInput::Irradiance {
            direct_normal_w_m2: dni,
            diffuse_horizontal_w_m2: dhi,
        },
        dew,
    )
    .unwrap()
}

/// DNI, DHI, Z, J, m, E0, ε, Δ, bin, [a..e], ∫lv cos ζ dω, Dv/Lz.
type Vector = (
    f64,
    f64,
    f64,
    u16,
    f64,
    f64,
    f64,
    f64,
    usize,
    [f64; 5],
    f64,
    f64,
);

/// The computed test vectors: DNI, DHI, Z, J → m, E0, ε, Δ, bin, a..e,
/// ∫lv cos ζ dω, Dv/Lz (printed to 4–5 decimals).
#[test]
fn computed_test_vectors() {
    #[rustfmt::skip]
    let vectors: [Vector; 3] = [
        (0.0, 100.0, 60.0, 172, 1.9928, 0.96744, 1.0000, 0.1507, 1,
         [0.8155, -0.5938, 0.5553, -0.4486, -0.0242], 5.4966, 2.8260),
        (200.0, 200.0, 45.0, 80, 1.4119, 1.00790, 1.6647, 0.2050, 4,
         [-1.0112, -0.5061, 14.5908, -3.2464, 0.1838], 4.2539, 4.8828),
        (800.0, 100.0, 30.0, 172, 1.1536, 0.96744, 7.9600, 0.0872, 8,
         [-0.9813, -0.1965, 21.9769, -5.8262, 1.3512], 2.1694, 3.6669),
    ];
    for (dni, dhi, z, j, m, e0, eps, delta, bin, abcde, integral, dv_lz) in vectors {
        let p = perez(dni, dhi, 90.0 - z, 135.0, j, None);
        let c = p.conditions();
        let half = |digits: i32| 0.5 * 10f64.powi(-digits) + 1e-12;
        assert!((c.air_mass - m).abs() <= half(4), "m {}", c.air_mass);
        assert!(
            (c.eccentricity - e0).abs() <= half(5),
            "E0 {}",
            c.eccentricity
        );
        assert!((c.clearness - eps).abs() <= half(4), "ε {}", c.clearness);
        assert!(
            (c.brightness - delta).abs() <= half(4),
            "Δ {}",
            c.brightness
        );
        assert_eq!(c.bin, bin);
        let q = p.parameters();
        for (got, want) in [q.a, q.b, q.c, q.d, q.e].into_iter().zip(abcde) {
            assert!(
                (got - want).abs() <= half(4),
                "{got} vs {want} (vector {dni}, {dhi})"
            );
        }
        let got_integral = p.horizontal_factor() * p.reference_value();
        assert!(
            (got_integral - integral).abs() <= half(4),
            "∫ {got_integral} vs {integral}"
        );
        assert!(
            (p.horizontal_factor() - dv_lz).abs() <= half(4),
            "Dv/Lz {}",
            p.horizontal_factor()
        );
    }
}

#[test]
fn unobstructed_horizontal_illuminance_is_the_diffuse_illuminance() {
    // Skies across the bins, low and high suns; E_h of the Sky is the
    // efficacy model's Dv, and an independent quadrature of the sky's
    // luminance gives the same to 1e-6.
    for (dni, dhi, alt, az, doy, dew) in [
        (0.0, 100.0, 30.0, 135.0, 172, None),
        (200.0, 200.0, 45.0, 200.0, 80, Some(5.0)),
        (800.0, 100.0, 60.0, 180.0, 172, Some(15.0)),
        (850.0, 60.0, 8.0, 100.0, 355, None),
        (420.0, 180.0, 20.0, 250.0, 30, Some(-10.0)),
        (650.0, 90.0, 88.5, 10.0, 172, None),
        (30.0, 420.0, 70.0, 190.0, 200, Some(20.0)),
    ] {
        let p = perez(dni, dhi, alt, az, doy, dew);
        let dv = p.diffuse_horizontal_illuminance_lux();
        let sky = p.clone().sky().unwrap();
        assert!((sky.horizontal_illuminance_lux() / dv - 1.0).abs() < 1e-12);
        let zs = (90.0 - alt).to_radians();
        let e_h = hemisphere_integral(zs, az.to_radians(), |d| sky.luminance_cd_m2(d));
        assert!(
            (e_h / dv - 1.0).abs() < 1e-6,
            "{dni} {dhi} at {alt}°: quadrature {e_h} vs Dv {dv} ({:e})",
            e_h / dv - 1.0
        );
        // The sky's luminance at the zenith is Dv / (Dv/Lz).
        assert!((sky.zenith_luminance_cd_m2() - dv / p.horizontal_factor()).abs() < 1e-9 * dv);
    }
}

#[test]
fn luminance_in_fixed_directions_matches_the_formulas() {
    let cases = [
        (0.0, 100.0, 30.0, 135.0, 172u16),
        (200.0, 200.0, 45.0, 200.0, 80),
        (800.0, 100.0, 60.0, 180.0, 172),
        (500.0, 150.0, 15.0, 90.0, 10),
        (100.0, 250.0, 50.0, 300.0, 250),
        (900.0, 40.0, 35.0, 160.0, 120),
    ];
    let dirs: Vec<DVec3> = [
        (90.0, 0.0),
        (60.0, 10.0),
        (45.0, 180.0),
        (30.0, 135.0),
        (10.0, 270.0),
        (2.0, 45.0),
        (0.3, 200.0),
        (75.0, 300.0),
    ]
    .iter()
    .map(|&(alt, az)| SunPosition::new(alt, az).direction())
    .collect();
    for (dni, dhi, alt, az, doy) in cases {
        let p = perez(dni, dhi, alt, az, doy, None);
        let r = Reference::new(dni, dhi, alt, az, f64::from(doy), 2.0);
        assert_eq!(p.conditions().bin, r.bin);
        assert!((p.conditions().clearness - r.eps).abs() < 1e-12);
        assert!((p.conditions().brightness - r.delta).abs() < 1e-12);
        assert!((p.conditions().sun_zenith_rad - r.z).abs() < 1e-12);
        let model = SkyModel::Perez(p.clone());
        let mut more = dirs.clone();
        // Next to the sun.
        more.push(SunPosition::new(alt + 0.5, az + 0.3).direction());
        for d in more {
            let want = r.lv(d) / r.lv_zenith();
            let got = model.relative_luminance(d);
            assert!(
                (got - want).abs() <= 1e-9 * want.max(1.0),
                "{got} vs {want} at {d}"
            );
        }
        assert_eq!(model.relative_luminance(DVec3::Z), 1.0);
        // Efficacies and illuminances.
        let c = p.conditions();
        assert!((c.diffuse_efficacy_lm_w - r.kd).abs() < 1e-9);
        assert!((c.direct_efficacy_lm_w - r.kb).abs() < 1e-9);
        assert!((p.diffuse_horizontal_illuminance_lux() - dhi * r.kd).abs() < 1e-6);
        assert!((p.direct_normal_illuminance_lux() - dni * r.kb).abs() < 1e-6);
    }
}

#[test]
fn dew_point_sets_the_precipitable_water_of_the_efficacy() {
    // W = exp(0.07·T − 0.075): T = 11 °C → 2.00371 cm, T = 25 °C → 5.33880 cm.
    assert!((precipitable_water_cm(25.0) - (1.75f64 - 0.075).exp()).abs() < 1e-12);
    assert!((precipitable_water_cm(25.0) - 5.338_80).abs() < 1e-5);
    let dry = perez(600.0, 120.0, 40.0, 180.0, 150, None);
    let wet = perez(600.0, 120.0, 40.0, 180.0, 150, Some(25.0));
    assert_eq!(dry.conditions().precipitable_water_cm, 2.0);
    let w = wet.conditions().precipitable_water_cm;
    assert!((w - 5.338_80).abs() < 1e-5);
    // Bin 7 at Δ, Z of this sky: K_d = a + bW + c cos Z + d ln Δ, so the
    // diffuse illuminances differ by D · b · ΔW exactly (b = 1.90).
    assert_eq!(dry.conditions().bin, wet.conditions().bin);
    let r = Reference::new(600.0, 120.0, 40.0, 180.0, 150.0, w);
    assert_eq!(r.bin, wet.conditions().bin);
    let b = table(EFFICACY_TABLE)[r.bin - 1][1][1];
    let diff = wet.diffuse_horizontal_illuminance_lux() - dry.diffuse_horizontal_illuminance_lux();
    assert!((diff - 120.0 * b * (w - 2.0)).abs() < 1e-6, "{diff}");
    // The distribution does not depend on W.
    assert_eq!(dry.parameters(), wet.parameters());
}

#[test]
fn illuminance_input_is_kept_and_the_iteration_is_gendaymtx_s() {
    let (iv, dv) = (70_000.0, 16_000.0);
    let (alt, az, doy) = (40.0, 170.0, 100u16);
    let p = Perez::new(
        SunPosition::new(alt, az),
        doy,
        PerezInput::Illuminance {
            direct_normal_lux: iv,
            diffuse_horizontal_lux: dv,
        },
        None,
    )
    .unwrap();
    assert_eq!(p.diffuse_horizontal_illuminance_lux(), dv);
    assert_eq!(p.direct_normal_illuminance_lux(), iv);
    assert!((p.clone().sky().unwrap().horizontal_illuminance_lux() / dv - 1.0).abs() < 1e-12);
    // Re-run the scheme with the reference model: start at lux·1367/127500,
    // update D = Dv/K_d, I = Iv/K_b at most 5 times until both move ≤ 10 W/m².
    let (mut d, mut i) = (dv * 1367.0 / 127_500.0, iv * 1367.0 / 127_500.0);
    let (mut td, mut ti) = (0.1, 0.1);
    let mut steps = 0;
    while ((d - td).abs() > 10.0 || (i - ti).abs() > 10.0) && steps < 5 {
        (td, ti) = (d, i);
        let r = Reference::new(i, d, alt, az, f64::from(doy), 2.0);
        (d, i) = (dv / r.kd, iv / r.kb);
        steps += 1;
    }
    assert!(steps >= 2, "{steps}");
    let c = p.conditions();
    assert!(
        (c.diffuse_horizontal_w_m2 - d).abs() < 1e-9,
        "{} vs {d}",
        c.diffuse_horizontal_w_m2
    );
    assert!((c.direct_normal_w_m2 - i).abs() < 1e-9);
    // Converged to the scheme's tolerance: Dv/K_d(final) is within 10 W/m².
    assert!((dv / c.diffuse_efficacy_lm_w - c.diffuse_horizontal_w_m2).abs() <= 10.0);
}

#[test]
fn limits_as_radiance_applies_them() {
    // Δ floor 0.2 in bins 2–5, distribution only: DNI 30, DHI 40 at Z = 30°
    // (ε = 1.65, bin 4, Δ = 0.035).
    let p = perez(30.0, 40.0, 60.0, 180.0, 172, None);
    let c = *p.conditions();
    assert!(
        c.clearness > 1.065 && c.clearness < 2.8 && c.brightness < 0.2,
        "{c:?}"
    );
    let r = Reference::new(30.0, 40.0, 60.0, 180.0, 172.0, 2.0);
    let q = p.parameters();
    assert!((q.a - r.abcde[0]).abs() < 1e-12 && (q.d - r.abcde[3]).abs() < 1e-12);
    let unfloored = skyband::sky::PerezParameters::for_bin(c.bin, c.sun_zenith_rad, c.brightness);
    assert!((unfloored.a - q.a).abs() > 1e-3);
    // … but the efficacy uses the real Δ.
    assert!((c.diffuse_efficacy_lm_w - r.kd).abs() < 1e-9);
    // Δ ≤ 0.6: a huge diffuse value at a low sun.
    let p = perez(0.0, 700.0, 5.0, 180.0, 1, None);
    assert_eq!(p.conditions().brightness, 0.6);
    // Δ ≥ 0.01.
    let p = perez(0.0, 1.0, 70.0, 180.0, 1, None);
    assert_eq!(p.conditions().brightness, 0.01);
    // ε ≤ 11.9.
    let p = perez(1000.0, 10.0, 60.0, 180.0, 172, None);
    assert_eq!(p.conditions().clearness, 11.9);
    assert_eq!(p.conditions().bin, 8);
    // Sun above 87°: the parameters use Z = 3°, the distribution the real sun.
    let p = perez(700.0, 100.0, 89.0, 30.0, 172, None);
    assert!((p.conditions().sun_zenith_rad - 3f64.to_radians()).abs() < 1e-15);
    assert_eq!(p.sun(), SunPosition::new(89.0, 30.0));
    // Sun below the horizon (twilight): Z = 90°, the distribution's sun on
    // the horizon, no direct sun reaches a horizontal plane.
    let p = perez(0.0, 20.0, -3.0, 250.0, 172, None);
    assert!((p.conditions().sun_zenith_rad - FRAC_PI_2).abs() < 1e-15);
    assert_eq!(p.sun(), SunPosition::new(0.0, 250.0));
    assert_eq!(p.given_sun(), SunPosition::new(-3.0, 250.0));
    assert_eq!(p.direct_sun().horizontal_illuminance_lux(), 0.0);
    let sky = p.sky().unwrap();
    assert!(sky.horizontal_illuminance_lux() > 0.0);
}

#[test]
fn every_condition_in_the_limits_gives_a_sky() {
    let (mut fallbacks, mut below_one) = (0, 0);
    for bin_eps in [1.0, 1.1, 1.3, 1.7, 2.3, 3.5, 5.0, 8.0] {
        for alt in [0.0, 1.0, 5.0, 15.0, 30.0, 45.0, 60.0, 75.0, 87.0, 90.0] {
            for dhi in [1.0, 20.0, 60.0, 120.0, 250.0, 500.0, 800.0] {
                // Choose DNI for the clearness: ε = ((D + I)/D + κZ³)/(1 + κZ³).
                let z = (90.0f64 - alt).clamp(3.0, 90.0).to_radians();
                let kz3 = 1.041 * z.powi(3);
                let dni = ((bin_eps * (1.0 + kz3) - kz3) - 1.0) * dhi;
                let dni = dni.clamp(0.0, 1300.0);
                let p = Perez::new(
                    SunPosition::new(alt, 180.0),
                    172,
                    PerezInput::Irradiance {
                        direct_normal_w_m2: dni,
                        diffuse_horizontal_w_m2: dhi,
                    },
                    None,
                );
                let p = p.unwrap_or_else(|e| panic!("ε {bin_eps} alt {alt} D {dhi}: {e}"));
                let f = p.horizontal_factor();
                assert!(f.is_finite() && f > 0.0, "{f}");
                fallbacks += usize::from(p.is_uniform_fallback());
                below_one +=
                    usize::from(SkyModel::Perez(p.clone()).relative_luminance(DVec3::Z) < 1.0);
                // E_h is the diffuse illuminance whatever the case.
                let dv = p.diffuse_horizontal_illuminance_lux();
                let sky = p.sky().unwrap();
                assert!((sky.horizontal_illuminance_lux() / dv - 1.0).abs() < 1e-12);
            }
        }
    }
    // The corners of the table the limits leave in: dark models (uniform
    // fallback) and models dark at the zenith occur, and still give skies.
    assert!(fallbacks > 0 && below_one > 0, "{fallbacks} {below_one}");
}

#[test]
fn bad_inputs_are_errors() {
    let sun = SunPosition::new(30.0, 180.0);
    let w = |dni: f64, dhi: f64| PerezInput::Irradiance {
        direct_normal_w_m2: dni,
        diffuse_horizontal_w_m2: dhi,
    };
    for (input, day, dew, what) in [
        (w(100.0, 0.0), 100, None, "diffuse horizontal irradiance"),
        (
            w(100.0, f64::NAN),
            100,
            None,
            "diffuse horizontal irradiance",
        ),
        (w(-1.0, 50.0), 100, None, "direct normal irradiance"),
        (w(1500.0, 50.0), 100, None, "direct normal irradiance"),
        (w(100.0, 50.0), 0, None, "day of year"),
        (w(100.0, 50.0), 367, None, "day of year"),
        (w(100.0, 50.0), 100, Some(99.9), "dew point"),
        (
            PerezInput::Illuminance {
                direct_normal_lux: 200_000.0,
                diffuse_horizontal_lux: 10_000.0,
            },
            100,
            None,
            "direct normal illuminance",
        ),
    ] {
        let e = Perez::new(sun, day, input, dew).unwrap_err();
        assert!(matches!(e, SkyError::PerezInput { .. }), "{e:?}");
        assert!(e.to_string().contains(what), "{e}");
    }
    let e = Perez::new(SunPosition::new(f64::NAN, 0.0), 100, w(1.0, 1.0), None).unwrap_err();
    assert!(matches!(e, SkyError::InvalidSun { .. }));
}

/// A ring of directions at one altitude (the annual sky grid's fast path)
/// gets the same luminance, bit for bit, as each direction on its own, for
/// Perez skies from overcast to clear and for every other model, at rings
/// from the horizon limit to the zenith and suns on and off the grid's
/// azimuths.
#[test]
fn a_ring_of_directions_has_the_luminance_of_each_alone() {
    use skyband::sky::{Normalisation, Sky};
    let sun = SunPosition::new(33.0, 147.3);
    let mut models: Vec<SkyModel> = [(0.0, 120.0), (300.0, 200.0), (850.0, 90.0), (0.0, 0.5)]
        .iter()
        .map(|&(dni, dhi)| SkyModel::Perez(perez(dni, dhi, 33.0, 147.3, 190, Some(9.0))))
        .collect();
    models.extend([
        SkyModel::uniform(),
        SkyModel::cie_overcast(),
        SkyModel::cie_clear(sun),
    ]);
    models.extend((1..=16).map(|t| SkyModel::cie_general(t, sun).unwrap()));
    for model in models {
        let sky = Sky::new(model, Normalisation::ZenithLuminance(4000.0), Some(sun)).unwrap();
        for alt_deg in [1e-7, 0.5, 5.5, 33.0, 61.0, 89.0, 90.0] {
            let (s, c) = f64::to_radians(alt_deg).sin_cos();
            let ring: Vec<DVec3> = (0..180)
                .map(|j| {
                    let az = f64::to_radians(2.0 * j as f64 + 0.3 * (alt_deg > 30.0) as u8 as f64);
                    DVec3::new(c * az.sin(), c * az.cos(), s)
                })
                .collect();
            let mut values = vec![f64::NAN; ring.len()];
            sky.ring_luminance_cd_m2(&ring, &mut values);
            for (d, v) in ring.iter().zip(&values) {
                let alone = sky.luminance_cd_m2(*d);
                assert_eq!(
                    v.to_bits(),
                    alone.to_bits(),
                    "{} at {d}",
                    sky.model().name()
                );
            }
        }
    }
}
