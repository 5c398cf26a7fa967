"""Output files: checked before the work starts, written atomically.

Every file the library or the CLI writes goes through :func:`atomic_write`: the data go
to a temporary file in the same folder, which is then renamed over the target, so an
interrupt or a failure leaves either the old file or the new one, never half of one.
:func:`check_output_file` and :func:`check_output_dir` are called before a long
computation, so that a bad path fails at once rather than after minutes.
"""

from __future__ import annotations

import contextlib
import io
import os
import tempfile
from pathlib import Path

from .errors import InputError

__all__ = ["atomic_write", "check_output_dir", "check_output_file", "save_figure"]


def _path(path: object, what: str) -> Path:
    if isinstance(path, bytes) or not isinstance(path, (str, os.PathLike)) or not str(path):
        raise InputError(what, path, "must be a file path")
    return Path(path)


def check_output_file(path: object, what: str = "output") -> Path:
    """Validate a file to be written: not a folder, in a folder that exists (created if
    missing) and is writable.

    Raises:
        InputError: The path is a folder, under a file, or not writable.
    """
    p = _path(path, what)
    if p.is_dir():
        raise InputError(what, str(p), f"{p} is a folder, not a file")
    check_output_dir(p.parent if str(p.parent) else Path("."), what)
    if p.exists() and not os.access(p, os.W_OK):
        raise InputError(what, str(p), f"{p} exists and is not writable")
    return p


def check_output_dir(path: object, what: str = "output folder") -> Path:
    """Validate (and create) a folder to write into.

    Raises:
        InputError: The path is a file, or the folder cannot be created or written.
    """
    p = _path(path, what)
    if p.exists() and not p.is_dir():
        raise InputError(what, str(p), f"{p} is a file, not a folder")
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(what, str(p), f"cannot create the folder {p}: {exc.strerror}") from None
    if not os.access(p, os.W_OK | os.X_OK):
        raise InputError(what, str(p), f"{p} is not writable")
    return p


def atomic_write(path: object, data: str | bytes, what: str = "output") -> Path:
    """Write ``data`` (text as UTF-8, or bytes) to ``path`` atomically.

    Returns:
        The path written.

    Raises:
        InputError: The file cannot be written (the target is left as it was).
    """
    p = check_output_file(path, what)
    raw = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    if p.exists() and not p.is_file():  # a device or a pipe: no renaming over it
        try:
            with p.open("wb") as fh:
                fh.write(raw)
        except OSError as exc:
            raise InputError(what, str(p), f"cannot write {p}: {exc.strerror}") from None
        return p
    umask = os.umask(0)
    os.umask(umask)
    mode = p.stat().st_mode & 0o7777 if p.exists() else 0o666 & ~umask
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
        with os.fdopen(fd, "wb") as fh:
            fh.write(raw)
        os.chmod(tmp, mode)
        os.replace(tmp, p)
    except OSError as exc:
        raise InputError(what, str(p), f"cannot write {p}: {exc.strerror}") from None
    finally:
        if tmp is not None:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
    return p


def save_figure(fig, path: object, what: str = "plot", **kwargs) -> Path:
    """Save a matplotlib figure atomically; the format follows the file's suffix.

    Args:
        fig: The ``matplotlib.figure.Figure``.
        path: The file (``.png``, ``.svg``, ...).
        what: What it is, for the error message.
        **kwargs: Passed to ``fig.savefig`` (e.g. ``dpi``).
    """
    p = _path(path, what)
    buffer = io.BytesIO()
    fig.savefig(buffer, format=p.suffix.lstrip(".") or "png", **kwargs)
    return atomic_write(p, buffer.getvalue(), what)
