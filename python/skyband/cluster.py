"""Large point sets and annual runs spread over a Dask cluster.

The points are cut into chunks, one task each; every worker loads the scene
once, keeps it for all its chunks (with its interreflection solve and, for
annual runs, what the surfaces see), and the results are joined in the
order of the points. Every point's result depends on that point and the
scene alone, so the joined arrays are the same bits as
:meth:`skyband.Scene.illuminance` or :meth:`skyband.Scene.annual` on one
machine, with any number of workers and any chunk size::

    from dask.distributed import Client
    import skyband.cluster

    client = Client("tcp://scheduler:8786")     # an existing scheduler
    # client = Client(LocalCluster(n_workers=2))  # or a cluster on this machine
    result = skyband.cluster.illuminance("site/scene.toml", points, normals,
                                         client=client)
    year = skyband.cluster.annual("site/scene.toml", "site/weather.epw",
                                  points, normals, client=client)

The workers read the scene (and the weather file) from the path given, so
it must name the same files on every machine: a shared file system, or the
same copy at the same path. Before computing, each worker checks that the
files it reads have the bytes the client read (SHA-256 of the scene file
and of every mesh, points and weather file it names) and raises
:class:`skyband.InputError` naming the file and the worker otherwise, so a
stale copy never gives silently different numbers. A scene given as a dict
(the :meth:`skyband.Scene.from_dict` schema) travels with the tasks.

Needs the optional extra ``pip install skyband[dask]`` (``dask`` and
``distributed``); docs/annual.md, "On a cluster".
"""

from __future__ import annotations

import hashlib
import os
import threading
from os import PathLike
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

import skyband
from skyband.errors import InputError

__all__ = [
    "DEFAULT_CHUNK_POINTS",
    "DEFAULT_ANNUAL_CHUNK_POINTS",
    "illuminance",
    "annual",
]

#: Points per task of :func:`illuminance`: a few seconds of kernel time on
#: an ordinary room, enough to hide the scheduler's overhead (about a
#: millisecond per task).
DEFAULT_CHUNK_POINTS = 4096
#: Points per task of :func:`annual`: each point's hourly results are
#: 8760 × 2 float32 (70 kB), so a task returns about 18 MB.
DEFAULT_ANNUAL_CHUNK_POINTS = 256

_Path = Union[str, "PathLike[str]"]
_SceneSpec = Union[_Path, Mapping[str, Any]]


def _sha256(path: str) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


class _Spec:
    """What a task needs to load the scene (the absolute path, or the dict
    and its base folder) and the digests of the files the client read.
    Plain data: it is pickled into every task."""

    def __init__(self, scene: _SceneSpec, base_dir: Optional[_Path]) -> None:
        self.path: Optional[str] = None
        self.scene_dict: Optional[Dict[str, Any]] = None
        self.base_dir: Optional[str] = None
        if isinstance(scene, Mapping):
            self.scene_dict = dict(scene)
            self.base_dir = os.path.abspath(os.fspath(base_dir if base_dir is not None else "."))
        else:
            self.path = os.path.abspath(os.fspath(scene))
        loaded = self.load()
        self.digests: Tuple[Tuple[str, str], ...] = tuple((p, _sha256(p)) for p in loaded.inputs)
        text = self.path if self.path is not None else skyband.scene_to_toml(self.scene_dict or {})
        self.key = hashlib.sha256(repr((text, self.base_dir, self.digests)).encode()).hexdigest()

    def load(self) -> Any:
        if self.path is not None:
            return skyband.load_scene(self.path)
        return skyband.Scene.from_dict(self.scene_dict or {}, self.base_dir)


def _worker_name() -> str:
    try:
        from distributed import get_worker

        return str(get_worker().address)
    except (ImportError, ValueError):
        return "(not a Dask worker)"


def _check(path: str, digest: str) -> None:
    """Raises InputError unless this machine's `path` has the client's bytes."""
    try:
        mine = _sha256(path)
    except OSError as e:
        raise InputError(f"{path}: cannot be read on worker {_worker_name()}: {e}") from None
    if mine != digest:
        raise InputError(
            f"{path}: on worker {_worker_name()} this file differs from the client's copy "
            "(every worker must read the same files: a shared file system or identical copies)"
        )


_cache_lock = threading.Lock()
#: The scene of the latest spec loaded in this process (a worker keeps one).
_cached: Dict[str, Any] = {}


def _scene_on_worker(spec: _Spec) -> Any:
    """The scene of `spec`, loaded once per process after its files are
    checked against the client's digests."""
    with _cache_lock:
        scene = _cached.get(spec.key)
        if scene is None:
            for path, digest in spec.digests:
                _check(path, digest)
            scene = spec.load()
            _cached.clear()
            _cached[spec.key] = scene
        return scene


