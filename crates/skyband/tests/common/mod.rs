//! Shared test geometry: the CIE 171:2006 daylight test room (4 × 4 × 3 m,
//! all internal reflectances 0) with its openings (docs/formulas.md §7.1).

#![allow(dead_code)]

pub mod lit;
pub mod quadrature;
pub mod rooms;

#[allow(unused_imports)]
pub use lit::{lit, Lit};

use glam::DVec3;
use skyband::geometry::{Material, MaterialId};
use skyband::SceneBuilder;

/// Band settings refined far beyond the defaults (96 base bands, 10
/// bisections, a tolerance of 1e-6, planes told apart by every boundary):
/// the converged reference of the tests that judge the defaults.
pub fn converged_bands() -> skyband::bands::BandSettings {
    skyband::bands::BandSettings {
        base_bands: 96,
        max_depth: 10,
        refine_tolerance: 1e-6,
        signature_edges: skyband::bands::settings::SignatureEdges::AllBoundaries,
        ..skyband::bands::BandSettings::default()
    }
}

/// Adds the axis-aligned rectangle with corners `a` and `b` (equal in one
/// coordinate) as two triangles.
pub fn rect(b: &mut SceneBuilder, lo: DVec3, hi: DVec3, m: MaterialId) {
    let d = hi - lo;
    let (p0, p1, p2, p3) = if d.x == 0.0 {
        (
            lo,
            DVec3::new(lo.x, hi.y, lo.z),
            hi,
            DVec3::new(lo.x, lo.y, hi.z),
        )
    } else if d.y == 0.0 {
        (
            lo,
            DVec3::new(hi.x, lo.y, lo.z),
            hi,
            DVec3::new(lo.x, lo.y, hi.z),
        )
    } else {
        (
            lo,
            DVec3::new(hi.x, lo.y, lo.z),
            hi,
            DVec3::new(lo.x, hi.y, lo.z),
        )
    };
    b.triangle([p0, p1, p2], m);
    b.triangle([p0, p2, p3], m);
}

/// A rectangle in a coordinate plane with a rectangular hole, as four strips.
/// `u` and `v` are the in-plane axes (0 = x, 1 = y, 2 = z), `w` the fixed
/// coordinate; outer [u0,u1]×[v0,v1], hole [h_u0,h_u1]×[h_v0,h_v1].
pub fn rect_with_hole(
    b: &mut SceneBuilder,
    axes: (usize, usize, usize),
    w: f64,
    outer: [f64; 4],
    hole: [f64; 4],
    m: MaterialId,
) {
    let (u, v, n) = axes;
    let pt = |pu: f64, pv: f64| {
        let mut p = [0.0; 3];
        p[u] = pu;
        p[v] = pv;
        p[n] = w;
        DVec3::from_array(p)
    };
    let [u0, u1, v0, v1] = outer;
    let [hu0, hu1, hv0, hv1] = hole;
    let strips = [
        [u0, u1, v0, hv0],
        [u0, u1, hv1, v1],
        [u0, hu0, hv0, hv1],
        [hu1, u1, hv0, hv1],
    ];
    for [a0, a1, b0, b1] in strips {
        if a1 - a0 > 0.0 && b1 - b0 > 0.0 {
            rect(b, pt(a0, b0), pt(a1, b1), m);
        }
    }
}

/// Room for case 5.9: roof opening `size` × `size` centred in the ceiling.
pub fn room_5_9(b: &mut SceneBuilder, size: f64) {
    let m = b.material(Material::opaque("black", 0.0));
    rect(b, DVec3::new(0.0, 0.0, 0.0), DVec3::new(4.0, 4.0, 0.0), m);
    rect(b, DVec3::new(0.0, 0.0, 0.0), DVec3::new(4.0, 0.0, 3.0), m);
    rect(b, DVec3::new(0.0, 4.0, 0.0), DVec3::new(4.0, 4.0, 3.0), m);
    rect(b, DVec3::new(0.0, 0.0, 0.0), DVec3::new(0.0, 4.0, 3.0), m);
    rect(b, DVec3::new(4.0, 0.0, 0.0), DVec3::new(4.0, 4.0, 3.0), m);
    let (h0, h1) = (2.0 - size / 2.0, 2.0 + size / 2.0);
    rect_with_hole(b, (0, 1, 2), 3.0, [0.0, 4.0, 0.0, 4.0], [h0, h1, h0, h1], m);
}

