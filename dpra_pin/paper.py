"""The paper's figures (Lee and Park 1998), each typed once: what the package starts
from or compares against.

The design parameters of the paper are in ``description/config/dpra.yaml`` (marked
``paper``); this module holds the rest of section 5:

* :data:`LOAD_CASE`, the grinding load case: a 300 N force and a 60 N m moment on the
  tool and a 50 kg payload. Their directions are not published; the nominal case of this
  package has the workpiece push the tool up (``+F ez``) and the wheel's reaction moment
  about the tool axis (``+M ez``), and the worst case takes every direction.
* :data:`MAX_MOTOR_TORQUE`, the bound of the computed and measured leg motor torques
  along the path (Fig. 15): 1.6 N m.
* :data:`PATH`, the velocity-control experiment (Fig. 13-14), moved into this model's
  workspace: the tool point O6 in a straight line from (-0.6, 0, 1.7) m to (0.6, 0, 1.7) m
  at constant orientation ``R = I``, 200 mm/s with 0.1 s of acceleration and of
  deceleration.
* :data:`TABLE1_MS`, Table 1: the time of each step of one control cycle on the
  paper's computer (ms), and :data:`PERIODS`, the two cycle times (s) it gives the
  velocity-control loop: 7.64 ms with the full Jacobian, 4.3 ms with the simplified one.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["LOAD_CASE", "MAX_MOTOR_TORQUE", "PATH", "PERIODS", "TABLE1_MS", "LoadCase", "Path"]


@dataclass(frozen=True)
class LoadCase:
    """A tool load: force and moment magnitudes on the tool at O6 and a payload there.

    Attributes:
        force: Magnitude of the force (N).
        moment: Magnitude of the moment (N m).
        payload: Point mass at O6 (kg).
    """

    force: float
    moment: float
    payload: float

    @property
    def force_vector(self) -> tuple[float, float, float]:
        """The nominal force ``(0, 0, F)`` (N, world axes): the workpiece pushes up."""
        return (0.0, 0.0, self.force)

    @property
    def moment_vector(self) -> tuple[float, float, float]:
        """The nominal moment ``(0, 0, M)`` (N m, world axes), about the tool axis."""
        return (0.0, 0.0, self.moment)


@dataclass(frozen=True)
class Path:
    """A straight tool path at constant orientation ``R = I`` with a speed profile.

    Attributes:
        start, end: O6 at the ends (m, world axes).
        speed: Cruise speed (m/s).
        accel_time: Duration of the acceleration and of the deceleration (s).
    """

    start: tuple[float, float, float]
    end: tuple[float, float, float]
    speed: float
    accel_time: float


#: The grinding load case of section 5.
LOAD_CASE = LoadCase(force=300.0, moment=60.0, payload=50.0)
#: The bound of the leg motor torques along the path, computed and measured (Fig. 15), N m.
MAX_MOTOR_TORQUE = 1.6
#: The velocity-control experiment of section 5, in this model's workspace.
PATH = Path(start=(-0.6, 0.0, 1.7), end=(0.6, 0.0, 1.7), speed=0.2, accel_time=0.1)
#: Table 1 (ms), by step of the control cycle.
TABLE1_MS = {
    "1 initial value X_p^0, J_p^0": 0.08,
    "2 Newton's iterations": 2.09,
    "3 Kin_center": 0.25,
    "4 J_c^-1": 0.40,
    "5 A": 3.01,
    "6 B": 0.82,
    "7 A B J_c^-1": 0.99,
    "5s A_s": 0.11,
    "6s B_s": 0.66,
    "7s A_s B_s J_c^-1": 0.71,
    "total full": 7.64,
    "total simplified": 4.3,
}
#: The control periods of Table 1 (s): the whole cycle with the full and with the
#: simplified Jacobian.
PERIODS = {
    "full": TABLE1_MS["total full"] / 1000.0,
    "simplified": TABLE1_MS["total simplified"] / 1000.0,
}
