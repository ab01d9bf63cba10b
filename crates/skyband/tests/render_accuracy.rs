//! The rendered image against a reference built independently: at a sample
//! of pixels, the illuminance of the surface seen is integrated by brute
//! force over the hemisphere (stratified cosine-weighted directions, each
//! traced against the triangles by a ray–triangle test written here), with
//! the CIE overcast luminance written here too, the uniform ground below
//! the horizon (ρ_g E_h / π, docs/formulas.md §11) and surfaces black (no
//! interreflection). The renderer's pixels — band kernel, interpolation,
//! anti-aliasing — must agree within 1 % RMS over building and ground.

mod common;

use std::f64::consts::PI;

use glam::DVec3;
use skyband::geometry::Material;
use skyband::render::{render, Camera, Projection, RenderSettings};
use skyband::sky::{Normalisation, Sky, SkyModel};

const LZ: f64 = 5000.0;
const RHO_GROUND: f64 = 0.25;
/// Quadrature: cosine-weighted strata in sin²θ and φ.
const N_THETA: usize = 96;
const N_PHI: usize = 192;

fn boxes() -> Vec<(DVec3, DVec3, f64)> {
    vec![
        (DVec3::new(-2.5, -1.0, 0.0), DVec3::new(2.0, 1.0, 1.2), 0.7),
        (DVec3::new(-2.5, -1.0, 1.2), DVec3::new(-1.2, 1.0, 3.0), 0.7),
        (DVec3::new(-2.8, -1.4, 3.0), DVec3::new(1.0, 1.4, 3.3), 0.5),
        (DVec3::new(3.5, 2.0, 0.0), DVec3::new(6.0, 5.0, 4.0), 0.4),
    ]
}

/// Nearest hit (t, triangle index) of a ray, by testing every triangle
/// (Möller & Trumbore 1997).
fn hit(tris: &[[DVec3; 3]], o: DVec3, d: DVec3) -> Option<(f64, usize)> {
    let mut best: Option<(f64, usize)> = None;
    for (i, [a, b, c]) in tris.iter().enumerate() {
        let (e1, e2) = (*b - *a, *c - *a);
        let p = d.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-14 {
            continue;
        }
        let s = o - *a;
        let u = s.dot(p) / det;
        if !(0.0..=1.0).contains(&u) {
            continue;
        }
        let q = s.cross(e1);
        let v = d.dot(q) / det;
        if v < 0.0 || u + v > 1.0 {
            continue;
        }
        let t = e2.dot(q) / det;
        if t > 1e-9 && best.is_none_or(|(bt, _)| t < bt) {
            best = Some((t, i));
        }
    }
    best
}

/// CIE traditional overcast sky, L = Lz (1 + 2 cos Z)/3 (docs/formulas.md §1.1).
fn overcast(d: DVec3) -> f64 {
    LZ * (1.0 + 2.0 * d.z) / 3.0
}

/// Brute-force illuminance at p with normal n.
fn reference_illuminance(tris: &[[DVec3; 3]], p: DVec3, n: DVec3) -> f64 {
    let e_h = 7.0 * PI / 9.0 * LZ;
    let ground = RHO_GROUND * e_h / PI;
    let helper = if n.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    let t1 = n.cross(helper).normalize();
    let t2 = n.cross(t1);
    let o = p + n * 1e-7;
    let mut sum = 0.0;
    for i in 0..N_THETA {
        let s2 = (i as f64 + 0.5) / N_THETA as f64;
        let (st, ct) = (s2.sqrt(), (1.0 - s2).sqrt());
        for j in 0..N_PHI {
            let phi = 2.0 * PI * (j as f64 + 0.5) / N_PHI as f64;
            let d = (t1 * phi.cos() + t2 * phi.sin()) * st + n * ct;
            if hit(tris, o, d).is_some() {
                continue;
            }
            sum += if d.z > 0.0 { overcast(d) } else { ground };
        }
    }
    PI * sum / (N_THETA * N_PHI) as f64
}