/// Room for case 5.11: façade opening in the wall y = 0 (x in [x0, x1], z in
/// [z0, z1]).
pub fn room_5_11(b: &mut SceneBuilder, hole: [f64; 4]) {
    let m = b.material(Material::opaque("black", 0.0));
    rect(b, DVec3::new(0.0, 0.0, 0.0), DVec3::new(4.0, 4.0, 0.0), m);
    rect(b, DVec3::new(0.0, 0.0, 3.0), DVec3::new(4.0, 4.0, 3.0), m);
    rect(b, DVec3::new(0.0, 4.0, 0.0), DVec3::new(4.0, 4.0, 3.0), m);
    rect(b, DVec3::new(0.0, 0.0, 0.0), DVec3::new(0.0, 4.0, 3.0), m);
    rect(b, DVec3::new(4.0, 0.0, 0.0), DVec3::new(4.0, 4.0, 3.0), m);
    rect_with_hole(b, (0, 2, 1), 0.0, [0.0, 4.0, 0.0, 3.0], hole, m);
}

/// Calculation points of the cases: (name, position, normal).
pub fn points_5_9() -> Vec<(String, DVec3, DVec3)> {
    let mut v = Vec::new();
    for (k, name) in ["A", "B", "C", "D", "E", "F"].iter().enumerate() {
        v.push((
            name.to_string(),
            DVec3::new(2.0, 0.0, 2.75 - 0.5 * k as f64),
            DVec3::Y,
        ));
    }
    for (k, name) in ["G", "H", "I", "J", "K", "L", "M", "N"].iter().enumerate() {
        v.push((
            name.to_string(),
            DVec3::new(2.0, 0.25 + 0.5 * k as f64, 0.0),
            DVec3::Z,
        ));
    }
    v
}

pub fn points_5_11() -> Vec<(String, DVec3, DVec3)> {
    let mut v = Vec::new();
    for (k, name) in ["A", "B", "C", "D", "E", "F"].iter().enumerate() {
        v.push((
            name.to_string(),
            DVec3::new(2.0, 4.0, 2.75 - 0.5 * k as f64),
            -DVec3::Y,
        ));
    }
    for (k, name) in ["G", "H", "I", "J", "K", "L", "M", "N"].iter().enumerate() {
        let y = 3.75 - 0.5 * k as f64;
        v.push((name.to_string(), DVec3::new(2.0, y, 0.0), DVec3::Z));
        v.push((format!("{name}'"), DVec3::new(2.0, y, 3.0), -DVec3::Z));
    }
    v
}

/// Case 5.10: the room of 5.9 with clear glass (τ(0) = 0.88) in the roof opening.
pub fn room_5_10(b: &mut SceneBuilder, size: f64) {
    room_5_9(b, size);
    let g = b.material(Material::glass("clear glass", 0.88));
    let (h0, h1) = (2.0 - size / 2.0, 2.0 + size / 2.0);
    rect(b, DVec3::new(h0, h0, 3.0), DVec3::new(h1, h1, 3.0), g);
}

