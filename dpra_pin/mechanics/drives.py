"""The drives of the DPRA: ball screws on legs 1-5 and a worm gear on the roll, each
driven by a motor (paper section 5: the lead and the worm ratio; the rest assumed in
``dpra.yaml``).

* :func:`gear_ratios`: motor angle per unit of actuator coordinate, lossless;
* :func:`reflected_inertias`: each rotor's inertia seen at its actuated joint;
* :func:`motor_torques`: the motor torques of actuator loads, the driving case (the
  motor supplies the losses: the load divided by ``Params.drive_ratios``);
* :func:`drive_use`: a load as a fraction of what its drive gives at the motor's rated
  torque (``Params.actuator_force_limits``); above 1 the drive is overloaded.
"""

from __future__ import annotations

import math

import numpy as np

from ..params import Params

__all__ = ["drive_use", "gear_ratios", "motor_torques", "reflected_inertias"]


def gear_ratios(params: Params) -> np.ndarray:
    """Motor angle per unit of actuator coordinate (6,), lossless.

    ``2 pi / screw_lead`` (rad per m) for the five ball screws, ``worm_ratio`` (rad per
    rad) for the roll. (``params.drive_ratios`` is this times the efficiency.)
    """
    return np.array([2.0 * math.pi / params.screw_lead] * 5 + [params.worm_ratio])


def reflected_inertias(params: Params) -> np.ndarray:
    """Rotor inertia of each motor reflected to its actuated joint (6,): ``J_r n^2``.

    kg for the five legs (the rotor and screw seen as a mass on the prismatic joint),
    kg m^2 for the roll.
    """
    n = gear_ratios(params)
    rotor = np.array([params.leg_motor_rotor_inertia] * 5 + [params.roll_motor_rotor_inertia])
    return rotor * n**2


def motor_torques(params: Params, tau_a: np.ndarray) -> np.ndarray:
    """Motor torques (..., 6) N m from actuator loads ``(F1..F5 [N], tau_roll [N m])``.

    Ball screws ``F lead / (2 pi eta_screw)``, roll ``tau / (worm_ratio eta_worm)``:
    the loads divided by :attr:`~dpra_pin.params.Params.drive_ratios`.
    """
    return np.asarray(tau_a, dtype=float) / params.drive_ratios


def drive_use(params: Params, tau_a: np.ndarray) -> np.ndarray:
    """``|tau_a|`` (..., 6) as a fraction of each drive's limit at its rated torque."""
    return np.abs(np.asarray(tau_a, dtype=float)) / params.actuator_force_limits
