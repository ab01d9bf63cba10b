#!/usr/bin/env python3
"""Daylight factors over the work plane of the example room, and a plot.

Loads examples/room/scene.toml (a 4 × 4 × 3 m room with a 2 × 1 m south
window under the CIE overcast sky), computes the daylight factor on a grid of
points 0.85 m above the floor, prints the usual statistics and saves a colour
map of the grid with the sky's fisheye beside it:

    python examples/python/room_daylight.py [--scene SCENE.toml] [--out PNG]

Needs `skyband` (scripts/test-python.sh or `maturin develop` in python/) and,
for the plot, matplotlib (`pip install 'skyband[plot]'`).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import skyband

ROOT = Path(__file__).resolve().parents[2]


def work_plane_grid(scene: skyband.Scene, spacing: float, height: float, margin: float):
    """Grid points over the scene's plan, `margin` in from its walls."""
    xyz = scene.triangles.reshape(-1, 3)
    (x0, y0, z0), (x1, y1, _) = xyz.min(axis=0), xyz.max(axis=0)
    xs = np.arange(x0 + margin, x1 - margin + 1e-9, spacing)
    ys = np.arange(y0 + margin, y1 - margin + 1e-9, spacing)
    x, y = np.meshgrid(xs, ys)
    points = np.stack([x, y, np.full_like(x, z0 + height)], axis=-1)
    return x, y, points.reshape(-1, 3)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", type=Path, default=ROOT / "examples" / "room" / "scene.toml")
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "room-daylight-factor.png")
    ap.add_argument("--spacing", type=float, default=0.1, help="grid spacing, m")
    ap.add_argument("--height", type=float, default=0.85, help="work plane above the floor, m")
    args = ap.parse_args()

    scene = skyband.load_scene(args.scene)
    for w in scene.warnings:
        print(f"warning: {w}")
    print(scene.sky_description)

    x, y, points = work_plane_grid(scene, args.spacing, args.height, margin=args.spacing / 2)
    result = scene.illuminance(points, [0.0, 0.0, 1.0])
    df = result["daylight_factor"].reshape(x.shape)
    print(
        f"{df.size} points at {args.height} m: daylight factor mean {df.mean():.2f} %, "
        f"min {df.min():.2f} %, max {df.max():.2f} %, uniformity (min/mean) {df.min() / df.mean():.2f}; "
        f"{100 * np.mean(df >= 2.0):.0f} % of the plane at 2 % or more"
    )

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no plot (pip install 'skyband[plot]')")
        return
    from skyband import plot

    fig, (ax_df, ax_sky) = plt.subplots(1, 2, figsize=(10.5, 4.2))
    plot.daylight_factor_map(x, y, df, ax=ax_df, vmax=10.0, title=f"daylight factor at {args.height} m")
    ax_df.plot([1.0, 3.0], [0.0, 0.0], color="deepskyblue", lw=4, solid_capstyle="butt")  # the window
    plot.sky_fisheye(scene.sky, ax=ax_sky, size=241)
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
