# Type stub of the `skyband` package (the compiled core is skyband._skyband).
import datetime
import os
from collections.abc import Iterator, Mapping
from typing import Any, Literal, Optional, TypedDict, Union, final

import numpy as np
import numpy.typing as npt

from skyband import errors as errors
from skyband import sky as sky
from skyband import annual as annual
from skyband.annual import read_epw as read_epw
from skyband.errors import InputError as InputError
from skyband.errors import OutputError as OutputError
from skyband.errors import SceneError as SceneError
from skyband.errors import SceneNotFoundError as SceneNotFoundError
from skyband.errors import SceneReadError as SceneReadError
from skyband.errors import SkybandError as SkybandError
from skyband.errors import SkyError as SkyError

__all__ = [
    "__version__",
    "OUTPUT_COLUMNS",
    "Illuminance",
    "Camera",
    "Scene",
    "SunPosition",
    "load_scene",
    "scene_to_toml",
    "sun_position",
    "write_image",
    "sky",
    "annual",
    "read_epw",
    "errors",
    "SkybandError",
    "SceneError",
    "SceneReadError",
    "SceneNotFoundError",
    "SkyError",
    "InputError",
    "OutputError",
]

__version__: str
OUTPUT_COLUMNS: tuple[str, ...]
"""The keys of `Scene.illuminance`, in the order of the CLI's CSV columns."""

_Path = Union[str, os.PathLike[str]]
_Vectors = npt.ArrayLike
_Exposure = Union[Literal["auto"], float]

class Illuminance(TypedDict):
    """The result of `Scene.illuminance`: float64 arrays of shape (N,)."""

    sky_lux: npt.NDArray[np.float64]
    ground_lux: npt.NDArray[np.float64]
    interreflected_lux: npt.NDArray[np.float64]
    sun_lux: npt.NDArray[np.float64]
    total_lux: npt.NDArray[np.float64]
    daylight_factor: npt.NDArray[np.float64]

class Camera(TypedDict):
    position: list[float]
    look_at: list[float]
    up: list[float]
    fov: float
    width: int
    height: int
    projection: str

@final
class SunPosition:
    """Altitude in degrees above the horizon, azimuth in degrees clockwise
    from north (0 N, 90 E, 180 S, 270 W)."""

    def __new__(cls, altitude: float, azimuth: float) -> SunPosition: ...
    @property
    def altitude(self) -> float: ...
    @property
    def azimuth(self) -> float: ...
    @property
    def zenith(self) -> float: ...
    @property
    def direction(self) -> npt.NDArray[np.float64]:
        """Unit vector towards the sun (x east, y north, z up), shape (3,)."""
    def __iter__(self) -> Iterator[float]: ...
    def __eq__(self, other: object, /) -> bool: ...

