#!/usr/bin/env python3
"""skyband annual against Radiance's two-phase (daylight-coefficient) method,
side by side, on the example room (examples/annual/scene.toml) under the
synthetic weather year of examples/annual/make_weather.py.

    python python/benchmarks/radiance_two_phase.py target/release/skyband [--work DIR]

(or set SKYBAND_CLI instead of the argument). Needs numpy and the Radiance
programs rfluxmtx, rcontrib, oconv, gendaymtx, dctimestep and epw2wea: from
--radiance-bin, else $RADIANCE_BIN, else the `bin` folder of an installed
`pyradiance` package (1.3.1 ships Radiance 6.0a), else PATH. Radiance's
library folder (reinhartb.cal) is put on RAYPATH.

What it does, in the work folder (default: a new temporary folder):

1. writes the weather file W.epw (make_weather.py) and a 96-point work plane
   (12 x 8 cell centres of the 4 x 4 m floor, z = 0.76 m, normals up) as
   P.csv (x,y,z,nx,ny,nz) and pts.txt (Radiance sensor rays);
2. times `skyband annual examples/annual/scene.toml --weather W.epw
   --points P.csv -o out.csv --hourly out.npy`;
3. builds the same room for Radiance from the scene (room.obj's polygons,
   the scene's reflectances as grey `plastic`, the window as `glass` of the
   same normal transmittance) and runs the two-phase method:
   `rfluxmtx -I+ -ab 6 -ad 4096 -lw 1e-4 -n 2` from the sensor points to a
   ground hemisphere (`#@rfluxmtx h=u`, one bin) and the Tregenza sky
   (`#@rfluxmtx h=r1 u=+Y`, 145 bins), `gendaymtx -m 1 -g rho rho rho` from
   W.wea (epw2wea) with the sun in the patches (gendaymtx's default: the
   four nearest patches), and `dctimestep`; illuminance is
   179 * (0.265 R + 0.670 G + 0.065 B);
4. reruns rfluxmtx (rcontrib seeds its random numbers from the clock:
   pure Monte Carlo is its default) to measure its run-to-run noise;
5. repeats 2-4 with the window as an open hole in both models (a copy of the
   scene with `kind = "opening"`; the Radiance room without the window);
6. diagnostics, each changing one modelling difference on one side
   (--no-diagnostics skips them; they take most of the run time):
   the sun in patches against an exact direct sun (DC(-ab 6) * sky
   - DC(-ab 1) * sun-only patches + the direct sun of gendaymtx's own suns,
   `gendaymtx -D`, traced with `rcontrib -ab 0`); -ab 6 against -ab 12 at
   -ad 65536; the Tregenza (MF 1) sky against Reinhart MF 4 (sky without
   sun); the sun's interreflected light from MF 1 against MF 4 patches;
   skyband with every hour's dew point at 11 C (gendaymtx's fixed value for
   .wea input). Then a Radiance reference (MF 4, -ab 12 -ad 65536, exact
   direct sun) against which both programs are compared; the same year
   without direct sun (DNI = 0) in both programs; and skyband's annual hours
   against single-instant `skyband points` runs of the same hours;
7. prints Markdown tables: times (wall and CPU seconds of the child
   processes), per-point annual mean illuminance and DA300 over the occupied
   hours (EPW hours 9..18, 3650 a year) compared point by point, Radiance's
   run-to-run noise, and the diagnostics.
"""

from __future__ import annotations

import argparse
import hashlib
import math
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
SCENE = ROOT / "examples" / "annual" / "scene.toml"
MAKE_WEATHER = ROOT / "examples" / "annual" / "make_weather.py"

NX, NY, HEIGHT = 12, 8, 0.76
ROOM = (4.0, 4.0)
LUM = (0.265, 0.670, 0.065)  # Radiance's RGB luminance weights, x 179 lm/W
EFFICACY = 179.0
OCC_FIRST, OCC_LAST = 9, 18  # EPW hours counted as occupied (08:00-18:00)

RFLUX_ARGS = ["-I+", "-ab", "6", "-ad", "4096", "-lw", "1e-4", "-n", "2"]


# ---------------------------------------------------------------- tools


def find_radiance(explicit: str | None) -> Path:
    cands = []
    if explicit:
        cands.append(Path(explicit))
    if os.environ.get("RADIANCE_BIN"):
        cands.append(Path(os.environ["RADIANCE_BIN"]))
    try:
        import pyradiance  # noqa: F401

        cands.append(Path(pyradiance.__file__).parent / "bin")
    except ImportError:
        pass
    w = shutil.which("rfluxmtx")
    if w:
        cands.append(Path(w).parent)
    for c in cands:
        if (c / "rfluxmtx").exists():
            return c
    sys.exit("no Radiance binaries found (rfluxmtx): pass --radiance-bin, set RADIANCE_BIN "
             "or install pyradiance")


class Runner:
    """Runs commands one at a time and books wall and CPU seconds.

    CPU seconds are user + system time of the finished children
    (RUSAGE_CHILDREN), which includes their own waited-for children
    (rfluxmtx's oconv and rcontrib, rcontrib's forked workers)."""

    def __init__(self, env: dict, cwd: Path):
        self.env, self.cwd = env, cwd
        self.times: dict[str, tuple[float, float]] = {}

    def run(self, label: str, cmd: list[str], stdin: Path | None = None,
            stdout: Path | None = None) -> tuple[float, float]:
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        fin = open(stdin, "rb") if stdin else subprocess.DEVNULL
        fout = open(stdout, "wb") if stdout else subprocess.DEVNULL
        try:
            p = subprocess.run([str(c) for c in cmd], stdin=fin, stdout=fout,
                               stderr=subprocess.PIPE, env=self.env, cwd=self.cwd)
        finally:
            if stdin:
                fin.close()
            if stdout:
                fout.close()
        wall = time.perf_counter() - t0
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
        err = p.stderr.decode(errors="replace")
        (self.cwd / "logs").mkdir(exist_ok=True)
        (self.cwd / "logs" / f"{label}.stderr").write_text(err)
        if p.returncode != 0:
            sys.exit(f"{label}: exit {p.returncode}: {' '.join(map(str, cmd))}\n{err[-2000:]}")
        self.times[label] = (wall, cpu)
        return wall, cpu


