"""PNG screenshots of meshcat pages in headless Chromium (software WebGL, no network).

Chromium is started in a session of its own (so that a Ctrl-C in the terminal does not
reach it before the command has cleaned up), is killed with its whole process group when
the screenshot is done, fails, times out or is interrupted, and is asked by the kernel to
die with the command (``PR_SET_PDEATHSIG`` on Linux) when the command is killed outright.
Headless Chromium does not finish a WebGL page in a window less than about 90 pixels
high: a screenshot smaller than :data:`MIN_RENDER` pixels on a side is rendered at a
multiple of its size (same aspect ratio, so the same picture) and scaled down.
"""

from __future__ import annotations

import contextlib
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path

from ..errors import BrowserNotFoundError, InputError, ViewerError
from ..files import check_output_file, staged_file
from ..validation import check_int, check_real

__all__ = [
    "CHROMIUM_FLAGS",
    "CHROMIUM_NAMES",
    "MAX_SIZE",
    "MIN_RENDER",
    "MIN_SIZE",
    "find_chromium",
    "screenshot_html",
    "screenshot_url",
]

#: Range of a screenshot's width and height (pixels).
MIN_SIZE, MAX_SIZE = 16, 4096
#: Smallest window edge Chromium renders at (pixels); smaller screenshots are rendered at
#: a multiple of their size and scaled down.
MIN_RENDER = 128

#: Executables tried, in order, after the environment variable ``DPRA_CHROMIUM``.
CHROMIUM_NAMES: tuple[str, ...] = ("chromium", "chromium-browser", "google-chrome")
#: Headless Chromium flags (software WebGL, no network chatter); see the Pinocchio notes.
CHROMIUM_FLAGS: tuple[str, ...] = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--hide-scrollbars",
)


def find_chromium() -> str:
    """The Chromium executable: ``$DPRA_CHROMIUM`` when it is set (and only it: a browser
    asked for by name is never replaced silently by another), else the first of
    :data:`CHROMIUM_NAMES` on ``PATH``.

    Raises:
        BrowserNotFoundError: ``$DPRA_CHROMIUM`` names no executable, or none is found.
    """
    tried = []
    env = os.environ.get("DPRA_CHROMIUM")
    if env is not None:
        found = shutil.which(env) if env.strip() else None
        if found:
            return found
        raise BrowserNotFoundError([f"$DPRA_CHROMIUM={env!r} (not an executable)"])
    for name in CHROMIUM_NAMES:
        tried.append(name)
        found = shutil.which(name)
        if found:
            return found
    raise BrowserNotFoundError(tried)


def screenshot_url(
    url: str,
    path: str | os.PathLike,
    size: tuple[int, int] = (1024, 768),
    *,
    timeout: float = 60.0,
    virtual_time_ms: int = 5000,
    extra_flags: Sequence[str] = (),
) -> Path:
    """Load ``url`` in headless Chromium and write a PNG screenshot.

    A fresh temporary profile is used and removed; Chromium is killed (its whole
    process group) after ``timeout`` seconds. The PNG is rendered to a temporary file in
    the target's folder and renamed over ``path`` only once it is complete, so an
    existing file survives a failure or an interrupt.

    Args:
        url: The page.
        path: The PNG to write (its folder is created).
        size: Window size in pixels (width, height), each in [MIN_SIZE, MAX_SIZE].
        timeout: Seconds before Chromium is killed, in (0, 3600].
        virtual_time_ms: Chromium's ``--virtual-time-budget``, in [0, 600000].
        extra_flags: More Chromium flags.

    Raises:
        InputError: A bad path, size, timeout or time budget.
        BrowserNotFoundError: No Chromium.
        ViewerError: Chromium failed, timed out or wrote no PNG (its log is the
            exception's ``log`` attribute, not part of the message).
    """
    out = check_output_file(path, "screenshot").resolve()
    try:
        width, height = size
    except (TypeError, ValueError):
        raise InputError("size", size, "must be (width, height) in pixels") from None
    width = check_int(width, "width", MIN_SIZE, MAX_SIZE)
    height = check_int(height, "height", MIN_SIZE, MAX_SIZE)
    timeout = check_real(timeout, "timeout", 0.0, 3600.0, low_open=True, unit="s")
    virtual_time_ms = check_int(virtual_time_ms, "virtual_time_ms", 0, 600_000)
    exe = find_chromium()
    scale = _render_scale(width, height)
    with staged_file(out, "screenshot", ".png") as tmp:
        log, returncode = _run_chromium(
            exe,
            url,
            tmp.resolve(),
            width * scale,
            height * scale,
            timeout,
            virtual_time_ms,
            extra_flags,
        )
        if tmp.stat().st_size == 0:
            error = ViewerError("screenshot", f"Chromium (exit {returncode}) wrote no PNG")
            error.log = log
            raise error
        with open(tmp, "rb") as fh:
            if fh.read(8) != b"\x89PNG\r\n\x1a\n":
                raise ViewerError("screenshot", "Chromium wrote a file that is not a PNG")
        if scale > 1:
            _scale_down(tmp, width, height)
    return out


