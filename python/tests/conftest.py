"""Shared fixtures: the repository, the CIE 171 reference data, scene dicts
of the reference geometries, and the `skyband` command line."""

from __future__ import annotations

import json
import os
import shutil
import threading
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE_ROOM = ROOT / "examples" / "room" / "scene.toml"
CIE171_JSON = ROOT / "crates" / "skyband" / "tests" / "data" / "cie171-daylight-recomputed.json"


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def cie171() -> dict:
    return json.loads(CIE171_JSON.read_text(encoding="utf-8"))


def ticks_while(work) -> int:
    """Runs `work()` on another thread and counts the turns a pure-Python
    loop gets meanwhile: many only if `work` releases the GIL."""
    done = threading.Event()
    worker = threading.Thread(target=lambda: (work(), done.set()))
    ticks = 0
    worker.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    worker.join()
    return ticks


def rect(lo, hi):
    """The axis-aligned rectangle with corners lo and hi (equal in one
    coordinate) as a polygon's vertices."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    if x0 == x1:
        return [[x0, y0, z0], [x0, y1, z0], [x0, y1, z1], [x0, y0, z1]]
    if y0 == y1:
        return [[x0, y0, z0], [x1, y0, z0], [x1, y0, z1], [x0, y0, z1]]
    return [[x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0]]


def room_5_11(hole, *, sky, sun=None, ground=0.30, material="black", reflectance=0.0):
    """CIE 171:2006 case 5.11 (docs/formulas.md §7.1): a 4 × 4 × 3 m room, all
    internal reflectances 0, an unglazed opening hole = [x0, x1, z0, z1] in
    the wall y = 0 (which faces the sun, azimuth 180°), ground 0.30."""
    x0, x1, z0, z1 = hole
    polygons = [
        rect((0, 0, 0), (4, 4, 0)),  # floor
        rect((0, 0, 3), (4, 4, 3)),  # ceiling
        rect((0, 4, 0), (4, 4, 3)),  # back wall
        rect((0, 0, 0), (0, 4, 3)),  # side walls
        rect((4, 0, 0), (4, 4, 3)),
    ]
    # The façade y = 0 around the opening, as up to four strips.
    for a0, a1, b0, b1 in [(0, 4, 0, z0), (0, 4, z1, 3), (0, x0, z0, z1), (x1, 4, z0, z1)]:
        if a1 > a0 and b1 > b0:
            polygons.append(rect((a0, 0, b0), (a1, 0, b1)))
    d = {
        "sky": sky,
        "ground": {"reflectance": ground},
        "materials": {material: {"reflectance": reflectance}},
        "polygon": [{"vertices": v, "material": material} for v in polygons],
    }
    if sun is not None:
        d["sun"] = sun
    return d


def points_5_11():
    """(name, point, normal) of case 5.11: wall points A–F on the back wall
    y = 4, floor G–N and ceiling G'–N' at y = 3.75 … 0.25."""
    out = []
    for k, name in enumerate("ABCDEF"):
        out.append((name, (2.0, 4.0, 2.75 - 0.5 * k), (0.0, -1.0, 0.0)))
    for k, name in enumerate("GHIJKLMN"):
        y = 3.75 - 0.5 * k
        out.append((name, (2.0, y, 0.0), (0.0, 0.0, 1.0)))
        out.append((name + "'", (2.0, y, 3.0), (0.0, 0.0, -1.0)))
    return out


def _find_cli() -> str | None:
    given = os.environ.get("SKYBAND_CLI")
    if given:
        return given
    dirs = [os.environ.get("CARGO_TARGET_DIR"), str(ROOT / "target")]
    for d in dirs:
        if d:
            p = Path(d) / "release" / "skyband"
            if p.is_file():
                return str(p)
    return shutil.which("skyband")


@pytest.fixture(scope="session")
def cli() -> str:
    """The `skyband` binary (SKYBAND_CLI, or target/release/skyband).
    scripts/test-python.sh builds it and sets SKYBAND_REQUIRE_CLI=1, so that
    a missing binary fails instead of skipping."""
    path = _find_cli()
    if path is None or not Path(path).is_file():
        message = "the skyband binary was not found (cargo build --release -p skyband-cli, or set SKYBAND_CLI)"
        if os.environ.get("SKYBAND_REQUIRE_CLI") == "1":
            pytest.fail(message)
        pytest.skip(message)
    return path


def pytest_sessionstart(session):
    """Under scripts/test-python.sh, the tests must see the installed wheel,
    not the source tree."""
    if os.environ.get("SKYBAND_EXPECT_INSTALLED") == "1":
        import skyband

        where = Path(skyband.__file__).resolve()
        if "site-packages" not in where.parts:
            raise pytest.UsageError(f"skyband was imported from {where}, not from the installed wheel")
