"""The collision model: SRDF, coal queries, the batch distances, and the description as
other engines read it (yourdfpy, MuJoCo)."""

import dataclasses
import itertools
import math
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy
from helpers import wide_limits

from dpra_pin.control.velocity_control import LinePath
from dpra_pin.kinematics import inverse_kinematics, leg_joints, leg_joints_batch
from dpra_pin.model.collision import (
    BatchCollision,
    clearance,
    link_pairs,
    make_geometry_data,
    segment_distance,
)
from dpra_pin.model.description import load_closures, srdf_string, urdf_string, write_urdf
from dpra_pin.model.home import home_configuration
from dpra_pin.model.robot import load
from dpra_pin.workspace.sampling import sample_central_joints


@pytest.fixture(scope="module")
def robot(tmp_path_factory):
    return yourdfpy.URDF.load(str(write_urdf(tmp_path_factory.mktemp("u") / "dpra.urdf")))


@pytest.fixture(scope="module")
def batch(dm):
    return BatchCollision(dm)


def _srdf_pairs():
    root = ET.fromstring(srdf_string())
    return {
        tuple(sorted((e.get("link1"), e.get("link2")))): e.get("reason")
        for e in root.iter("disable_collisions")
    }


def test_srdf_lists_exactly_the_designed_contacts(robot):
    """Jointed neighbours, the two sides of each cut spherical joint, and U3's housing
    with the roll drive: derived here from the URDF's tree and the closures sidecar. The
    bodies behind a universal joint are checked against the plate the joint sits on."""
    solid = {n for n, link in robot.link_map.items() if link.collisions}
    parent = {j.child: j.parent for j in robot.joint_map.values()}

    def body(link):  # frames hang from solid links by fixed joints
        while link not in solid:
            link = parent[link]
        return link

    expected = set()
    for j in robot.joint_map.values():
        if j.type != "fixed" and j.parent in solid and j.child in solid:
            expected.add(tuple(sorted((j.parent, j.child))))
    expected.add(("base_2", "platform_1"))  # one rigid body (fixed joint)
    for c in load_closures().closures:
        expected.add(tuple(sorted((body(c.frame1), body(c.frame2)))))
    expected.add(("central_u3_cross", "tool_flange"))
    pairs = _srdf_pairs()
    assert set(pairs) == expected
    assert all(a in robot.link_map and b in robot.link_map for a, b in pairs)


def test_model_collision_pairs_exclude_the_srdf(dm):
    disabled = set(_srdf_pairs())
    pairs = set(link_pairs(dm))
    assert not pairs & disabled
    links = {dm.model.frames[o.parentFrame].name for o in dm.collision_model.geometryObjects}
    all_pairs = {tuple(sorted(p)) for p in itertools.combinations(links, 2)}
    assert pairs == all_pairs - disabled


def test_every_body_has_collision_geometry(robot):
    frames = {n for n, link in robot.link_map.items() if not link.collisions}
    expected_frames = {"tool"} | {f"leg{i}_tip" for i in range(1, 6)}
    expected_frames |= {f"platform_1_anchor_{i}" for i in (1, 2, 3)}
    expected_frames |= {f"base_2_anchor_{i}" for i in (4, 5)}
    assert frames == expected_frames
    for name in frames:  # massless frames carry an explicit zero inertial
        inertial = robot.link_map[name].inertial
        assert inertial is not None and inertial.mass == 0.0


def test_home_and_path_are_apart(dm, params):
    c = clearance(dm, home_configuration(dm).q)
    assert not c.colliding_pairs
    assert c.min_distance > 0.01
    path = LinePath()
    for t in np.linspace(0, path.duration, 9):
        theta = inverse_kinematics(params, path.pose(t)).central_joints
        assert clearance(dm, dm.configuration(theta, leg_joints(params, theta))).min_distance > 0.01


def test_h2_zero_puts_the_housings_into_each_other(params):
    """With Base-2 in Platform-1's plane the spherical joints of legs 3 and 4-5 are 27.8 mm
    apart: their housings cannot fit (the reason for the default h2)."""
    dm0 = load(params.replace(h2=0.0))
    c = clearance(dm0, home_configuration(dm0).q)
    assert ("base_2", "leg3_rod") in c.colliding_pairs


