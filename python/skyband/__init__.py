"""skyband — band-source daylighting (Nishita & Nakamae 1986, generalised).

Illuminance, daylight factors and sky luminance on numpy arrays, computed by
the Rust engine with the GIL released::

    import numpy as np
    import skyband

    scene = skyband.load_scene("examples/room/scene.toml")
    points = np.array([[2.0, 1.0, 0.85], [2.0, 3.0, 0.85]])
    result = scene.illuminance(points, [0.0, 0.0, 1.0])
    result["daylight_factor"]        # percent, shape (2,)

    image = scene.render(width=240, height=160)        # (160, 240, 3) float32, cd/m²
    scene.render(output="view.hdr")                    # and the file `skyband render` writes
    skyband.write_image("view.exr", image, scene=scene)

Conventions: right-handed world, z up, x east, y north, metres; azimuth in
degrees clockwise from north; luminance in cd/m², illuminance in lux.

* :func:`load_scene`, :meth:`Scene.from_dict`: scenes (docs/scene-reference.md);
* :meth:`Scene.illuminance`: the columns of ``skyband points``;
* :meth:`Scene.render`, :func:`write_image`: images of the scene's camera in
  cd/m², and the ``.hdr``/``.exr``/``.png`` files of ``skyband render``;
* :mod:`skyband.sky`: sky models as objects; :class:`SunPosition`;
* :mod:`skyband.annual`, :func:`read_epw`: EPW weather files and the annual
  metrics (DA, cDA, UDI, sDA, ASE, EN 17037) on numpy arrays;
* :mod:`skyband.errors`: exceptions by kind;
* :mod:`skyband.cluster` (``pip install skyband[dask]``): large point sets
  and annual runs on a Dask cluster, the same bits as one local call;
* :mod:`skyband.plot` (``pip install skyband[plot]``): sky fisheyes and
  daylight-factor maps.
"""

from typing import List, TypedDict

import numpy as np
import numpy.typing as npt

from skyband import _skyband, annual, errors, sky
from skyband.annual import read_epw
from skyband._skyband import (
    OUTPUT_COLUMNS,
    Scene,
    SunPosition,
    __version__,
    load_scene,
    scene_to_toml,
    sun_position,
    write_image,
)
from skyband.errors import (
    InputError,
    OutputError,
    SceneError,
    SceneNotFoundError,
    SceneReadError,
    SkybandError,
    SkyError,
)


class Illuminance(TypedDict):
    """What :meth:`Scene.illuminance` returns: float64 arrays of shape (N,),
    keyed (in this order) as the columns of ``skyband points``."""

    sky_lux: npt.NDArray[np.float64]
    ground_lux: npt.NDArray[np.float64]
    interreflected_lux: npt.NDArray[np.float64]
    sun_lux: npt.NDArray[np.float64]
    total_lux: npt.NDArray[np.float64]
    daylight_factor: npt.NDArray[np.float64]


class Camera(TypedDict):
    """What :attr:`Scene.camera` returns: the scene's ``[camera]`` table."""

    position: List[float]
    look_at: List[float]
    up: List[float]
    fov: float
    width: int
    height: int
    projection: str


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
