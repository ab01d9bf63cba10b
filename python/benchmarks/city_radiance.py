#!/usr/bin/env python3
"""skyband against Radiance's rtrace on the generated city of make_city.py
(900 blocks with fins and balconies, about 1 M triangles), side by side on
the same 20 street, facade and roof points, CIE overcast sky, sky and ground
components only (no interreflection).

    python python/benchmarks/city_radiance.py target/release/skyband [--work DIR] [--blocks N]

(or set SKYBAND_CLI instead of the argument). Radiance's programs (obj2rad,
oconv, rtrace) come from --radiance-bin, else $RADIANCE_BIN, else the `bin`
folder of an installed `pyradiance` package, else PATH.

What it does, in the work folder (default: a new temporary folder):

1. writes the city, its scene file and the points (make_city.py);
2. times `skyband points` on all 20 points and on one cheap point (a facade
   point); the difference over 19 is the CPU time per point, loading apart;
3. converts city.obj with obj2rad, the materials as grey `plastic`, the sky
   as a `brightfunc` of the CIE overcast luminance (1 + 2 sin h)/3 Lz over
   the upper hemisphere and the uniform ground luminance rho E_h / pi below
   it (the ground of skyband's uniform model); `rtrace -I -h -ab 1 -ad N
   -aa 0` (N = 16384 by default) gives the irradiance, 179 lm/W times the
   grey value gives lux. With -ab 1 a ray that meets a surface returns its
   direct light only, and the glowing sky is no light source: so the result
   is the sky and ground components, what skyband computes without
   interreflection. Timed the same way (all points, one point);
4. reruns rtrace with `-u+` (uncorrelated sampling) to measure its noise;
5. prints Markdown tables.

With --no-radiance it times skyband alone, per kind of point (street,
facade, roof), for the cost against scene size (--blocks 3, 10, 30: about
10 k, 120 k and 1 M triangles).
"""

from __future__ import annotations

import argparse
import math
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import make_city  # noqa: E402

#: lm/W of Radiance's white light (its `-I` irradiance times this is lux).
RADIANCE_EFFICACY = 179.0
#: Radiance's RGB to luminance weights (its photopic convention).
RADIANCE_RGB_LUMINANCE = (0.265, 0.670, 0.065)
ZENITH_LUMINANCE = 1000.0
GROUND_REFLECTANCE = 0.2
#: CIE overcast: E_h = 7 pi / 9 Lz (docs/formulas.md).
OVERCAST_HORIZONTAL_FACTOR = 7.0 * math.pi / 9.0
#: The facade point used for the one-point (loading) runs.
CHEAP_POINT = 10


def radiance_bin(arg: str | None) -> str:
    if arg:
        return arg
    if os.environ.get("RADIANCE_BIN"):
        return os.environ["RADIANCE_BIN"]
    try:
        import pyradiance

        return os.path.join(os.path.dirname(pyradiance.__file__), "bin")
    except ImportError:
        return os.path.dirname(shutil.which("rtrace") or "")


def timed(cmd, stdin=None, stdout=None, cwd=None):
    """Runs cmd; returns (wall s, CPU s of the child)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    subprocess.run(cmd, stdin=stdin, stdout=stdout, cwd=cwd, check=True)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def read_points(path):
    with open(path) as f:
        next(f)
        return [tuple(float(v) for v in line.split(",")) for line in f if line.strip()]


def write_points(path, pts):
    with open(path, "w") as f:
        f.write("x,y,z,nx,ny,nz\n")
        for p in pts:
            f.write(",".join(f"{v:g}" for v in p) + "\n")


def skyband_lux(path):
    with open(path) as f:
        header = next(f).strip().split(",")
        k = header.index("total_lux")
        return [float(line.split(",")[k]) for line in f if line.strip()]


def write_overcast_sky(work, zenith_luminance, ground_luminance):
    """skybr.cal and sky.rad in `work`: the CIE overcast sky (1 + 2 sin h)/3
    Lz over the upper hemisphere and the uniform ground luminance below it,
    both glowing hemispheres (no light sources), in Radiance's W/sr/m2."""
    with open(os.path.join(work, "skybr.cal"), "w") as f:
        f.write("skybr = if(Dz, A1 * (1 + 2 * Dz) / 3, A2);\n")
    with open(os.path.join(work, "sky.rad"), "w") as f:
        f.write("void brightfunc skyfunc\n2 skybr skybr.cal\n0\n"
                f"2 {zenith_luminance / RADIANCE_EFFICACY} {ground_luminance / RADIANCE_EFFICACY}\n\n"
                "skyfunc glow skyglow\n0\n0\n4 1 1 1 0\n\n"
                "skyglow source sky\n0\n0\n4 0 0 1 180\n\n"
                "skyglow source ground\n0\n0\n4 0 0 -1 180\n")


def radiance_scene(work, rbin):
    ground = GROUND_REFLECTANCE * OVERCAST_HORIZONTAL_FACTOR * ZENITH_LUMINANCE / math.pi
    with open(os.path.join(work, "materials.rad"), "w") as f:
        for name, rho in (("wall", 0.4), ("fin", 0.5), ("balcony", 0.5)):
            f.write(f"void plastic {name}\n0\n0\n5 {rho} {rho} {rho} 0 0\n\n")
    write_overcast_sky(work, ZENITH_LUMINANCE, ground)
    with open(os.path.join(work, "city.rad"), "w") as out:
        subprocess.run([os.path.join(rbin, "obj2rad"), "city.obj"], cwd=work, stdout=out,
                       check=True)
    with open(os.path.join(work, "city.oct"), "w") as out:
        return timed([os.path.join(rbin, "oconv"), "materials.rad", "sky.rad", "city.rad"],
                     stdout=out, cwd=work)