def read_rmtx(path: Path) -> np.ndarray:
    """A Radiance matrix file (header + ascii/float/double) as (rows, cols, comps)."""
    data = path.read_bytes()
    end = data.index(b"\n\n")
    head = data[:end].decode(errors="replace")
    info = {}
    for line in head.splitlines():
        if "=" in line:
            k, v = line.split("=", 1)
            info[k.strip()] = v.strip()
    rows, cols, comps = int(info["NROWS"]), int(info["NCOLS"]), int(info.get("NCOMP", "3"))
    fmt = info.get("FORMAT", "ascii")
    body = data[end + 2:]
    if fmt.startswith("float") or fmt.startswith("double"):
        big = info.get("BigEndian", "0") == "1"
        dt = np.dtype((">" if big else "<") + ("f4" if fmt.startswith("float") else "f8"))
        a = np.frombuffer(body, dtype=dt, count=rows * cols * comps)
    else:
        a = np.array(body.split(), dtype=np.float64)
    return a.reshape(rows, cols, comps).astype(np.float64)


def to_lux(m: np.ndarray) -> np.ndarray:
    return EFFICACY * (LUM[0] * m[..., 0] + LUM[1] * m[..., 1] + LUM[2] * m[..., 2])


def dc_times_sky(dc: np.ndarray, sky: np.ndarray) -> np.ndarray:
    """(points, patches, 3) x (patches, hours, 3) -> lux (points, hours), per channel."""
    out = np.zeros((dc.shape[0], sky.shape[1]))
    for c in range(3):
        out += EFFICACY * LUM[c] * (dc[:, :, c] @ sky[:, :, c])
    return out


# ---------------------------------------------------------------- inputs


def write_points(work: Path) -> np.ndarray:
    pts = []
    for j in range(NY):
        for i in range(NX):
            pts.append(((i + 0.5) * ROOM[0] / NX, (j + 0.5) * ROOM[1] / NY, HEIGHT))
    pts = np.array(pts)
    with open(work / "P.csv", "w") as f:
        f.write("x,y,z,nx,ny,nz\n")
        for x, y, z in pts:
            f.write(f"{x:.6f},{y:.6f},{z:.6f},0,0,1\n")
    with open(work / "pts.txt", "w") as f:
        for x, y, z in pts:
            f.write(f"{x:.6f} {y:.6f} {z:.6f} 0 0 1\n")
    return pts


def set_dew_point(src: Path, dst: Path, dew: float) -> None:
    """A copy of an EPW with every hour's dew point (field 8) set to `dew`."""
    lines = src.read_text().splitlines()
    out = lines[:8]
    for ln in lines[8:]:
        f = ln.split(",")
        f[7] = f"{dew:.1f}"
        f[6] = f"{max(float(f[6]), dew):.1f}"
        out.append(",".join(f))
    dst.write_text("\n".join(out) + "\n")


def set_no_direct(src: Path, dst: Path) -> None:
    """A copy of an EPW without direct sun: DNI = 0 and GHI = DHI in every hour."""
    lines = src.read_text().splitlines()
    out = lines[:8]
    for ln in lines[8:]:
        f = ln.split(",")
        f[14] = "0"
        f[13] = f[15]
        out.append(",".join(f))
    dst.write_text("\n".join(out) + "\n")


def hour_scene(src: Path, dst: Path, site: dict, scene: dict, mo: int, da: int, hr: int,
               dni: float, dhi: float, dew: float) -> Path:
    """`src` for one weather hour: a Perez sky of that hour's DNI/DHI/dew point and the sun at the
    middle of the hour (local standard time), as `skyband annual` takes it; mesh paths made absolute."""
    text = src.read_text()
    sky = "[sky]\n" + "".join(f"{k} = {v!r}\n".replace("'", '"') for k, v in scene["sky"].items())
    assert sky in text, "the scene's [sky] table is not where expected"
    tz = site["tz"]
    off = f"{'+' if tz >= 0 else '-'}{int(abs(tz)):02d}:{int(round(abs(tz) % 1 * 60)):02d}"
    text = text.replace(sky, f"[site]\nlatitude = {site['lat']}\nlongitude = {site['lon']}\nelevation = {site['elev']}\n"
                             f"date_time = \"2021-{mo:02d}-{da:02d}T{hr - 1:02d}:30:00{off}\"\n\n"
                             f"[sky]\nmodel = \"perez\"\ndirect_normal_irradiance = {dni}\n"
                             f"diffuse_horizontal_irradiance = {dhi}\ndew_point = {dew}\n")
    mesh = 'file = "../room/room.obj"'
    if mesh in text:
        text = text.replace(mesh, f'file = "{(SCENE.parent / "../room/room.obj").resolve()}"')
    dst.write_text(text)
    return dst


def opening_scene(work: Path) -> Path:
    """The annual scene with the window as an open hole (absolute mesh path)."""
    text = SCENE.read_text()
    glass = 'kind = "glass"\ntransmittance = 0.7\n'
    mesh = 'file = "../room/room.obj"'
    assert glass in text and mesh in text, "examples/annual/scene.toml changed: update opening_scene()"
    text = text.replace(glass, 'kind = "opening"\n')
    text = text.replace(mesh, f'file = "{(SCENE.parent / "../room/room.obj").resolve()}"')
    out = work / "scene_opening.toml"
    out.write_text(text)
    return out


def read_obj(path: Path) -> list[tuple[str, list[tuple[float, float, float]]]]:
    verts, faces, mat = [], [], None
    for raw in path.read_text().splitlines():
        ln = raw.split("#", 1)[0].split()
        if not ln:
            continue
        if ln[0] == "v":
            verts.append(tuple(float(t) for t in ln[1:4]))
        elif ln[0] == "usemtl":
            mat = ln[1]
        elif ln[0] == "f":
            idx = [int(t.split("/")[0]) for t in ln[1:]]
            faces.append((mat, [verts[i - 1 if i > 0 else len(verts) + i] for i in idx]))
    return faces


def glass_transmissivity(tau: float) -> float:
    """Radiance glass: transmissivity for a normal transmittance (Radiance reference manual)."""
    return (math.sqrt(0.8402528435 + 0.0072522239 * tau * tau) - 0.9166530661) / 0.0036261119 / tau


