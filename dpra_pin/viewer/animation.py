"""Actuator trajectories for :meth:`~dpra_pin.viewer.scene.DpraViewer.animate`: the
bounds of an animation (its time step and number of rows) and a built-in demo motion.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..errors import InputError
from ..params import Params
from ..validation import check_actuators, check_params, check_real

__all__ = [
    "MAX_DEMO_DURATION",
    "MAX_DT",
    "MAX_FRAMES",
    "MIN_DT",
    "demo_trajectory",
]

#: Range of an animation's time step (s) and its largest number of frames (each one a
#: closed-loop solve and a meshcat keyframe).
MIN_DT, MAX_DT = 1e-3, 10.0
MAX_FRAMES = 20_000
#: Longest demo trajectory (s).
MAX_DEMO_DURATION = 600.0


# --- the demo trajectory ------------------------------------------------------------------


def demo_trajectory(
    params: Params, home: Sequence[float], *, duration: float = 6.0, dt: float = 0.05
) -> np.ndarray:
    """A smooth built-in actuator trajectory (N, 6) starting and ending at ``home``.

    Legs 1-3 rise and tilt the first platform, legs 4-5 tilt the second one and theta6
    rolls the tool; amplitudes stay well inside the strokes.

    Args:
        params: Design parameters.
        home: The actuators to start and end at, within the strokes.
        duration: Length of the motion (s), in (0, MAX_DEMO_DURATION].
        dt: Time step (s), in [MIN_DT, MAX_DT], at most ``duration``, and at most
            :data:`MAX_FRAMES` rows.

    Raises:
        InputError: A bad ``home``, ``duration`` or ``dt``.
    """
    check_params(params)
    home = check_actuators(params, home)
    duration = check_real(duration, "duration", 0.0, MAX_DEMO_DURATION, low_open=True, unit="s")
    dt = check_real(dt, "dt", MIN_DT, min(MAX_DT, duration), unit="s")
    if duration / dt + 1 > MAX_FRAMES:
        raise InputError(
            "dt", dt, f"gives more than {MAX_FRAMES} frames over {duration:g} s: use a larger dt"
        )
    t = np.arange(0.0, duration + 0.5 * dt, dt)
    s = np.sin(np.pi * t / duration) ** 2  # 0 -> 1 -> 0, zero slope at both ends
    w = 2.0 * np.pi * t / duration
    traj = np.tile(home, (t.size, 1))
    half13 = 0.5 * (params.L13_max - params.L13_min)
    half45 = 0.5 * (params.L45_max - params.L45_min)
    for k, phase in enumerate((0.0, 2.0 * np.pi / 3.0, 4.0 * np.pi / 3.0)):
        traj[:, k] += half13 * s * (0.25 + 0.2 * np.sin(w + phase))
    traj[:, 3] += 0.5 * half45 * s * np.sin(w)
    traj[:, 4] -= 0.5 * half45 * s * np.sin(w)
    traj[:, 5] += 0.8 * s * np.sin(w)
    return traj