/// The 5.11 room with grey surfaces of reflectance `rho` (floor, walls, ceiling).
pub fn room_5_11_grey(b: &mut SceneBuilder, hole: [f64; 4], rho: f64) {
    let m = b.material(Material::opaque("grey", rho));
    rect(b, DVec3::new(0.0, 0.0, 0.0), DVec3::new(4.0, 4.0, 0.0), m);
    rect(b, DVec3::new(0.0, 0.0, 3.0), DVec3::new(4.0, 4.0, 3.0), m);
    rect(b, DVec3::new(0.0, 4.0, 0.0), DVec3::new(4.0, 4.0, 3.0), m);
    rect(b, DVec3::new(0.0, 0.0, 0.0), DVec3::new(0.0, 4.0, 3.0), m);
    rect(b, DVec3::new(4.0, 0.0, 0.0), DVec3::new(4.0, 4.0, 3.0), m);
    rect_with_hole(b, (0, 2, 1), 0.0, [0.0, 4.0, 0.0, 3.0], hole, m);
}

/// The CIE 171 room with its 2 × 1 m façade window, grey (ρ 0.5), and a
/// 3 m wall (ρ 0.3) 6 m in front of it, on a ground of ρ 0.2.
pub fn room_5_11_obstructed() -> skyband::Scene {
    let mut b = skyband::Scene::builder();
    b.ground_reflectance(0.2);
    room_5_11_grey(&mut b, [1.0, 3.0, 1.0, 2.0], 0.5);
    let wall = b.material(Material::opaque("mask", 0.3));
    rect(
        &mut b,
        DVec3::new(-4.0, -6.0, 0.0),
        DVec3::new(8.0, -6.0, 3.0),
        wall,
    );
    b.build().unwrap()
}

/// An axis-aligned box as 12 triangles.
pub fn cuboid(b: &mut SceneBuilder, lo: DVec3, hi: DVec3, m: MaterialId) {
    rect(b, DVec3::new(lo.x, lo.y, hi.z), hi, m);
    rect(b, lo, DVec3::new(hi.x, hi.y, lo.z), m);
    rect(b, lo, DVec3::new(hi.x, lo.y, hi.z), m);
    rect(b, DVec3::new(lo.x, hi.y, lo.z), hi, m);
    rect(b, lo, DVec3::new(lo.x, hi.y, hi.z), m);
    rect(b, DVec3::new(hi.x, lo.y, lo.z), hi, m);
}

/// A furnished office, 6 × 4 × 3 m, a 3 × 1.5 m window (sill 0.9 m) in the
/// south wall y = 0, with desks, shelves and cabinets: 222 triangles.
pub fn furnished_room(b: &mut SceneBuilder) {
    let wall = b.material(Material::opaque("wall", 0.6));
    let floor = b.material(Material::opaque("floor", 0.3));
    let ceiling = b.material(Material::opaque("ceiling", 0.8));
    let wood = b.material(Material::opaque("wood", 0.4));
    let (w, d, h) = (6.0, 4.0, 3.0);
    rect(b, DVec3::new(0.0, 0.0, 0.0), DVec3::new(w, d, 0.0), floor);
    rect(b, DVec3::new(0.0, 0.0, h), DVec3::new(w, d, h), ceiling);
    rect(b, DVec3::new(0.0, d, 0.0), DVec3::new(w, d, h), wall);
    rect(b, DVec3::new(0.0, 0.0, 0.0), DVec3::new(0.0, d, h), wall);
    rect(b, DVec3::new(w, 0.0, 0.0), DVec3::new(w, d, h), wall);
    rect_with_hole(
        b,
        (0, 2, 1),
        0.0,
        [0.0, w, 0.0, h],
        [1.5, 4.5, 0.9, 2.4],
        wall,
    );
    // Four desks (tops and legs), two shelves, two cabinets.
    for (x, y) in [(0.8, 1.0), (3.4, 1.0), (0.8, 2.6), (3.4, 2.6)] {
        cuboid(
            b,
            DVec3::new(x, y, 0.72),
            DVec3::new(x + 1.6, y + 0.8, 0.75),
            wood,
        );
        for (dx, dy) in [(0.05, 0.05), (1.5, 0.05), (0.05, 0.7), (1.5, 0.7)] {
            cuboid(
                b,
                DVec3::new(x + dx, y + dy, 0.0),
                DVec3::new(x + dx + 0.05, y + dy + 0.05, 0.72),
                wood,
            );
        }
    }
    cuboid(
        b,
        DVec3::new(0.3, 3.6, 0.0),
        DVec3::new(2.3, 3.95, 2.0),
        wood,
    );
    cuboid(
        b,
        DVec3::new(5.6, 0.5, 0.0),
        DVec3::new(5.95, 2.5, 1.2),
        wood,
    );
}

