#!/usr/bin/env python3
"""The paper's fig. 8 building (examples/fig8/b_overcast.toml: 1,008
triangles, CIE overcast, ground 0.25; or c_clear_sun.toml, the CIE clear
sky with its sun) rendered by skyband with its defaults against Mitsuba 3
path traced to convergence (docs/benchmarks.md, "Images against a path
tracer").

    python python/benchmarks/mitsuba_fig8.py [--spp 8192] [--work DIR]
        [--scene b_overcast|c_clear_sun] [--ground lit|uniform]
        [--no-interreflection] [--patch-size M]

Needs what mitsuba_box.py needs. Mitsuba gets the scene's own triangles
(split by material into one mesh each, the scene's RGB reflectances as
diffuse BSDFs), the sky as a latitude-longitude map of skyband's sky
luminance, the sun (if any) as a directional emitter of the scene's direct
normal illuminance, a 20 km ground square and the scene's camera. Pixels are
compared by luminance (Rec. 709) where four sub-pixel samples of Mitsuba's
geometry (normal and distance) agree, so anti-aliased edges are left out;
ground farther than 300 m from the building too (see mitsuba_box.py).
"""

import os
import re
import time
import tomllib

import numpy as np

import skyband
from mitsuba_box import FAR_GROUND_M, compare, parse_args, sky_map

HERE = os.path.dirname(os.path.abspath(__file__))
FIG8 = os.path.join(HERE, "..", "..", "examples", "fig8")


def split_obj(path, out_dir):
    """One OBJ per `usemtl` material: {material: file}."""
    verts, faces = [], {}
    current = None
    with open(path, encoding="utf-8") as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                verts.append(line)
            elif parts[0] == "usemtl":
                current = parts[1]
            elif parts[0] == "f":
                faces.setdefault(current, []).append(line)
    files = {}
    for material, lines in faces.items():
        name = os.path.join(out_dir, f"{material}.obj")
        with open(name, "w", encoding="utf-8") as f:
            f.writelines(verts)
            f.writelines(lines)
        files[material] = name
    return files


def mitsuba_scene(mi, variant, scene_toml, sky, sun, spp, seed, work):
    cam = scene_toml["camera"]
    files = split_obj(os.path.join(FIG8, "building.obj"), work)
    mono = variant.endswith("mono")
    sky_bitmap, to_world = sky_map(mi, sky, mono)
    d = {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": 64, "rr_depth": 16},
        "sensor": {
            "type": "perspective",
            "fov": cam["fov"],
            "fov_axis": "x",
            "to_world": mi.ScalarTransform4f().look_at(
                origin=cam["position"], target=cam["look_at"], up=[0, 0, 1]
            ),
            "film": {"type": "hdrfilm", "width": cam["width"], "height": cam["height"], "rfilter": {"type": "box"}},
            "sampler": {"type": "independent", "sample_count": spp, "seed": seed},
        },
        "sky": {"type": "envmap", "bitmap": sky_bitmap, "to_world": to_world},
        "ground": {
            "type": "rectangle",
            "to_world": mi.ScalarTransform4f().scale([10_000.0, 10_000.0, 1.0]),
            "bsdf": {"type": "diffuse", "reflectance": scene_toml["ground"]["reflectance"]},
        },
    }
    if sun is not None:
        towards, dni = sun
        d["sun"] = {"type": "directional", "direction": (-np.asarray(towards)).tolist(), "irradiance": dni}
    for material, path in files.items():
        rho = scene_toml["materials"][material]["reflectance"]
        rgb = rho if isinstance(rho, list) else [rho] * 3
        luminous = 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]
        value = luminous if mono else {"type": "rgb", "value": rgb}
        d[f"mesh_{material}"] = {
            "type": "obj",
            "filename": path,
            "face_normals": True,
            "bsdf": {"type": "twosided", "bsdf": {"type": "diffuse", "reflectance": value}},
        }
    return d


def geometry_mask(mi, scene_dict, width, height):
    """Pixels whose four sub-pixel samples see the same plane (normal and
    distance), the luminance-weighting free of edges; and the distance of
    the point seen from the building's footprint... (ground points beyond
    FAR_GROUND_M are left out)."""
    d = dict(scene_dict)
    d["integrator"] = {"type": "aov", "aovs": "nn:geo_normal,dd:depth,pp:position"}
    sensor = dict(d["sensor"])
    sensor["film"] = dict(sensor["film"], width=2 * width, height=2 * height)
    sensor["sampler"] = {"type": "independent", "sample_count": 1}
    d["sensor"] = sensor
    img = np.array(mi.render(mi.load_dict(d), spp=1))
    # Channels: the AOVs in order (normal 3, depth 1, position 3) after the
    # integrator's own outputs, which the aov integrator does not have.
    n, depth, pos = img[..., 0:3], img[..., 3], img[..., 4:7]
    blocks = lambda a: a.reshape(height, 2, width, 2, *a.shape[2:]).swapaxes(1, 2).reshape(height, width, 4, *a.shape[2:])
    nb, db, pb = blocks(n), blocks(depth), blocks(pos)
    hit = np.all(db > 0, axis=-1)
    same_n = np.all(np.abs(nb - nb[:, :, :1]).max(axis=-1) < 1e-3, axis=-1)
    same_d = (db.max(axis=-1) - db.min(axis=-1)) < 0.05 * db.mean(axis=-1)
    centre = pb.mean(axis=2)
    ground = np.abs(centre[..., 2]) < 1e-3
    far = ground & (np.hypot(centre[..., 0] - 15.0, centre[..., 1] - 7.0) > FAR_GROUND_M)
    return hit & same_n & same_d & ~far, ground, centre


