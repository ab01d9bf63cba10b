# Type stub of `skyband.sky`.
from typing import Optional, Union, final

import numpy as np
import numpy.typing as npt

from skyband import SunPosition

__all__ = ["Sky", "Uniform", "CIEOvercast", "CIEClear", "CIEGeneral", "Blend"]

_Sun = Union[SunPosition, tuple[float, float]]

class Sky:
    """Base class of every sky: a relative distribution and its level."""

    @property
    def name(self) -> str: ...
    @property
    def has_level(self) -> bool: ...
    @property
    def zenith_luminance(self) -> float:
        """cd/m²; raises SkyError for a sky without a level."""
    @property
    def sun(self) -> Optional[SunPosition]: ...
    @property
    def depends_on_sun(self) -> bool: ...
    def horizontal_illuminance(self) -> float:
        """Unobstructed horizontal illuminance from the sky alone, lux."""
    def luminance(self, directions: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """cd/m² towards directions of shape (..., 3); shape (...)."""
    def relative_luminance(self, directions: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """L/Lz towards directions of shape (..., 3); shape (...)."""
    def __eq__(self, other: object, /) -> bool: ...

@final
class Uniform(Sky):
    def __new__(
        cls,
        *,
        zenith_luminance: Optional[float] = None,
        horizontal_illuminance: Optional[float] = None,
        sun: Optional[_Sun] = None,
    ) -> Uniform: ...

@final
class CIEOvercast(Sky):
    def __new__(
        cls,
        *,
        zenith_luminance: Optional[float] = None,
        horizontal_illuminance: Optional[float] = None,
        sun: Optional[_Sun] = None,
    ) -> CIEOvercast: ...

@final
class CIEClear(Sky):
    def __new__(
        cls,
        sun: _Sun,
        *,
        zenith_luminance: Optional[float] = None,
        horizontal_illuminance: Optional[float] = None,
    ) -> CIEClear: ...

@final
class CIEGeneral(Sky):
    def __new__(
        cls,
        type: int,
        sun: Optional[_Sun] = None,
        *,
        zenith_luminance: Optional[float] = None,
        horizontal_illuminance: Optional[float] = None,
    ) -> CIEGeneral: ...
    @property
    def type(self) -> int: ...

@final
class Blend(Sky):
    def __new__(
        cls,
        first: Sky,
        second: Sky,
        weight: float,
        *,
        zenith_luminance: Optional[float] = None,
        horizontal_illuminance: Optional[float] = None,
        sun: Optional[_Sun] = None,
    ) -> Blend: ...
    @property
    def first(self) -> Sky: ...
    @property
    def second(self) -> Sky: ...
    @property
    def weight(self) -> float: ...