/// The 96-point work plane of [`furnished_room`] (12 × 8 at 0.85 m).
pub fn furnished_grid() -> Vec<(DVec3, DVec3)> {
    let mut pts = Vec::new();
    for j in 0..8 {
        for i in 0..12 {
            pts.push((
                DVec3::new(0.25 + 0.5 * i as f64, 0.25 + 0.5 * j as f64, 0.85),
                DVec3::Z,
            ));
        }
    }
    pts
}

/// The exterior of `examples/fig8` (84 boxes, 1,008 triangles, written by
/// `make_building.py`), read from its OBJ text (`v`, triangular `f` and
/// `usemtl` lines, which is all that script writes). Trees reflect 0.2,
/// everything else 0.55.
pub fn fig8_exterior(b: &mut SceneBuilder) {
    const BUILDING_OBJ: &str = include_str!("../../../../examples/fig8/building.obj");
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
}

/// The camera of `examples/fig8` at the given size.
pub fn fig8_camera(width: u32, height: u32) -> skyband::render::Camera {
    upright_perspective(
        DVec3::new(-22.0, -48.0, 10.0),
        DVec3::new(10.0, 4.0, 5.0),
        50.0,
        (width, height),
    )
}

/// A perspective camera with +Z up and a horizontal field of view in degrees.
fn upright_perspective(
    position: DVec3,
    look_at: DVec3,
    fov_deg: f64,
    (width, height): (u32, u32),
) -> skyband::render::Camera {
    skyband::render::Camera::new(
        position,
        look_at,
        DVec3::Z,
        fov_deg,
        width,
        height,
        skyband::render::Projection::Perspective,
    )
    .expect("valid camera")
}

/// A city of `n × n` boxes on a 12 m pitch, 8 m footprint, heights 6–30 m
/// (12 triangles each: `n = 9` gives 972), with 4 m streets between them.
pub fn block_city(b: &mut SceneBuilder, n: usize) {
    let m = b.material(Material::opaque("facade", 0.3));
    for i in 0..n {
        for j in 0..n {
            let x0 = (i as f64 - n as f64 / 2.0) * 12.0 + 2.0;
            let y0 = (j as f64 - n as f64 / 2.0) * 12.0 + 2.0;
            let h = 6.0 + ((i * 7 + j * 13) % 9) as f64 * 3.0;
            cuboid(
                b,
                DVec3::new(x0, y0, 0.0),
                DVec3::new(x0 + 8.0, y0 + 8.0, h),
                m,
            );
        }
    }
}

/// A view over [`block_city`] from a corner, 25 m up, 60° wide.
pub fn block_city_camera(width: u32, height: u32) -> skyband::render::Camera {
    upright_perspective(
        DVec3::new(-70.0, -75.0, 25.0),
        DVec3::new(0.0, 0.0, 5.0),
        60.0,
        (width, height),
    )
}

/// The 12 triangles of the axis-aligned box [lo, hi], outward-wound.
pub fn box_triangles(lo: DVec3, hi: DVec3) -> [[DVec3; 3]; 12] {
    skyband::geometry::Aabb { min: lo, max: hi }.triangles()
}

/// `f` run on a rayon pool of `threads` threads (for the same-bits tests).
pub fn on_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}
