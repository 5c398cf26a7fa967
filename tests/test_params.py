import math
import os

import numpy as np
import pytest
import yaml

from dpra_pin.errors import ParameterError
from dpra_pin.params import default_params_path, load_params, parse_overrides


def test_defaults_are_the_paper_values_in_si(params):
    # docs/geometry.md table, mm and degrees converted here
    assert params.rB1 == pytest.approx(250e-3)
    assert params.rP1 == pytest.approx(80e-3)
    assert params.rB2 == pytest.approx(80e-3)
    assert params.rP2 == pytest.approx(150e-3)
    assert params.cp == pytest.approx(20e-3)
    assert params.zeta1 == pytest.approx(math.radians(20))
    assert params.zeta2 == pytest.approx(math.radians(45))
    assert (params.L13_min, params.L13_max) == pytest.approx((0.754, 1.128))
    assert (params.L45_min, params.L45_max) == pytest.approx((0.630, 0.800))
    assert (params.theta6_min, params.theta6_max) == pytest.approx((-math.pi, math.pi))
    assert (params.l2, params.d6) == pytest.approx((0.710, 0.100))  # assumed (docs/geometry.md)


def test_yaml_file_is_the_source(params):
    raw = yaml.safe_load(default_params_path().read_text())
    assert raw == params.as_dict()


def test_every_load_starts_from_the_packaged_file_as_it_is(tmp_path, monkeypatch):
    """The packaged defaults are parsed once per version of the file: a load's overrides
    or user file never carry over into the next load, and an edited file is read again."""
    import dpra_pin.params as params_module

    assert load_params(overrides={"cp": 0.03}).cp == 0.03
    f = tmp_path / "mine.yaml"
    f.write_text("rP2: 0.2\n")
    assert load_params(f).rP2 == 0.2
    raw = yaml.safe_load(default_params_path().read_text())
    assert load_params().as_dict() == raw  # neither change stayed
    copy = tmp_path / "dpra.yaml"
    copy.write_text(default_params_path().read_text())
    monkeypatch.setattr(params_module, "default_params_path", lambda: copy)
    assert load_params().as_dict() == raw
    copy.write_text(copy.read_text().replace("rB1: 0.250 ", "rB1: 0.2625"))  # same size
    os.utime(copy, ns=(0, 10**9))  # and a modification time of its own
    assert load_params().rB1 == 0.2625
    copy.write_text(copy.read_text().replace("rB1: 0.2625", "rB1: 0.27"))  # a new size
    assert load_params().rB1 == 0.27
    copy.unlink()
    with pytest.raises(ParameterError, match="cannot read"):
        load_params()


def test_override_and_user_file(tmp_path):
    assert load_params(overrides={"cp": 0.03}).cp == 0.03
    f = tmp_path / "mine.yaml"
    f.write_text("rP2: 0.2\nl2: 0.8\n")
    p = load_params(f, {"l2": 0.75})
    assert (p.rP2, p.l2, p.rB1) == (0.2, 0.75, 0.25)


