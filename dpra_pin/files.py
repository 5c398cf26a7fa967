"""Files the library reads and writes: paths checked before the work starts, outputs
written atomically, inputs read within a size and without blocking.

Every path is first checked as text (:func:`check_path_text`): not empty, not ``-`` (no
command writes a file to stdout through ``-o -``), no line break or other control
character (the ``wrote FILE`` line stays one line), no component longer than
:data:`MAX_NAME_BYTES` and no path longer than :data:`MAX_PATH_BYTES`. An output must be
a regular file (or a new one): a folder, a device (``/dev/null``, ``/dev/full``), a pipe
or a socket is refused before the work starts.

Every file the library or the CLI writes goes through :func:`atomic_write` (or
:func:`staged_file`): the data go to a temporary file in the same folder, which is then
renamed over the target, so an interrupt or a failure leaves either the old file or the
new one, never half of one. :func:`check_output_file` and :func:`check_output_dir` are
called before a long computation, so that a bad path fails at once rather than after
minutes; they create nothing. The missing folders of an output are created when it is
written, and removed again if the write fails.

Inputs (:func:`read_input_file`) must be regular files: a FIFO (which would block until
a writer comes), a device or a socket is refused at once, and at most ``limit`` bytes
are read.
"""

from __future__ import annotations

import contextlib
import io
import os
import stat
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path

from .errors import InputError

__all__ = [
    "MAX_NAME_BYTES",
    "MAX_PATH_BYTES",
    "atomic_write",
    "check_distinct_outputs",
    "check_output_dir",
    "check_output_file",
    "check_path_text",
    "make_folders",
    "read_input_file",
    "remove_empty_folders",
    "save_figure",
    "staged_file",
]

#: Longest file or folder name (bytes, UTF-8): Linux's NAME_MAX on its file systems.
MAX_NAME_BYTES = 255
#: Longest path (bytes, UTF-8): Linux's PATH_MAX.
MAX_PATH_BYTES = 4095
#: Bytes of the target's name kept in the name of its temporary file.
_TEMP_NAME_BYTES = 64


def check_path_text(path: object, what: str) -> Path:
    """``path`` as a :class:`~pathlib.Path`, checked as text only (nothing is opened).

    Raises:
        InputError: Not a ``str`` or path-like, empty, ``-``, holding a line break or
            another control character, a name over :data:`MAX_NAME_BYTES` bytes or a
            path over :data:`MAX_PATH_BYTES` bytes.
    """
    if isinstance(path, bytes) or not isinstance(path, (str, os.PathLike)):
        raise InputError(what, path, "must be a file path")
    text = os.fspath(path)
    if not isinstance(text, str) or not text:
        raise InputError(what, path, "must be a file path, not empty")
    if text == "-":
        raise InputError(what, text, "'-' names no file (stdout is not written through '-')")
    bad = [c for c in text if ord(c) < 0x20 or ord(c) == 0x7F]
    if bad:
        raise InputError(
            what, repr(text), f"must not contain a line break or control character ({bad[0]!r})"
        )
    try:
        raw = os.fsencode(text)
    except UnicodeEncodeError:
        raise InputError(what, repr(text), "is not a valid file name (bad characters)") from None
    if len(raw) > MAX_PATH_BYTES:
        raise InputError(what, f"{text[:40]}...", f"is longer than {MAX_PATH_BYTES} bytes")
    longest = max(raw.split(b"/"), key=len)
    if len(longest) > MAX_NAME_BYTES:
        name = os.fsdecode(longest)
        raise InputError(
            what,
            f"{text[:40]}...",
            f"has a name of {len(longest)} bytes ({name[:20]}...): at most {MAX_NAME_BYTES}",
        )
    return Path(text)


def _nearest_existing(folder: Path) -> Path:
    """``folder`` or its nearest ancestor that exists (``.`` for a relative path)."""
    for candidate in (folder, *folder.parents):
        if candidate.exists():
            return candidate
    return Path(".")


