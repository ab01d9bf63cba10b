"""Exceptions raised by skyband, by kind.

Every one derives from :class:`SkybandError` and from the built-in class that
fits it, so ``except ValueError`` or ``except FileNotFoundError`` work too::

    SkybandError
    ├── SceneError (ValueError)         something is wrong in a scene file or dict
    │   └── SceneReadError (OSError)    the scene file or an OBJ file cannot be read
    │       └── SceneNotFoundError (FileNotFoundError)
    ├── SkyError (ValueError)           a sky object the engine refuses
    ├── InputError (ValueError)         bad arrays and options: shapes, non-finite values,
    │                                   zero normals, image file extensions
    └── OutputError (OSError)           an output file (an image) cannot be written
"""

from __future__ import annotations

from typing import Optional

__all__ = [
    "SkybandError",
    "SceneError",
    "SceneReadError",
    "SceneNotFoundError",
    "SkyError",
    "InputError",
    "OutputError",
]


class SkybandError(Exception):
    """The base class of every error that skyband raises."""


class SceneError(SkybandError, ValueError):
    """Something is wrong in a scene (file or dict).

    ``str(error)`` is the message the command line prints, e.g.
    ``room.toml:12: sky.model: unknown sky model "cie-foggy" (...)``.

    Attributes:
        message: the same as ``str(error)``.
        file: the scene file as given, or ``"<dict>"`` for ``Scene.from_dict``.
        line: its 1-based line, or None (always None for dicts).
        key: the dotted key path (``materials.wall.reflectance``,
            ``mesh[1].file``), or None.
        obj_file: the OBJ file concerned, for errors about one.
        obj_line: the 1-based line of that OBJ file, where there is one.
    """

    def __init__(
        self,
        message: str,
        *,
        file: Optional[str] = None,
        line: Optional[int] = None,
        key: Optional[str] = None,
        obj_file: Optional[str] = None,
        obj_line: Optional[int] = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.file = file
        self.line = line
        self.key = key
        self.obj_file = obj_file
        self.obj_line = obj_line

    def __str__(self) -> str:
        return self.message

    def __reduce__(self):  # keeps the attributes through pickling
        return (_rebuild, (type(self), self.message, _state(self)))


def _state(e):
    state = e.__dict__.copy()
    if isinstance(e, OSError):  # errno, strerror and filename are slots, not in __dict__
        state.update(errno=e.errno, strerror=e.strerror, filename=e.filename)
    return state


def _rebuild(cls, message, state):
    e = cls.__new__(cls)
    Exception.__init__(e, message)
    for name, value in state.items():
        setattr(e, name, value)
    return e


class SceneReadError(SceneError, OSError):
    """The scene file, or an OBJ file it refers to, cannot be read.

    ``errno``, ``strerror`` and ``filename`` are those of the failed read
    (``filename`` is the OBJ file for OBJ files).
    """

    def __init__(
        self,
        message: str,
        *,
        file: Optional[str] = None,
        line: Optional[int] = None,
        key: Optional[str] = None,
        obj_file: Optional[str] = None,
        obj_line: Optional[int] = None,
        errno: Optional[int] = None,
        strerror: Optional[str] = None,
        filename: Optional[str] = None,
    ) -> None:
        super().__init__(message, file=file, line=line, key=key, obj_file=obj_file, obj_line=obj_line)
        self.errno = errno  # type: ignore[assignment]
        self.strerror = strerror  # type: ignore[assignment]
        self.filename = filename


class SceneNotFoundError(SceneReadError, FileNotFoundError):
    """The scene file, or an OBJ file it refers to, does not exist."""


class SkyError(SkybandError, ValueError):
    """A sky the engine refuses: unknown type, level not positive, no sun
    where one is needed, sun below the horizon, blend weight out of [0, 1]."""


class InputError(SkybandError, ValueError):
    """Bad input arrays or options: wrong shape, non-finite values, zero
    normals or directions, a thread count of 0, an image size or exposure
    out of range, an image file name that is not .png, .hdr or .exr."""


class OutputError(SkybandError, OSError):
    """An output file (an image from :meth:`Scene.render` or
    :func:`write_image`) cannot be written: its folder is missing or not
    writable, the disk is full, the path is a directory, a device or a
    read-only file, ... Files are written to a temporary sibling
    and renamed into place, so nothing is left behind and an existing file
    of that name is as it was.

    ``str(error)`` is the message the command line prints, e.g.
    ``cannot create out/view.hdr: No such file or directory (os error 2)``
    or ``refusing to write out: it is a directory``.

    Attributes:
        message: the same as ``str(error)``.
        filename: the file that was to be written.
        errno, strerror: those of the failed operation, or None.
    """

    def __init__(
        self,
        message: str,
        *,
        errno: Optional[int] = None,
        strerror: Optional[str] = None,
        filename: Optional[str] = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.errno = errno  # type: ignore[assignment]
        self.strerror = strerror  # type: ignore[assignment]
        self.filename = filename

    def __str__(self) -> str:
        return self.message

    def __reduce__(self):  # keeps the attributes through pickling
        return (_rebuild, (type(self), self.message, _state(self)))
