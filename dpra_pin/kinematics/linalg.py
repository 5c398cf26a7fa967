"""The small inverses of Newton's method (2x2, 3x3), over a function namespace ``xp``."""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["inverse2", "inverse3"]


def _regular(xp, det, entries: Sequence, power: int):
    """``det`` finite and ``|det| > 1e-14 max|entries|^power``: invertible in practice."""
    return xp.isfinite(det) & (abs(det) > 1e-14 * xp.absmax(entries) ** power)


def inverse3(xp, J: Sequence) -> tuple:
    """``(M, ok)``: the inverse of a 3x3 matrix (row-major 9-tuple) by its adjugate, and
    whether the matrix is regular (where it is not, ``M`` is meaningless)."""
    a, b, c, d, e, f, g, h, i = J
    A = e * i - f * h
    B = f * g - d * i
    C = d * h - e * g
    det = a * A + b * B + c * C
    ok = _regular(xp, det, J, 3)
    r = 1.0 / xp.where(ok, det, 1.0)
    M = (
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
    return M, ok


def inverse2(xp, J: Sequence) -> tuple:
    """``(M, ok)``: the inverse of a 2x2 matrix (row-major 4-tuple), as :func:`inverse3`."""
    a, b, c, d = J
    det = a * d - b * c
    ok = _regular(xp, det, J, 2)
    r = 1.0 / xp.where(ok, det, 1.0)
    return (d * r, -b * r, -c * r, a * r), ok