@final
class Scene:
    """A scene ready for calculation, from `load_scene` or `Scene.from_dict`."""

    @staticmethod
    def from_dict(d: Mapping[str, Any], base_dir: Optional[_Path] = None) -> Scene:
        """A scene from a dict of the scene-file schema; errors name `<dict>`."""
    def illuminance(
        self, points: _Vectors, normals: _Vectors, *, threads: Optional[int] = None
    ) -> Illuminance:
        """Illuminance at points (N, 3) with normals (N, 3) or (3,)."""
    def render(
        self,
        *,
        width: Optional[int] = None,
        height: Optional[int] = None,
        samples: Optional[int] = None,
        tolerance: Optional[float] = None,
        exact: bool = False,
        threads: Optional[int] = None,
        output: Optional[_Path] = None,
        exposure: Optional[_Exposure] = None,
        belts: Optional[bool] = None,
        belt_thresholds: Optional[list[float]] = None,
    ) -> npt.NDArray[np.float32]:
        """The view of the scene's [camera]: shape (height, width, 3), RGB in
        cd/m², rows from the top; the pixels of `skyband render`, bit for bit.

        `width`/`height` override the camera's size (same horizontal fov),
        `samples` (1..=16), `tolerance` and `exposure` the [render] table;
        `exact` evaluates the kernel at every sample (slow). With `output`
        (.png, .hdr or .exr) the image is also written as `skyband render -o`
        writes it; a PNG gets daylight-factor colour belts with `belts=True`
        or `belt_thresholds` (percent; default [render] belts /
        belt_thresholds, else 0.5, 1, 2, 3, 5, 10). The GIL is released;
        `threads` sets the worker threads.
        Raises SceneError without a camera, InputError for bad options,
        OutputError when the file cannot be written."""
    def annual(
        self,
        weather: _Path,
        points: _Vectors,
        normals: _Vectors,
        *,
        threads: Optional[int] = None,
    ) -> dict[str, Any]:
        """A year of daylight from an EPW file, as `skyband annual`:
        `total_lux` and `direct_sun_lux` float32 (N, 8760) (NaN where the
        weather file has no value), `diffuse_horizontal_lux` (8760,), `site`."""
    def glare(
        self,
        view: Optional[str] = None,
        *,
        position: Optional[_Vectors] = None,
        direction: Optional[_Vectors] = None,
        up: Optional[_Vectors] = None,
        size: int = 800,
        threads: Optional[int] = None,
        output: Optional[_Path] = None,
    ) -> dict[str, Any]:
        """The glare of a [[view]] (by name) or of position/direction: `dgp`,
        `class`, `ev_lux`, `sources` and the fisheye `image` (cd/m²), as
        `skyband glare` computes them; `output` also writes the fisheye."""
    @property
    def view_names(self) -> list[str]:
        """Names of the scene's [[view]] tables, in file order."""
    @property
    def grid_names(self) -> list[str]:
        """Names of the scene's [[grid]] tables, in file order."""
    def grid(self, name: str, *, thresholds: list[float] = ...) -> dict[str, Any]:
        """Computes a [[grid]]: points, normals, the illuminance columns,
        shape ((columns, rows) or None) and a summary of daylight factors."""
    def with_sky(
        self, sky: sky.Sky, *, direct_normal_illuminance: Optional[float] = None
    ) -> Scene:
        """The same geometry, settings, camera and grids under another sky
        (with a direct sun of `direct_normal_illuminance` lux at the sky's
        sun, if given); interreflection is solved anew on first use."""
    @property
    def sky(self) -> sky.Sky: ...
    @property
    def sun(self) -> Optional[SunPosition]: ...
    @property
    def direct_normal_illuminance(self) -> Optional[float]: ...
    @property
    def ground_reflectance(self) -> float: ...
    @property
    def horizontal_illuminance(self) -> float:
        """Unobstructed horizontal illuminance from the sky alone, lux."""
    @property
    def global_horizontal_illuminance(self) -> float: ...
    @property
    def sky_description(self) -> str: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def source(self) -> str: ...
    @property
    def inputs(self) -> list[str]:
        """Every file the scene was read from (scene file, meshes, points files)."""
    @property
    def triangle_count(self) -> int: ...
    @property
    def triangles(self) -> npt.NDArray[np.float64]:
        """Shape (T, 3, 3): triangle, vertex, x/y/z (metres, the file's frame)."""
    @property
    def material_names(self) -> list[str]: ...
    @property
    def interreflection(self) -> bool: ...
    @property
    def camera(self) -> Optional[Camera]: ...

def load_scene(path: _Path) -> Scene:
    """Reads a scene file (TOML, docs/scene-reference.md)."""

def sun_position(
    latitude: float, longitude: float, when: datetime.datetime, *, elevation: float = 0.0
) -> SunPosition:
    """Apparent solar altitude and azimuth by NREL SPA for a timezone-aware datetime."""

def scene_to_toml(d: Mapping[str, Any]) -> str:
    """The TOML text that `Scene.from_dict(d)` reads."""

def write_image(
    path: _Path,
    image: npt.ArrayLike,
    *,
    exposure: Optional[_Exposure] = None,
    scene: Optional[Scene] = None,
) -> None:
    """Writes an (H, W, 3) image in cd/m² as `skyband render` does: .hdr
    (Radiance RGBE, W/sr/m² at 179 lm/W), .exr (float RGB, cd/m²) or .png
    (sRGB tone-mapped with `exposure`: "auto" or k in 1/(cd/m²); default the
    scene's [render] exposure, else "auto" over all pixels). `scene` puts its
    sky, sun and camera (at the image's size) in the header. Atomic: a
    failed write leaves nothing behind. Raises InputError (extension, shape,
    non-finite values, exposure) or OutputError."""
