"""adam.simulate and adam.fidelity: bit for bit the command line's, in both engines."""
import json
import subprocess

import numpy as np
import pytest

import adam
from conftest import ADAM_BIN, cli_json, data, ticks_during, without_wall_times

FAST = {"time": 1, "trials": 2}
FAST_FLAGS = ["--time", "1", "--trials", "2"]

CASES = [
    ("quadruped.adam", {}, []),
    ("worm.adam", {"engine": "mujoco"}, ["--engine", "mujoco"]),
    ("quadruped.adam", {"engine": "mujoco", "trial_seed": 7}, ["--engine", "mujoco", "--trial-seed", "7"]),
    ("worm.adam", {"terrain": "rough:0.3", "target": 3}, ["--terrain", "rough:0.3", "--target", "3"]),
    ("cpg_worm.adam", {"sensor_noise": 0.1, "motor_noise": 2}, ["--sensor-noise", "0.1", "--motor-noise", "2"]),
    ("quadruped.adam", {"stepper": "quick", "dt": 0.005, "statistic": "median"},
     ["--quick", "--dt", "0.005", "--statistic", "median"]),
    ("worm.adam", {"legacy_physics": True}, ["--legacy-physics"]),
    ("worm.adam", {"legacy_physics": True, "dt": 0.005}, ["--legacy-physics", "--dt", "0.005"]),
]


@pytest.mark.parametrize("name,options,flags", CASES)
def test_simulate_is_simulate_json(name, options, flags):
    r = adam.simulate(adam.load(data(name)), **FAST, **options)
    cli = cli_json("simulate", data(name), *FAST_FLAGS, *flags)
    assert r.state_hash == cli["state_hash"]
    assert without_wall_times(r.report) == without_wall_times(cli)
    unit = cli["score_unit"].replace("/", "_per_").lower()
    assert r.score == cli[f"score_{unit}"]
    assert r.trials == cli[f"trial_scores_{unit}"]
    assert r.valid is True and r.reason == ""
    assert r.audit["motor_work_j"] == cli["motor_work_j"]


def test_fitness_by_name(quadruped):
    r = adam.simulate(quadruped, fitness="efficiency", **FAST)
    cli = cli_json("simulate", data("quadruped.adam"), "--fitness", "efficiency", *FAST_FLAGS)
    assert r.score == cli["score_m_per_j"]
    with pytest.raises(ValueError, match="fitness"):
        adam.simulate(quadruped, fitness="speedy", **FAST)
    with pytest.raises(ValueError, match="target"):
        adam.simulate(quadruped, fitness="progress", **FAST)


def test_the_trajectory_is_the_recording(quadruped, tmp_path):
    r = adam.simulate(quadruped, record=True, rate=20, **FAST)
    rec = tmp_path / "q.json"
    subprocess.run([ADAM_BIN, "simulate", data("quadruped.adam"), *FAST_FLAGS, "--rate", "20", "--record", rec],
                   capture_output=True, check=True)
    cli = json.loads(rec.read_text())
    poses = np.array([f["poses"] for f in cli["frames"]])
    assert r.trajectory.shape == poses.shape == (len(r.times), len(r.body_cubes), 7)
    np.testing.assert_array_equal(r.trajectory, poses)
    np.testing.assert_array_equal(r.times, [f["t"] for f in cli["frames"]])
    assert r.body_cubes == [b["cubes"] for b in cli["bodies"]]
    assert r.trajectory.flags["C_CONTIGUOUS"]
    # Recording changes nothing of the evaluation.
    assert r.state_hash == adam.simulate(quadruped, **FAST).state_hash


def test_a_recorded_protocol_is_applied(tmp_path, quadruped):
    # A robot whose text records a protocol (as evolve's best.adam): scored by it, options given win.
    problem = adam.Problem(quadruped, params=["phase"], time=1, trials=2, trial_seed=5)
    robot = problem.robot(problem.x0)
    path = tmp_path / "tuned.adam"
    path.write_text(robot.format())
    plain = adam.simulate(robot)
    assert plain.report["trial_seed"] == 5 and plain.report["time_s"] == 1
    assert plain.score == pytest.approx(problem.evaluate(problem.x0), abs=0)
    assert adam.simulate(robot, trial_seed=9).report["trial_seed"] == 9
    assert adam.simulate(robot, ignore_protocol=True, time=1, trials=1).report["trial_seed"] == 1


@pytest.mark.parametrize("name,options,flags", [("worm.adam", {}, []),
                                                ("quadruped.adam", {"engine": "mujoco"}, ["--engine", "mujoco"])])
def test_fidelity_is_fidelity_json(name, options, flags):
    rep = adam.fidelity(adam.load(data(name)), trials=2, protocol_trials=1, time=1, **options)
    cli = cli_json("fidelity", data(name), "--trials", "2", "--protocol-trials", "1", "--time", "1", *flags)
    assert without_wall_times(rep) == without_wall_times(cli)


@pytest.mark.parametrize("bad,match", [
    ({"dt": 0}, "dt: expected a step in"),
    ({"trials": 0}, "trials: expected 1.."),
    ({"trials": 1.5}, "trials: expected an integer"),
    ({"engine": "bullet"}, "engine: expected ode or mujoco"),
    ({"terrain": "lava"}, "terrain"),
    ({"time": "long"}, "time: expected a number"),
    ({"trial_seed": -1}, "trial_seed: expected"),
])
def test_invalid_options_raise_value_error_naming_them(quadruped, bad, match):
    with pytest.raises(ValueError, match=match):
        adam.simulate(quadruped, **bad)


def test_unknown_option_is_a_type_error(quadruped):
    with pytest.raises(TypeError, match="'tmie'"):
        adam.simulate(quadruped, tmie=3)


def test_options_by_key_and_by_flag_name_agree(quadruped):
    a = adam.simulate(quadruped, time=1, trials=1, dt=0.005)
    b = adam.simulate(quadruped, time_s=1, trials=1, dt_s=0.005)
    assert a.state_hash == b.state_hash
    assert "trial_seed" in adam.option_names() and adam.default_options()["trials"] == 4


def test_simulate_releases_the_gil(worm):
    assert ticks_during(lambda: adam.simulate(worm, time=3, trials=2)) > 10  # the other thread ran meanwhile
