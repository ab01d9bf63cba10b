"""skyband.read_epw and the annual metrics (the Rust implementations through
the binding) against files written field by field here, hand-computed
values, a small independent numpy implementation written in this file and,
when it is installed, the honeybee-radiance-postprocess package."""

from __future__ import annotations

import numpy as np
import pytest

import skyband
from skyband import annual

HEADER = """LOCATION,Golden,CO,USA,TMY3,724666,39.74,-105.18,-7.0,1829.0
DESIGN CONDITIONS,0
TYPICAL/EXTREME PERIODS,0
GROUND TEMPERATURES,0
HOLIDAYS/DAYLIGHT SAVINGS,No,0,0,0
COMMENTS 1,test
COMMENTS 2,
DATA PERIODS,1,1,Data,Sunday, 1/ 1,12/31
"""
DAYS = [31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31]


def epw_text(special=None) -> str:
    rows = [HEADER]
    for m, n in enumerate(DAYS, start=1):
        for d in range(1, n + 1):
            for h in range(1, 25):
                # Fields 7, 8 dry bulb and dew point; 14-16 radiation; 17-19 illuminance.
                dew = "99.9" if (m, d, h) == (1, 2, 3) else "4.5"
                dni = "9999" if (m, d, h) == (1, 2, 3) else str(h)
                row = (
                    f"2001,{m},{d},{h},0,flags,21.0,{dew},50,81000,0,1415,300,"
                    f"{10 * h},{dni},{d},{100 * h},999999,{1000 * d},0,0,0,0,0,0,0,9,9,0,0,0,0,0,0,0\n"
                )
                if special:
                    row = special(m, d, h) or row
                rows.append(row)
    return "".join(rows)


def test_read_epw_gives_header_and_hourly_arrays(tmp_path):
    p = tmp_path / "golden.epw"
    p.write_text(epw_text())
    w = skyband.read_epw(p)
    assert (w.city, w.latitude, w.longitude, w.time_zone, w.elevation) == ("Golden", 39.74, -105.18, -7.0, 1829.0)
    assert w.direct_normal_irradiance.shape == (8760,)
    assert w.direct_normal_irradiance.dtype == np.float64
    # Field 15 is the direct normal radiation (= the hour here), field 16 the diffuse (= the day).
    assert w.direct_normal_irradiance[13] == 14.0
    assert w.diffuse_horizontal_irradiance[24 * 40] == 10.0
    assert w.dew_point[0] == 4.5
    # Missing values are NaN, never 0: 2 January hour 3.
    i = 24 + 2
    assert (w.month[i], w.day[i], w.hour[i]) == (1, 2, 3)
    assert np.isnan(w.dew_point[i]) and np.isnan(w.direct_normal_irradiance[i])
    assert np.isnan(w.direct_normal_illuminance).all()
    assert w.diffuse_horizontal_illuminance[24 * 40] == 10_000.0
    assert not w.leap_day_dropped


def test_read_epw_errors_name_file_line_and_field(tmp_path):
    bad = epw_text(lambda m, d, h: "2001,1,1,5,0,x,1,1,1,1,0,0,0,0,-3,1\n" if (m, d, h) == (1, 1, 5) else None)
    p = tmp_path / "bad.epw"
    p.write_text(bad)
    with pytest.raises(skyband.InputError) as e:
        skyband.read_epw(p)
    assert f"{p}:13: direct normal radiation:" in str(e.value)
    with pytest.raises(skyband.InputError):
        skyband.read_epw(tmp_path / "missing.epw")


# ----- an independent implementation of the definitions (docs/annual.md) -----


def ref_da(ill, occ, t=300.0):
    x = ill[:, occ]
    return 100.0 * (x >= t).sum(axis=1) / x.shape[1]


def ref_cda(ill, occ, t=300.0):
    x = ill[:, occ]
    return 100.0 * np.minimum(x / t, 1.0).mean(axis=1)


def ref_udi(ill, occ, lo=100.0, hi=3000.0):
    x = ill[:, occ]
    n = x.shape[1]
    return (100.0 * (x < lo).sum(1) / n, 100.0 * ((x >= lo) & (x <= hi)).sum(1) / n, 100.0 * (x > hi).sum(1) / n)


def ref_ase(direct, occ, t=1000.0, hours=250):
    h = (direct[:, occ] > t).sum(axis=1)
    return 100.0 * (h > hours).mean(), h


def random_year(seed, points=40):
    rng = np.random.default_rng(seed)
    # Multiples of 50 lx, so that many values sit exactly on 100, 300, 1000, 3000.
    ill = 50.0 * rng.integers(0, 80, size=(points, 8760))
    direct = np.where(rng.random((points, 8760)) < 0.08, 50.0 * rng.integers(0, 60, size=(points, 8760)), 0.0)
    return ill, direct


def test_occupied_window():
    occ = annual.occupied_hours()
    assert occ.shape == (8760,) and occ.sum() == 3650
    assert list(np.flatnonzero(occ[:24])) == list(range(8, 18))  # EPW hours 9..18
    assert annual.occupied_hours(0, 24).sum() == 8760
    with pytest.raises(skyband.InputError):
        annual.occupied_hours(18, 8)


