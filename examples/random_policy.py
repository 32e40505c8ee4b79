#!/usr/bin/env python3
"""Run policies in adam.Env, the Gymnasium-style environment: a random one, and the robot's
own open-loop sine as the baseline any learned policy has to beat.

    PYTHONPATH=build/python python3 examples/random_policy.py data/worm.adam --episodes 3

Each episode is one of the protocol's perturbed trials (start yaw, drop, friction; the
terrain and target when given); the reward is the gain of the trial's fitness per control
period, so an episode's return is the distance (or progress) it made."""
import argparse

import numpy as np

import adam


def run_episode(env, policy, seed=None):
    obs, info = env.reset(seed=seed)
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
        steps += 1
        if terminated or truncated:
            return total, steps, info


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("robot", nargs="?", default="data/worm.adam")
    ap.add_argument("--episodes", type=int, default=3)
    ap.add_argument("--time", type=float, default=10.0, help="measured seconds per episode")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()

    env = adam.Env(adam.load(args.robot), time=args.time)
    print(f"{args.robot}: actions {env.action_space.shape} (targets of {', '.join(env.action_names)}), "
          f"observations {env.observation_space.shape}, {env.control_hz:g} steps per second")
    rng = np.random.default_rng(args.seed)
    policies = {
        "random": lambda obs: env.action_space.sample(rng),
        "open-loop sine": lambda obs: env.open_loop_action(obs[-1]),  # obs[-1] is the time t
    }
    for name, policy in policies.items():
        returns = []
        for k in range(args.episodes):
            total, steps, info = run_episode(env, policy, seed=args.seed if k == 0 else None)
            returns.append(total)
            end = "" if info["valid"] else f" (ended: {info['reason']})"
            print(f"  {name:<15} episode {k}: return {total:7.3f} m in {steps} steps{end}")
        print(f"  {name:<15} mean return {np.mean(returns):.3f} m")


if __name__ == "__main__":
    main()
