"""The engine through Python against references it did not produce
(docs/formulas.md §1, §2.2, §2.3, §7): closed forms, published test vectors and the
recomputed CIE 171:2006 values."""

from __future__ import annotations

import math

import numpy as np
import pytest

import skyband
from skyband.sky import Blend, CIEClear, CIEGeneral, CIEOvercast, Uniform

from conftest import points_5_11, room_5_11

LZ = 1000.0


def open_scene(model: str, ground: float = 0.0) -> skyband.Scene:
    return skyband.Scene.from_dict(
        {"sky": {"model": model, "zenith_luminance": LZ}, "ground": {"reflectance": ground}}
    )


def tilted_normal(beta_deg: float) -> np.ndarray:
    b = math.radians(beta_deg)
    return np.array([0.0, -math.sin(b), math.cos(b)])


# -- §1: unobstructed skies -------------------------------------------------


def test_unobstructed_horizontal_illuminance():
    for model, exact in [("uniform", math.pi * LZ), ("cie-overcast", 7.0 * math.pi / 9.0 * LZ)]:
        r = open_scene(model).illuminance([[0.0, 0.0, 0.0]], [0.0, 0.0, 1.0])
        assert r["sky_lux"][0] == pytest.approx(exact, rel=1e-7)
        assert r["daylight_factor"][0] == pytest.approx(100.0, abs=1e-5)
        assert r["ground_lux"][0] == 0.0
        assert r["sun_lux"][0] == 0.0
        assert r["total_lux"][0] == r["sky_lux"][0]


def test_sky_objects_know_their_horizontal_illuminance():
    # E_h = πL (uniform) and 7π/9·Lz (overcast), docs/formulas.md §1.2.
    assert Uniform(zenith_luminance=LZ).horizontal_illuminance() == pytest.approx(math.pi * LZ, rel=1e-15)
    o = CIEOvercast(zenith_luminance=LZ)
    assert o.horizontal_illuminance() == pytest.approx(7.0 * math.pi / 9.0 * LZ, rel=1e-15)
    # Setting the level by E_h gives it back; Lz/Eh = 9/(7π).
    o2 = CIEOvercast(horizontal_illuminance=10_000.0)
    assert o2.horizontal_illuminance() == 10_000.0
    assert o2.zenith_luminance / 10_000.0 == pytest.approx(9.0 / (7.0 * math.pi), rel=1e-14)


BETAS = [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0, 105.0, 120.0, 135.0, 150.0, 180.0]
SHEET_TABLE = {
    "cie-overcast": [1, 0.97431, 0.90320, 0.79747, 0.66943, 0.53171, 0.39618, 0.27289, 0.16943, 0.09036, 0.03718, 0],
    "uniform": [1, 0.98296, 0.93301, 0.85355, 0.75, 0.62941, 0.5, 0.37059, 0.25, 0.14645, 0.06699, 0],
}


@pytest.mark.parametrize("model", ["cie-overcast", "uniform"])
def test_tilted_planes_match_the_sheet_table(model):
    scene = open_scene(model)
    eh = scene.horizontal_illuminance
    normals = np.array([tilted_normal(b) for b in BETAS])
    r = scene.illuminance(np.zeros((len(BETAS), 3)), normals)
    np.testing.assert_allclose(r["sky_lux"] / eh, SHEET_TABLE[model], atol=1e-5)
    assert np.all(r["ground_lux"] == 0.0)


def test_tilted_planes_match_the_closed_form():
    # Overcast: E(β) = Lz [π(1 + cos β)/6 + 4((π − β) cos β + sin β)/9], docs/formulas.md §1.2.
    betas = np.array([7.0, 37.0, 81.0, 100.0, 163.0, 179.0])
    b = np.radians(betas)
    want = LZ * (np.pi * (1 + np.cos(b)) / 6 + 4 * ((np.pi - b) * np.cos(b) + np.sin(b)) / 9)
    scene = open_scene("cie-overcast")
    r = scene.illuminance(np.zeros((len(b), 3)), np.array([tilted_normal(x) for x in betas]))
    np.testing.assert_allclose(r["sky_lux"], want, atol=1e-5 * scene.horizontal_illuminance)


