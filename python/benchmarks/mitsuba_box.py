#!/usr/bin/env python3
"""skyband's default image of a box on the ground against Mitsuba 3 path
traced to convergence, side by side (docs/benchmarks.md, "Images against a
path tracer").

    python python/benchmarks/mitsuba_box.py [--sky overcast|clear-sun]
        [--spp 4096] [--work DIR] [--ground lit|uniform]

Needs the skyband Python package, numpy and mitsuba (3.x, PyPI; its LLVM
back end `llvm_ad_mono`). The scene: a 10 x 6 x 8 m box (reflectance 0.6)
on ground of reflectance 0.25, 480 x 320, under the CIE overcast sky or the
CIE clear sky with its sun (altitude 35°, --sun-azimuth). Both renderers see the same sky: Mitsuba's is a
latitude-longitude map of skyband's own sky luminance (its `luminance`
function), 4096 x 2048, the sun a directional emitter of the same direct
normal illuminance; the ground is a 20 km square. skyband renders with its
defaults (interreflection and the lit ground on); the luminance of each
pixel is compared over the pixels whose four corners see the same face of
the box or the ground (edges are anti-aliased differently), as RMS and mean
of the relative difference, per face and for the ground near the box.
Mitsuba's own noise is estimated from two independent halves of its
samples.
"""

import argparse
import os
import tempfile
import time

import numpy as np

import skyband

BOX_LO = np.array([-5.0, -3.0, 0.0])
BOX_HI = np.array([5.0, 3.0, 8.0])
BOX_RHO = 0.6
GROUND_RHO = 0.25
WIDTH, HEIGHT, FOV = 480, 320, 50.0
EYE = np.array([-22.0, -30.0, 9.0])
TARGET = np.array([0.0, 0.0, 3.0])
ZENITH = 8000.0
SUN_ALTITUDE_DEG = 35.0
SUN_DNI = 70_000.0
# Ground farther than this from the box is left out of the comparison: there
# a pixel spans metres of ground within a fraction of a degree of the
# horizon, where Mitsuba's ground (a 20 km square) ends and skyband's
# infinite plane does not.
FAR_GROUND_M = 300.0


def scene_dict(sky_name, ground_model, sun_azimuth):
    x0, y0, z0 = BOX_LO
    x1, y1, z1 = BOX_HI
    faces = [
        [[x0, y0, z0], [x1, y0, z0], [x1, y0, z1], [x0, y0, z1]],
        [[x1, y0, z0], [x1, y1, z0], [x1, y1, z1], [x1, y0, z1]],
        [[x1, y1, z0], [x0, y1, z0], [x0, y1, z1], [x1, y1, z1]],
        [[x0, y1, z0], [x0, y0, z0], [x0, y0, z1], [x0, y1, z1]],
        [[x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]],
    ]
    d = {
        "ground": {"reflectance": GROUND_RHO, "model": ground_model},
        "materials": {"box": {"reflectance": BOX_RHO}},
        "polygon": [{"vertices": f, "material": "box"} for f in faces],
        "camera": {
            "position": EYE.tolist(),
            "look_at": TARGET.tolist(),
            "fov": FOV,
            "width": WIDTH,
            "height": HEIGHT,
        },
    }
    if sky_name == "overcast":
        d["sky"] = {"model": "cie-overcast", "zenith_luminance": ZENITH}
    else:
        d["sky"] = {"model": "cie-clear", "zenith_luminance": ZENITH}
        d["sun"] = {"altitude": SUN_ALTITUDE_DEG, "azimuth": sun_azimuth, "direct_normal_illuminance": SUN_DNI}
    return d