def write_radiance_room(work: Path, scene: dict, with_window: bool, name: str) -> Path:
    mats = scene["materials"]
    mesh = (SCENE.parent / scene["mesh"][0]["file"]).resolve()
    faces = read_obj(mesh)
    lines = ["# the room of examples/annual/scene.toml, written by radiance_two_phase.py"]
    used = sorted({m for m, _ in faces})
    for m in used:
        d = mats[m]
        kind = d.get("kind", "opaque")
        if kind == "opaque":
            r = d["reflectance"]
            r = [r] * 3 if isinstance(r, (int, float)) else r
            lines.append(f"void plastic {m}\n0\n0\n5 {r[0]:g} {r[1]:g} {r[2]:g} 0 0")
        elif kind == "glass" and with_window:
            tn = glass_transmissivity(d["transmittance"])
            lines.append(f"void glass {m}\n0\n0\n3 {tn:.6f} {tn:.6f} {tn:.6f}")
    n = 0
    for m, vs in faces:
        kind = mats[m].get("kind", "opaque")
        if kind == "opening" or (kind == "glass" and not with_window):
            continue
        n += 1
        coords = " ".join(f"{x:g} {y:g} {z:g}" for x, y, z in vs)
        lines.append(f"{m} polygon {m}.{n}\n0\n0\n{3 * len(vs)} {coords}")
    out = work / name
    out.write_text("\n".join(lines) + "\n")
    return out


SKY_RAD = """# receivers: ground hemisphere (one bin) and the Reinhart/Tregenza sky (MF {mf})
#@rfluxmtx h=u u=+Y
void glow groundglow
0
0
4 1 1 1 0

groundglow source ground
0
0
4 0 0 -1 180

#@rfluxmtx h=r{mf} u=+Y
void glow skyglow
0
0
4 1 1 1 0

skyglow source skydome
0
0
4 0 0 1 180
"""


# ---------------------------------------------------------------- metrics


def occupied_mask() -> np.ndarray:
    h = np.arange(8760) % 24 + 1
    return (h >= OCC_FIRST) & (h <= OCC_LAST)


