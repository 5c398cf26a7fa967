"""A MuJoCo model (MJCF) of the closed-loop DPRA, generated from the same description.

MuJoCo imports the generated URDF (:func:`dpra_pin.urdf_string`; its ``<mujoco>`` block
keeps every frame link as a body, ``fusestatic="false"``) into an :class:`mujoco.MjSpec`,
and this module edits the spec; no second robot is written by hand:

* a **site** at the origin of each frame link: ``leg{i}_tip``, ``platform_1_anchor_{1,2,3}``,
  ``base_2_anchor_{4,5}`` and ``tool`` (O6, frame {6});
* the five **loop closures** of ``closures.yaml`` as ``connect`` equalities between the
  sites ``leg{i}_tip`` and their anchors (site form: closes from any start);
* the **joint limits** of the URDF (MuJoCo ``range``, limited);
* **collision exclusions** (``<exclude>``) for the allowed contacts of the SRDF;
* the reflected **rotor inertia** of each motor as the ``armature`` of its actuated
  joint (:func:`dpra_pin.mechanics.dynamics.reflected_inertias`), as in the Pinocchio dynamics;
* one **actuator** per actuated joint, named after it (``leg1_prismatic`` ...
  ``leg5_prismatic``, ``theta6``): by default a position servo whose ``ctrl`` is the
  actuator value in SI (m, rad), ``ctrlrange`` its stroke; with ``actuators="motor"``
  a force/torque motor whose ``ctrl`` is the force (N) or torque (N m), ``ctrlrange`` and
  ``forcerange`` the drive limits :attr:`Params.actuator_force_limits`;
* a **keyframe** ``home``: the closed home configuration (:func:`dpra_pin.home_configuration`)
  and its ``ctrl`` (the home actuators for servos, the static holding loads for motors);
* an optional **payload**, a point mass on the ``tool`` body.

**Solver settings** (:class:`MujocoSettings`). MuJoCo's equality constraints are soft:
at rest each closure stretches by about ``R f / (k d)`` (``f`` its force, ``R`` the
regularisation set by ``solimp``'s ``d``, ``k`` the stiffness set by ``solref``). The
defaults make them as stiff as MuJoCo allows at the time step: ``solref = (2 timestep,
1)`` (the smallest time constant MuJoCo accepts, critically damped) and ``solimp =
(0.9999, 0.9999, 0.001, 0.5, 2)``; implicit-fast integration at 1 ms, the Newton
solver with a tight tolerance. What they cost in accuracy is measured by
``scripts/mujoco_accuracy.py`` and reported in ``docs/dynamics.md``.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import InputError
from .files import atomic_write, check_output_file
from .mechanics.drives import reflected_inertias
from .mechanics.statics import static_forces
from .model.description import load_closures, srdf_string, urdf_string
from .model.home import home_configuration
from .model.robot import DpraModel, load
from .params import Params, load_params
from .validation import MAX_PAYLOAD, check_instance, check_int, check_real, real_array

__all__ = [
    "ACTUATOR_KINDS",
    "FRAME_SITES",
    "MujocoSettings",
    "build_spec",
    "mjcf_string",
    "mujoco_indices",
    "settle",
    "write_mjcf",
]

#: The actuator kinds of :func:`build_spec`.
ACTUATOR_KINDS = ("position", "motor")

#: The sites added at the origin of the frame links (one per body of that name).
FRAME_SITES: tuple[str, ...] = (
    "tool",
    *(f"leg{i}_tip" for i in range(1, 6)),
    *(f"platform_1_anchor_{i}" for i in range(1, 4)),
    *(f"base_2_anchor_{i}" for i in (4, 5)),
)

_INTEGRATORS = ("euler", "implicit", "implicitfast", "rk4")
#: Range of the MuJoCo time step (s).
MIN_TIMESTEP, MAX_TIMESTEP = 1e-6, 0.1


@dataclass(frozen=True)
class MujocoSettings:
    """MuJoCo solver and servo settings of the generated MJCF.

    Attributes:
        timestep: Integration step, s.
        integrator: ``"implicitfast"`` (default: the servo damping is integrated
            implicitly), ``"implicit"``, ``"euler"`` or ``"rk4"``.
        solref: ``(timeconst, dampratio)`` of the closures; ``None``: ``(2 timestep, 1)``,
            the stiffest MuJoCo accepts.
        solimp: The closures' impedance ``(dmin, dmax, width, midpoint, power)``.
        iterations: Constraint-solver iterations at most (Newton).
        tolerance: Constraint-solver tolerance.
        servo_frequency: Natural frequency of each position servo (Hz) about its
            reflected rotor inertia: ``kp = m w^2``, ``kv = 2 zeta m w``.
        servo_damping: Damping ratio ``zeta`` of the servos.
    """

    timestep: float = 1e-3
    integrator: str = "implicitfast"
    solref: tuple[float, float] | None = None
    solimp: tuple[float, float, float, float, float] = (0.9999, 0.9999, 0.001, 0.5, 2.0)
    iterations: int = 100
    tolerance: float = 1e-12
    servo_frequency: float = 30.0
    servo_damping: float = 1.0

    def __post_init__(self) -> None:
        check_real(self.timestep, "timestep", MIN_TIMESTEP, MAX_TIMESTEP, unit="s")
        for name in ("servo_frequency", "servo_damping"):
            check_real(getattr(self, name), name, 0.0, 1e6, low_open=True)
        check_real(self.tolerance, "tolerance", 0.0, 1.0, low_open=True)
        if self.solref is not None:
            ref = real_array(self.solref, "solref", "2 numbers (timeconst, dampratio)")
            if ref.shape != (2,) or not np.all(np.isfinite(ref)) or not np.all(ref > 0):
                raise InputError("solref", self.solref, "2 positive numbers (timeconst, dampratio)")
        solimp = real_array(self.solimp, "solimp", "5 numbers (dmin, dmax, width, mid, power)")
        if solimp.shape != (5,) or not np.all(np.isfinite(solimp)):
            raise InputError("solimp", self.solimp, "5 numbers (dmin, dmax, width, mid, power)")
        if self.integrator not in _INTEGRATORS:
            raise InputError("integrator", self.integrator, "one of " + ", ".join(_INTEGRATORS))
        if len(self.solimp) != 5 or not all(0 < x for x in self.solimp[:3]):
            raise InputError("solimp", self.solimp, "5 numbers (dmin, dmax, width, mid, power)")
        if not (0 < self.solimp[0] < 1 and 0 < self.solimp[1] < 1):
            raise InputError("solimp", self.solimp, "dmin and dmax must be in (0, 1)")
        check_int(self.iterations, "iterations", 1, 100_000)

    @property
    def closure_solref(self) -> tuple[float, float]:
        """The closures' ``solref`` actually used."""
        return self.solref if self.solref is not None else (2.0 * self.timestep, 1.0)


