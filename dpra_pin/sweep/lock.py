"""The lock of a sweep table: two sweeps writing one ``--output`` would interleave their
rows and each rewrite the table at its end, so the second is refused at once.

The lock is an ``flock`` on a file beside the table (``.NAME.lock``), held while the
sweep runs and removed when it ends, also when it fails or is interrupted (SIGINT,
SIGTERM). A sweep killed outright (``kill -9``) leaves the file; the kernel has
released its lock, so the next sweep takes it over.
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import os
from collections.abc import Iterator
from pathlib import Path

from ..errors import InputError
from ..files import MAX_NAME_BYTES, make_folders, remove_empty_folders

__all__ = ["lock_path", "table_lock"]


def lock_path(table: Path) -> Path:
    """The lock file of the table ``table``: ``.NAME.lock`` beside it (a long name cut,
    with a hash of the whole name)."""
    name = f".{table.name}.lock"
    if len(os.fsencode(name)) > MAX_NAME_BYTES:
        digest = hashlib.sha1(os.fsencode(table.name)).hexdigest()[:12]
        head = os.fsencode(table.name)[:64].decode("utf-8", "ignore")
        name = f".{head}.{digest}.lock"
    return table.with_name(name)


@contextlib.contextmanager
def table_lock(table: Path, what: str = "--output") -> Iterator[list[Path]]:
    """Hold the lock of ``table`` while the block runs.

    Yields:
        The folders created for the table (removed on exit if they are still empty).

    Raises:
        InputError: Another sweep holds the lock (its process id is named), or the lock
            file cannot be created.
    """
    lock = lock_path(table)
    created = make_folders(lock.parent, what)
    try:
        fd = _acquire(lock, table, what)
    except BaseException:
        remove_empty_folders(created)
        raise
    try:
        yield created
    finally:
        with contextlib.suppress(OSError):
            os.unlink(lock)  # while holding it: a sweep waiting on it opens a new one
        os.close(fd)
        remove_empty_folders(created)


def _acquire(lock: Path, table: Path, what: str) -> int:
    """The open, locked lock file (its descriptor), with this process's id in it."""
    try:
        while True:
            fd = os.open(lock, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                holder = os.read(fd, 32).decode("ascii", "replace").strip() or "?"
                os.close(fd)
                raise InputError(
                    what,
                    str(table),
                    f"another sweep (process {holder}) is writing this table: wait for it "
                    "to end, or give another --output",
                ) from None
            try:  # its last holder may have removed the file between open and flock
                if os.path.samestat(os.fstat(fd), os.stat(lock)):
                    break
            except FileNotFoundError:
                pass
            os.close(fd)
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
    except OSError as exc:
        raise InputError(what, str(table), f"cannot lock {lock}: {exc.strerror}") from None
    return fd