def test_ground_light_on_tilted_planes():
    # E_g = ρ_g E_gh (1 − cos β)/2 for an infinite uniform ground (docs/formulas.md §11).
    rho = 0.3
    for model in ["uniform", "cie-overcast"]:
        scene = open_scene(model, ground=rho)
        eh = scene.horizontal_illuminance
        betas = np.array([0.0, 30.0, 90.0, 135.0, 180.0])
        r = scene.illuminance(np.zeros((5, 3)), np.array([tilted_normal(x) for x in betas]))
        want = rho * eh * (1 - np.cos(np.radians(betas))) / 2
        np.testing.assert_allclose(r["ground_lux"], want, atol=1e-9 * eh)


def test_direct_sun_is_en_cos_incidence():
    scene = skyband.Scene.from_dict(
        {
            "sky": {"model": "cie-overcast", "zenith_luminance": LZ},
            "sun": {"altitude": 30.0, "azimuth": 200.0, "direct_normal_illuminance": 80_000.0},
        }
    )
    r = scene.illuminance([[0.0, 0.0, 0.0]], [0.0, 0.0, 1.0])
    assert r["sun_lux"][0] == pytest.approx(40_000.0, rel=1e-12)
    assert r["total_lux"][0] == r["sky_lux"][0] + r["sun_lux"][0]
    assert scene.direct_normal_illuminance == 80_000.0
    assert scene.global_horizontal_illuminance == pytest.approx(scene.horizontal_illuminance + 40_000.0)


# -- §1, §2.2: sky luminance ------------------------------------------------


def direction(zenith_deg: float, azimuth_deg: float) -> np.ndarray:
    z, a = math.radians(zenith_deg), math.radians(azimuth_deg)
    return np.array([math.sin(a) * math.sin(z), math.cos(a) * math.sin(z), math.cos(z)])


def test_overcast_luminance_is_moon_spencer():
    o = CIEOvercast(zenith_luminance=LZ)
    z = np.array([0.0, 10.0, 45.0, 80.0, 89.999])
    dirs = np.array([direction(x, 123.0) for x in z])
    np.testing.assert_allclose(o.luminance(dirs), LZ * (1 + 2 * np.cos(np.radians(z))) / 3, rtol=1e-12)
    # Below the horizon the sky gives nothing; relative luminance its horizon limit.
    assert o.luminance([0.0, 0.0, -1.0]) == 0.0
    assert Uniform(zenith_luminance=5.0).luminance(np.array([[1.0, 2.0, 3.0]] * 4)).tolist() == [5.0] * 4


@pytest.mark.parametrize("sky_type, want", [(1, 0.8325846), (12, 0.4544524), (5, 1.0), (15, 0.2869260), (16, 0.8047379)])
def test_general_sky_published_vectors(sky_type, want):
    # colour-science docstrings (docs/formulas.md §2.2): Z = 45°, Az = 180°, sun Zs = 30°, Az_s = 0°.
    sky = CIEGeneral(sky_type, sun=(60.0, 0.0))
    got = sky.relative_luminance(direction(45.0, 180.0))
    assert got.shape == ()
    assert float(got) == pytest.approx(want, abs=5e-8)


# Eh/Lz of the ISO 15469 skies at solar altitude 30° and 60° (docs/formulas.md §2.3).
EH_OVER_LZ = {
    1: (2.4495, 2.4495), 2: (2.5566, 2.0860), 5: (3.1416, 3.1416), 7: (3.6730, 2.4212),
    9: (4.5528, 3.4593), 12: (6.3941, 3.1906), 13: (6.9952, 3.0259), 15: (8.1160, 3.0159),
    16: (2.4435, 2.4435),
}


