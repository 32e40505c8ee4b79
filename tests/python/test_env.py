"""adam.Env: the protocol's trials, driven by a policy, bit for bit the trials adam.simulate runs."""
import numpy as np
import pytest

import adam
from conftest import data


@pytest.fixture(scope="module")
def env(worm):
    return adam.Env(worm, time=1)


def test_spaces(env, worm):
    powered = [m["name"] for m in adam.check(worm)["module_list"] if m["kind"] == "powered"]
    assert env.action_names == powered
    assert env.action_space.shape == (len(powered),)
    assert np.all(env.action_space.low < 0) and np.all(env.action_space.high > 0)
    n = len(env.observation_names)
    assert env.observation_space.shape == (n,)
    assert env.observation_names[-1] == "t"
    obs, info = env.reset(seed=3)
    assert obs.shape == (n,) and env.observation_space.contains(obs)
    assert info == {"trial_seed": 3, "trial": 0}
    assert env.action_space.contains(env.action_space.sample(np.random.default_rng(1)))


@pytest.mark.parametrize("name,options", [
    ("worm.adam", {}),
    ("worm.adam", {"engine": "mujoco"}),
    ("quadruped.adam", {"target": 3, "terrain": "rough:0.3"}),
])
def test_the_open_loop_policy_is_simulate(name, options):
    robot = adam.load(data(name))
    opts = dict(time=1, trials=2, trial_seed=7, control_hz=100, **options)  # one step per period (dt 0.01)
    env = adam.Env(robot, **opts)
    sim = adam.simulate(robot, **opts)
    for k in range(2):
        obs, info = env.reset(seed=7) if k == 0 else env.reset()
        assert info["trial"] == k
        total, truncated = 0.0, False
        while not truncated:
            obs, reward, terminated, truncated, info = env.step(env.open_loop_action(obs[-1]))
            assert not terminated
            total += reward
        assert env.state_hash == sim.trial_hashes[k]
        assert info["fitness"] == pytest.approx(total, abs=1e-12)
        if k == 0:
            first = info["fitness"]
    # The trials' fitness under the protocol's statistic (min) is simulate's score.
    assert min(first, info["fitness"]) == sim.score


def test_a_random_policy_runs_and_is_reproducible(env):
    def episode(seed):
        rng = np.random.default_rng(seed)
        obs, _ = env.reset(seed=11)
        total, done = 0.0, False
        while not done:
            obs, reward, terminated, truncated, info = env.step(env.action_space.sample(rng))
            total += reward
            done = terminated or truncated
        return total, env.state_hash

    assert episode(1) == episode(1)
    assert episode(1) != episode(2)


def test_steps_and_truncation(env):
    env.reset(seed=1)
    steps = 0
    while True:
        _, _, terminated, truncated, info = env.step(np.zeros(env.action_space.shape))
        steps += 1
        if terminated or truncated:
            break
    assert truncated and info["time_s"] == pytest.approx(1.0)
    assert steps == round(1.0 * env.control_hz)
    with pytest.raises(Exception):
        env.step(np.zeros(env.action_space.shape))


def test_a_guard_terminates(worm):
    env = adam.Env(worm, time=1, max_speed_mps=0.05)
    env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(env.action_space.high)
    while not terminated and not truncated:
        obs, reward, terminated, truncated, info = env.step(env.action_space.high)
    assert terminated and reward == 0 and not info["valid"] and "bound" in info["reason"]


def test_bad_actions_and_options(env, worm):
    env.reset(seed=1)
    with pytest.raises(ValueError, match="targets"):
        env.step(np.zeros(env.action_space.shape[0] + 1))
    with pytest.raises(ValueError, match="control_hz"):
        adam.Env(worm, control_hz=0)
    with pytest.raises(TypeError, match="'speed'"):
        adam.Env(worm, speed=1)
    fresh = adam.Env(worm, time=1)
    with pytest.raises(RuntimeError, match="reset"):
        fresh.step(np.zeros(fresh.action_space.shape))
