"""Climate-based annual daylight: EPW weather files and annual metrics.

The reader and every metric are the Rust engine's (crate ``skyband-weather``
and ``skyband::analysis::annual``); this module only shapes numpy arrays.
Definitions, sources and edge cases are in ``docs/annual.md``::

    import numpy as np
    import skyband

    weather = skyband.read_epw("site.epw")          # 8760 hours, NaN = missing
    occupied = skyband.annual.occupied_hours()      # 08:00-18:00, 3650 hours
    ill = np.zeros((96, 8760), np.float32)          # points x hours, lux
    skyband.annual.sda(ill, occupied)               # percent of points

Illuminance matrices are (points, hours) arrays of lux; a NaN is a missing
value for that point and hour and is left out. ``occupied`` is a boolean
array over the hours (``None``: every hour).
"""

from __future__ import annotations

from dataclasses import dataclass
from os import PathLike
from typing import Dict, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

from skyband import _skyband  # type: ignore[attr-defined]  # the compiled core has no stub

__all__ = [
    "Weather",
    "read_epw",
    "occupied_hours",
    "da",
    "cda",
    "udi",
    "sda",
    "sunlit_hours",
    "ase",
    "mean_illuminance",
    "daylight_hours",
    "en17037",
]

_Array = npt.NDArray[np.float64]
_Mask = Optional[npt.ArrayLike]

#: IES LM-83-12 thresholds and the UDI limits (docs/annual.md).
DA_THRESHOLD_LUX = 300.0
SDA_TIME_FRACTION_PERCENT = 50.0
ASE_THRESHOLD_LUX = 1000.0
ASE_HOURS_LIMIT = 250
UDI_LOWER_LUX = 100.0
UDI_UPPER_LUX = 3000.0
#: EN 17037 daylight hours: half of the 8760-hour year.
EN17037_DAYLIGHT_HOURS = 4380


@dataclass(frozen=True)
class Weather:
    """An EPW file: the LOCATION header and 8760 hourly float64 arrays (a
    leap-year file's 29 February is dropped; NaN = missing in the file).
    Hour ``hour`` (1-24) is the interval ending at that hour, local standard
    time (UTC + ``time_zone`` hours)."""

    source: str
    city: str
    state_province: str
    country: str
    wmo: str
    latitude: float
    longitude: float
    time_zone: float
    elevation: float
    leap_day_dropped: bool
    year: npt.NDArray[np.int64]
    month: npt.NDArray[np.int64]
    day: npt.NDArray[np.int64]
    hour: npt.NDArray[np.int64]
    dry_bulb: _Array
    dew_point: _Array
    global_horizontal_irradiance: _Array
    direct_normal_irradiance: _Array
    diffuse_horizontal_irradiance: _Array
    global_horizontal_illuminance: _Array
    direct_normal_illuminance: _Array
    diffuse_horizontal_illuminance: _Array


def read_epw(path: Union[str, PathLike]) -> Weather:
    """Reads an EnergyPlus EPW file; raises ``skyband.InputError`` naming
    the file, line and field of anything malformed."""
    return Weather(**_skyband.read_epw(path))


def occupied_hours(start: int = 8, end: int = 18) -> npt.NDArray[np.bool_]:
    """The hours [start, end) local standard time of every day of the
    8760-hour year: EPW hours h with start < h <= end (3650 by default)."""
    return _skyband.annual_occupied_hours(start, end)


def _point(metric: str, ill: npt.ArrayLike, occupied: _Mask, a: float = 0.0, b: float = 0.0) -> _Array:
    return _skyband.annual_point_metric(metric, np.asarray(ill, dtype=np.float64), occupied, a, b)


def da(ill: npt.ArrayLike, occupied: _Mask = None, threshold: float = DA_THRESHOLD_LUX) -> _Array:
    """Daylight autonomy per point: percent of occupied hours with E >= threshold."""
    return _point("da", ill, occupied, threshold)


def cda(ill: npt.ArrayLike, occupied: _Mask = None, threshold: float = DA_THRESHOLD_LUX) -> _Array:
    """Continuous daylight autonomy per point: percent, min(E/threshold, 1) per hour."""
    return _point("cda", ill, occupied, threshold)


def udi(
    ill: npt.ArrayLike,
    occupied: _Mask = None,
    lower: float = UDI_LOWER_LUX,
    upper: float = UDI_UPPER_LUX,
) -> Tuple[_Array, _Array, _Array]:
    """UDI per point: percent of occupied hours below ``lower``, in
    [lower, upper] and above ``upper``."""
    return (
        _point("udi_below", ill, occupied, lower, upper),
        _point("udi_useful", ill, occupied, lower, upper),
        _point("udi_above", ill, occupied, lower, upper),
    )


def sda(
    ill: npt.ArrayLike,
    occupied: _Mask = None,
    threshold: float = DA_THRESHOLD_LUX,
    fraction: float = SDA_TIME_FRACTION_PERCENT,
) -> float:
    """sDA: percent of points whose DA(threshold) is at least ``fraction`` percent."""
    return _skyband.annual_sda(list(da(ill, occupied, threshold)), fraction)


def sunlit_hours(
    direct: npt.ArrayLike, occupied: _Mask = None, threshold: float = ASE_THRESHOLD_LUX
) -> npt.NDArray[np.int64]:
    """Per point: occupied hours with direct-sun illuminance > threshold."""
    return _point("sunlit", direct, occupied, threshold).astype(np.int64)


def ase(
    direct: npt.ArrayLike,
    occupied: _Mask = None,
    threshold: float = ASE_THRESHOLD_LUX,
    hours: int = ASE_HOURS_LIMIT,
) -> Tuple[float, npt.NDArray[np.int64]]:
    """ASE: percent of points with more than ``hours`` occupied hours of
    direct sun alone above ``threshold`` lux, and the per-point hours."""
    h = sunlit_hours(direct, occupied, threshold)
    return _skyband.annual_ase([int(x) for x in h], hours), h


def mean_illuminance(ill: npt.ArrayLike, occupied: _Mask = None) -> _Array:
    """Mean illuminance per point over the occupied hours, lux."""
    return _point("mean", ill, occupied)


def daylight_hours(
    diffuse_horizontal_illuminance: npt.ArrayLike, count: int = EN17037_DAYLIGHT_HOURS
) -> npt.NDArray[np.bool_]:
    """EN 17037 daylight hours: the ``count`` hours with the highest diffuse
    horizontal illuminance (ties to the earlier hour, NaN never)."""
    d = np.asarray(diffuse_horizontal_illuminance, dtype=np.float64)
    return _skyband.annual_daylight_hours(list(d), count)


def en17037(ill: npt.ArrayLike, daylight: npt.ArrayLike) -> Dict[str, object]:
    """EN 17037 daylight provision of one reference plane over the daylight
    hours: ``{"hours", "level", "minimum", "medium", "high"}``, each level a
    dict of ``target_hours_percent``, ``minimum_hours_percent`` and ``met``."""
    return _skyband.annual_en17037(np.asarray(ill, dtype=np.float64), daylight)
