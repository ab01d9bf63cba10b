//! Seconds per image of `skyband render` (run: `cargo bench -p skyband --bench render`).
//!
//! A 480 × 320 anti-aliased image (default settings: 4 × 4 samples at edges,
//! interpolation tolerance 1 %) of the 1,008-triangle building exterior of
//! `examples/fig8` (read from its OBJ file), under the CIE overcast sky, and
//! under the CIE clear sky with direct sun. All cores (the rayon pool).
//!
//! Each image runs the band kernel at a few thousand points, so a run takes
//! as long as that many kernel evaluations on this scene (see the `kernel`
//! bench); criterion's flat sampling runs each image once per sample.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};
use glam::DVec3;
use skyband::geometry::Material;
use skyband::render::{render, Camera, Projection, RenderSettings};
use skyband::sky::{Normalisation, Sky, SkyModel};
use skyband::sun::{Sun, SunPosition};
use skyband::Scene;

/// The exterior of `examples/fig8` (84 boxes written by `make_building.py`).
const BUILDING_OBJ: &str = include_str!("../../../examples/fig8/building.obj");

/// Builds the scene from the OBJ text (only `v`, `f` with three indices and
/// `usemtl`, which is all `make_building.py` writes).
fn exterior(sky: Sky, sun: Option<Sun>) -> Scene {
    let mut b = Scene::builder(sky);
    b.ground_reflectance(0.25).sun(sun);
    let mut vertices = Vec::new();
    let mut materials = std::collections::BTreeMap::new();
    let mut current = None;
    for line in BUILDING_OBJ.lines() {
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let c: Vec<f64> = it.map(|s| s.parse().expect("number")).collect();
                vertices.push(DVec3::new(c[0], c[1], c[2]));
            }
            Some("usemtl") => {
                let name = it.next().expect("material name").to_owned();
                let rho = if name == "tree" { 0.2 } else { 0.55 };
                let id = *materials
                    .entry(name.clone())
                    .or_insert_with(|| b.material(Material::opaque(name, rho)));
                current = Some(id);
            }
            Some("f") => {
                let v: Vec<DVec3> = it
                    .map(|s| vertices[s.parse::<usize>().expect("index") - 1])
                    .collect();
                b.triangle([v[0], v[1], v[2]], current.expect("usemtl first"));
            }
            _ => {}
        }
    }
    b.build().expect("valid scene")
}

fn camera() -> Camera {
    Camera::new(
        DVec3::new(-22.0, -48.0, 10.0),
        DVec3::new(10.0, 4.0, 5.0),
        DVec3::Z,
        50.0,
        480,
        320,
        Projection::Perspective,
    )
    .expect("valid camera")
}

fn bench_render(c: &mut Criterion) {
    let sun = SunPosition::new(42.0, 200.0);
    let cases = [
        (
            "overcast",
            exterior(
                Sky::new(
                    SkyModel::cie_overcast(),
                    Normalisation::ZenithLuminance(6000.0),
                    None,
                )
                .expect("sky"),
                None,
            ),
        ),
        (
            "clear_with_sun",
            exterior(
                Sky::new(SkyModel::cie_clear(sun), Normalisation::SolarAltitude, None)
                    .expect("sky"),
                Some(Sun {
                    position: sun,
                    direct_normal_illuminance_lux: 80_000.0,
                }),
            ),
        ),
    ];
    let cam = camera();
    let mut g = c.benchmark_group("render_480x320_exterior_1008_triangles");
    g.sampling_mode(SamplingMode::Flat);
    g.sample_size(10);
    g.warm_up_time(Duration::from_millis(1));
    g.measurement_time(Duration::from_secs(60));
    for (name, scene) in &cases {
        assert_eq!(scene.triangles().len(), 1008);
        g.bench_function(*name, |bench| {
            bench.iter(|| {
                render(scene, &cam, &RenderSettings::default(), &|_, _| {}).expect("render")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench_render);
criterion_main!(benches);