def _check_folder_chain(folder: Path, what: str, target: Path | None = None) -> None:
    """The folder an output goes into: it exists and a file can be made in it, or its
    nearest existing ancestor is a folder (not a file) in which the missing folders can
    be made (they are made and removed again: nothing is left)."""
    named = str(target if target is not None else folder)  # the path as given, in the error
    existing = _nearest_existing(folder)
    if not existing.is_dir():
        raise InputError(what, named, f"{existing} is a file, not a folder")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise InputError(what, named, f"{existing} is not writable")
    if existing != folder:
        try:
            remove_empty_folders(make_folders(folder, what))
        except InputError as exc:
            raise InputError(what, named, exc.reason) from None
        return
    try:  # os.access says yes to root everywhere, /proc included: try it
        fd, probe = tempfile.mkstemp(prefix=".dpra-probe.", dir=folder)
    except OSError as exc:
        raise InputError(what, named, f"cannot write in {folder}: {exc.strerror}") from None
    os.close(fd)
    os.unlink(probe)


def check_output_file(path: object, what: str = "output") -> Path:
    """Validate a file to be written (nothing is created): a new file, or an existing
    regular file that is writable, in a folder that exists or can be created.

    Raises:
        InputError: A bad path (:func:`check_path_text`), a folder, a device, a pipe or
            a socket, a path under a file, or a place that is not writable.
    """
    p = check_path_text(path, what)
    try:
        if p.is_dir():
            raise InputError(what, str(p), f"{p} is a folder, not a file")
        if p.exists():
            if not p.is_file():
                raise InputError(
                    what,
                    str(p),
                    f"{p} is not a regular file (a device, a pipe or a socket): give the "
                    "path of a file",
                )
            if not os.access(p, os.W_OK):
                raise InputError(what, str(p), f"{p} exists and is not writable")
        _check_folder_chain(p.parent, what, p)
    except OSError as exc:
        raise InputError(what, str(p), f"cannot use {p}: {exc.strerror}") from None
    return p


def check_output_dir(path: object, what: str = "output folder") -> Path:
    """Validate a folder to write into (created when its first file is written).

    Raises:
        InputError: A bad path, a file, or a place that is not writable.
    """
    p = check_path_text(path, what)
    try:
        if p.exists() and not p.is_dir():
            raise InputError(what, str(p), f"{p} is a file, not a folder")
        _check_folder_chain(p, what)
    except OSError as exc:
        raise InputError(what, str(p), f"cannot use {p}: {exc.strerror}") from None
    return p


def check_distinct_outputs(outputs: Sequence[tuple[str, object]]) -> None:
    """Refuse two outputs of one command that name the same file (``dpra view --html X
    --screenshot X`` would write X twice, the second over the first).

    Args:
        outputs: ``(option, path)`` pairs; ``None`` paths are skipped.

    Raises:
        InputError: Two options naming the same file (after resolving ``..`` and links).
    """
    seen: dict[str, str] = {}
    for option, path in outputs:
        if path is None:
            continue
        key = os.path.realpath(os.fspath(path))
        if key in seen:
            raise InputError(option, str(path), f"is also the file of {seen[key]}: give two files")
        seen[key] = option


def make_folders(folder: Path, what: str = "output folder") -> list[Path]:
    """Create ``folder`` and its missing parents; the folders created, outermost first
    (for :func:`remove_empty_folders` after a failure).

    Raises:
        InputError: A folder cannot be created.
    """
    missing = []
    for candidate in (folder, *folder.parents):
        if candidate.exists():
            break
        missing.append(candidate)
    created = []
    try:
        for d in reversed(missing):
            try:
                d.mkdir()
            except FileExistsError:
                if not d.is_dir():
                    raise
                continue
            created.append(d)
    except OSError as exc:
        remove_empty_folders(created)
        raise InputError(
            what, str(folder), f"cannot create the folder {folder}: {exc.strerror}"
        ) from None
    return created


