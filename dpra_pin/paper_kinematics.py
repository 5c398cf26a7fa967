"""The paper's kinematics under its former module name: see :mod:`dpra_pin.kinematics`.

Kept so that ``from dpra_pin.paper_kinematics import direct_kinematics`` goes on working;
new code imports from :mod:`dpra_pin.kinematics`.
"""

from __future__ import annotations

from .kinematics import *  # noqa: F403
from .kinematics import __all__  # noqa: F401