def _render_scale(width: int, height: int) -> int:
    """The integer factor that brings the smaller edge to :data:`MIN_RENDER` pixels."""
    return max(1, math.ceil(MIN_RENDER / min(width, height)))


def _scale_down(png: Path, width: int, height: int) -> None:
    """Resize the PNG at ``png`` to ``width`` x ``height`` pixels (in place)."""
    from PIL import Image

    with Image.open(png) as image:
        small = image.resize((width, height), Image.Resampling.LANCZOS)
    small.save(png, format="PNG")


def _die_with_parent() -> None:
    """In the child, before Chromium starts: the kernel kills it when this process dies
    (Linux ``prctl(PR_SET_PDEATHSIG, SIGKILL)``; elsewhere nothing)."""
    if not sys.platform.startswith("linux"):
        return
    import ctypes

    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGKILL))  # PR_SET_PDEATHSIG


def _run_chromium(
    exe: str,
    url: str,
    out: Path,
    width: int,
    height: int,
    timeout: float,
    virtual_time_ms: int,
    extra_flags: Sequence[str],
) -> tuple[str, int]:
    """Run headless Chromium writing its screenshot to ``out``: ``(log, exit status)``."""
    with tempfile.TemporaryDirectory(prefix="dpra-chromium-") as profile:
        cmd = [
            exe,
            *CHROMIUM_FLAGS,
            f"--user-data-dir={profile}",
            f"--window-size={width},{height}",
            f"--virtual-time-budget={int(virtual_time_ms)}",
            *extra_flags,
            f"--screenshot={out}",
            url,
        ]
        try:
            proc = subprocess.Popen(
                cmd,
                stdin=subprocess.DEVNULL,
                stdout=subprocess.PIPE,
                stderr=subprocess.STDOUT,
                start_new_session=True,
                preexec_fn=_die_with_parent,
            )
        except OSError as exc:
            raise ViewerError("screenshot", f"cannot start {exe}: {exc.strerror}") from None
        try:
            log, _ = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
            raise ViewerError("screenshot", f"Chromium timed out after {timeout:g} s") from None
        finally:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)  # helpers left behind, if any
            with contextlib.suppress(subprocess.TimeoutExpired):
                proc.wait(5.0)  # gone before its profile folder is removed
    return log.decode("utf-8", "replace"), proc.returncode


# meshcat's "Open Controls" panel (dat.GUI) has no place in a picture of the robot
_HIDE_CONTROLS = "<style>.dg { display: none !important; }</style>\n"


def screenshot_html(
    html: str,
    path: str | os.PathLike,
    size: tuple[int, int] = (1024, 768),
    *,
    timeout: float = 60.0,
    virtual_time_ms: int = 5000,
) -> Path:
    """Render an HTML page (e.g. :meth:`DpraViewer.static_html`) to a PNG.

    Raises:
        BrowserNotFoundError: No Chromium.
        ViewerError: Chromium failed, timed out or wrote no PNG.
    """
    with tempfile.TemporaryDirectory(prefix="dpra-html-") as tmp:
        page = Path(tmp) / "scene.html"
        page.write_text(_HIDE_CONTROLS + html, encoding="utf-8")
        return screenshot_url(
            page.as_uri(), path, size, timeout=timeout, virtual_time_ms=virtual_time_ms
        )
