"""How long a positional workspace sweep may run unasked: the voxel budget.

Both positional sweeps (:func:`~dpra_pin.workspace.positional_workspace`,
:func:`~dpra_pin.workspace.stewart_positional_workspace`) count the voxels of
:func:`~dpra_pin.workspace.positional_box`; with the interference check a voxel costs
about a microsecond of CPU or less (``make docs`` measures it: docs/measured.md), so
:data:`MAX_QUICK_VOXELS` is well under a minute. A finer step (below about
6 mm for the paper's design; 1 mm would be 3.5e9 voxels, hours) must be asked for with
``allow_long=True`` (``dpra workspace --allow-long``).
"""

from __future__ import annotations

import math

from ..errors import InputError
from .grid import cell_centres

__all__ = ["MAX_QUICK_VOXELS", "check_voxel_budget", "positional_voxels"]

#: Most voxels a positional sweep counts without ``allow_long`` (about a minute).
MAX_QUICK_VOXELS = 30_000_000


def positional_voxels(box, step: float) -> int:
    """The number of voxels of a box (``lo``, ``hi``: :func:`positional_box`) at ``step``
    (m)."""
    return math.prod(cell_centres(a, b, step).size for a, b in zip(box.lo, box.hi, strict=True))


def check_voxel_budget(box, step: float, allow_long: bool, what: str = "step") -> int:
    """The voxels of a sweep of ``box`` at ``step``; refused above
    :data:`MAX_QUICK_VOXELS` unless ``allow_long``.

    Raises:
        InputError: Too many voxels and not ``allow_long`` (the message names the count
            and the way out).
    """
    voxels = positional_voxels(box, step)
    if voxels > MAX_QUICK_VOXELS and not allow_long:
        option = "--allow-long" if what.startswith("--") else "allow_long=True"
        raise InputError(
            what,
            step,
            f"gives {voxels:.3g} voxels per sweep (more than {MAX_QUICK_VOXELS:.3g}: many "
            f"minutes); give a larger step or {option}",
        )
    return voxels
