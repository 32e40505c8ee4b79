#!/usr/bin/env python3
"""Tune the quadruped's phases with scipy, Adam scoring every candidate.

    PYTHONPATH=build/python python3 examples/tune_phases.py
    PYTHONPATH=build/python python3 examples/tune_phases.py --evals 60 --time 3   # a quick look

The seed's phase-only tuning (chapter 3.7) with an optimiser Adam does not have: scipy's
differential evolution drives adam.Problem, which scores a whole population per call in
parallel (vectorized=True). The tuned robot is then judged on held-out trials, and written
out with its protocol so that `adam simulate` and `adam fidelity` score it the same way."""
import argparse

import numpy as np
from scipy.optimize import differential_evolution

import adam


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("robot", nargs="?", default="data/quadruped.adam")
    ap.add_argument("--evals", type=int, default=400, help="evaluation budget (about)")
    ap.add_argument("--time", type=float, default=10.0, help="measured seconds per trial")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", help="write the tuned robot here")
    args = ap.parse_args()

    problem = adam.Problem(adam.load(args.robot), params=["phase"], time=args.time)
    lower, upper = problem.bounds
    start = problem.evaluate(problem.x0)
    print(f"{problem.dimension} phases to tune; the robot as written scores {start:.3f} m")

    popsize = 5  # times the dimension: a population of 5 d per generation
    generations = max(1, args.evals // (popsize * problem.dimension) - 1)
    calls = []

    def cost(X):  # scipy minimises; with vectorized=True X is (d, n)
        scores = problem.evaluate(np.asarray(X).T)
        calls.append(len(scores))
        return -scores

    res = differential_evolution(cost, list(zip(lower, upper)), popsize=popsize, maxiter=generations,
                                 seed=args.seed, vectorized=True, updating="deferred", polish=False)
    best = problem.robot(res.x)
    print(f"{sum(calls)} evaluations: training score {-res.fun:.3f} m")
    fid = adam.fidelity(best, time=args.time)
    held = fid["variants"][0]["median_m"]
    print(f"held-out median {held:.3f} m; {'trustworthy' if fid['trustworthy'] else 'NOT trustworthy'}")
    if args.out:
        with open(args.out, "w") as f:
            f.write(best.format())


if __name__ == "__main__":
    main()