@pytest.mark.parametrize("seed", [1, 2])
def test_metrics_against_the_independent_implementation(seed):
    ill, direct = random_year(seed)
    occ = annual.occupied_hours()
    np.testing.assert_allclose(annual.da(ill, occ), ref_da(ill, occ), rtol=0, atol=1e-9)
    np.testing.assert_allclose(annual.cda(ill, occ), ref_cda(ill, occ), rtol=0, atol=1e-9)
    for got, want in zip(annual.udi(ill, occ), ref_udi(ill, occ)):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-9)
    da = ref_da(ill, occ)
    assert annual.sda(ill, occ) == pytest.approx(100.0 * (da >= 50.0).mean(), abs=1e-12)
    pct, hours = annual.ase(direct, occ)
    want_pct, want_hours = ref_ase(direct, occ)
    assert list(hours) == list(want_hours)
    assert pct == pytest.approx(want_pct, abs=1e-12)
    np.testing.assert_allclose(annual.mean_illuminance(ill, occ), ill[:, occ].mean(axis=1), rtol=1e-12)
    # float32 input gives the same.
    np.testing.assert_allclose(annual.da(ill.astype(np.float32), occ), ref_da(ill, occ), atol=1e-9)


def test_ase_edges_exactly_250_hours_and_1000_lux():
    direct = np.zeros((3, 600))
    direct[0, :251] = 1000.5  # 251 hours: over-lit
    direct[1, :250] = 9000.0  # exactly 250: not
    direct[2, :500] = 1000.0  # at 1000 lx: no hour counts
    pct, hours = annual.ase(direct)
    assert list(hours) == [251, 250, 0]
    assert pct == pytest.approx(100.0 / 3.0)


def test_missing_values_are_left_out():
    ill = np.array([[300.0, np.nan, 0.0, 600.0], [np.nan] * 4])
    da = annual.da(ill)
    assert da[0] == pytest.approx(200.0 / 3.0)
    assert np.isnan(da[1])
    assert annual.sda(ill) == 100.0  # the all-missing point is left out


def test_en17037_hand_case_and_daylight_hours():
    d = np.array([5.0, 10.0, np.nan, 10.0, 0.0, 7.0])
    assert list(annual.daylight_hours(d, 3)) == [False, True, False, True, False, True]
    # 20 points, 2 daylight hours: 10 at 750 lx, 9 at 500, 1 at 499 -> high met.
    hour = np.full(20, 500.0)
    hour[:10] = 750.0
    hour[19] = 499.0
    ill = np.stack([hour, hour], axis=1)
    r = annual.en17037(ill, np.array([True, True]))
    assert r["level"] == "high"
    assert r["high"]["target_hours_percent"] == 100.0
    assert r["high"]["minimum_hours_percent"] == 100.0
    r = annual.en17037(np.zeros((20, 2)), np.array([True, True]))
    assert r["level"] is None


def test_against_honeybee_radiance_postprocess():
    """The same metrics from honeybee-radiance-postprocess, where it is
    installed (it pins numpy 2.1.0 and CuPy, so it is not in
    requirements-test.txt). It counts ASE points with >= 250 hours where LM-83
    says more than 250; the matrices here have no point at exactly 250."""
    hb = pytest.importorskip("honeybee_radiance_postprocess.metrics")
    for seed in (3, 4):
        ill, direct = random_year(seed)
        occ = annual.occupied_hours()
        x = ill[:, occ]
        np.testing.assert_allclose(annual.da(ill, occ), hb.da_array2d(x, x.shape[1], 300), atol=1e-9)
        np.testing.assert_allclose(annual.cda(ill, occ), hb.cda_array2d(x, x.shape[1], 300), atol=1e-9)
        np.testing.assert_allclose(annual.udi(ill, occ)[1], hb.udi_array2d(x, x.shape[1], 100, 3000), atol=1e-9)
        assert annual.sda(ill, occ) == pytest.approx(100.0 * hb.sda_array2d(x, 50, 300, x.shape[1]))
        pct, hours = annual.ase(direct, occ)
        hb_pct, hb_hours = hb.ase_array2d(direct[:, occ], 250, 1000)
        assert list(hours) == list(hb_hours)
        assert 250 not in set(hours)
        assert pct == pytest.approx(hb_pct)


def test_perez_scene_from_python():
    """A Perez sky in a scene dict: open ground gets the efficacy model's
    diffuse illuminance (computed here by hand, bin 6) and the sky object
    is the base Sky class."""
    import math

    s = skyband.Scene.from_dict(
        {
            "sky": {
                "model": "perez",
                "direct_normal_irradiance": 600.0,
                "diffuse_horizontal_irradiance": 120.0,
                "day_of_year": 172,
            },
            "sun": {"altitude": 40.0, "azimuth": 180.0},
            "ground": {"reflectance": 0.0},
        }
    )
    z = math.radians(50.0)
    m = 1.0 / (math.cos(z) + 0.15 * (93.885 - 50.0) ** -1.253)
    g = 2.0 * math.pi * 171 / 365
    e0 = 1.00011 + 0.034221 * math.cos(g) + 0.00128 * math.sin(g) + 0.000719 * math.cos(2 * g) + 0.000077 * math.sin(2 * g)
    delta = 120.0 * m / (1367.0 * e0)
    dv = 120.0 * (106.42 + 3.83 * 2.0 - 36.15 * math.cos(z) - 28.83 * math.log(delta))
    assert s.horizontal_illuminance == pytest.approx(dv, rel=1e-12)
    r = s.illuminance([[0.0, 0.0, 0.0]], [0.0, 0.0, 1.0])
    assert r["sky_lux"][0] == pytest.approx(dv, rel=1e-5)
    assert type(s.sky).__name__ == "Sky"
    assert 'model="perez"' in repr(s.sky)
