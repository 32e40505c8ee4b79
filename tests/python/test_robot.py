"""Robots, check and export: the same as the command line's."""
import subprocess

import numpy as np
import pytest

import adam
from conftest import ADAM_BIN, cli_json, data


def test_load_gives_the_robot_of_the_file(quadruped):
    assert quadruped.modules == 14
    assert quadruped.name == data("quadruped.adam")
    assert quadruped.controller == "sine"


def test_format_is_adam_fmt():
    for name in ("quadruped.adam", "worm.adam"):
        fmt = subprocess.run([ADAM_BIN, "fmt", data(name)], capture_output=True, text=True, check=True).stdout
        assert adam.load(data(name)).format() == fmt
        expanded = subprocess.run([ADAM_BIN, "fmt", "--expand", data(name)], capture_output=True, text=True,
                                  check=True).stdout
        assert adam.load(data(name)).format(expanded=True) == expanded


def test_parse_round_trips_its_own_format(quadruped):
    again = adam.parse(quadruped.format(), name="again.adam")
    assert again.format() == quadruped.format()
    assert again.name == "again.adam"


@pytest.mark.parametrize("name", ["quadruped.adam", "worm.adam"])
def test_check_is_check_json(name):
    assert adam.check(adam.load(data(name))) == cli_json("check", data(name))
    assert adam.check(adam.load(data(name)), sweep=True) == cli_json("check", "--sweep", data(name))


def test_cube_poses_are_the_placement(quadruped):
    poses = quadruped.cube_poses()
    assert poses.shape == (2 * quadruped.modules, 7)
    np.testing.assert_allclose(np.linalg.norm(poses[:, 3:], axis=1), 1.0, atol=1e-12)  # unit quaternions
    cubes = adam.check(quadruped)["cubes"]  # check's placement: centres and rotation matrices
    assert len(cubes) == 2 * quadruped.modules
    np.testing.assert_allclose(poses[:, :3], [c["center_m"] for c in cubes], atol=1e-12)
    for pose, cube in zip(poses, cubes):
        w, x, y, z = pose[3:]
        rotation = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                    [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                    [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
        np.testing.assert_allclose(rotation, cube["rotation"], atol=1e-12)
    np.testing.assert_allclose(quadruped.cube_poses(cube_size=0.1)[:, :3], poses[:, :3] * 0.1, atol=1e-12)


def test_script_error_names_the_place(tmp_path):
    bad = tmp_path / "bad.adam"
    bad.write_text("x{\n")
    cli = cli_json("check", bad)["error"]
    with pytest.raises(adam.ScriptError) as e:
        adam.load(str(bad))
    assert (e.value.file, e.value.line, e.value.column) == (cli["file"], cli["line"], cli["column"])
    assert e.value.message == cli["message"]
    assert str(e.value) == f"{cli['file']}:{cli['line']}:{cli['column']}: {cli['message']}"
    assert isinstance(e.value, ValueError)


def test_a_missing_file_is_a_script_error():
    with pytest.raises(adam.ScriptError, match="no/such.adam"):
        adam.load("no/such.adam")


FOLDED = "STRUCTURE\n  Ha\n    P1(Hc)\n    P5(Hb)\nPARAMETERS\n  Hb.initAngle(-90)\n"


def test_an_intersecting_robot_is_a_validation_error(tmp_path):
    robot = adam.parse(FOLDED, name="folded.adam")
    assert adam.check(robot)["valid"] is False
    (tmp_path / "folded.adam").write_text(FOLDED)
    cli = cli_json("check", tmp_path / "folded.adam")["error"]
    for call in (lambda: adam.simulate(robot), lambda: adam.fidelity(robot), lambda: adam.export(robot),
                 lambda: adam.Problem(robot, params=["phase"])):
        with pytest.raises(adam.ValidationError) as e:
            call()
        assert (e.value.file, e.value.line, e.value.column) == ("folded.adam", 4, 8)
        assert e.value.message == cli["message"]


@pytest.mark.parametrize("fmt", ["urdf", "mjcf"])
def test_export_is_adam_export(fmt, quadruped):
    cli = subprocess.run([ADAM_BIN, "export", data("quadruped.adam"), "--format", fmt], capture_output=True, text=True,
                         check=True).stdout
    assert adam.export(quadruped, fmt) == cli
    cli = subprocess.run([ADAM_BIN, "export", data("quadruped.adam"), "--format", fmt, "--cube-size", "0.1"],
                         capture_output=True, text=True, check=True).stdout
    assert adam.export(quadruped, fmt, cube_size=0.1) == cli


def test_export_refuses_an_unknown_format(quadruped):
    with pytest.raises(ValueError, match="format"):
        adam.export(quadruped, "sdf")
