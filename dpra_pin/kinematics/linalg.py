"""The small inverses of Newton's method (2x2, 3x3), over a function namespace ``xp``.

A matrix counts as singular when its determinant is not finite or ``|det| <= 1e-14
max|entries|^n`` (``n`` its size); its "inverse" is then all NaN, so that the Newton step
through it is NaN and the iteration stops as divergent (:func:`.newton.step_ends`).
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["inverse2", "inverse3"]


def _reciprocal(xp, det, entries: Sequence, power: int):
    """``1 / det`` where the matrix is regular in practice, NaN where it is not.

    The power of the largest entry is a product (numpy's ``x ** 3`` of an array costs a
    ``pow`` call per element, more than a sine)."""
    m = xp.absmax(entries)
    scale = m * m if power == 2 else m * m * m
    return xp.reciprocal(det, abs(det) > 1e-14 * scale)


def inverse3(xp, J: Sequence) -> tuple:
    """The inverse of a 3x3 matrix (row-major 9-tuple) by its adjugate, row-major; NaN
    if the matrix is singular."""
    a, b, c, d, e, f, g, h, i = J
    A = e * i - f * h
    B = f * g - d * i
    C = d * h - e * g
    r = _reciprocal(xp, a * A + b * B + c * C, J, 3)
    return (
        A * r,
        (c * h - b * i) * r,
        (b * f - c * e) * r,
        B * r,
        (a * i - c * g) * r,
        (c * d - a * f) * r,
        C * r,
        (b * g - a * h) * r,
        (a * e - b * d) * r,
    )


def inverse2(xp, J: Sequence) -> tuple:
    """The inverse of a 2x2 matrix (row-major 4-tuple), as :func:`inverse3`."""
    a, b, c, d = J
    r = _reciprocal(xp, a * d - b * c, J, 2)
    return d * r, -b * r, -c * r, a * r
