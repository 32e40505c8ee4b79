#!/usr/bin/env python3
"""Evaluate a robot as `adam simulate` does, then check that its score is physics.

    PYTHONPATH=build/python python3 examples/evaluate.py data/quadruped.adam
    PYTHONPATH=build/python python3 examples/evaluate.py data/worm.adam --engine mujoco --time 5

Prints the protocol's score (the worst of 4 perturbed trials by default), each trial, the
energy audit, and `adam fidelity`'s verdict on held-out trials at dt, dt/2, dt/4 and in the
other engine: report the held-out figure, not the training one (docs/python.md)."""
import argparse

import adam


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("robot", help="an Adam script")
    ap.add_argument("--time", type=float, default=10.0, help="measured seconds per trial")
    ap.add_argument("--engine", default="ode", choices=["ode", "mujoco"])
    ap.add_argument("--held-out", type=int, default=8, help="held-out trials per fidelity variant")
    args = ap.parse_args()

    robot = adam.load(args.robot)
    report = adam.check(robot)
    print(f"{robot.name}: {robot.modules} modules, {report['bodies']} rigid bodies, valid {report['valid']}")

    result = adam.simulate(robot, time=args.time, engine=args.engine)
    unit = result.report["score_unit"]
    trials = ", ".join(f"{t:.3f}" for t in result.trials)
    print(f"score {result.score:.3f} {unit} ({result.report['statistic']} of trials {trials}), "
          f"state hash {result.state_hash}")
    print(f"motors' positive work {result.audit['motor_work_j']:.1f} J, "
          f"deepest contact {1000 * result.audit['max_penetration_m']:.1f} mm")

    fid = adam.fidelity(robot, trials=args.held_out, time=args.time, engine=args.engine)
    for v in fid["variants"]:
        print(f"  {v['name']:<14} held-out median {v['median_' + unit.replace('/', '_per_').lower()]:.3f} {unit}")
    print("verdict:", "trustworthy" if fid["trustworthy"] else "NOT trustworthy", *fid["reasons"], sep="\n  ")


if __name__ == "__main__":
    main()