def _brute_segment_distance(p1, q1, p2, q2, n=201):
    s = np.linspace(0, 1, n)
    a = p1 + np.outer(s, q1 - p1)
    b = p2 + np.outer(s, q2 - p2)
    return np.min(np.linalg.norm(a[:, None] - b[None], axis=-1))


def _coal_link_distances(dm, q) -> dict:
    """Reference of :func:`clearance`: coal's distance of every geometry pair, read one
    result at a time, the smallest per link pair (named by each geometry's parent frame)
    in the order the pairs first appear."""
    data, gd = dm.model.createData(), make_geometry_data(dm)
    pin.computeDistances(dm.model, data, dm.collision_model, gd, q)
    objects, out = dm.collision_model.geometryObjects, {}
    for k, cp in enumerate(dm.collision_model.collisionPairs):
        names = [dm.model.frames[objects[g].parentFrame].name for g in (cp.first, cp.second)]
        key = tuple(sorted(names))
        out[key] = min(out.get(key, math.inf), gd.distanceResults[k].min_distance)
    return out


def test_clearance_is_the_smallest_coal_distance_of_each_link_pair(dm, params):
    rng = np.random.default_rng(3)
    th = sample_central_joints(params, 3, rng)
    wide = rng.uniform([-1.2, -1.2, 0.7, -1.3, -1.3, -3], [1.2, 1.2, 1.15, 1.3, 1.3, 3], (5, 6))
    qs = dm.configuration(np.vstack([th, wide]), leg_joints_batch(params, np.vstack([th, wide])))
    collided = 0
    for q in qs:
        c = clearance(dm, q)  # fresh workspaces, as the reference's: the same GJK runs
        ref = _coal_link_distances(dm, q)
        assert list(c.distances) == list(ref) and c.distances == ref  # same order, exact
        assert c.min_distance == min(ref.values())
        collided += bool(c.colliding_pairs)
    assert collided > 0  # the wide samples collide in places
    # a model whose collision pairs change after a query: the link pairs follow them
    other = dataclasses.replace(dm, collision_model=pin.GeometryModel(dm.collision_model))
    first = clearance(other, qs[0]).distances
    assert first == _coal_link_distances(dm, qs[0])
    gone = next(iter(first))
    objects = other.collision_model.geometryObjects
    pairs = [(cp.first, cp.second) for cp in other.collision_model.collisionPairs]
    for pair in pairs:  # (the pairs as numbers: the vector's elements move on removal)
        names = [dm.model.frames[objects[g].parentFrame].name for g in pair]
        if tuple(sorted(names)) == gone:
            other.collision_model.removeCollisionPair(pin.CollisionPair(*pair))
    after = clearance(other, qs[0]).distances
    assert gone not in after and after == _coal_link_distances(other, qs[0])


def test_segment_distance(rng):
    cases = [rng.normal(size=(4, 3)) for _ in range(60)]
    p = rng.normal(size=3)
    cases.append(np.array([p, p, rng.normal(size=3), rng.normal(size=3)]))  # a point
    d = rng.normal(size=3)
    ez = np.array([0.0, 0.0, 1.0])
    cases.append(np.array([p, p + d, p + ez, p + ez + 2 * d]))  # parallel
    cases.append(np.array([p, p, p + 1, p + 1]))  # two points
    for c in cases:
        got = segment_distance(*c)
        ref = _brute_segment_distance(*c)
        assert ref - 2e-2 <= got <= ref + 1e-12  # the brute force is on a 1/200 grid