#[test]
fn overcast_exterior_within_one_percent_rms_of_brute_force() {
    let sky = Sky::new(
        SkyModel::cie_overcast(),
        Normalisation::ZenithLuminance(LZ),
        None,
    )
    .unwrap();
    let mut b = common::lit(sky);
    b.ground_reflectance(RHO_GROUND);
    let mut tris = Vec::new();
    let mut rho = Vec::new();
    for (lo, hi, r) in boxes() {
        let m = b.material(Material::opaque(format!("m{r}"), r));
        for t in common::box_triangles(lo, hi) {
            b.triangle(t, m);
            tris.push(t);
            rho.push(r);
        }
    }
    let scene = b.build().unwrap();
    let (w, h) = (120u32, 80u32);
    let cam = Camera::new(
        DVec3::new(8.0, -10.0, 5.5),
        DVec3::new(0.5, 0.5, 1.3),
        DVec3::Z,
        55.0,
        w,
        h,
        Projection::Perspective,
    )
    .unwrap();
    let out = render(
        &scene.evaluator(),
        &cam,
        &RenderSettings::default(),
        &|_, _| {},
    )
    .unwrap();

    // What each pixel centre sees (triangle index, or usize::MAX for the ground).
    const GROUND: usize = usize::MAX;
    let seen = |x: u32, y: u32| -> Option<(usize, DVec3, DVec3)> {
        let d = cam.ray(x as f64 + 0.5, y as f64 + 0.5)?;
        let tri = hit(&tris, cam.position, d);
        let tg = (d.z < 0.0).then(|| -cam.position.z / d.z);
        match (tri, tg) {
            (Some((t, i)), tg) if tg.is_none_or(|g| t < g) => {
                let [a, bb, c] = tris[i];
                let mut n = (bb - a).cross(c - a).normalize();
                if n.dot(d) > 0.0 {
                    n = -n;
                }
                Some((i, cam.position + d * t, n))
            }
            (_, Some(g)) => Some((GROUND, cam.position + d * g, DVec3::Z)),
            _ => None,
        }
    };
    // A regular sample of pixels whose whole 3 × 3 neighbourhood sees the
    // same plane (the centre sample is then the pixel's value).
    let plane_of = |i: usize| -> (i64, i64, i64, i64) {
        if i == GROUND {
            return (0, 0, 1, 0);
        }
        let [a, bb, c] = tris[i];
        let n = (bb - a).cross(c - a).normalize();
        let q = |v: f64| (v * 1e6).round() as i64;
        (q(n.x.abs()), q(n.y.abs()), q(n.z.abs()), q(n.dot(a).abs()))
    };
    let (mut se, mut n, mut worst) = (0.0, 0usize, 0.0f64);
    let (mut on_ground, mut on_building) = (0, 0);
    for y in (1..h - 1).step_by(5) {
        for x in (1..w - 1).step_by(5) {
            let Some((i, p, nrm)) = seen(x, y) else {
                continue;
            };
            let same = (-1..=1).all(|dy: i32| {
                (-1..=1).all(|dx: i32| {
                    seen((x as i32 + dx) as u32, (y as i32 + dy) as u32)
                        .is_some_and(|(j, _, _)| plane_of(j) == plane_of(i))
                })
            });
            if !same {
                continue;
            }
            let r = if i == GROUND { RHO_GROUND } else { rho[i] };
            let l_ref = r / PI * reference_illuminance(&tris, p, nrm);
            let l = out.image.luminance(x, y);
            let e = (l - l_ref) / l_ref;
            se += e * e;
            n += 1;
            worst = worst.max(e.abs());
            if i == GROUND {
                on_ground += 1;
            } else {
                on_building += 1;
            }
        }
    }
    let rms = (se / n as f64).sqrt();
    eprintln!(
        "{n} pixels ({on_building} building, {on_ground} ground): rms {rms:.5}, worst {worst:.4}; \
         {} kernel evaluations for {} pixels",
        out.stats.evaluations, out.stats.pixels
    );
    assert!(on_building >= 40 && on_ground >= 40);
    assert!(rms < 0.01, "rms {rms}");
}
