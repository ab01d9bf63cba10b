#!/usr/bin/env python3
"""skyband against Radiance's rtrace on the paper's fig. 9 office
(examples/fig9: 142 faces, an opening, furniture) with interreflection,
side by side on the scene's 96-point work-plane grid, CIE overcast.

    python python/benchmarks/office_radiance.py target/release/skyband [--work DIR]

(or set SKYBAND_CLI). Radiance's programs as for city_radiance.py.

What it does, in the work folder (default: a new temporary folder):

1. writes a variant of examples/fig9/scene.toml: CIE overcast of zenith
   luminance 1000 cd/m2 and no sun, the ground uniform (rho 0.25: what
   Radiance's glowing ground hemisphere is), interreflection on;
2. times `skyband grid` on it (its radiosity solve and the 96 points) and
   takes the points from its output;
3. converts office.obj with obj2rad (the opening's faces left out, the
   materials as `plastic` of the scene's RGB reflectances), the sky as in
   city_radiance.py, and times `rtrace -I -h -ab 6 -ad 2048 -aa 0 -lw 1e-5`
   (Radiance's illuminance: 179 lm/W times 0.265 R + 0.670 G + 0.065 B)
   twice with `-u+`, for its noise, and once at `-ab 12 -ad 16384 -lr -14`
   as a reference less biased and less noisy;
4. prints Markdown tables: CPU seconds and the differences per point.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import subprocess
import sys
import tempfile
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from city_radiance import (  # noqa: E402
    OVERCAST_HORIZONTAL_FACTOR,
    radiance_bin,
    rms,
    rtrace,
    timed,
    write_overcast_sky,
)

FIG9 = os.path.join(HERE, "..", "..", "examples", "fig9")
ZENITH_LUMINANCE = 1000.0
GROUND_REFLECTANCE = 0.25
OPENING = "window"


def variant(work):
    text = open(os.path.join(FIG9, "scene.toml"), encoding="utf-8").read()
    text = re.sub(r"\[sky\][^\[]*", f'[sky]\nmodel = "cie-overcast"\nzenith_luminance = {ZENITH_LUMINANCE}\n\n', text, count=1)
    text = re.sub(r"\[sun\][^\[]*", "", text, count=1)
    text = text.replace("[ground]\n", '[ground]\nmodel = "uniform"\n', 1)
    text = text.replace('file = "office.obj"', f'file = "{os.path.abspath(os.path.join(FIG9, "office.obj"))}"')
    path = os.path.join(work, "office.toml")
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    return path


def radiance_scene(work, rbin, scene):
    materials = tomllib.load(open(scene, "rb"))["materials"]
    with open(os.path.join(work, "materials.rad"), "w") as f:
        for name, m in materials.items():
            if m.get("kind") == "opening":
                continue
            rho = m["reflectance"]
            r, g, b = rho if isinstance(rho, list) else (rho, rho, rho)
            f.write(f"void plastic {name}\n0\n0\n5 {r} {g} {b} 0 0\n\n")
    # The opening is a hole: its faces are left out.
    kept, current = [], None
    for line in open(os.path.join(FIG9, "office.obj"), encoding="utf-8"):
        if line.startswith("usemtl"):
            current = line.split()[1]
        if line.startswith("f ") and current == OPENING:
            continue
        kept.append(line)
    with open(os.path.join(work, "office.obj"), "w") as f:
        f.writelines(kept)
    ground = GROUND_REFLECTANCE * OVERCAST_HORIZONTAL_FACTOR * ZENITH_LUMINANCE / math.pi
    write_overcast_sky(work, ZENITH_LUMINANCE, ground)
    with open(os.path.join(work, "office.rad"), "w") as out:
        subprocess.run([os.path.join(rbin, "obj2rad"), "office.obj"], cwd=work, stdout=out, check=True)
    with open(os.path.join(work, "office.oct"), "w") as out:
        subprocess.run([os.path.join(rbin, "oconv"), "materials.rad", "sky.rad", "office.rad"],
                       stdout=out, cwd=work, check=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("skyband", nargs="?", default=os.environ.get("SKYBAND_CLI"))
    ap.add_argument("--work")
    ap.add_argument("--radiance-bin")
    a = ap.parse_args()
    if not a.skyband:
        sys.exit("give the skyband binary (or set SKYBAND_CLI)")
    work = a.work or tempfile.mkdtemp(prefix="skyband-office-")
    os.makedirs(work, exist_ok=True)
    rbin = radiance_bin(a.radiance_bin)
    scene = variant(work)
    _, sb_cpu = timed([os.path.abspath(a.skyband), "grid", scene, "-o", "sb.csv"], cwd=work)
    with open(os.path.join(work, "sb.csv")) as f:
        header = next(f).strip().split(",")
        rows = [dict(zip(header, line.strip().split(","))) for line in f if line.strip()]
    pts = [tuple(float(r[k]) for k in ("x", "y", "z", "nx", "ny", "nz")) for r in rows]
    sb = [float(r["total_lux"]) for r in rows]

    radiance_scene(work, rbin, scene)
    usual = ["-ab", "6", "-ad", "2048", "-aa", "0", "-lw", "1e-5"]
    r1, _, r1_cpu = rtrace(work, rbin, "office.oct", pts, usual + ["-u+"])
    r2, _, _ = rtrace(work, rbin, "office.oct", pts, usual + ["-u+"])
    reference = ["-ab", "12", "-ad", "16384", "-aa", "0", "-lr", "-14", "-lw", "1e-6"]
    ref, _, ref_cpu = rtrace(work, rbin, "office.oct", pts, reference)

    def stats(x, y):
        rel = [(a - b) / b for a, b in zip(x, y) if b > 0]
        return 100 * rms(rel), 100 * sum(rel) / len(rel), 100 * max(rel, key=abs)

    print(f"fig. 9 office, {len(pts)} work-plane points, CIE overcast, interreflection; work folder {work}\n")
    print("| program | CPU s | against the -ab 12 reference: RMS / mean / worst |")
    print("|---|---|---|")
    s = stats(sb, ref)
    print(f"| skyband grid (solve included) | {sb_cpu:.2f} | {s[0]:.2f} % / {s[1]:+.2f} % / {s[2]:+.2f} % |")
    s = stats(r1, ref)
    print(f"| rtrace {' '.join(usual)} | {r1_cpu:.2f} | {s[0]:.2f} % / {s[1]:+.2f} % / {s[2]:+.2f} % |")
    print(f"| rtrace -ab 12 -ad 16384 -lr -14 (reference) | {ref_cpu:.2f} | |")
    n = stats(r1, r2)
    print(f"\nrtrace -ab 6 run against run (-u+): {n[0]:.2f} % RMS")


if __name__ == "__main__":
    main()
