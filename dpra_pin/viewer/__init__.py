"""A meshcat view of the DPRA in its closed-loop configuration, with headless screenshots.

* :mod:`.scene`: the scene (:func:`show`, :class:`DpraViewer`, the demo trajectory);
* :mod:`.server`: a meshcat server bound to 127.0.0.1 on free ports;
* :mod:`.screenshot`: PNG screenshots in headless Chromium.

Trajectory CSV files are read and written by :mod:`dpra_pin.control.trajectory`.
"""

from __future__ import annotations

from ..control.trajectory import read_actuator_csv
from ..errors import ViewerError
from .scene import (
    ANCHOR_NAMES,
    COLLISION_COLOR,
    DEFAULT_CAMERA_POSITION,
    DEFAULT_CAMERA_TARGET,
    FRAME_NAMES,
    GROUND_PATH,
    ROOT,
    DpraViewer,
    demo_trajectory,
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
    "MeshcatServer",
    "ViewerError",
    "demo_trajectory",
    "find_chromium",
    "read_actuator_csv",
    "screenshot_html",
    "screenshot_url",
    "show",
    "start_server",
]
