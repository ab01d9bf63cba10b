//! Solids that run through each other (balcony slabs through the fins of a
//! façade, as in the paper's fig. 8 building): their segments cross within
//! a sample plane, and the surface seen changes at the crossing, between
//! two segment ends. The kernel's light from the surfaces seen, under a
//! luminance that differs from triangle to triangle, against an
//! independent estimate by ray casting (docs/method.md, "Visibility along a
//! sample plane").

mod common;

use glam::DVec3;
use skyband::bands::{BandSettings, SurfaceLuminance};
use skyband::geometry::Material;
use skyband::sky::{Normalisation, Sky, SkyModel};
use skyband::{Evaluator, Scene};

/// A luminance per triangle: the slab's triangles (those wholly between
/// z = 3 and 3.2) ten times the rest, so that seeing a fin where the slab
/// is, or the reverse, shows.
struct ByTriangle;

impl SurfaceLuminance for ByTriangle {
    fn luminance_cd_m2(&self, scene: &Scene, t: u32, _: DVec3, _: DVec3, _: Option<f64>) -> f64 {
        let v = scene.triangles()[t as usize].vertices;
        if v.iter().all(|p| (3.0..=3.2).contains(&p.z)) {
            1000.0
        } else {
            50.0 + 10.0 * (t % 7) as f64
        }
    }
}

/// A wall (y ≥ 0) with fins 0.25 m wide every 1.9 m, 0.6 m deep, and a
/// slab 1.2 m deep at z = 3–3.2 running through them: all closed boxes.
fn facade() -> common::Lit {
    let sky = Sky::new(
        SkyModel::cie_overcast(),
        Normalisation::ZenithLuminance(1000.0),
        None,
    );
    let mut b = common::lit(sky.unwrap());
    b.ground_reflectance(0.2);
    let m = b.material(Material::opaque("concrete", 0.5));
    common::cuboid(
        &mut b,
        DVec3::new(-1.0, 0.0, 0.0),
        DVec3::new(11.0, 6.0, 9.0),
        m,
    );
    for k in 0..6 {
        let x = k as f64 * 1.9;
        common::cuboid(
            &mut b,
            DVec3::new(x, -0.6, 0.0),
            DVec3::new(x + 0.25, 0.0, 9.0),
            m,
        );
    }
    common::cuboid(
        &mut b,
        DVec3::new(-1.0, -1.2, 3.0),
        DVec3::new(11.0, 0.0, 3.2),
        m,
    );
    b.build().unwrap()
}

/// Strata per axis of the ray estimate.
const RAYS_PER_AXIS: usize = 1600;

/// E from the surfaces seen, π times the mean luminance over m × m
/// stratified cosine-weighted rays.
fn ray_cast(scene: &Scene, p: DVec3, n: DVec3, m: usize) -> f64 {
    let t1 = n
        .cross(if n.x.abs() < 0.6 { DVec3::X } else { DVec3::Y })
        .normalize();
    let t2 = n.cross(t1);
    let mut sum = 0.0;
    for i in 0..m {
        for j in 0..m {
            let (u1, u2) = ((i as f64 + 0.5) / m as f64, (j as f64 + 0.5) / m as f64);
            let (r, phi) = (u1.sqrt(), std::f64::consts::TAU * u2);
            let d = t1 * (r * phi.cos()) + t2 * (r * phi.sin()) + n * (1.0 - u1).sqrt();
            if let Some(h) = scene
                .bvh()
                .closest_hit(scene.triangles(), p, d, f64::INFINITY)
            {
                sum += ByTriangle.luminance_cd_m2(scene, h.triangle, p, d, None);
            }
        }
    }
    std::f64::consts::PI * sum / (m * m) as f64
}

#[test]
fn the_surface_seen_changes_where_solids_cross() {
    let lit = facade();
    // Points on the wall in the bays, just under and over the slab, and in
    // front of the façade.
    let points = [
        (DVec3::new(1.05, -0.01, 2.8), -DVec3::Y),
        (DVec3::new(4.4, -0.01, 2.5), -DVec3::Y),
        (DVec3::new(6.0, -0.01, 3.4), -DVec3::Y),
        (
            DVec3::new(2.5, -2.0, 1.5),
            DVec3::new(0.2, 1.0, 0.3).normalize(),
        ),
        (
            DVec3::new(8.0, -0.5, 2.9),
            DVec3::new(-0.6, 0.3, 0.74).normalize(),
        ),
    ];
    let rays: Vec<f64> = points
        .iter()
        .map(|&(p, n)| ray_cast(&lit.scene, p, n, RAYS_PER_AXIS))
        .collect();
    for culling in [false, true] {
        let bands = BandSettings {
            back_face_culling: culling,
            ..BandSettings::default()
        };
        let ev = Evaluator::new(&lit.scene, &lit.daylight)
            .with_bands(bands)
            .with_surfaces(Some(&ByTriangle));
        for (&(p, n), &rays) in points.iter().zip(&rays) {
            let kernel = ev.diffuse(p, n).surface_lux;
            // The ray estimate's own error: rays of a stratum on the wrong
            // side of an edge whose luminance steps by up to 1000 cd/m², of
            // order 1/RAYS_PER_AXIS (measured 1e-3 at the worst point with
            // 1,500 per axis, converging on the kernel's value).
            assert!(
                (kernel - rays).abs() <= 2e-3 * rays,
                "culling {culling}, {p}: kernel {kernel} against rays {rays}"
            );
        }
    }
}