@pytest.mark.slow
def test_batch_distances_agree_with_coal(dm, params, batch):
    """1000 configurations: 500 within the limits, 500 beyond them (with collisions)."""
    rng = np.random.default_rng(1)
    th = sample_central_joints(params, 500, rng)
    wide = rng.uniform([-1.2, -1.2, 0.7, -1.3, -1.3, -3], [1.2, 1.2, 1.15, 1.3, 1.3, 3], (500, 6))
    th = np.vstack([th, wide])
    q = dm.configuration(th, leg_joints_batch(params, th))
    D = batch.link_distances(q)
    D0 = batch.link_distances(q, cutoff=0.0)
    data, gd = dm.model.createData(), make_geometry_data(dm)
    collided = 0
    for n in range(len(q)):
        c = clearance(dm, q[n], data=data, geometry_data=gd)
        ref = np.array([c.distances[p] for p in batch.pairs])
        apart = batch.exact & (ref > 0.0)
        np.testing.assert_allclose(D[n][apart], ref[apart], atol=1e-8)
        np.testing.assert_array_equal(D[n] <= 0, ref <= 0)
        np.testing.assert_array_equal(D0[n] <= 0, ref <= 0)
        assert np.all(D[n][~batch.exact] <= ref[~batch.exact] + 1e-9)  # plate pairs: bounds
        collided += bool(c.colliding_pairs)
    assert 50 < collided < 500  # the wide half collides in places, the limited half nowhere
    assert np.all(batch.collision_free(q[:500]))


def test_drive_limits_in_the_urdf(robot, params):
    """effort and velocity of the actuated joints: the motor ratings through the paper's
    5 mm lead and 1/90 worm."""
    force = 2 * math.pi * params.screw_efficiency * params.leg_motor_rated_torque / 0.005
    speed = params.leg_motor_rated_speed * 0.005 / (2 * math.pi)
    for i in range(1, 6):
        lim = robot.joint_map[f"leg{i}_prismatic"].limit
        assert lim.effort == pytest.approx(force) and lim.velocity == pytest.approx(speed)
    lim = robot.joint_map["theta6"].limit
    assert lim.effort == pytest.approx(params.roll_motor_rated_torque * 90 * 0.5)
    assert lim.velocity == pytest.approx(params.roll_motor_rated_speed / 90)
    np.testing.assert_allclose(params.actuator_force_limits, [force] * 5 + [lim.effort])
    np.testing.assert_allclose(params.actuator_speed_limits, [speed] * 5 + [lim.velocity])


def test_urdf_is_the_same_everywhere():
    text = urdf_string()
    assert "autogenerated" not in text and "site-packages" not in text
    assert "/work/" not in text and "/tmp" not in text
    assert text == urdf_string(None)


def test_mujoco_keeps_the_frames_and_the_mass(dm):
    mujoco = pytest.importorskip("mujoco")
    m = mujoco.MjModel.from_xml_string(urdf_string())
    names = {m.body(k).name for k in range(m.nbody)}
    frames = {f"leg{i}_tip" for i in range(1, 6)} | {"tool"}
    frames |= {f"platform_1_anchor_{i}" for i in (1, 2, 3)} | {f"base_2_anchor_{i}" for i in (4, 5)}
    assert frames <= names
    pin_mass = sum(dm.model.inertias[j].mass for j in range(dm.model.njoints))
    # base_1 is the world in both; MuJoCo's world body 0 carries it
    assert float(np.sum(m.body_mass)) == pytest.approx(pin_mass, rel=1e-12)


def test_pinocchio_total_mass_is_the_parameter_sum(dm, params):
    p = params
    total = (
        p.mass_base_1
        + 2 * p.mass_central_u
        + p.mass_central_u  # the central guide
        + p.mass_platform_1
        + p.mass_base_2
        + p.mass_platform_2
        + p.mass_tool
        + 5 * (p.mass_leg_cross + p.mass_leg_cylinder + p.mass_leg_rod)
    )
    assert sum(dm.model.inertias[j].mass for j in range(dm.model.njoints)) == pytest.approx(total)
    data = dm.model.createData()
    pin.computeTotalMass(dm.model, data)  # the moving links: base_1 is fixed to the world
    assert data.mass[0] == pytest.approx(total - p.mass_base_1, rel=1e-12)


# --- the fast verdicts: proven bounds, the same answers ---------------------------------


def _clusters(params, rng, centres: int, members: int, spread: float):
    """``centres`` random central-joint vectors beyond the limits (collisions included),
    each with ``members`` small perturbations: configurations (n, 21) and group labels."""
    lo = np.array([-1.2, -1.2, 0.7, -1.3, -1.3, -3.0])
    c = rng.uniform(lo, -lo * [1, 1, -1.15 / 0.7, 1, 1, 1], (centres, 6))
    th = np.repeat(c, members, axis=0) + rng.normal(0, spread, (centres * members, 6)) * [
        1,
        1,
        0.3,
        1,
        1,
        1,
    ]
    return th, np.repeat(np.arange(centres), members)


