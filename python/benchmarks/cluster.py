"""Times skyband.cluster against one local call on the same machine, and
checks that the results are the same bits (docs/benchmarks.md, "On a
cluster"). Needs the installed package with its dask extra:

    python python/benchmarks/cluster.py [--workers 2] [--points 4096]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from distributed import Client, LocalCluster

import skyband
import skyband.cluster as cluster

ROOT = Path(__file__).resolve().parents[2]
ROOM = ROOT / "examples" / "room" / "scene.toml"
ANNUAL = ROOT / "examples" / "annual" / "scene.toml"


def timed(f):
    t = time.perf_counter()
    out = f()
    return out, time.perf_counter() - t


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--points", type=int, default=4096)
    ap.add_argument("--annual-chunk", type=int, default=cluster.DEFAULT_ANNUAL_CHUNK_POINTS)
    args = ap.parse_args()
    rng = np.random.default_rng(1)
    pts = np.column_stack([rng.uniform(0.1, 3.9, (args.points, 2)), np.full(args.points, 0.85)])
    up = [0.0, 0.0, 1.0]
    with tempfile.TemporaryDirectory() as tmp:
        epw = Path(tmp) / "w.epw"
        subprocess.run([sys.executable, str(ROOT / "examples/annual/make_weather.py"), str(epw)], check=True)
        x, y = np.meshgrid(np.arange(0.2, 3.9, 0.2), np.arange(0.2, 3.9, 0.2))
        plane = np.column_stack([x.ravel(), y.ravel(), np.full(x.size, 0.76)])
        local, t_local = timed(lambda: skyband.load_scene(ROOM).illuminance(pts, up))
        year, t_year = timed(lambda: skyband.load_scene(ANNUAL).annual(epw, plane, up))
        with LocalCluster(n_workers=args.workers, threads_per_worker=1, dashboard_address=None) as lc, Client(lc) as c:
            far, t_far = timed(lambda: cluster.illuminance(ROOM, pts, up, client=c, chunk_points=512))
            far_year, t_far_year = timed(lambda: cluster.annual(ANNUAL, epw, plane, up, client=c, chunk_points=args.annual_chunk))
    same = all(np.array_equal(far[k], local[k]) for k in skyband.OUTPUT_COLUMNS)
    same_year = np.array_equal(far_year["total_lux"].view(np.uint32), year["total_lux"].view(np.uint32))
    print(f"| illuminance, example room with interreflection, {args.points} points | {t_local:.2f} s | {t_far:.2f} s | {same} |")
    print(f"| annual, example room, {len(plane)} points, 8760 hours, chunks of {args.annual_chunk} | {t_year:.2f} s | {t_far_year:.2f} s | {same_year} |")


if __name__ == "__main__":
    main()
