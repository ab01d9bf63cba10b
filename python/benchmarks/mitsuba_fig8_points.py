#!/usr/bin/env python3
"""Illuminance at points of the fig. 8 façade, skyband's defaults against
Mitsuba 3, split by what the light comes from: the sky seen directly, the
ground and the building (docs/benchmarks.md, "Images against a path
tracer", fig. 8 with the sun).

    python python/benchmarks/mitsuba_fig8_points.py [--scene c_clear_sun]
        [--rays 262144]

Needs what mitsuba_fig8.py needs, and builds Mitsuba's scene the same way.
The points: the middle of every bay between two fins of the main façade
(the face y = 0, facing -y), 1.5, 2.5, 4.5, 5.5, 7.5 and 8.5 m up: under
the balcony slabs, and with the sun of c_clear_sun.toml in the slabs'
shadow. Mitsuba's irradiance at a point is pi times the mean radiance along
cosine-weighted rays from it (its `path` integrator, depth 64), each ray's
radiance booked to the sky, the ground or the building by what it hits
first; skyband's parts are its `illuminance` columns (sky_lux less the
ground and the interreflected parts is the sky seen directly). The direct
sun, which a ray cannot hit, is skyband's exact shadow ray in both totals.
"""

import argparse
import os
import tempfile
import time
import tomllib

import numpy as np

import skyband
from mitsuba_fig8 import FIG8, mitsuba_scene

FIN_PITCH_M = 1.9
FIRST_BAY_M = 0.9 + 0.25 + (1.9 - 0.25) / 2  # after the first fin (make_building.py)
BAYS = 15
HEIGHTS_M = [1.5, 2.5, 4.5, 5.5, 7.5, 8.5]
# Rays start this far off the surface (m), clear of its own triangle.
OFFSET_M = 2e-4
# Rays per point and pass (memory), and per pass in all.
RAYS_PER_PASS = 6_000_000


def facade_points():
    xs = FIRST_BAY_M + FIN_PITCH_M * np.arange(BAYS)
    p = np.array([[x, 0.0, z] for z in HEIGHTS_M for x in xs])
    n = np.tile([0.0, -1.0, 0.0], (len(p), 1))
    return p, n


def mitsuba_parts(mi, scene_dict, p, n, rays, seed=5):
    """Irradiance (lux) per point from the sky, the ground and the building."""
    scene = mi.load_dict(scene_dict)
    integrator = scene.integrator()
    count = len(p)
    per = max(1, min(rays, RAYS_PER_PASS // count))
    acc = np.zeros((3, count))
    done = 0
    rng = np.random.default_rng(seed)
    a = np.where(np.abs(n[:, :1]) > 0.9, [[0.0, 1.0, 0.0]], [[1.0, 0.0, 0.0]])
    t = np.cross(n, a)
    t /= np.linalg.norm(t, axis=1, keepdims=True)
    b = np.cross(n, t)
    f = lambda x: mi.Float(x.astype(np.float32))
    while done < rays:
        u1, u2 = rng.random((count, per)), rng.random((count, per))
        r, phi = np.sqrt(u1), 2 * np.pi * u2
        d = (r * np.cos(phi))[..., None] * t[:, None] + (r * np.sin(phi))[..., None] * b[:, None]
        d = (d + np.sqrt(1 - u1)[..., None] * n[:, None]).reshape(-1, 3)
        o = np.repeat(p + OFFSET_M * n, per, axis=0)
        ray = mi.Ray3f(mi.Point3f(f(o[:, 0]), f(o[:, 1]), f(o[:, 2])), mi.Vector3f(f(d[:, 0]), f(d[:, 1]), f(d[:, 2])))
        hit = scene.ray_intersect(ray)
        valid, z = np.array(hit.is_valid()), np.array(hit.p.z)
        sampler = mi.load_dict({"type": "independent"})
        sampler.seed(done + seed, count * per)
        radiance = np.array(integrator.sample(scene, sampler, ray)[0])
        lux = np.pi * (0.2126 * radiance[:, 0] + 0.7152 * radiance[:, 1] + 0.0722 * radiance[:, 2])
        part = np.where(~valid, 0, np.where(np.abs(z) < 1e-4, 1, 2))
        for k in range(3):
            acc[k] += np.where(part == k, lux, 0.0).reshape(count, per).sum(axis=1)
        done += per
    return acc / done


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", choices=["b_overcast", "c_clear_sun"], default="c_clear_sun")
    ap.add_argument("--rays", type=int, default=262_144)
    args = ap.parse_args()
    import mitsuba as mi

    path = os.path.join(FIG8, f"{args.scene}.toml")
    with open(path, "rb") as fh:
        scene_toml = tomllib.load(fh)
    scene = skyband.load_scene(path)
    p, n = facade_points()
    t0, c0 = time.perf_counter(), time.process_time()
    ours = scene.illuminance(p, n)
    print(f"skyband: {time.perf_counter() - t0:.1f} s wall, {time.process_time() - c0:.1f} CPU-s ({len(p)} points, the solve included)")

    mi.set_variant("llvm_ad_rgb")
    sun = None
    if scene.sun is not None and scene.direct_normal_illuminance:
        sun = (np.asarray(scene.sun.direction), scene.direct_normal_illuminance)
    with tempfile.TemporaryDirectory() as work:
        d = mitsuba_scene(mi, "llvm_ad_rgb", scene_toml, scene.sky, sun, 1, 0, work)
        t0 = time.perf_counter()
        sky, ground, building = mitsuba_parts(mi, d, p, n, args.rays)
    print(f"mitsuba: {time.perf_counter() - t0:.1f} s wall, {args.rays} rays a point")

    direct = ours["sky_lux"] - ours["ground_lux"] - ours["interreflected_lux"]
    rows = [
        ("sky seen directly", direct, sky),
        ("ground", ours["ground_lux"], ground),
        ("building", ours["interreflected_lux"], building),
        ("total", ours["total_lux"], sky + ground + building + ours["sun_lux"]),
    ]
    print(f"{'height m':>8s} " + " ".join(f"{name[:12]:>12s}" for name, _, _ in rows) + "   (skyband / Mitsuba - 1, %, mean over the bays)")
    for z in HEIGHTS_M:
        m = p[:, 2] == z
        print(f"{z:8.1f} " + " ".join(f"{100 * (a[m] / b[m] - 1).mean():+12.2f}" for _, a, b in rows))
    for name, a, b in rows:
        e = a / b - 1
        print(f"{name:18s} mean {100 * e.mean():+6.2f} %  RMS {100 * np.sqrt((e ** 2).mean()):5.2f} %  worst {100 * e[np.argmax(np.abs(e))]:+6.2f} %")


if __name__ == "__main__":
    main()