def test_joint_placements_match_pinocchio(dm, batch, params, rng):
    th = sample_central_joints(params, 20, rng)
    q = dm.configuration(th, leg_joints_batch(params, th))
    R, p = batch.joint_placements(q)
    data = dm.model.createData()
    for n in range(len(q)):
        pin.forwardKinematics(dm.model, data, q[n])
        for j in range(dm.model.njoints):
            np.testing.assert_allclose(R[n, j], data.oMi[j].rotation, atol=1e-13)
            np.testing.assert_allclose(p[n, j], data.oMi[j].translation, atol=1e-13)


def test_golden_minimum_stops_only_when_proven_above(rng):
    """Distances from segments to a point (convex in t, Lipschitz |b - a|): the early
    exit returns a bound above its threshold that is below the true minimum (a fine
    sampling), and the others the same value as the full search."""
    from dpra_pin.model.primitives import golden_minimum

    a, b = rng.normal(size=(500, 3)), rng.normal(size=(500, 3))

    def f(t, a0, ab):
        return np.linalg.norm(a0 + ab * t[:, None], axis=1)

    full = golden_minimum(f, (a, b - a))
    thr = rng.uniform(0.0, 1.0, 500)
    counter: dict = {}
    early = golden_minimum(f, (a, b - a), np.linalg.norm(b - a, axis=1), thr, counter)
    t = np.linspace(0, 1, 4001)
    brute = np.linalg.norm(a[:, None] + (b - a)[:, None] * t[None, :, None], axis=2).min(1)
    stopped = early != full
    assert stopped.any() and (~stopped).any()
    assert np.all(early[stopped] > thr[stopped]) and np.all(early[stopped] <= brute[stopped])
    assert np.all((full > thr)[stopped])  # a stop never hides a minimum below its threshold
    assert counter["golden"] < 62 * 500


@pytest.mark.parametrize("margin", [0.0, pytest.param(0.005, marks=pytest.mark.slow)])
def test_fast_verdicts_agree_with_coal(dm, params, batch, rng, margin):
    """Clusters of nearby configurations beyond the limits, many of them colliding: the
    grouped verdicts equal coal's, pair by pair through the smallest distance."""
    th, groups = _clusters(params, rng, 30, 6, 0.02)
    q = dm.configuration(th, leg_joints_batch(params, th))
    fast = batch.collision_free(q, margin, groups)
    data, gd = dm.model.createData(), make_geometry_data(dm)
    ref = np.array([clearance(dm, x, data=data, geometry_data=gd).min_distance for x in q])
    plates = np.array([not e for e in batch.exact])
    # plate pairs are bounds in the batch: where one is the closest, only check the sign
    # of coal's verdict that they imply (never free where coal collides)
    D = batch.link_distances(q)
    by_plates = D[:, plates].min(axis=1) < D[:, ~plates].min(axis=1)
    np.testing.assert_array_equal(fast[~by_plates], ref[~by_plates] > margin)
    assert not np.any(fast & (ref <= margin))
    assert 0 < fast.sum() < len(q)


@pytest.mark.slow  # make test; make quick keeps the 89-degree masks of the workspace
def test_fast_verdicts_equal_the_exact_path_on_colliding_designs(params, rng):
    """h2 = 0 (every configuration collides) and the limits opened to 89 deg (the rim
    collides): grouped verdicts equal the exact path's (cutoff inf) one by one."""
    for design in (params.replace(h2=0.0), wide_limits(params)):
        dm0 = load(design)
        bc = BatchCollision(dm0)
        th, groups = _clusters(design, rng, 40, 8, 0.03)
        q = dm0.configuration(th, leg_joints_batch(design, th))
        exact = bc.compute_link_distances(q).min(axis=1)
        for margin in (0.0, 0.01):
            fast = bc.compute_collision_free(q, margin, groups)
            np.testing.assert_array_equal(fast, exact > margin)
        assert not np.all(exact > 0.0)
    assert bc.stats["relative_bounds"] > 0 and bc.stats["representatives"] == 2 * 40
