"""Batch kinematics of tables (:mod:`dpra_pin.kinematics.tables`): blocks, progress,
and the rows against the scalar solvers."""

import numpy as np
import pytest
from reference import random_feasible_theta, readings

from dpra_pin.errors import OutOfStrokeError
from dpra_pin.kinematics import direct_kinematics
from dpra_pin.kinematics.tables import BLOCK, solve_dk_table, solve_ik_table


def test_a_table_of_several_blocks_reports_progress_and_matches_the_scalar_dk(params, rng):
    th = random_feasible_theta(params, rng, 5)
    base = np.array([[*readings(params, t), t[5]] for t in th])
    A = base[np.arange(2 * BLOCK + 3) % len(base)]
    lines = np.arange(A.shape[0]) + 2
    seen = []
    table = solve_dk_table(params, A, lines, progress=seen.append)
    assert seen == [BLOCK / A.shape[0], 2 * BLOCK / A.shape[0], 1.0]
    for k in (0, BLOCK, 2 * BLOCK + 2):  # one row of each block
        one = direct_kinematics(params, A[k])
        got = [table.columns[n][k] for n in ("x", "y", "z")]
        np.testing.assert_allclose(got, one.pose.translation, atol=1e-13)
        assert table.columns["iterations"][k] == sum(one.iterations)
    ik = solve_ik_table(
        params,
        np.column_stack([table.columns[n] for n in ("x", "y", "z", "roll", "pitch", "yaw")]),
        lines,
    )
    np.testing.assert_allclose(
        np.column_stack([ik.columns[n] for n in ("L1", "L2", "L3", "L4", "L5", "theta6")]),
        A,
        atol=1e-9,
    )


def test_a_bad_row_in_a_later_block_is_named_by_its_line(params):
    A = np.tile([0.941, 0.941, 0.941242, 0.714898, 0.714898, 0.0], (BLOCK + 10, 1))
    A[BLOCK + 4, 3] = 0.95  # L4 out of stroke
    lines = np.arange(A.shape[0]) * 2 + 1  # every other line of the file
    with pytest.raises(OutOfStrokeError, match=f"line {int(lines[BLOCK + 4])}"):
        solve_dk_table(params, A, lines, what="CSV f")