def _mujoco():
    try:
        import mujoco
    except ImportError:  # pragma: no cover - depends on the installation
        raise InputError(
            "mujoco", None, "MuJoCo is not installed: pip install 'dpra_pin[mujoco]'"
        ) from None
    return mujoco


def _srdf_pairs() -> list[tuple[str, str]]:
    root = ET.fromstring(srdf_string())
    return [(e.get("link1"), e.get("link2")) for e in root.iter("disable_collisions")]


def mujoco_indices(mj_model, names: list[str] | tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    """``qpos`` and ``qvel`` addresses in a MuJoCo model of the named one-dof joints.

    With ``names`` the joints of a Pinocchio model in its order, ``qpos[iq] = q`` and
    ``qvel[iv] = dq`` map Pinocchio's vectors to MuJoCo's (the two order the tree
    differently).
    """
    iq = np.array([mj_model.joint(n).qposadr[0] for n in names], dtype=int)
    iv = np.array([mj_model.joint(n).dofadr[0] for n in names], dtype=int)
    return iq, iv


def build_spec(
    params: Params | None = None,
    *,
    actuators: str = "position",
    payload: float = 0.0,
    settings: MujocoSettings | None = None,
    dm: DpraModel | None = None,
):
    """The :class:`mujoco.MjSpec` of the closed-loop DPRA.

    Args:
        params: Design parameters (``None``: the defaults; ignored when ``dm`` is given).
        actuators: ``"position"`` servos (ctrl = actuator value, m or rad) or
            ``"motor"`` (ctrl = force, N, or torque, N m).
        payload: Point mass on the ``tool`` body (kg).
        settings: Solver and servo settings.
        dm: A loaded Pinocchio model to take the parameters and home configuration from.

    Raises:
        InputError: An unknown actuator kind, a bad payload, MuJoCo not installed.
    """
    mujoco = _mujoco()
    if actuators not in ACTUATOR_KINDS:
        raise InputError("actuators", actuators, "one of " + ", ".join(ACTUATOR_KINDS))
    payload = check_real(payload, "payload", 0.0, MAX_PAYLOAD, unit="kg")
    settings = settings if settings is not None else MujocoSettings()
    check_instance(settings, MujocoSettings, "settings", "a MujocoSettings")
    dm = dm if dm is not None else load(params if params is not None else load_params())
    p = dm.params
    spec = mujoco.MjSpec.from_string(urdf_string(p))
    spec.modelname = "dpra"
    spec.compiler.fusestatic = False

    for name in FRAME_SITES:
        spec.body(name).add_site(name=name, pos=[0.0, 0.0, 0.0])
    if payload > 0:
        spec.body("tool").mass = float(payload)

    closures = load_closures()
    solref = list(settings.closure_solref)
    for c in closures.closures:
        spec.add_equality(
            name=c.name,
            type=mujoco.mjtEq.mjEQ_CONNECT,
            objtype=mujoco.mjtObj.mjOBJ_SITE,
            name1=c.frame1,
            name2=c.frame2,
            solref=solref,
            solimp=list(settings.solimp),
        )
    for b1, b2 in _srdf_pairs():
        spec.add_exclude(name=f"{b1}__{b2}", bodyname1=b1, bodyname2=b2)

    armature = reflected_inertias(p)
    w = 2.0 * math.pi * settings.servo_frequency
    for k, joint in enumerate(closures.actuated_joints):
        spec.joint(joint).armature = float(armature[k])
        act = spec.add_actuator(name=joint, target=joint, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        limit = float(p.actuator_force_limits[k])
        if actuators == "position":
            m = float(armature[k])
            act.set_to_position(kp=m * w * w, kv=2.0 * settings.servo_damping * m * w)
            act.ctrlrange = [float(p.stroke_low[k]), float(p.stroke_high[k])]
        else:
            act.set_to_motor()
            act.ctrlrange = [-limit, limit]
            act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.forcerange = [-limit, limit]
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE

    opt = spec.option
    opt.timestep = settings.timestep
    opt.integrator = getattr(mujoco.mjtIntegrator, f"mjINT_{settings.integrator.upper()}")
    opt.solver = mujoco.mjtSolver.mjSOL_NEWTON
    opt.iterations = settings.iterations
    opt.tolerance = settings.tolerance

    # the keyframe: MuJoCo orders qpos by its own traversal, so compile once to map
    home = home_configuration(dm).q
    names = [dm.model.names[j] for j in range(1, dm.model.njoints)]
    iq, _ = mujoco_indices(spec.compile(), names)
    qpos = np.zeros(len(names))
    qpos[iq] = home
    if actuators == "position":
        ctrl = home[dm.actuated_idx]
    else:
        ctrl = static_forces(dm, home, payload=payload).tau_a
    spec.add_key(name="home", qpos=qpos.tolist(), ctrl=np.asarray(ctrl).tolist())
    return spec


def mjcf_string(params: Params | None = None, **kwargs) -> str:
    """The MJCF text of :func:`build_spec` (same arguments), numbers at full precision.

    MuJoCo's XML writer rounds every number to 6 significant digits (an anchor at
    0.0692820323 m becomes 0.069282, 3e-8 m off; a 60 deg limit 1.0472 rad). Each number
    it wrote for a named body, joint, site, actuator, equality, keyframe, the geoms and
    inertials of the bodies and the options is rewritten here with ``repr`` precision
    from the compiled model, so the file compiles to the same model bit for bit.
    """
    spec = build_spec(params, **kwargs)
    model = spec.compile()
    settings = kwargs.get("settings") or MujocoSettings()
    note = (
        " The closed-loop DPRA (Lee and Park 1998), generated by dpra_pin from its URDF: do not "
        "edit, run `dpra mjcf` again. Loops: 5 connect equalities between sites, solref "
        f"{settings.closure_solref}, solimp {settings.solimp}; timestep {settings.timestep} s, "
        f"{settings.integrator}. Actuators: {kwargs.get('actuators', 'position')}. SI units. "
    )
    return _full_precision(spec.to_xml(), model, note)


def _fmt(values: object, n: int) -> str:
    flat = np.atleast_1d(np.asarray(values, dtype=float)).ravel()[:n]
    return " ".join(repr(float(x)) for x in flat)


def _full_precision(xml: str, model, note: str = "") -> str:
    """Rewrite the numbers MuJoCo's writer rounded, from the compiled ``model``."""
    import mujoco

    root = ET.fromstring(xml)
    if note:
        root.insert(0, ET.Comment(note))

    def fill(elem: ET.Element, table: dict[str, object]) -> None:
        for attr, values in table.items():
            text = elem.get(attr)
            if text is not None:
                elem.set(attr, _fmt(values, len(text.split())))

    def obj_id(kind, elem: ET.Element) -> int:
        return mujoco.mj_name2id(model, kind, elem.get("name", ""))

    opt = root.find("option")
    if opt is not None:
        fill(opt, {"timestep": model.opt.timestep, "tolerance": model.opt.tolerance})
    for body in root.iter("body"):
        b = obj_id(mujoco.mjtObj.mjOBJ_BODY, body)
        if b < 0:
            continue
        fill(body, {"pos": model.body_pos[b], "quat": model.body_quat[b]})
        for inertial in body.findall("inertial"):
            fill(
                inertial,
                {
                    "pos": model.body_ipos[b],
                    "quat": model.body_iquat[b],
                    "mass": model.body_mass[b],
                    "diaginertia": model.body_inertia[b],
                },
            )
        for k, geom in enumerate(body.findall("geom")):
            g = model.body_geomadr[b] + k
            fill(
                geom,
                {"size": model.geom_size[g], "pos": model.geom_pos[g], "quat": model.geom_quat[g]},
            )

    def arrays(prefix: str, *attributes: str) -> dict[str, np.ndarray]:
        """MuJoCo's compiled arrays ``model.<prefix>_<attribute>``, by attribute."""
        return {a: getattr(model, f"{prefix}_{a}") for a in attributes}

    # named elements: (path, object type, {attribute: the compiled array, by element id})
    joint_arrays = arrays("jnt", "range", "axis", "pos")
    joint_arrays["armature"] = model.dof_armature[model.jnt_dofadr]
    joint_arrays["actuatorfrcrange"] = model.jnt_actfrcrange
    named = (
        ("joint", mujoco.mjtObj.mjOBJ_JOINT, joint_arrays),
        ("site", mujoco.mjtObj.mjOBJ_SITE, arrays("site", "pos", "quat", "size")),
        (
            "actuator/*",
            mujoco.mjtObj.mjOBJ_ACTUATOR,
            arrays("actuator", "gainprm", "biasprm", "ctrlrange", "forcerange", "gear"),
        ),
        ("equality/*", mujoco.mjtObj.mjOBJ_EQUALITY, arrays("eq", "solref", "solimp")),
        ("key", mujoco.mjtObj.mjOBJ_KEY, arrays("key", "qpos", "ctrl")),
    )
    for path, kind, table in named:
        for elem in root.iterfind(f".//{path}"):
            index = obj_id(kind, elem)
            if index >= 0:
                fill(elem, {attr: values[index] for attr, values in table.items()})
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="unicode") + "\n"


def settle(model, data, *, max_time: float = 5.0, velocity_tol: float = 1e-10) -> float:
    """Step MuJoCo until every joint speed is below ``velocity_tol`` (or ``max_time``).

    Checks every 50 steps; ends with ``mj_forward`` so that the data are consistent.

    Returns:
        The simulated time, s.
    """
    import mujoco

    t0 = data.time
    while data.time - t0 < max_time:
        for _ in range(50):
            mujoco.mj_step(model, data)
        if np.abs(data.qvel).max() < velocity_tol:
            break
    mujoco.mj_forward(model, data)
    return float(data.time - t0)


def write_mjcf(path: str | Path, params: Params | None = None, **kwargs) -> Path:
    """Write the MJCF to ``path`` atomically; return the path.

    Raises:
        InputError: A path that cannot be written (checked before the model is built).
    """
    check_output_file(path, "MJCF file")
    return atomic_write(path, mjcf_string(params, **kwargs), "MJCF file")
