//! Images of plain surfaces are smooth without denoising: the paper's
//! fig. 9 office (`examples/fig9`), rendered at its 480 × 320 with the
//! default settings (interreflection, sun), shows its plain floor as a
//! smooth function of the pixel — each pixel against the median of its
//! 5 × 5 neighbours (docs/validation.md, "Smooth images").

use std::path::PathBuf;

use skyband::render::film::LUMINANCE_WEIGHTS;
use skyband::render::trace::{SurfaceKeys, Tracer};
use skyband_scene::{load_scene, render_view, RenderOptions};

/// Half the side of the neighbourhood (5 × 5).
const HALF: usize = 2;
/// The bounds on a pixel's relative departure from its neighbourhood's
/// median: its median over the floor, and its 90th percentile (sun-patch
/// edges, the genuine discontinuities of a plain floor, are among the last
/// tenth).
const MEDIAN_BOUND: f64 = 0.002;
const P90_BOUND: f64 = 0.01;

#[test]
fn the_fig9_floor_renders_smooth_with_the_defaults() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/fig9/scene.toml");
    let loaded = load_scene(&path).unwrap();
    let radiosity = loaded.solve_interreflection(&|_, _| {});
    assert!(radiosity.is_some(), "the example solves interreflection");
    let evaluator = loaded.evaluator(radiosity.as_ref());
    let view = render_view(&loaded, &RenderOptions::default()).unwrap();
    let out =
        skyband::render::render(&evaluator, &view.camera, &view.settings, &|_, _| {}).unwrap();

    // The floor's pixels: the centre ray meets a triangle of the floor.
    let scene = &loaded.scene;
    let floor = scene
        .materials()
        .iter()
        .position(|m| m.name == "floor")
        .expect("a floor material") as u32;
    let keys = SurfaceKeys::new(scene);
    let floor_keys: Vec<u32> = (0..scene.triangles().len())
        .filter(|&t| scene.triangles()[t].material == floor)
        .map(|t| keys.triangle_key[t])
        .collect();
    let tracer = Tracer::new(&evaluator, &keys);
    let cam = &view.camera;
    let (w, h) = (cam.width as usize, cam.height as usize);
    let on_floor: Vec<bool> = (0..w * h)
        .map(|k| {
            let (i, j) = (k % w, k / w);
            cam.ray(i as f64 + 0.5, j as f64 + 0.5)
                .is_some_and(|d| floor_keys.contains(&tracer.trace(cam.position, d).key))
        })
        .collect();
    let luminance: Vec<f64> = out
        .image
        .pixels
        .iter()
        .map(|p| (0..3).map(|c| LUMINANCE_WEIGHTS[c] * p[c] as f64).sum())
        .collect();

    let mut departures = Vec::new();
    for j in HALF..h - HALF {
        for i in HALF..w - HALF {
            let window: Vec<usize> = (j - HALF..=j + HALF)
                .flat_map(|y| (i - HALF..=i + HALF).map(move |x| y * w + x))
                .collect();
            if !window.iter().all(|&k| on_floor[k]) {
                continue;
            }
            let mut values: Vec<f64> = window.iter().map(|&k| luminance[k]).collect();
            values.sort_by(f64::total_cmp);
            let median = values[values.len() / 2];
            departures.push((luminance[j * w + i] - median).abs() / median);
        }
    }
    assert!(
        departures.len() > 10_000,
        "the floor fills {} whole neighbourhoods",
        departures.len()
    );
    departures.sort_by(f64::total_cmp);
    let quantile = |q: f64| departures[((departures.len() - 1) as f64 * q) as usize];
    let (median, p90) = (quantile(0.5), quantile(0.9));
    println!(
        "fig9 floor, {} pixels: median {:.3} %, 90th percentile {:.3} %",
        departures.len(),
        100.0 * median,
        100.0 * p90
    );
    assert!(median <= MEDIAN_BOUND, "median {median}");
    assert!(p90 <= P90_BOUND, "90th percentile {p90}");
}
