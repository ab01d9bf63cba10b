"""Plotting helpers (the ``plot`` extra: ``pip install 'skyband[plot]'``).

* :func:`sky_fisheye`: a sky's luminance over the dome, an equidistant
  (angular) fisheye as seen looking up (north at the top, east on the left),
  or as a map (east on the right);
* :func:`daylight_factor_map`: daylight factors over a work plane as a colour
  map with contour lines.

Both draw on a matplotlib ``Axes`` (a new figure if none is given) and return
what they drew, so the figure can be saved with ``ax.figure.savefig(...)``.

The CLI's daylight-factor palette comes with sensor grids (``[[grid]]``,
``skyband grid``), which the engine does not have yet; until then
:func:`daylight_factor_map` uses a matplotlib colour map (``viridis`` unless
``cmap`` says otherwise).
"""

from __future__ import annotations

from typing import Any, Optional, Sequence

import numpy as np
import numpy.typing as npt

from skyband.sky import Sky

__all__ = ["sky_fisheye", "daylight_factor_map", "fisheye_directions"]

#: Daylight-factor contour levels drawn by default, percent (BRE/EN 17037
#: practice: 1 %, 2 % and 5 % are the usual design thresholds).
DEFAULT_DF_LEVELS = (0.5, 1.0, 2.0, 3.0, 5.0, 10.0)


def _pyplot():
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "skyband.plot needs matplotlib: pip install 'skyband[plot]'"
        ) from e
    return plt


def _axes(ax):
    if ax is not None:
        return ax
    _, ax = _pyplot().subplots(figsize=(5.0, 4.2))
    return ax


def fisheye_directions(size: int, *, east_left: bool = True) -> npt.NDArray[np.float64]:
    """Unit directions of a ``size`` × ``size`` equidistant fisheye of the
    upper hemisphere, shape (size, size, 3), row 0 at the top of the image
    (north). The zenith is at the centre, the horizon on the inscribed circle;
    outside it the directions are NaN. With ``east_left`` (the default) the
    image is the sky seen looking up; otherwise it is a map (east right)."""
    if size < 2:
        raise ValueError("size must be at least 2")
    c = (np.arange(size) + 0.5) / size * 2.0 - 1.0
    u, v = np.meshgrid(c, -c)  # u right, v up; row 0 is the top
    r = np.hypot(u, v)
    theta = r * (np.pi / 2.0)  # zenith angle, equidistant
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.where(r > 0.0, np.sin(theta) / r, 0.0)
    east = (-u if east_left else u) * s
    north = v * s
    d = np.stack([east, north, np.cos(theta)], axis=-1)
    d[r > 1.0] = np.nan
    return d


