"""Sky luminance distributions as objects.

Every sky is a relative distribution (1 at the zenith) with an absolute
level, set by ``zenith_luminance`` (cd/m²) or ``horizontal_illuminance``
(lux, the unobstructed horizontal illuminance from the sky alone), or else
from the solar altitude of ``sun`` (Radiance gensky's formulas)::

    from skyband.sky import CIEOvercast, CIEGeneral, Blend
    overcast = CIEOvercast(zenith_luminance=8000.0)
    clear = CIEGeneral(type=12, sun=(60.0, 180.0))          # level from the sun
    mix = Blend(CIEOvercast(), CIEGeneral(12, sun=(60.0, 180.0)), 0.3,
                horizontal_illuminance=20000.0)
    overcast.horizontal_illuminance()                        # 7π/9 · 8000 lux
    overcast.luminance([[0, 0, 1], [1, 0, 0.2]])             # cd/m², vectorised

A sky given neither a level nor a sun (``CIEOvercast()``) is a distribution
only: ``relative_luminance`` works, ``luminance`` and
``horizontal_illuminance`` raise :class:`skyband.SkyError`. The parts of a
:class:`Blend` are such distributions, like ``[sky.first]`` and
``[sky.second]`` in a scene file.

Directions are world vectors, x east, y north, z up (normalised for you);
azimuths are degrees clockwise from north. A sun is a
:class:`skyband.SunPosition` or an ``(altitude, azimuth)`` pair in degrees.
"""

from skyband._skyband import Blend, CIEClear, CIEGeneral, CIEOvercast, Sky, Uniform

__all__ = ["Sky", "Uniform", "CIEOvercast", "CIEClear", "CIEGeneral", "Blend"]