def rtrace(work, rbin, octree, pts, options):
    """`rtrace -h -I OPTIONS OCTREE` at the points (x, y, z, nx, ny, nz):
    (illuminance in lux per point, wall s, CPU s). Lux is 179 lm/W times
    Radiance's photopic weights of the irradiance's RGB."""
    rays = os.path.join(work, "rays.txt")
    with open(rays, "w") as f:
        for p in pts:
            f.write(" ".join(f"{v}" for v in p) + "\n")
    out = os.path.join(work, "rtrace.out")
    cmd = [os.path.join(rbin, "rtrace"), "-h", "-I", *options, octree]
    with open(rays) as fin, open(out, "w") as fout:
        wall, cpu = timed(cmd, stdin=fin, stdout=fout, cwd=work)
    lux = []
    with open(out) as f:
        for line in f:
            if line.strip():
                rgb = [float(v) for v in line.split()[:3]]
                lux.append(RADIANCE_EFFICACY * sum(w * c for w, c in zip(RADIANCE_RGB_LUMINANCE, rgb)))
    return lux, wall, cpu


def rms(values):
    return math.sqrt(sum(v * v for v in values) / len(values))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("skyband", nargs="?", default=os.environ.get("SKYBAND_CLI"))
    ap.add_argument("--work")
    ap.add_argument("--blocks", type=int, default=30)
    ap.add_argument("--ambient-divisions", type=int, default=16384)
    ap.add_argument("--radiance-bin")
    ap.add_argument("--no-radiance", action="store_true",
                    help="skyband only, with its cost per point for each kind of point")
    a = ap.parse_args()
    if not a.skyband:
        sys.exit("give the skyband binary (or set SKYBAND_CLI)")
    work = a.work or tempfile.mkdtemp(prefix="skyband-city-")
    os.makedirs(work, exist_ok=True)
    rbin = radiance_bin(a.radiance_bin)
    triangles = make_city.write(work, a.blocks)
    pts = read_points(os.path.join(work, "points.csv"))
    write_points(os.path.join(work, "one.csv"), [pts[CHEAP_POINT]])
    sky = os.path.abspath(a.skyband)

    sb_all = timed([sky, "points", "city.toml", "--points", "points.csv", "-o", "sb.csv"],
                   cwd=work)
    sb_one = timed([sky, "points", "city.toml", "--points", "one.csv", "-o", "sb1.csv"],
                   cwd=work)
    sb = skyband_lux(os.path.join(work, "sb.csv"))
    if a.no_radiance:
        print(f"city: {triangles} triangles, loading and one point {sb_one[1]:.2f} CPU s")
        print("| points | CPU s per point |")
        print("|---|---|")
        for kind, sel in (("street", range(0, 8)), ("facade", range(8, 16)), ("roof", range(16, 20))):
            write_points(os.path.join(work, f"{kind}.csv"), [pts[k] for k in sel])
            run = timed([sky, "points", "city.toml", "--points", f"{kind}.csv", "-o", f"{kind}_out.csv"],
                        cwd=work)
            print(f"| {kind} ({len(sel)}) | {(run[1] - sb_one[1]) / len(sel):.3f} |")
        return

    oconv = radiance_scene(work, rbin)
    sky_only = ["-ab", "1", "-ad", str(a.ambient_divisions), "-aa", "0"]
    rad, *rad_all = rtrace(work, rbin, "city.oct", pts, sky_only)
    _, *rad_one = rtrace(work, rbin, "city.oct", [pts[CHEAP_POINT]], sky_only)
    rad2, *_ = rtrace(work, rbin, "city.oct", pts, sky_only + ["-u+"])

    n = len(pts) - 1
    print(f"city: {triangles} triangles, {len(pts)} points, work folder {work}\n")
    print("| program | run, all points: wall / CPU s | one point: wall / CPU s "
          "| CPU s per point (difference / 19) |")
    print("|---|---|---|---|")
    print(f"| skyband points | {sb_all[0]:.1f} / {sb_all[1]:.1f} | {sb_one[0]:.1f} / "
          f"{sb_one[1]:.1f} | {(sb_all[1] - sb_one[1]) / n:.3f} |")
    print(f"| rtrace -ab 1 -ad {a.ambient_divisions} -aa 0 (oconv {oconv[1]:.1f} CPU s apart) | "
          f"{rad_all[0]:.1f} / {rad_all[1]:.1f} | {rad_one[0]:.1f} / {rad_one[1]:.1f} | "
          f"{(rad_all[1] - rad_one[1]) / n:.3f} |")
    rel = [(r - s) / s for r, s in zip(rad, sb)]
    noise = [(r2 - r) / r for r, r2 in zip(rad, rad2)]
    print(f"\nrtrace against skyband: {100 * rms(rel):.2f} % RMS, mean {100 * sum(rel) / len(rel):+.2f} %, "
          f"worst {100 * max(rel, key=abs):+.2f} %; rtrace run against run (-u+): "
          f"{100 * rms(noise):.2f} % RMS\n")
    print("| point | x, y, z | skyband lux | rtrace lux | difference |")
    print("|---|---|---|---|---|")
    kinds = ["street"] * 8 + ["facade"] * 8 + ["roof"] * 4
    for k, (p, s, r) in enumerate(zip(pts, sb, rad)):
        print(f"| {k} {kinds[k]} | {p[0]:g}, {p[1]:g}, {p[2]:g} | {s:.1f} | {r:.1f} | "
              f"{100 * (r - s) / s:+.2f} % |")


if __name__ == "__main__":
    main()