@pytest.mark.parametrize("sky_type", sorted(EH_OVER_LZ))
def test_general_sky_horizontal_illuminance_matches_the_sheet(sky_type):
    for alt, want in zip((30.0, 60.0), EH_OVER_LZ[sky_type]):
        sky = CIEGeneral(sky_type, sun=(alt, 77.0), zenith_luminance=1.0)
        assert sky.horizontal_illuminance() == pytest.approx(want, abs=1.5e-4)


def test_horizontal_illuminance_is_the_integral_of_luminance():
    # Brute-force hemisphere quadrature of the vectorised luminance
    # (Gauss–Legendre in cos Z, uniform in azimuth) against the engine's E_h.
    sun = skyband.SunPosition(35.0, 140.0)
    skies = [
        CIEClear(sun, zenith_luminance=2000.0),
        CIEGeneral(12, sun, zenith_luminance=2000.0),
        CIEGeneral(8, sun, zenith_luminance=2000.0),
        Blend(CIEOvercast(), CIEGeneral(14, sun), 0.4, zenith_luminance=2000.0),
    ]
    mu, w = np.polynomial.legendre.leggauss(160)
    mu, w = 0.5 * (mu + 1.0), 0.5 * w  # cos Z in (0, 1)
    phi = (np.arange(720) + 0.5) * (2 * np.pi / 720)
    s = np.sqrt(1 - mu**2)
    dirs = np.stack(
        [np.outer(s, np.sin(phi)), np.outer(s, np.cos(phi)), np.outer(mu, np.ones_like(phi))], axis=-1
    )
    for sky in skies:
        lum = sky.luminance(dirs)
        assert lum.shape == (160, 720)
        eh = np.sum(lum * (mu * w)[:, None]) * (2 * np.pi / 720)
        assert eh == pytest.approx(sky.horizontal_illuminance(), rel=2e-4), sky.name


# -- §7: CIE 171:2006 case 5.11 ---------------------------------------------


def cie171_components(d):
    """The components CIE 171 defines: the sky component and the externally
    reflected one from a uniform ground (skyband's default lights the ground
    as the room shadows it, and adds interreflection)."""
    d["ground"]["model"] = "uniform"
    d["settings"] = {"interreflection": False}
    return d


@pytest.mark.parametrize("opening, hole", [("2x1", [1.0, 3.0, 1.0, 2.0]), ("4x3", [0.0, 4.0, 0.0, 3.0])])
def test_cie171_case_5_11(cie171, opening, hole):
    """Façade openings under all 16 skies, sun altitude 60° azimuth 180°,
    direct sun excluded, ground 0.30: within 1 % or 0.02 percentage points
    of the recomputed reference at every point."""
    computed = cie171["5.11"][opening]["computed"]
    pts = points_5_11()
    points = np.array([p for _, p, _ in pts])
    normals = np.array([n for _, _, n in pts])
    failures = []
    for t in range(1, 17):
        sky = {"model": "cie-general", "type": t, "zenith_luminance": LZ}
        scene = skyband.Scene.from_dict(cie171_components(room_5_11(hole, sky=sky, sun={"altitude": 60.0, "azimuth": 180.0})))
        df = scene.illuminance(points, normals)["daylight_factor"]
        for (name, _, _), got in zip(pts, df):
            want = computed[str(t)].get(name)
            if want is None:
                continue
            if abs(got - want) > max(0.01 * want, 0.02):
                failures.append(f"type {t} point {name}: got {got:.4f}, want {want:.4f}")
    assert not failures, "\n".join(failures)


def test_cie171_scene_sky_is_the_same_object():
    sky = {"model": "cie-general", "type": 12, "zenith_luminance": LZ}
    scene = skyband.Scene.from_dict(room_5_11([1, 3, 1, 2], sky=sky, sun={"altitude": 60.0, "azimuth": 180.0}))
    obj = CIEGeneral(type=12, sun=(60.0, 180.0), zenith_luminance=LZ)
    assert scene.sky == obj
    assert isinstance(scene.sky, CIEGeneral)
    assert scene.sky.horizontal_illuminance() == obj.horizontal_illuminance() == scene.horizontal_illuminance
