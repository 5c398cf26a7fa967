"""A meshcat view of the DPRA in its closed-loop configuration, with headless screenshots.

* :mod:`.scene`: the scene (:func:`show`, :class:`DpraViewer`);
* :mod:`.animation`: the bounds of an animation, the rows it records as keyframes and
  the demo trajectory;
* :mod:`.server`: a meshcat server bound to 127.0.0.1 on free ports;
* :mod:`.screenshot`: PNG screenshots in headless Chromium;
* :mod:`.interactive`, :mod:`.recorder`, :mod:`.webapp`: ``dpra view --interactive``, the
  robot moved from a browser page and its JSON API (docs/viewer.md).

Trajectory CSV files are read and written by :mod:`dpra_pin.control.trajectory`.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

#: Public name -> the module that defines it (imported on first use, PEP 562: the meshcat
#: server subprocess imports :mod:`.server` without Pinocchio, trimesh or scipy).
_EXPORTS: dict[str, str] = {
    "read_actuator_csv": "..control.trajectory",
    "ViewerError": "..errors",
    "demo_trajectory": ".animation",
    "InteractiveSession": ".interactive",
    "ViewerState": ".interactive",
    "SceneRecorder": ".recorder",
    "ANCHOR_NAMES": ".scene",
    "COLLISION_COLOR": ".scene",
    "DEFAULT_CAMERA_POSITION": ".scene",
    "DEFAULT_CAMERA_TARGET": ".scene",
    "FRAME_NAMES": ".scene",
    "GROUND_PATH": ".scene",
    "ROOT": ".scene",
    "DpraViewer": ".scene",
    "show": ".scene",
    "CHROMIUM_FLAGS": ".screenshot",
    "CHROMIUM_NAMES": ".screenshot",
    "find_chromium": ".screenshot",
    "screenshot_html": ".screenshot",
    "screenshot_url": ".screenshot",
    "MeshcatServer": ".server",
    "start_server": ".server",
    "InteractiveServer": ".webapp",
}


__all__ = [
    "ANCHOR_NAMES",
    "CHROMIUM_FLAGS",
    "CHROMIUM_NAMES",
    "COLLISION_COLOR",
    "DEFAULT_CAMERA_POSITION",
    "DEFAULT_CAMERA_TARGET",
    "FRAME_NAMES",
    "GROUND_PATH",
    "ROOT",
    "DpraViewer",
    "InteractiveServer",
    "InteractiveSession",
    "MeshcatServer",
    "SceneRecorder",
    "ViewerError",
    "ViewerState",
    "demo_trajectory",
    "find_chromium",
    "read_actuator_csv",
    "screenshot_html",
    "screenshot_url",
    "show",
    "start_server",
]

if TYPE_CHECKING:
    from ..control.trajectory import read_actuator_csv
    from ..errors import ViewerError
    from .animation import demo_trajectory
    from .interactive import InteractiveSession, ViewerState
    from .recorder import SceneRecorder
    from .scene import (
        ANCHOR_NAMES,
        COLLISION_COLOR,
        DEFAULT_CAMERA_POSITION,
        DEFAULT_CAMERA_TARGET,
        FRAME_NAMES,
        GROUND_PATH,
        ROOT,
        DpraViewer,
        show,
    )
    from .screenshot import (
        CHROMIUM_FLAGS,
        CHROMIUM_NAMES,
        find_chromium,
        screenshot_html,
        screenshot_url,
    )
    from .server import MeshcatServer, start_server
    from .webapp import InteractiveServer


def __getattr__(name: str) -> object:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(module, __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_EXPORTS))