def _illuminance_task(spec: _Spec, points: np.ndarray, normals: np.ndarray, threads: Optional[int]) -> Dict[str, np.ndarray]:
    return dict(_scene_on_worker(spec).illuminance(points, normals, threads=threads))


def _annual_task(
    spec: _Spec,
    weather: Tuple[str, str],
    points: np.ndarray,
    normals: np.ndarray,
    threads: Optional[int],
) -> Dict[str, Any]:
    _check(*weather)
    return dict(_scene_on_worker(spec).annual(weather[0], points, normals, threads=threads))


def _arrays(points: npt.ArrayLike, normals: npt.ArrayLike) -> Tuple[np.ndarray, np.ndarray]:
    p = np.ascontiguousarray(points, dtype=np.float64)
    n = np.ascontiguousarray(normals, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] != 3:
        raise InputError(f"points must have shape (N, 3), not {p.shape}")
    if n.shape == (3,):
        n = np.ascontiguousarray(np.broadcast_to(n, p.shape))
    if n.shape != p.shape:
        raise InputError(f"normals must have shape (3,) or {p.shape}, not {n.shape}")
    return p, n


def _check_options(chunk_points: int, threads: Optional[int]) -> None:
    if isinstance(chunk_points, bool) or not isinstance(chunk_points, int) or chunk_points < 1:
        raise InputError(f"chunk_points must be a whole number of at least 1, not {chunk_points!r}")
    if threads is not None and (isinstance(threads, bool) or not isinstance(threads, int) or threads < 1):
        raise InputError(f"threads must be a whole number of at least 1, not {threads!r}")


def _client(client: Any) -> Any:
    try:
        from distributed import get_client
    except ImportError:
        raise ImportError("skyband.cluster needs Dask: pip install skyband[dask]") from None
    return client if client is not None else get_client()


def _run(
    client: Any,
    task: Any,
    lead: Sequence[Any],
    points: np.ndarray,
    normals: np.ndarray,
    threads: Optional[int],
    chunk_points: int,
    progress: bool,
) -> List[Dict[str, Any]]:
    """`task(*lead, points, normals, threads)` per chunk, results in order."""
    client = _client(client)
    futures = []
    for a in range(0, len(points), chunk_points):
        b = min(a + chunk_points, len(points))
        futures.append(client.submit(task, *lead, points[a:b], normals[a:b], threads, pure=False))
    if progress:
        from distributed import progress as show

        show(futures)
    return list(client.gather(futures))


def illuminance(
    scene: _SceneSpec,
    points: npt.ArrayLike,
    normals: npt.ArrayLike,
    *,
    client: Any = None,
    base_dir: Optional[_Path] = None,
    chunk_points: int = DEFAULT_CHUNK_POINTS,
    threads: Optional[int] = None,
    progress: bool = False,
) -> Dict[str, np.ndarray]:
    """:meth:`skyband.Scene.illuminance` of the scene file (or scene dict,
    relative paths from `base_dir`) at `points` (N, 3) with `normals` (N, 3)
    or (3,), computed on the Dask cluster of `client` (default: the current
    client) in chunks of `chunk_points`; the same keys and the same bits.
    `threads` is each task's thread count (default: all the worker's
    cores); `progress` shows Dask's progress bar."""
    _check_options(chunk_points, threads)
    spec = _Spec(scene, base_dir)
    p, n = _arrays(points, normals)
    if len(p) == 0:
        return dict(spec.load().illuminance(p, n))
    parts = _run(client, _illuminance_task, (spec,), p, n, threads, chunk_points, progress)
    return {k: np.concatenate([part[k] for part in parts]) for k in skyband.OUTPUT_COLUMNS}


def annual(
    scene: _SceneSpec,
    weather: _Path,
    points: npt.ArrayLike,
    normals: npt.ArrayLike,
    *,
    client: Any = None,
    base_dir: Optional[_Path] = None,
    chunk_points: int = DEFAULT_ANNUAL_CHUNK_POINTS,
    threads: Optional[int] = None,
    progress: bool = False,
) -> Dict[str, Any]:
    """:meth:`skyband.Scene.annual` (a year from the EPW file `weather`) on
    the Dask cluster of `client`, in chunks of `chunk_points`: the same keys
    and the same bits. Each worker computes what the scene's surfaces see
    once and keeps it for all its chunks."""
    _check_options(chunk_points, threads)
    spec = _Spec(scene, base_dir)
    w = os.path.abspath(os.fspath(weather))
    try:
        digest = _sha256(w)
    except OSError as e:
        raise InputError(f"{w}: cannot be read: {e}") from None
    p, n = _arrays(points, normals)
    if len(p) == 0:
        return dict(spec.load().annual(w, p, n))
    parts = _run(client, _annual_task, (spec, (w, digest)), p, n, threads, chunk_points, progress)
    out = dict(parts[0])
    for k in ("total_lux", "direct_sun_lux"):
        out[k] = np.concatenate([part[k] for part in parts])
    return out