def remove_empty_folders(folders: Sequence[Path]) -> None:
    """Remove the folders of :func:`make_folders` that are still empty, innermost first."""
    for d in reversed(list(folders)):
        with contextlib.suppress(OSError):
            d.rmdir()


def _temp_prefix(p: Path) -> str:
    """``.NAME.`` with NAME cut to a few dozen bytes: a name near the length limit must
    leave room for the temporary file's own suffix."""
    name = os.fsencode(p.name)[:_TEMP_NAME_BYTES].decode("utf-8", "ignore")
    return f".{name}."


@contextlib.contextmanager
def staged_file(path: object, what: str = "output", suffix: str = ".tmp") -> Iterator[Path]:
    """A temporary file in the folder of ``path``, renamed over ``path`` when the block
    ends without an error, else removed (with the folders created for it).

    Yields:
        The temporary file's path (an empty file, to be written by the block).

    Raises:
        InputError: ``path`` cannot be written (the target is left as it was).
    """
    p = check_output_file(path, what)
    created = make_folders(p.parent, what) if str(p.parent) else []
    tmp: Path | None = None
    done = False
    try:
        fd, name = tempfile.mkstemp(prefix=_temp_prefix(p), suffix=suffix, dir=p.parent)
        os.close(fd)
        tmp = Path(name)
        yield tmp
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, p.stat().st_mode & 0o7777 if p.exists() else 0o666 & ~umask)
        os.replace(tmp, p)
        done = True
    except OSError as exc:
        raise InputError(what, str(p), f"cannot write {p}: {exc.strerror}") from None
    finally:
        if not done:
            if tmp is not None:
                with contextlib.suppress(OSError):
                    tmp.unlink()
            remove_empty_folders(created)


def atomic_write(path: object, data: str | bytes, what: str = "output") -> Path:
    """Write ``data`` (text as UTF-8, or bytes) to ``path`` atomically.

    Returns:
        The path written.

    Raises:
        InputError: The file cannot be written (the target is left as it was, and no
            folder created for it remains).
    """
    raw = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    with staged_file(path, what) as tmp, open(tmp, "wb") as fh:
        fh.write(raw)
    return Path(path)  # type: ignore[arg-type]


def read_input_file(path: object, what: str, limit: int) -> bytes:
    """The bytes of a regular file, at most ``limit`` of them, read without blocking.

    Raises:
        InputError: A bad path, a file that cannot be read, a folder, a FIFO, a device
            or a socket (refused at once: a FIFO with no writer would block), or a file
            larger than ``limit`` bytes.
    """
    p = check_path_text(path, what)
    flags = os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(p, flags)
    except OSError as exc:
        raise InputError(what, str(p), f"cannot read: {exc.strerror}") from None
    try:
        mode = os.fstat(fd).st_mode
        if stat.S_ISDIR(mode):
            raise InputError(what, str(p), "is a folder, not a file")
        if not stat.S_ISREG(mode):
            raise InputError(
                what, str(p), "is not a regular file (a pipe, a device or a socket): give a file"
            )
        os.set_blocking(fd, True)
        with os.fdopen(fd, "rb", closefd=True) as fh:
            fd = -1
            raw = fh.read(limit + 1)
    except OSError as exc:
        raise InputError(what, str(p), f"cannot read: {exc.strerror}") from None
    finally:
        if fd >= 0:
            os.close(fd)
    if len(raw) > limit:
        raise InputError(what, str(p), f"is larger than {limit} bytes")
    return raw


def save_figure(fig, path: object, what: str = "plot", **kwargs) -> Path:
    """Save a matplotlib figure atomically; the format follows the file's suffix.

    Args:
        fig: The ``matplotlib.figure.Figure``.
        path: The file (``.png``, ``.svg``, ...).
        what: What it is, for the error message.
        **kwargs: Passed to ``fig.savefig`` (e.g. ``dpi``).
    """
    p = check_path_text(path, what)
    buffer = io.BytesIO()
    fig.savefig(buffer, format=p.suffix.lstrip(".") or "png", **kwargs)
    return atomic_write(p, buffer.getvalue(), what)
