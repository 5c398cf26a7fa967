"""The plot of a :class:`~dpra_pin.mechanics.torques.TorqueProfile` (:func:`plot_torques`):
motor torques against time like the paper's Fig. 15, PNG, written atomically.

Each leg motor's dynamic torque (solid) and static torque (dashed); the paper's bound
(1.6 N m, dotted) and the assumed drives' rating (dash-dot); the ramps at the start and
the end, where the peaks are, magnified below the whole motion; the roll motor in a
panel of its own with its own rating. Curves that coincide on the path (motors 1 and 2,
4 and 5, by the robot's symmetry) are drawn wide and light under a thin line with
markers, and named as equal in the legend; the legends sit outside the axes, so no peak
is hidden.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..control.plots import coincident_styles
from ..files import atomic_write, check_output_dir
from ..paper import MAX_MOTOR_TORQUE
from .torques import TorqueProfile

__all__ = ["plot_torques"]


def _leg_panel(ax, profile: TorqueProfile, styles: list, colors: list, rated: float) -> None:
    t = profile.times
    for i in range(5):
        st = dict(styles[i])
        c = colors[i % len(colors)]
        ax.plot(t, profile.dynamic_motor_torques[:, i], color=c, **st)
        st.pop("label")
        st.pop("marker", None)
        st.pop("markersize", None)
        st.pop("markevery", None)
        ax.plot(t, profile.static_motor_torques[:, i], color=c, ls="--", **st)
    for y in (MAX_MOTOR_TORQUE, -MAX_MOTOR_TORQUE):
        ax.axhline(y, color="k", lw=0.9, ls=":")
    for y in (rated, -rated):
        ax.axhline(y, color="tab:red", lw=0.9, ls="-.")
    ax.grid(alpha=0.3)


def plot_torques(profile: TorqueProfile, directory: str | Path) -> list[Path]:
    """Write the Fig. 15-like PNG of ``profile`` into ``directory``.

    Returns:
        The paths written (one PNG, named for the speed and the profile).
    """
    import io

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = profile.times
    rated = profile.rated_motor_torques
    legs = np.concatenate(
        (profile.dynamic_motor_torques[:, :5], profile.static_motor_torques[:, :5])
    )
    scale = max(float(np.abs(legs).max()), 1e-9)
    names = [f"motor {i + 1}" for i in range(5)]
    styles = coincident_styles(profile.dynamic_motor_torques[:, :5], names)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig = plt.figure(figsize=(11, 9.5))
    grid = fig.add_gridspec(3, 2, height_ratios=[3, 2, 1.3], hspace=0.35, wspace=0.15)
    whole = fig.add_subplot(grid[0, :])
    starts = fig.add_subplot(grid[1, 0])
    ends = fig.add_subplot(grid[1, 1], sharey=starts)
    roll = fig.add_subplot(grid[2, :], sharex=whole)
    limit = 1.12 * max(scale, rated[0], MAX_MOTOR_TORQUE)
    for ax in (whole, starts, ends):
        _leg_panel(ax, profile, styles, colors, rated[0])
        ax.set_ylim(-limit, limit)
    ramp = profile.path.accel_time if profile.path is not None else 0.05 * (t[-1] - t[0])
    window = min(3 * ramp, 0.5 * (t[-1] - t[0]))
    starts.set_xlim(t[0], t[0] + window)
    ends.set_xlim(t[-1] - window, t[-1])
    starts.set_title("start of the motion (magnified)", fontsize=9)
    ends.set_title("end of the motion (magnified)", fontsize=9)
    ends.tick_params(labelleft=False)
    whole.set_ylabel("leg motor torque (N m)")
    starts.set_ylabel("leg motor torque (N m)")
    for ax in (starts, ends):
        ax.set_xlabel("time (s)")
    handles, labels = whole.get_legend_handles_labels()
    extra = [
        (plt.Line2D([], [], color="k", ls="-", lw=1.5), "dynamic"),
        (plt.Line2D([], [], color="k", ls="--", lw=1.5), "static"),
        (plt.Line2D([], [], color="k", ls=":", lw=0.9), f"paper: |T| < {MAX_MOTOR_TORQUE:g} N m"),
        (plt.Line2D([], [], color="tab:red", ls="-.", lw=0.9), f"drive rating {rated[0]:.3g} N m"),
    ]
    whole.legend(
        handles + [h for h, _ in extra],
        labels + [label for _, label in extra],
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        frameon=False,
        fontsize=8,
    )
    c6 = colors[5 % len(colors)]
    roll.plot(
        t, profile.dynamic_motor_torques[:, 5], color=c6, lw=1.5, label="motor 6 (roll), dynamic"
    )
    roll.plot(
        t,
        profile.static_motor_torques[:, 5],
        color=c6,
        lw=3.5,
        alpha=0.35,
        ls="--",
        label="motor 6, static",
    )
    for y in (rated[5], -rated[5]):
        roll.axhline(y, color="tab:red", lw=0.9, ls="-.")
    roll.plot([], [], color="tab:red", ls="-.", lw=0.9, label=f"drive rating {rated[5]:.3g} N m")
    r = np.concatenate((profile.dynamic_motor_torques[:, 5], profile.static_motor_torques[:, 5]))
    span = 1.15 * max(float(np.abs(r).max()), rated[5], 1e-3)
    roll.set_ylim(-span, span)
    roll.set_ylabel("roll motor (N m)")
    roll.set_xlabel("time (s)")
    roll.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, fontsize=8)
    roll.grid(alpha=0.3)
    f, m = profile.force, profile.moment
    kind = profile.path.profile if profile.path is not None else profile.source
    whole.set_title(
        f"Motor torques (Fig. 15): {profile.speed:.3g} m/s, {kind}; force ({f[0]:g}, "
        f"{f[1]:g}, {f[2]:g}) N, moment ({m[0]:g}, {m[1]:g}, {m[2]:g}) N m, payload "
        f"{profile.payload:g} kg",
        fontsize=9,
    )
    fig.subplots_adjust(left=0.07, right=0.8, top=0.95, bottom=0.06)
    buffer = io.BytesIO()
    fig.savefig(buffer, dpi=110, format="png")
    plt.close(fig)
    directory = check_output_dir(directory, "plots folder")
    tag = (
        ""
        if profile.path is None or profile.path.profile == "trapezoid"
        else f"_{profile.path.profile}"
    )
    name = f"torques_{profile.speed:.3g}mps{tag}.png"
    return [atomic_write(directory / name, buffer.getvalue())]