def main():
    import mitsuba as mi

    def extra(ap):
        ap.add_argument("--patch-size", type=float, default=None, help="metres (default: skyband's)")
        ap.add_argument("--scene", choices=["b_overcast", "c_clear_sun"], default="b_overcast")

    args, work = parse_args(__doc__, "skyband-fig8-", 8192, extra)
    path = os.path.join(FIG8, f"{args.scene}.toml")
    with open(path, "rb") as f:
        scene_toml = tomllib.load(f)
    text = open(path, encoding="utf-8").read()
    text = text.replace("[ground]\n", f'[ground]\nmodel = "{args.ground}"\n', 1)
    if args.no_interreflection:
        text += "\n[settings]\ninterreflection = false\n"
    elif args.patch_size:
        text += f"\n[settings]\npatch_size = {args.patch_size}\n"
    text = re.sub(r'file = "building.obj"', f'file = "{os.path.join(FIG8, "building.obj")}"', text)
    variant_path = os.path.join(work, "variant.toml")
    with open(variant_path, "w", encoding="utf-8") as f:
        f.write(text)
    scene = skyband.load_scene(variant_path)
    t0, c0 = time.perf_counter(), time.process_time()
    ours = scene.render()
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    ours_l = 0.2126 * ours[..., 0] + 0.7152 * ours[..., 1] + 0.0722 * ours[..., 2]
    print(f"skyband: {wall:.1f} s wall, {cpu:.1f} CPU-s (ground {args.ground}, interreflection {not args.no_interreflection})")

    variant = "llvm_ad_mono" if "llvm_ad_mono" in mi.variants() else "llvm_ad_rgb"
    mi.set_variant(variant)
    sun = None
    if scene.sun is not None and scene.direct_normal_illuminance:
        sun = (np.asarray(scene.sun.direction), scene.direct_normal_illuminance)
    tag = "" if args.scene == "b_overcast" else f"{args.scene}_"
    ref_path = os.path.join(work, f"mitsuba_fig8_{tag}{args.spp}.npy")
    if os.path.exists(ref_path):
        halves = np.load(ref_path)
    else:
        t0 = time.perf_counter()
        out = []
        for seed in (1, 2):
            d = mitsuba_scene(mi, variant, scene_toml, scene.sky, sun, args.spp // 2, seed, work)
            img = np.array(mi.render(mi.load_dict(d), spp=args.spp // 2, seed=seed))
            out.append(img[..., 0] if img.shape[-1] == 1 else 0.2126 * img[..., 0] + 0.7152 * img[..., 1] + 0.0722 * img[..., 2])
        halves = np.stack(out)
        print(f"mitsuba: {time.perf_counter() - t0:.1f} s wall for {args.spp} spp")
        np.save(ref_path, halves)
    ref = halves.mean(axis=0)
    d = mitsuba_scene(mi, variant, scene_toml, scene.sky, sun, 1, 0, work)
    mask, ground, centre = geometry_mask(mi, d, ours_l.shape[1], ours_l.shape[0])
    mask &= ref > 0
    noise = compare(halves[0], halves[1], mask)[0] / 2
    print(f"Mitsuba's own noise (halves): {100 * noise:.2f} % RMS per pixel")
    rows = [
        ("all surfaces", mask),
        ("building and objects", mask & ~ground),
        ("ground", mask & ground),
        ("lowest metre (not ground)", mask & ~ground & (centre[..., 2] < 1.0)),
    ]
    print(f"{'region':26s} {'pixels':>7s} {'RMS %':>7s} {'mean %':>7s}")
    for name, m in rows:
        if m.sum():
            rms, mean = compare(ours_l, ref, m)
            print(f"{name:26s} {int(m.sum()):7d} {100 * rms:7.2f} {100 * mean:+7.2f}")
    np.save(os.path.join(work, f"skyband_fig8_{tag}{args.ground}_{args.patch_size}.npy"), ours_l)


if __name__ == "__main__":
    main()