def metrics(hourly: np.ndarray, occ: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    e = hourly[:, occ]
    return e.mean(axis=1), 100.0 * (e >= 300.0).mean(axis=1)


def compare(a: np.ndarray, b: np.ndarray, occ: np.ndarray) -> dict:
    """a against b (b the reference): relative differences of the annual means,
    DA300 differences in percentage points."""
    ma, da = metrics(a, occ)
    mb, db = metrics(b, occ)
    rel = (ma - mb) / mb
    dd = da - db
    iw = int(np.argmax(np.abs(rel)))
    jw = int(np.argmax(np.abs(dd)))
    nz = db > 0
    reld = (da[nz] - db[nz]) / db[nz]
    return dict(mean_rel=rel.mean(), mean_abs_rel=np.abs(rel).mean(), rms_rel=math.sqrt((rel ** 2).mean()),
                worst_rel=rel[iw], worst_rel_point=iw, mean_dd=dd.mean(), mean_abs_dd=np.abs(dd).mean(),
                worst_dd=dd[jw], worst_dd_point=jw,
                mean_abs_reld=np.abs(reld).mean() if nz.any() else float("nan"),
                worst_reld=reld[np.argmax(np.abs(reld))] if nz.any() else float("nan"),
                sda_a=100.0 * (da >= 50).mean(), sda_b=100.0 * (db >= 50).mean(),
                mean_a=ma.mean(), mean_b=mb.mean(), da_a=da.mean(), da_b=db.mean())


def noise(r1: np.ndarray, r2: np.ndarray, occ: np.ndarray) -> dict:
    m1, d1 = metrics(r1, occ)
    m2, d2 = metrics(r2, occ)
    rel = (m1 - m2) / (0.5 * (m1 + m2))
    dd = d1 - d2
    return dict(rms_rel=math.sqrt((rel ** 2).mean()), max_rel=np.abs(rel).max(),
                rms_dd=math.sqrt((dd ** 2).mean()), max_dd=np.abs(dd).max())


def pct(x: float, digits: int = 2) -> str:
    return f"{100 * x:+.{digits}f} %"


# ---------------------------------------------------------------- main


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("skyband", nargs="?", default=os.environ.get("SKYBAND_CLI"),
                    help="skyband binary (default: $SKYBAND_CLI)")
    ap.add_argument("--work", type=Path, help="work folder (default: a new temporary folder)")
    ap.add_argument("--radiance-bin", help="folder of the Radiance programs")
    ap.add_argument("--ad", default="4096", help="rfluxmtx -ad (default 4096)")
    ap.add_argument("--hi-ad", default="65536", help="-ad of the diagnostics' low-noise runs (default 65536)")
    ap.add_argument("--hi-lw", default="1e-6", help="-lw of the low-noise runs (keep below 1/-ad; default 1e-6)")
    ap.add_argument("--repeat", type=int, default=3,
                    help="timed runs of skyband and of rfluxmtx per window (default 3; rfluxmtx at least 2)")
    ap.add_argument("--no-diagnostics", action="store_true", help="only the two-phase comparison")
    args = ap.parse_args()
    if not args.skyband:
        sys.exit("give the skyband binary as the argument or in SKYBAND_CLI")
    rflux_args = with_option(RFLUX_ARGS, "-ad", args.ad)
    rbin = find_radiance(args.radiance_bin)
    work = (args.work or Path(tempfile.mkdtemp(prefix="radbench-"))).resolve()
    work.mkdir(parents=True, exist_ok=True)
    # a private copy of the binary, so that a rebuild during the run cannot change it
    skyband = work / "skyband"
    shutil.copy2(Path(args.skyband).resolve(), skyband)
    sky_sha = hashlib.sha256(skyband.read_bytes()).hexdigest()
    load0 = os.getloadavg()
    env = dict(os.environ)
    env["PATH"] = f"{rbin}{os.pathsep}{env.get('PATH', '')}"
    lib = rbin.parent / "lib"
    env["RAYPATH"] = os.pathsep.join(["."] + ([str(lib)] if lib.is_dir() else []) +
                                     ([env["RAYPATH"]] if env.get("RAYPATH") else []))
    run = Runner(env, work)
    log = lambda *a: print(*a, file=sys.stderr, flush=True)  # noqa: E731
    log(f"work folder {work}; Radiance from {rbin}")

    scene = tomllib.loads(SCENE.read_text())
    rho_g = scene.get("ground", {}).get("reflectance", 0.2)
    occ = occupied_mask()
    assert occ.sum() == 3650

    # ---- inputs
    run.run("make_weather", [sys.executable, MAKE_WEATHER, work / "W.epw"])
    loc = (work / "W.epw").read_text().splitlines()[0].split(",")
    site = dict(lat=float(loc[6]), lon=float(loc[7]), tz=float(loc[8]), elev=float(loc[9]))
    pts = write_points(work)
    npts = len(pts)

    # ---- skyband
    def skyband_run(label, scene_path, epw, out):
        run.run(label, [skyband, "annual", scene_path, "--weather", epw, "--points", work / "P.csv",
                        "-o", work / f"{out}.csv", "--hourly", work / f"{out}.npy"])
        h = np.load(work / f"{out}.npy").astype(np.float64)
        assert h.shape == (npts, 8760), h.shape
        return h

    log(f"skyband annual (glazed window, the example scene) x {args.repeat} ...")
    sb = {"glazed": skyband_run("skyband", SCENE, work / "W.epw", "out")}
    sb_same = True
    for k in range(2, args.repeat + 1):
        sb_same &= np.array_equal(skyband_run(f"skyband_{k}", SCENE, work / "W.epw", f"out_{k}"), sb["glazed"])
    log("skyband annual (opening) ...")
    sb["opening"] = skyband_run("skyband_opening", opening_scene(work), work / "W.epw", "out_opening")
    sb_csv = {}
    for cfg, out in (("glazed", "out"), ("opening", "out_opening")):
        rows = (work / f"{out}.csv").read_text().splitlines()
        hdr = rows[0].split(",")
        sb_csv[cfg] = {k: np.array([float(r.split(",")[hdr.index(k)]) for r in rows[1:]])
                       for k in ("mean_lux", "da_300", "sun_hours", "ase_hours")}

    # ---- Radiance two-phase
    rooms = {"glazed": write_radiance_room(work, scene, True, "room_glazed.rad"),
             "opening": write_radiance_room(work, scene, False, "room_opening.rad")}
    (work / "sky1.rad").write_text(SKY_RAD.format(mf=1))
    run.run("epw2wea", ["epw2wea", work / "W.epw", work / "W.wea"])
    wea_head = (work / "W.wea").read_text().splitlines()[:6]

    def rflux(label, room, extra=(), mf=1, ab_args=None):
        out = work / f"dc_{label}.mtx"
        a = list(ab_args or rflux_args) + list(extra)
        run.run(f"rfluxmtx_{label}", ["rfluxmtx", *a, "-faf", "-y", str(npts), "-", f"sky{mf}.rad", room],
                stdin=work / "pts.txt", stdout=out)
        m = read_rmtx(out)
        assert m.shape == (npts, 144 * mf * mf + 2, 3), m.shape
        return m

    g = f"{rho_g:g}"
    log("gendaymtx ...")
    run.run("gendaymtx", ["gendaymtx", "-m", "1", "-g", g, g, g, "-of", work / "W.wea"],
            stdout=work / "sky.mtx")
    rad, dc, noise_res = {}, {}, {}
    sky = read_rmtx(work / "sky.mtx")
    assert sky.shape == (146, 8760, 3)
    nrf = max(2, args.repeat)
    for cfg in ("glazed", "opening"):
        log(f"rfluxmtx ({cfg}) x {nrf} ...")
        runs = []
        for k in range(1, nrf + 1):
            if k > 1:
                time.sleep(1.1)  # rcontrib seeds from time(0): the next run gets another seed
            dc[f"{cfg}_{k}"] = rflux(f"{cfg}_{k}", rooms[cfg])
            runs.append(dc_times_sky(dc[f"{cfg}_{k}"], sky))
        dc[cfg] = dc[f"{cfg}_1"]
        run.run(f"dctimestep_{cfg}", ["dctimestep", "-of", work / f"dc_{cfg}_1.mtx", work / "sky.mtx"],
                stdout=work / f"ill_{cfg}.mtx")
        ill = read_rmtx(work / f"ill_{cfg}.mtx")
        assert ill.shape == (npts, 8760, 3), ill.shape
        rad[cfg] = to_lux(ill)
        rad[cfg + "_2"] = runs[1]
        rad[cfg + "_runs"] = runs
        noise_res[cfg] = noise(rad[cfg], runs[1], occ)
        pairs = [noise(runs[i], runs[j], occ) for i in range(nrf) for j in range(i + 1, nrf)]
        noise_res[cfg + "_pairs"] = {k: math.sqrt(np.mean([q[k] ** 2 for q in pairs])) for k in ("rms_rel", "rms_dd")}
    np_check = np.abs(dc_times_sky(dc["glazed"], sky) - rad["glazed"]).max()

    # ---- diagnostics
    diag = []  # (what, side, comparison dict)
    resid = []
    extra_info = {}
    if not args.no_diagnostics:
        log("diagnostics ...")
        # exact direct sun: gendaymtx's own suns (-D) traced with rcontrib -ab 0
        run.run("gendaymtx_sun", ["gendaymtx", "-m", "1", "-g", g, g, g, "-d", "-of", work / "W.wea"],
                stdout=work / "sky_sun.mtx")
        run.run("gendaymtx_sky", ["gendaymtx", "-m", "1", "-g", g, g, g, "-s", "-of", work / "W.wea"],
                stdout=work / "sky_nosun.mtx")
        run.run("gendaymtx_D", ["gendaymtx", "-n", "-D", work / "suns.rad", "-M", work / "suns.mod",
                                "-g", g, g, g, work / "W.wea"])
        sky_sun = read_rmtx(work / "sky_sun.mtx")
        sky_sun[0] = 0.0  # the ground row: -d leaves the (sky + sun) ground in it; DC(-ab 1) sees no ground anyway
        sky_nosun = read_rmtx(work / "sky_nosun.mtx")
        mods = (work / "suns.mod").read_text().split()
        hour_of_mod = np.array([int(m[len("solar"):]) // 60 for m in mods])
        # the suns as light sources carry gendaymtx's radiance: check against the patch suns
        sun_rgb = {}
        for blk in (work / "suns.rad").read_text().split("void light ")[1:]:
            t = blk.split()
            sun_rgb[t[0]] = [float(v) for v in t[4:7]]
        sun_rgb = np.array([sun_rgb[m] for m in mods])  # (suns, 3) radiance, W/sr/m2
        omega = 2 * math.pi * (1 - math.cos(math.radians(0.533 / 2)))
        sun_lux = to_lux(sun_rgb) * omega
        omega_patch = patch_solid_angles(1)
        patch_lux = EFFICACY * np.einsum("ph,p->h", to_lux(sky_sun) / EFFICACY, omega_patch)
        ok = sun_lux > 1.0
        extra_info["sun_check"] = np.abs(sun_lux[ok] / patch_lux[hour_of_mod[ok]] - 1).max() if ok.any() else 0
        hi12 = ["-I+", "-ab", "12", "-lr", "-14", "-ad", args.hi_ad, "-lw", args.hi_lw, "-n", "2"]
        hi6 = with_option(with_option(hi12, "-ab", "6"), "-lr", "-10")
        ab1 = ["-I+", "-ab", "1", "-ad", "65536", "-lw", "1e-6", "-n", "2"]
        extra_info["hi12"], extra_info["hi6"] = hi12, hi6
        (work / "sky4.rad").write_text(SKY_RAD.format(mf=4))
        # the same year without direct sun (DNI = 0, GHI = DHI): a sky-only year for both programs
        set_no_direct(work / "W.epw", work / "W_nodni.epw")
        run.run("epw2wea_nodni", ["epw2wea", work / "W_nodni.epw", work / "W_nodni.wea"])
        skies4 = {}
        for lab, flags, wea in (("sky4", [], "W.wea"), ("sky4_sun", ["-d"], "W.wea"), ("sky4_nosun", ["-s"], "W.wea"),
                                ("sky4_nodni", [], "W_nodni.wea")):
            run.run(f"gendaymtx_{lab}", ["gendaymtx", "-m", "4", "-g", g, g, g, *flags, "-of", work / wea],
                    stdout=work / f"{lab}.mtx")
            skies4[lab] = read_rmtx(work / f"{lab}.mtx")
            (work / f"{lab}.mtx").unlink()  # 240 MB each
        skies4["sky4_sun"][0] = 0.0
        for cfg in ("glazed", "opening"):
            # direct view of the patches (-ab 1), many samples (low noise)
            log(f"  {cfg}: direct view of the patches, exact suns ...")
            dc1 = rflux(f"{cfg}_ab1", rooms[cfg], ab_args=ab1)
            dc1_4 = rflux(f"{cfg}_ab1_mf4", rooms[cfg], ab_args=ab1, mf=4)
            oct_ = work / f"suns_{cfg}.oct"
            run.run(f"oconv_suns_{cfg}", ["oconv", rooms[cfg], work / "suns.rad"], stdout=oct_)
            run.run(f"rcontrib_suns_{cfg}", ["rcontrib", "-I+", "-ab", "0", "-dc", "1", "-dt", "0", "-dj", "0",
                                             "-ds", "0", "-n", "2", "-faf", "-y", str(npts),
                                             "-M", work / "suns.mod", oct_],
                    stdin=work / "pts.txt", stdout=work / f"sundirect_{cfg}.mtx")
            # rcontrib writes coefficients (per unit radiance of each sun): times the sun's radiance
            sd = to_lux(read_rmtx(work / f"sundirect_{cfg}.mtx") * sun_rgb[None, :, :])  # (points, suns)
            direct = np.zeros((npts, 8760))
            np.add.at(direct, (slice(None), hour_of_mod), sd)
            patch_direct = dc_times_sky(dc1, sky_sun)
            diag.append((f"sun in 4 patches (two-phase, run 1) vs exact direct sun, {cfg}", "Radiance",
                         compare(rad[cfg], rad[cfg] - patch_direct + direct, occ)))
            # direct-sun hours: skyband's sun_hours / ase_hours against Radiance's exact direct sun
            dsun = direct[:, occ]
            extra_info[f"sunhours_{cfg}"] = (sb_csv[cfg]["sun_hours"], (dsun > 0).sum(axis=1),
                                             sb_csv[cfg]["ase_hours"], (dsun >= 1000).sum(axis=1))
            extra_info[f"direct_sum_{cfg}"] = (patch_direct[:, occ].sum(), direct[:, occ].sum())
            # -ab 6 against -ab 12, both with many samples
            log(f"  {cfg}: rfluxmtx {' '.join(hi12)} (and -ab 6; MF 1 and MF 4) ...")
            dc12 = rflux(f"{cfg}_hi12", rooms[cfg], ab_args=hi12)
            dc6 = rflux(f"{cfg}_hi6", rooms[cfg], ab_args=hi6)
            diag.append((f"-ab 6 vs -ab 12 (-ad {args.hi_ad}), {cfg}", "Radiance",
                         compare(dc_times_sky(dc6, sky), dc_times_sky(dc12, sky), occ)))
            # the reference: Reinhart MF 4, -ab 12, the direct sun exact
            dc12_4 = rflux(f"{cfg}_hi12_mf4", rooms[cfg], mf=4, ab_args=hi12)
            ref = lambda d4: (dc_times_sky(d4, skies4["sky4"]) - dc_times_sky(dc1_4, skies4["sky4_sun"])  # noqa: E731
                              + direct)
            r_ref = ref(dc12_4)
            if cfg == "glazed":
                time.sleep(1.1)
                dc12_4b = rflux(f"{cfg}_hi12_mf4_2", rooms[cfg], mf=4, ab_args=hi12)
                r_refb = ref(dc12_4b)
                noise_res["reference"] = noise(r_ref, r_refb, occ)
                dc12_4 = 0.5 * (dc12_4 + dc12_4b)
                r_ref = 0.5 * (r_ref + r_refb)
                diag.append((f"Tregenza MF 1 vs Reinhart MF 4 sky, no sun (-ab 12 -ad {args.hi_ad}), glazed",
                             "Radiance", compare(dc_times_sky(dc12, sky_nosun),
                                                 dc_times_sky(dc12_4, skies4["sky4_nosun"]), occ)))
            # the sun's interreflected light from MF 1 patches (4 nearest) instead of MF 4 patches
            r_ref1 = dc_times_sky(dc12, sky) - patch_direct + direct
            diag.append((f"sun's interreflected light from MF 1 vs MF 4 patches (direct sun exact), {cfg}",
                         "Radiance", compare(r_ref1, r_ref, occ)))
            rad[cfg + "_ref"] = r_ref
            rad[cfg + "_ref_parts"] = (dc_times_sky(dc12_4, skies4["sky4_nosun"]),
                                       dc_times_sky(dc12_4 - dc1_4, skies4["sky4_sun"]), direct)
            rad[cfg + "_nodni"] = dc_times_sky(dc12_4, skies4["sky4_nodni"])
        del skies4
        # dew point
        set_dew_point(work / "W.epw", work / "W_dew11.epw", 11.0)
        log("skyband annual (dew point 11 C; no direct sun) ...")
        sb["glazed_dew11"] = skyband_run("skyband_dew11", SCENE, work / "W_dew11.epw", "out_dew11")
        diag.append(("EPW dew point vs 11 C everywhere (gendaymtx's .wea value), glazed", "skyband",
                     compare(sb["glazed"], sb["glazed_dew11"], occ)))
        for cfg, sc in (("glazed", SCENE), ("opening", work / "scene_opening.toml")):
            sb[cfg + "_nodni"] = skyband_run(f"skyband_nodni_{cfg}", sc, work / "W_nodni.epw", f"out_nodni_{cfg}")
        for cfg in ("glazed", "opening"):
            resid.append((f"Radiance two-phase (run 1) vs the Radiance reference, {cfg}",
                          compare(rad[cfg], rad[cfg + "_ref"], occ)))
        for cfg in ("glazed", "opening"):
            resid.append((f"skyband vs the Radiance reference, {cfg}", compare(sb[cfg], rad[cfg + "_ref"], occ)))
        resid.append(("skyband with the dew point at 11 C vs the Radiance reference, glazed",
                      compare(sb["glazed_dew11"], rad["glazed_ref"], occ)))
        for cfg in ("glazed", "opening"):
            resid.append((f"no direct sun all year (DNI = 0): skyband vs Radiance DC (MF 4, -ab 12), {cfg}",
                          compare(sb[cfg + "_nodni"], rad[cfg + "_nodni"], occ)))
        # skyband's annual hours against single-instant `skyband points` runs of the same hours
        log("skyband points, single hours ...")
        single = []
        wlines = (work / "W.epw").read_text().splitlines()[8:]
        for cfg, sc in (("glazed", SCENE), ("opening", work / "scene_opening.toml")):
            for (mo, da, hr), nodni in (((6, 21, 13), True), ((7, 27, 13), False), ((11, 8, 13), False)):
                idx = next(i for i, ln in enumerate(wlines) if ln.split(",")[1:4] == [str(mo), str(da), str(hr)])
                f = wlines[idx].split(",")
                dni, dhi, dew = (0.0 if nodni else float(f[14])), float(f[15]), float(f[7])
                st = hour_scene(sc, work / f"hour_{cfg}_{idx}.toml", site, scene, mo, da, hr, dni, dhi, dew)
                out = work / f"hour_{cfg}_{idx}.csv"
                run.run(f"skyband_points_{cfg}_{idx}", [skyband, "points", st, "--points", work / "P.csv", "-o", out])
                rows = out.read_text().splitlines()
                hdr = rows[0].split(",")
                col = lambda k: np.array([float(r.split(",")[hdr.index(k)]) for r in rows[1:]])  # noqa: E731
                tot, ir = col("total_lux"), col("interreflected_lux")
                ann = (sb[cfg + "_nodni"] if nodni else sb[cfg])[:, idx]
                single.append((cfg, f"2021-{mo:02d}-{da:02d} EPW hour {hr}, DNI {dni:g}, DHI {dhi:g} W/m²",
                               tot, ir, ann, rad[cfg + "_nodni"][:, idx] if nodni else None))
        extra_info["single"] = single

    # ---- report
    t = run.times
    P = print
    P("## skyband annual vs Radiance two-phase (rfluxmtx / gendaymtx / dctimestep)\n")
    P(f"Room: examples/annual/scene.toml (examples/room/room.obj, floor {scene['materials']['floor']['reflectance']}, "
      f"wall {scene['materials']['wall']['reflectance']}, ceiling {scene['materials']['ceiling']['reflectance']}, "
      f"window glass τ(0) = {scene['materials']['window']['transmittance']}, ground {rho_g}); "
      f"site {site['lat']} N {site['lon']} E, UTC{site['tz']:+g} (W.epw header; W.wea: "
      f"{'; '.join(wea_head[1:4])}); {npts} points ({NX} x {NY}) at z = {HEIGHT} m, normals up; "
      f"occupied hours: EPW hours {OCC_FIRST}..{OCC_LAST} ({occ.sum()}).\n")
    load1 = os.getloadavg()
    P(f"rfluxmtx {' '.join(rflux_args)}; gendaymtx -m 1 -g {g} {g} {g} (sun in the 4 nearest patches); "
      f"work folder {work}; skyband binary sha256 {sky_sha[:16]}…; Radiance from {rbin}; "
      f"load average (1 min) {load0[0]:.2f} at the start, {load1[0]:.2f} at the end.\n")
    P("### Times (CPU = user + system of the process and its children; median of the runs, "
      "min–max in brackets)\n")
    P("| step | runs | wall s | CPU s |\n|---|---:|---:|---:|")

    def trow(name, labels):
        labels = [lb for lb in labels if lb in t]
        if not labels:
            return None
        w = [t[lb][0] for lb in labels]
        c = [t[lb][1] for lb in labels]
        rng = lambda v: f" ({min(v):.2f}–{max(v):.2f})" if len(v) > 1 else ""  # noqa: E731
        P(f"| {name} | {len(labels)} | {np.median(w):.2f}{rng(w)} | {np.median(c):.2f}{rng(c)} |")
        return float(np.median(w)), float(np.median(c))

    trow("skyband annual, total (glazed, the example scene)", ["skyband"] + [f"skyband_{k}" for k in range(2, 20)])
    trow("skyband annual, total (opening)", ["skyband_opening"])
    rf = trow(f"Radiance rfluxmtx (glazed)", [f"rfluxmtx_glazed_{k}" for k in range(1, 20)])
    trow(f"Radiance rfluxmtx (opening)", [f"rfluxmtx_opening_{k}" for k in range(1, 20)])
    gd = trow("Radiance gendaymtx -m 1 (8760 h)", ["gendaymtx"])
    dt = trow("Radiance dctimestep (glazed)", ["dctimestep_glazed"])
    trow("Radiance dctimestep (opening)", ["dctimestep_opening"])
    ew = trow("Radiance epw2wea", ["epw2wea"])
    P(f"| Radiance two-phase total (glazed: epw2wea + rfluxmtx + gendaymtx + dctimestep) | | "
      f"{ew[0] + rf[0] + gd[0] + dt[0]:.2f} | {ew[1] + rf[1] + gd[1] + dt[1]:.2f} |")
    for lab, name in (("rfluxmtx_glazed_hi12", f"rfluxmtx {' '.join(extra_info.get('hi12', []))} (glazed)"),
                      ("rfluxmtx_glazed_hi6", f"rfluxmtx {' '.join(extra_info.get('hi6', []))} (glazed)"),
                      ("rfluxmtx_glazed_ab1", "rfluxmtx -I+ -ab 1 -ad 65536 -lw 1e-6 -n 2 (glazed)"),
                      ("rcontrib_suns_glazed", "rcontrib -ab 0, one source per sun hour (glazed)")):
        if lab in t:
            P(f"| diagnostics: {name} | 1 | {t[lab][0]:.2f} | {t[lab][1]:.2f} |")
    P("")
    P(f"skyband's {args.repeat} runs gave {'identical' if sb_same else 'DIFFERENT'} hourly results.\n")
    P("### skyband vs Radiance two-phase, per point (Radiance run 1 is the reference)\n")
    P("| window | mean lux skyband / Radiance | mean rel. diff. | mean abs rel. | worst rel. (x, y) "
      "| DA300 skyband / Radiance (mean %) | mean DA diff. (pp) | mean abs (pp) | worst (pp, x, y) "
      "| sDA300/50 skyband / Radiance |")
    P("|---|---|---:|---:|---:|---|---:|---:|---:|---|")
    comp = {}
    pxy = lambda i: f"at ({pts[i][0]:.2f}, {pts[i][1]:.2f})"  # noqa: E731
    for cfg in ("glazed", "opening"):
        c = comp[cfg] = compare(sb[cfg], rad[cfg], occ)
        P(f"| {cfg} | {c['mean_a']:.1f} / {c['mean_b']:.1f} | {pct(c['mean_rel'])} | {100 * c['mean_abs_rel']:.2f} % "
          f"| {pct(c['worst_rel'])} {pxy(c['worst_rel_point'])} | {c['da_a']:.1f} / {c['da_b']:.1f} "
          f"| {c['mean_dd']:+.2f} | {c['mean_abs_dd']:.2f} | {c['worst_dd']:+.2f} {pxy(c['worst_dd_point'])} "
          f"| {c['sda_a']:.1f} / {c['sda_b']:.1f} % |")
    P("")
    for cfg in ("glazed", "opening"):
        c = compare(sb[cfg], np.mean(rad[cfg + "_runs"], axis=0), occ)
        P(f"Against the mean of the {len(rad[cfg + '_runs'])} Radiance runs ({cfg}): mean rel. {pct(c['mean_rel'])}, mean abs "
          f"{100 * c['mean_abs_rel']:.2f} %, worst {pct(c['worst_rel'])}; DA300 mean abs {c['mean_abs_dd']:.2f} pp, "
          f"worst {c['worst_dd']:+.2f} pp.")
    for cfg in ("glazed", "opening"):
        c = comp[cfg]
        P(f"DA300 relative differences ({cfg}, points with Radiance DA300 > 0): mean abs "
          f"{100 * c['mean_abs_reld']:.2f} %, worst {pct(c['worst_reld'])}.")
    P("")
    P("### Radiance run-to-run noise (rfluxmtx reruns; rcontrib seeds from the clock)\n")
    P("| runs | RMS rel. diff. of annual means, runs 1–2 | max | RMS DA300 diff. (pp), runs 1–2 | max (pp) "
      "| RMS over all pairs of runs: means / DA300 |")
    P("|---|---:|---:|---:|---:|---|")
    for cfg in ("glazed", "opening"):
        n, q = noise_res[cfg], noise_res[cfg + "_pairs"]
        P(f"| {cfg}, rfluxmtx {' '.join(rflux_args)}, {len(rad[cfg + '_runs'])} runs | {100 * n['rms_rel']:.2f} % "
          f"| {100 * n['max_rel']:.2f} % | {n['rms_dd']:.2f} | {n['max_dd']:.2f} "
          f"| {100 * q['rms_rel']:.2f} % / {q['rms_dd']:.2f} pp |")
    if "reference" in noise_res:
        n = noise_res["reference"]
        P(f"| glazed, the reference below (rfluxmtx {' '.join(extra_info['hi12'])}, MF 4, exact direct sun), 2 runs (the reference is their mean) "
          f"| {100 * n['rms_rel']:.2f} % | {100 * n['max_rel']:.2f} % | {n['rms_dd']:.2f} | {n['max_dd']:.2f} | |")
    P("\n(The RMS difference of two independent runs is √2 × one run's RMS error.)\n")
    if diag:
        P("### Diagnostics: one modelling difference at a time (first vs second; per point)\n")
        P("| change | side | mean rel. diff. | mean abs rel. | worst rel. | mean DA300 diff. (pp) | mean abs (pp) | worst (pp) |")
        P("|---|---|---:|---:|---:|---:|---:|---:|")
        for what, side, c in diag:
            P(f"| {what} | {side} | {pct(c['mean_rel'])} | {100 * c['mean_abs_rel']:.2f} % | {pct(c['worst_rel'])} "
              f"| {c['mean_dd']:+.2f} | {c['mean_abs_dd']:.2f} | {c['worst_dd']:+.2f} |")
        P("")
        P("### Against a Radiance reference with the sun, patch and bounce differences removed\n")
        P(f"Reference: DC(rfluxmtx {' '.join(extra_info['hi12'])}, Reinhart MF 4 receiver, 2305 + 1 patches; "
          "glazed: the mean of two runs) × the gendaymtx -m 4 sky with its sun in the 4 nearest MF 4 patches, "
          "minus DC(-ab 1 -ad 65536, MF 4) × the sun-only patches (gendaymtx -m 4 -d), plus the exact direct sun "
          "of gendaymtx's own sun positions and intensities (gendaymtx -D, rcontrib -ab 0, one 0.533° source per "
          "hour): the direct sun exact, the sun's interreflected light from MF 4 patches, up to 12 bounces.\n")
        P("| comparison | mean rel. diff. | mean abs rel. | worst rel. | mean DA300 diff. (pp) | mean abs (pp) | worst (pp) |")
        P("|---|---:|---:|---:|---:|---:|---:|")
        for what, c in resid:
            P(f"| {what} | {pct(c['mean_rel'])} | {100 * c['mean_abs_rel']:.2f} % | {pct(c['worst_rel'])} "
              f"| {c['mean_dd']:+.2f} | {c['mean_abs_dd']:.2f} | {c['worst_dd']:+.2f} |")
        P("")
        P("Per-point relative difference of the annual mean (%), skyband vs the Radiance reference, glazed; "
          "rows from the window (y = 0.25 m) to the back wall (y = 3.75 m), columns x = 0.17 … 3.83 m:\n")
        ma, _ = metrics(sb["glazed"], occ)
        mb, _ = metrics(rad["glazed_ref"], occ)
        rel = (100 * (ma - mb) / mb).reshape(NY, NX)
        P("| y \\ x | " + " | ".join(f"{(i + 0.5) * ROOM[0] / NX:.2f}" for i in range(NX)) + " |")
        P("|---" * (NX + 1) + "|")
        for j in range(NY):
            P(f"| {(j + 0.5) * ROOM[1] / NY:.2f} | " + " | ".join(f"{v:+.1f}" for v in rel[j]) + " |")
        P("")
        P(f"Annual mean illuminance (lx) at x = {(NX // 2 - 0.5) * ROOM[0] / NX:.2f} m, skyband / reference / "
          "two-phase run 1 (glazed), by depth: " + "; ".join(
              f"y {(j + 0.5) * ROOM[1] / NY:.2f}: {ma.reshape(NY, NX)[j, NX // 2 - 1]:.0f} / "
              f"{mb.reshape(NY, NX)[j, NX // 2 - 1]:.0f} / "
              f"{metrics(rad['glazed'], occ)[0].reshape(NY, NX)[j, NX // 2 - 1]:.0f}" for j in range(NY)) + ".\n")
        P("The reference's parts (glazed; mean over the occupied hours, lx) by depth y: "
          + "; ".join(f"y {(j + 0.5) * ROOM[1] / NY:.2f}: sky {v[0]:.0f}, sun interreflected {v[1]:.0f}, "
                      f"direct sun {v[2]:.0f}" for j, v in enumerate(zip(*[metrics(x, occ)[0].reshape(NY, NX).mean(axis=1)
                                                                          for x in rad['glazed_ref_parts']]))) + ".\n")
        P("### skyband's annual hours against single-instant `skyband points` runs of the same hours\n")
        P("Relative difference (%) of the annual run's hour against `skyband points` with that hour's Perez sky and "
          "sun (the same scene, points, site and sun time), by depth y (row means); for the hour of the year without "
          "direct sun also `skyband points` against Radiance (DC MF 4, -ab 12 -ad " + args.hi_ad + ", that hour). "
          "IR = interreflected light of the single-instant run (share of its total).\n")
        P("| window | hour | compared | " + " | ".join(f"y {(j + 0.5) * ROOM[1] / NY:.2f}" for j in range(NY)) + " |")
        P("|---|---|---" + "|---:" * NY + "|")
        rowm = lambda x: x.reshape(NY, NX).mean(axis=1)  # noqa: E731
        for cfg, what, tot, ir, ann, radh in extra_info["single"]:
            P(f"| {cfg} | {what} | annual vs single | " + " | ".join(f"{v:+.2f}" for v in 100 * (rowm(ann) / rowm(tot) - 1)) + " |")
            P(f"| | | IR share of single | " + " | ".join(f"{v:.0f} %" for v in 100 * rowm(ir) / rowm(tot)) + " |")
            if radh is not None:
                P(f"| | | single vs Radiance | " + " | ".join(f"{v:+.2f}" for v in 100 * (rowm(tot) / rowm(radh) - 1)) + " |")
        P("")
        P("### Direct-sun hours (occupied), skyband vs Radiance's exact direct sun (gendaymtx's sun positions)\n")
        P("| window | sum of sun hours skyband / Radiance | max per-point diff. | hours ≥ 1000 lx skyband / Radiance "
          "| max per-point diff. |")
        P("|---|---|---:|---|---:|")
        for cfg in ("glazed", "opening"):
            a, b, c_, d = extra_info[f"sunhours_{cfg}"]
            P(f"| {cfg} | {a.sum():.0f} / {b.sum():.0f} | {np.abs(a - b).max():.0f} | {c_.sum():.0f} / {d.sum():.0f} "
              f"| {np.abs(c_ - d).max():.0f} |")
        P("")
        for cfg in ("glazed", "opening"):
            pdir, edir = extra_info[f"direct_sum_{cfg}"]
            P(f"Direct sun on the points over the occupied hours ({cfg}): via the patches "
              f"(DC -ab 1 × gendaymtx -d) {pdir / npts / occ.sum():.1f} lx, exact {edir / npts / occ.sum():.1f} lx "
              f"(mean over points and hours).")
        P(f"Checks: gendaymtx -D sun illuminance vs its patch sun (sum of patch radiance × solid angle): "
          f"max rel. diff. {extra_info['sun_check']:.2e}.")
    P(f"Checks: dctimestep vs numpy DC × sky: max abs diff. {np_check:.3g} lx; skyband out.csv mean_lux vs "
      f"the mean of out.npy: max abs diff. {np.abs(sb_csv['glazed']['mean_lux'] - metrics(sb['glazed'], occ)[0]).max():.3g} lx; "
      f"da_300: {np.abs(sb_csv['glazed']['da_300'] - metrics(sb['glazed'], occ)[1]).max():.3g} pp.")


def with_option(opts: list[str], flag: str, value: str) -> list[str]:
    out = list(opts)
    out[out.index(flag) + 1] = value
    return out


def patch_solid_angles(mf: int) -> np.ndarray:
    """gendaymtx's patch solid angles (rh_init): ground, the rings, the zenith cap."""
    tnaz = [30, 30, 24, 24, 18, 12, 6]
    alpha = (math.pi / 2) / (7 * mf + 0.5)
    dom = [2 * math.pi]
    for i in range(7 * mf):
        n = tnaz[i // mf] * mf
        dom += [2 * math.pi * (math.sin(alpha * (i + 1)) - math.sin(alpha * i)) / n] * n
    dom.append(2 * math.pi * (1 - math.cos(alpha * 0.5)))
    return np.array(dom)


if __name__ == "__main__":
    main()
