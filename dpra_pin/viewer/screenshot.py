"""PNG screenshots of meshcat pages in headless Chromium (software WebGL, no network)."""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import subprocess
import tempfile
from collections.abc import Sequence
from pathlib import Path

from ..errors import BrowserNotFoundError, ViewerError

__all__ = ["CHROMIUM_FLAGS", "CHROMIUM_NAMES", "find_chromium", "screenshot_html", "screenshot_url"]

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
    """The Chromium executable: ``$DPRA_CHROMIUM``, else the first of
    :data:`CHROMIUM_NAMES` on ``PATH``.

    Raises:
        BrowserNotFoundError: None found.
    """
    tried = []
    env = os.environ.get("DPRA_CHROMIUM")
    if env:
        tried.append(f"$DPRA_CHROMIUM={env}")
        found = shutil.which(env)
        if found:
            return found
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
    process group) after ``timeout`` seconds.

    Raises:
        BrowserNotFoundError: No Chromium.
        ViewerError: Chromium failed, timed out or wrote no PNG.
    """
    exe = find_chromium()
    out = Path(path).resolve()
    out.parent.mkdir(parents=True, exist_ok=True)
    with contextlib.suppress(FileNotFoundError):
        out.unlink()
    width, height = (int(v) for v in size)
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
        proc = subprocess.Popen(
            cmd,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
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
    if not out.is_file() or out.stat().st_size == 0:
        tail = log.decode("utf-8", "replace").strip().splitlines()[-2:]
        raise ViewerError(
            "screenshot",
            f"Chromium (exit {proc.returncode}) wrote no PNG to {out}: " + " | ".join(tail),
        )
    with open(out, "rb") as fh:
        if fh.read(8) != b"\x89PNG\r\n\x1a\n":
            raise ViewerError("screenshot", f"{out} is not a PNG")
    return out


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
