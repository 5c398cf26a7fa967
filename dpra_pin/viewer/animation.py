"""Actuator trajectories for :meth:`~dpra_pin.viewer.scene.DpraViewer.animate`: the
bounds of an animation (its time step, number of rows and keyframe rate), the rows it
records as keyframes (:func:`compute_keyframes`) and a built-in demo motion.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..params import Params
from ..validation import check_actuators, check_params, check_real

__all__ = [
    "DEFAULT_FPS",
    "MAX_DEMO_DURATION",
    "MAX_DT",
    "MAX_FPS",
    "MAX_FRAMES",
    "MIN_DT",
    "MIN_FPS",
    "Keyframes",
    "compute_keyframes",
    "demo_trajectory",
]

#: Range of an animation's time step (s) and its largest number of frames (each one a
#: closed-loop solve and a meshcat keyframe).
MIN_DT, MAX_DT = 1e-3, 10.0
MAX_FRAMES = 20_000
#: Range of the keyframe rate asked of an animation (keyframes per second, Hz) and its
#: default: a browser draws at most about 60 frames per second.
MIN_FPS, MAX_FPS = 1.0, 1000.0
DEFAULT_FPS = 60.0
#: Longest demo trajectory (s).
MAX_DEMO_DURATION = 600.0


# --- the keyframes --------------------------------------------------------------------------


@dataclass(frozen=True)
class Keyframes:
    """The rows of an N-row trajectory recorded as meshcat keyframes.

    Attributes:
        rows: The recorded rows, increasing: every ``step``-th one from 0, then ``N - 1``
            if it is not among them.
        frames: Each recorded row's keyframe number, ``row / step`` (a whole number
            but for a last row off the grid); meshcat plays keyframe ``f`` at
            ``f / framerate = row * dt`` s.
        step: Rows from one keyframe to the next (1: every row).
        framerate: Keyframes per second of the clip, ``1 / (step * dt)``, Hz.
    """

    rows: tuple[int, ...]
    frames: tuple[float, ...]
    step: int
    framerate: float


def compute_keyframes(n: int, dt: float, fps: float | None) -> Keyframes:
    """The keyframes of an ``n``-row trajectory of time step ``dt`` (s) recorded at about
    ``fps`` keyframes per second (Hz; ``None``: every row), arguments trusted.

    ``step = max(1, round(1 / (fps * dt)))``: the whole number of rows nearest to one
    keyframe period, at least one. The last row is always the last keyframe; when
    ``n - 1`` is not a multiple of ``step`` the last interval holds the
    ``(n - 1) mod step`` remaining rows, shorter than the others by less than one step,
    so the clip lasts ``(n - 1) * dt`` like the trajectory.
    """
    step = 1 if fps is None else max(1, round(1.0 / (fps * dt)))
    rows = list(range(0, n, step))
    if rows[-1] != n - 1:
        rows.append(n - 1)
    frames = tuple(r // step if r % step == 0 else r / step for r in rows)
    return Keyframes(tuple(rows), frames, step, 1.0 / (step * dt))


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