def camera_rays(u, v):
    """World directions through image coordinates (u, v) in pixels (u to the
    right, v down), as skyband's perspective camera defines them."""
    fwd = TARGET - EYE
    fwd /= np.linalg.norm(fwd)
    right = np.cross(fwd, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, fwd)
    half = np.tan(np.radians(FOV) / 2)
    x = (2 * u / WIDTH - 1) * half
    y = (1 - 2 * v / HEIGHT) * half * HEIGHT / WIDTH
    d = fwd + x[..., None] * right + y[..., None] * up
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def surface_ids(u, v):
    """What a ray through (u, v) meets first: 0 sky, 1 ground, 2.. box faces
    (2 + axis * 2 + side)."""
    d = camera_rays(u, v)
    shape = d.shape[:-1]
    d = d.reshape(-1, 3)
    ids = np.zeros(len(d), int)
    t_best = np.full(len(d), np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -EYE[2] / d[:, 2]
        hit = (t > 0) & np.isfinite(t)
        ids[hit], t_best[hit] = 1, t[hit]
        for axis in range(3):
            for side, plane in enumerate((BOX_LO[axis], BOX_HI[axis])):
                t = (plane - EYE[axis]) / d[:, axis]
                p = EYE + t[:, None] * d
                inside = np.ones(len(d), bool)
                for other in range(3):
                    if other != axis:
                        inside &= (p[:, other] >= BOX_LO[other]) & (p[:, other] <= BOX_HI[other])
                hit = (t > 0) & inside & (t < t_best)
                ids[hit], t_best[hit] = 2 + 2 * axis + side, t[hit]
    return ids.reshape(shape), (EYE + t_best[:, None] * d).reshape(shape + (3,))


def interior_mask():
    """Pixels whose four corners (and centre) see the same surface, and
    that surface."""
    v, u = np.mgrid[0:HEIGHT, 0:WIDTH].astype(float)
    corners = [surface_ids(u + du, v + dv)[0] for du, dv in [(0.02, 0.02), (0.98, 0.02), (0.02, 0.98), (0.98, 0.98)]]
    centre, points = surface_ids(u + 0.5, v + 0.5)
    same = np.all([c == centre for c in corners], axis=0)
    return same & (centre > 0), centre, points


def sky_map(mi, sky, mono):
    """A Mitsuba envmap bitmap of `sky`'s luminance (latitude-longitude,
    4096 x 2048, zero below the horizon) and the transform that turns its
    local frame (+Y up) to the world's (+Z up).

    Mitsuba's envmap reads direction d at u = atan2(d.x, -d.z) / 2π,
    v = acos(d.y) / π of its local frame; the transform maps local
    (x, y, z) to world (x, -z, y)."""
    w, h = 4096, 2048
    jj, ii = np.mgrid[0:h, 0:w].astype(float)
    theta = (jj + 0.5) / h * np.pi
    phi = (ii + 0.5) / w * 2 * np.pi
    local = np.stack([np.sin(theta) * np.sin(phi), np.cos(theta), -np.sin(theta) * np.cos(phi)], axis=-1)
    world = np.stack([local[..., 0], -local[..., 2], local[..., 1]], axis=-1)
    lum = np.zeros((h, w))
    upper = world[..., 2] > 0
    lum[upper] = sky.luminance(world[upper])
    to_world = mi.ScalarTransform4f([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])
    channels = 1 if mono else 3
    return mi.Bitmap(np.repeat(lum.astype(np.float32)[..., None], channels, axis=-1)), to_world


def mitsuba_render(sky, sun, spp, seed):
    import mitsuba as mi

    # The monochrome variant where the installed Mitsuba has it (3.6+), else
    # RGB with grey materials and a grey sky (equal channels).
    variant = "llvm_ad_mono" if "llvm_ad_mono" in mi.variants() else "llvm_ad_rgb"
    mi.set_variant(variant)
    sky_bitmap, to_world = sky_map(mi, sky, variant.endswith("mono"))
    scene = {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": 64, "rr_depth": 16},
        "sensor": {
            "type": "perspective",
            "fov": FOV,
            "fov_axis": "x",
            "to_world": mi.ScalarTransform4f().look_at(origin=EYE.tolist(), target=TARGET.tolist(), up=[0, 0, 1]),
            "film": {"type": "hdrfilm", "width": WIDTH, "height": HEIGHT, "rfilter": {"type": "box"}},
            "sampler": {"type": "independent", "sample_count": spp, "seed": seed},
        },
        "sky": {
            "type": "envmap",
            "bitmap": sky_bitmap,
            "to_world": to_world,
        },
        "ground": {
            "type": "rectangle",
            "to_world": mi.ScalarTransform4f().scale([10_000.0, 10_000.0, 1.0]),
            "bsdf": {"type": "diffuse", "reflectance": GROUND_RHO},
        },
        "box": {
            "type": "cube",
            "to_world": mi.ScalarTransform4f()
            .translate(((BOX_LO + BOX_HI) / 2).tolist())
            .scale(((BOX_HI - BOX_LO) / 2).tolist()),
            "bsdf": {"type": "diffuse", "reflectance": BOX_RHO},
        },
    }
    if sun is not None:
        alt, az = np.radians(sun[0]), np.radians(sun[1])
        towards = np.array([np.sin(az) * np.cos(alt), np.cos(az) * np.cos(alt), np.sin(alt)])
        scene["sun"] = {"type": "directional", "direction": (-towards).tolist(), "irradiance": SUN_DNI}
    s = mi.load_dict(scene)
    img = np.array(mi.render(s, spp=spp, seed=seed))
    return img[..., 0]


def compare(a, b, mask):
    r = a[mask] / b[mask] - 1
    return float(np.sqrt(np.mean(r**2))), float(np.mean(r))


def parse_args(doc, prefix, spp, extra=lambda ap: None):
    """The options both benchmarks take (and `extra`'s), and the work folder."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--spp", type=int, default=spp)
    ap.add_argument("--ground", choices=["lit", "uniform"], default="lit")
    ap.add_argument("--no-interreflection", action="store_true")
    ap.add_argument("--work", default=None)
    extra(ap)
    args = ap.parse_args()
    work = args.work or tempfile.mkdtemp(prefix=prefix)
    os.makedirs(work, exist_ok=True)
    return args, work


def main():
    def extra(ap):
        ap.add_argument("--sky", choices=["overcast", "clear-sun"], default="overcast")
        ap.add_argument("--sun-azimuth", type=float, default=215.0, help="degrees; 80 puts both faces seen in shade")

    args, work = parse_args(__doc__, "skyband-mitsuba-", 4096, extra)

    d = scene_dict(args.sky, args.ground, args.sun_azimuth)
    if args.no_interreflection:
        d["settings"] = {"interreflection": False}
    scene = skyband.Scene.from_dict(d)
    t0, c0 = time.perf_counter(), time.process_time()
    ours = scene.render()
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    ours_l = 0.2126 * ours[..., 0] + 0.7152 * ours[..., 1] + 0.0722 * ours[..., 2]
    print(f"skyband: {wall:.1f} s wall, {cpu:.1f} CPU-s (ground {args.ground}, interreflection {not args.no_interreflection})")

    tag = args.sky if args.sky == "overcast" else f"{args.sky}{args.sun_azimuth:g}"
    ref_path = os.path.join(work, f"mitsuba_{tag}_{args.spp}.npy")
    if os.path.exists(ref_path):
        halves = np.load(ref_path)
    else:
        sun = (SUN_ALTITUDE_DEG, args.sun_azimuth) if args.sky == "clear-sun" else None
        t0 = time.perf_counter()
        halves = np.stack([mitsuba_render(scene.sky, sun, args.spp // 2, seed) for seed in (1, 2)])
        print(f"mitsuba: {time.perf_counter() - t0:.1f} s wall for {args.spp} spp")
        np.save(ref_path, halves)
    ref = halves.mean(axis=0)
    mask, ids, points = interior_mask()
    dist = np.max(np.maximum(BOX_LO[:2] - points[..., :2], points[..., :2] - BOX_HI[:2]), axis=-1)
    mask &= (ids != 1) | (dist < FAR_GROUND_M)
    noise = compare(halves[0], halves[1], mask)[0] / 2
    print(f"Mitsuba's own noise (halves): {100 * noise:.2f} % RMS per pixel")
    names = {1: "ground", 2: "west", 3: "east", 4: "south", 5: "north", 6: "bottom", 7: "roof"}
    rows = [("all surfaces", mask)]
    for k in sorted(set(ids[mask].tolist())):
        rows.append((names[k], mask & (ids == k)))
    for lo, hi in [(0, 1), (1, 3), (3, 10), (10, 50), (50, FAR_GROUND_M)]:
        rows.append((f"ground {lo}-{hi:g} m", mask & (ids == 1) & (dist >= lo) & (dist < hi)))
    rows.append(("faces' lowest metre", mask & (ids >= 2) & (points[..., 2] < 1.0)))
    print(f"{'region':22s} {'pixels':>7s} {'RMS %':>7s} {'mean %':>7s}")
    for name, m in rows:
        if m.sum() == 0:
            continue
        rms, mean = compare(ours_l, ref, m)
        print(f"{name:22s} {int(m.sum()):7d} {100 * rms:7.2f} {100 * mean:+7.2f}")
    np.save(os.path.join(work, f"skyband_{tag}_{args.ground}.npy"), ours_l)


if __name__ == "__main__":
    main()