@pytest.mark.parametrize(
    ("overrides", "name", "words"),
    [
        ({"rB1": -0.1}, "rB1", "[0.001, 10]"),
        ({"rP2": 0.0}, "rP2", "[0.001, 10]"),
        ({"rB1": 1e300}, "rB1", "[0.001, 10]"),
        ({"d6": 1e300}, "d6", "[0, 10]"),
        ({"rB1": 1e-300}, "rB1", "[0.001, 10]"),
        ({"mass_tool": -1.0}, "mass_tool", "[0, 100000]"),
        ({"cp": 0.8}, "cp", "shortest stroke end"),
        ({"L13_min": 1.2}, "L13_min", "less than L13_max"),
        ({"L45_max": 0.6}, "L45_min", "less than L45_max"),
        ({"bogus": 1.0}, "bogus", "unknown parameter"),
        ({"cp": "abc"}, "cp", "must be a number"),
        ({"cp": True}, "cp", "must be a number"),
        ({"cp": float("nan")}, "cp", "finite"),
        ({"zeta1": 2.0}, "zeta1", "(0, 1.5708)"),
        ({"screw_efficiency": 1.5}, "screw_efficiency", "(0, 1]"),
        ({"sph13_cone_limit": 0.0}, "sph13_cone_limit", "(0, 1.5708)"),
        ({"sph45_cone_limit": 1.6}, "sph45_cone_limit", "(0, 1.5708)"),
        ({"leg_motor_rated_torque": 0.0}, "leg_motor_rated_torque", "(0, 10000]"),
        ({"roll_motor_rated_speed": -1.0}, "roll_motor_rated_speed", "(0, 100000]"),
        ({"spherical_housing_radius": -0.01}, "spherical_housing_radius", "[0.001, 10]"),
        ({"central_guide_length": 0.9}, "central_guide_length", "below Platform-1"),
        ({"central_rod_length": 0.3}, "central_rod_length", "stay in its guide"),
        ({"central_rod_length": 0.75}, "central_rod_length", "central universal joint"),
        ({"theta3_min": 0.1, "theta3_max": 0.2}, "central_guide_length", "below Platform-1"),
        ({"leg_cylinder_start": 0.5}, "leg_cylinder_start", "no length"),
        ({"central_guide_start": 0.65}, "central_guide_start", "no length"),
        ({"ujoint_housing_radius": 0.0}, "ujoint_housing_radius", "[0.001, 10]"),
    ],
)
def test_bad_parameters_are_named(overrides, name, words):
    with pytest.raises(ParameterError) as info:
        load_params(overrides=overrides)
    assert info.value.name == name
    assert words in str(info.value)


def test_parse_overrides():
    assert parse_overrides(["cp=0.03", " l2 = 0.7"]) == {"cp": 0.03, "l2": 0.7}
    with pytest.raises(ParameterError, match="NAME=VALUE"):
        parse_overrides(["cp"])
    with pytest.raises(ParameterError, match="must be a number"):
        parse_overrides(["cp=1cm"])


def test_bad_user_file(tmp_path):
    f = tmp_path / "bad.yaml"
    f.write_text("- 1\n- 2\n")
    with pytest.raises(ParameterError, match="mapping"):
        load_params(f)
    with pytest.raises(ParameterError, match="cannot read"):
        load_params(tmp_path / "missing.yaml")


def test_params_are_frozen(params):
    with pytest.raises(AttributeError):
        params.cp = 1.0


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("cp: 0.02\ncp: 0.03\n", "line 2, column 1: duplicate key 'cp'"),
        ("a: &x [1, 2]\nb: *x\n", "aliases (*name) are not allowed"),
        ("cp: [1, 2\n", "not valid YAML at line 2"),
        ("cp: {a: 1}\n", "must be a number"),
        ("cp\n", "mapping of name: value"),
    ],
)
def test_bad_yaml_is_one_line(tmp_path, text, words):
    f = tmp_path / "p.yaml"
    f.write_text(text)
    with pytest.raises(ParameterError) as info:
        load_params(f)
    assert words in str(info.value) and "\n" not in str(info.value)


def test_yaml_bytes_that_are_not_text(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_bytes(bytes(range(256)) * 4)
    with pytest.raises(ParameterError, match="UTF-8"):
        load_params(f)
    f.write_text("cp: 1\n", encoding="utf-16")
    with pytest.raises(ParameterError, match="UTF-8"):
        load_params(f)
    f.write_bytes(b"# " + b"x" * (2 << 20))
    with pytest.raises(ParameterError, match="larger than"):
        load_params(f)


def test_exponent_floats_are_numbers(tmp_path):
    f = tmp_path / "p.yaml"
    f.write_text("cp: 2e-2\nl2: 7.1E-1\nrP2: 15e-2\n")
    p = load_params(f)
    assert (p.cp, p.l2, p.rP2) == (0.02, 0.71, 0.15)
    assert yaml.safe_load("x: 2e-2") == {"x": "2e-2"}  # PyYAML itself is left alone


def test_params_built_directly_are_validated(params):
    with pytest.raises(ParameterError, match="must be a number"):
        params.replace(cp="x")
    with pytest.raises(ParameterError, match="finite"):
        params.replace(l2=float("inf"))
    assert params.replace(l2=np.float64(0.7)).l2 == 0.7
    assert params.replace(worm_ratio=np.int64(60)).worm_ratio == 60.0
    with pytest.raises(ParameterError, match="path of a YAML file"):
        load_params(5)