def sky_fisheye(
    sky: Sky,
    *,
    ax: Optional[Any] = None,
    size: int = 361,
    relative: bool = False,
    log: bool = False,
    cmap: str = "magma",
    east_left: bool = True,
    colorbar: bool = True,
    show_sun: bool = True,
) -> Any:
    """Draws the luminance of ``sky`` (cd/m², or L/Lz with ``relative``) as an
    equidistant fisheye with altitude circles every 30° and the compass
    points; returns the ``AxesImage``. ``log`` uses a logarithmic colour
    scale. A sky without a level needs ``relative=True``."""
    ax = _axes(ax)
    d = fisheye_directions(size, east_left=east_left)
    inside = np.isfinite(d[..., 0])
    values = np.full(d.shape[:-1], np.nan)
    f = sky.relative_luminance if relative else sky.luminance
    values[inside] = f(d[inside])
    norm = None
    if log:
        from matplotlib.colors import LogNorm

        finite = values[inside]
        norm = LogNorm(vmin=max(finite.min(), 1e-12), vmax=finite.max())
    image = ax.imshow(
        values,
        extent=(-1.0, 1.0, -1.0, 1.0),
        origin="upper",
        cmap=cmap,
        norm=norm,
        interpolation="nearest",
    )
    t = np.linspace(0.0, 2.0 * np.pi, 361)
    for alt in (0.0, 30.0, 60.0):
        rr = 1.0 - alt / 90.0
        ax.plot(rr * np.cos(t), rr * np.sin(t), color="0.6", lw=0.6)
    x_east = -1.0 if east_left else 1.0
    for label, (x, y) in {
        "N": (0.0, 1.08),
        "S": (0.0, -1.08),
        "E": (1.08 * x_east, 0.0),
        "W": (-1.08 * x_east, 0.0),
    }.items():
        ax.text(x, y, label, ha="center", va="center")
    sun = sky.sun
    if show_sun and sun is not None and sun.altitude > 0.0:
        rr = 1.0 - sun.altitude / 90.0
        az = np.radians(sun.azimuth)
        ax.plot(
            [rr * np.sin(az) * x_east],
            [rr * np.cos(az)],
            marker="o",
            mfc="none",
            mec="cyan",
            ms=9,
        )
    ax.set_xlim(-1.15, 1.15)
    ax.set_ylim(-1.15, 1.15)
    ax.set_aspect("equal")
    ax.set_axis_off()
    ax.set_title(sky.name)
    if colorbar:
        cb = ax.figure.colorbar(image, ax=ax, shrink=0.85)
        cb.set_label("L / Lz" if relative else "luminance (cd/m²)")
    return image


def daylight_factor_map(
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    daylight_factor: npt.ArrayLike,
    *,
    ax: Optional[Any] = None,
    cmap: str = "viridis",
    levels: Optional[Sequence[float]] = DEFAULT_DF_LEVELS,
    vmax: Optional[float] = None,
    colorbar: bool = True,
    title: Optional[str] = "daylight factor",
) -> Any:
    """Draws daylight factors (percent) over a plane: ``x``, ``y`` and
    ``daylight_factor`` are 2-D arrays of the same shape (a regular grid, as
    from ``numpy.meshgrid``) or 1-D arrays of scattered points. Contour lines
    are drawn and labelled at ``levels`` (None for none). Returns the mappable
    (a ``QuadMesh`` or ``TriMesh``/``PathCollection``)."""
    ax = _axes(ax)
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    df = np.asarray(daylight_factor, dtype=float)
    if not (x.shape == y.shape == df.shape):
        raise ValueError(
            f"x, y and daylight_factor must have the same shape, got {x.shape}, {y.shape}, {df.shape}"
        )
    top = vmax if vmax is not None else float(np.nanmax(df)) if df.size else 1.0
    if df.ndim == 2:
        mappable = ax.pcolormesh(x, y, df, cmap=cmap, vmin=0.0, vmax=top, shading="nearest")
        contour_args = (x, y, df)
        tri = False
    elif df.ndim == 1:
        if df.size >= 3:
            mappable = ax.tripcolor(x, y, df, cmap=cmap, vmin=0.0, vmax=top, shading="gouraud")
        else:
            mappable = ax.scatter(x, y, c=df, cmap=cmap, vmin=0.0, vmax=top)
        contour_args = (x, y, df)
        tri = True
    else:
        raise ValueError("daylight_factor must be 1-D (scattered points) or 2-D (a grid)")
    if levels is not None and df.size >= 4:
        inside = [lv for lv in levels if np.nanmin(df) < lv < np.nanmax(df)]
        if inside:
            draw = ax.tricontour if tri else ax.contour
            cs = draw(*contour_args, levels=inside, colors="white", linewidths=0.8)
            ax.clabel(cs, fmt="%g %%", fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    if title:
        ax.set_title(title)
    if colorbar:
        over = df.size > 0 and float(np.nanmax(df)) > top
        cb = ax.figure.colorbar(mappable, ax=ax, extend="max" if over else "neither")
        cb.set_label("daylight factor (%)")
    return mappable
