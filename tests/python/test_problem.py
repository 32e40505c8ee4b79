"""adam.Problem and adam.optimize: scored as `adam optimize` scores its candidates."""

import numpy as np
import pytest

import adam
from conftest import cli_json, data, ticks_during

FAST = {"time": 1, "trials": 2}
FAST_FLAGS = ["--time", "1", "--trials", "2"]


@pytest.fixture(scope="module")
def problem(quadruped):
    return adam.Problem(quadruped, params=["phase", "amplitude"], **FAST)


def test_bounds_and_start(problem, quadruped):
    lower, upper = problem.bounds
    assert lower.shape == upper.shape == problem.x0.shape == (problem.dimension,)
    assert np.all(lower < upper) and np.all(lower <= problem.x0) and np.all(problem.x0 <= upper)
    assert len(problem.names) == problem.dimension
    assert sum(n.endswith(".phase") for n in problem.names) == sum(n.endswith(".amplitude") for n in problem.names) - 1
    # Every powered hinge's amplitude, every phase but the reference's.
    powered = sum(1 for m in adam.check(quadruped)["module_list"] if m["kind"] == "powered")
    assert problem.dimension == 2 * powered - 1


def test_the_start_scores_as_optimize_scores_it(problem, tmp_path):
    cli = cli_json("optimize", data("quadruped.adam"), "--params", "phase,amplitude", "--evals", 1, *FAST_FLAGS,
                   "--out", tmp_path / "o.adam")
    assert problem.evaluate(problem.x0) == cli["start_score_m"]


def test_a_batch_is_its_points_whatever_the_threads(problem):
    rng = np.random.default_rng(3)
    lower, upper = problem.bounds
    X = rng.uniform(lower, upper, size=(5, problem.dimension))
    one = problem.evaluate(X, threads=1)
    assert one.shape == (5,)
    np.testing.assert_array_equal(problem.evaluate(X, threads=2), one)
    np.testing.assert_array_equal([problem.evaluate(x) for x in X], one)


def test_the_robot_of_a_point_scores_the_same(problem):
    x = problem.bounds[1] * 0.5
    robot = problem.robot(x)
    assert adam.simulate(robot).score == problem.evaluate(x)  # its text records the problem's protocol


def test_wrong_shapes_are_refused(problem):
    with pytest.raises(ValueError, match="columns"):
        problem.evaluate(np.zeros((2, problem.dimension + 1)))
    with pytest.raises(ValueError, match="shape"):
        problem.evaluate(np.zeros((1, 1, problem.dimension)))
    with pytest.raises(ValueError):
        adam.Problem(adam.load(data("quadruped.adam")), params=["wings"])


def test_evaluate_releases_the_gil(problem):
    assert ticks_during(lambda: problem.evaluate(np.tile(problem.x0, (4, 1)), threads=1)) > 10


def test_optimize_is_adam_optimize(quadruped, tmp_path):
    seen = []
    res = adam.optimize(quadruped, params=["phase"], algorithm="LN_BOBYQA", evals=6, seed=3,
                        progress=lambda i, score, best: seen.append((i, score, best)), **FAST)
    out = tmp_path / "o.adam"
    cli = cli_json("optimize", data("quadruped.adam"), "--params", "phase", "--algorithm", "LN_BOBYQA", "--evals", 6,
                   "--seed", 3, *FAST_FLAGS, "--out", out)
    assert res["score"] == cli["best_score_m"]
    assert res["start_score"] == cli["start_score_m"]
    assert res["evaluations"] == cli["evaluations"] == 6
    assert res["robot"].format(expanded=True) == adam.load(str(out)).format(expanded=True)
    assert res["robot"].format().startswith("// protocol: ")
    assert [i for i, _, _ in seen] == list(range(1, 7))
    assert list(res["trace"]) == [s for _, s, _ in seen]
    assert res["interrupted"] is False


def test_an_error_in_the_callback_stops_and_is_raised(quadruped):
    def boom(i, score, best):
        if i == 2:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        adam.optimize(quadruped, evals=20, progress=boom, **FAST)


def test_keyboard_interrupt_stops_cleanly_and_keeps_the_best(quadruped):
    def interrupt(i, score, best):
        if i == 3:
            raise KeyboardInterrupt

    res = adam.optimize(quadruped, evals=50, progress=interrupt, **FAST)
    assert res["interrupted"] is True
    assert res["evaluations"] == 3
    assert res["status"] == "FORCED_STOP"
    assert res["score"] == max(res["trace"])
