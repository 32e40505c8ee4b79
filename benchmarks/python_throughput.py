#!/usr/bin/env python3
"""adam.Problem.evaluate's throughput against `adam optimize`'s, at the same threads
(issue goal: at least 0.9x). Both score candidates of the same robot's parameters with the
same options; optimize's figure is its evaluations over its own wall time (the search only,
not the held-out check after it) with `--algorithm random`, Problem's a batch of the very
points optimize evaluated (read from its --trace), whose scores must equal the trace's.
Rounds alternate the two, so a busy machine slows both alike; the ratio of the medians is
printed.

    PYTHONPATH=build/python python3 benchmarks/python_throughput.py [--adam build/adam]
        [--robot data/quadruped.adam] [--evals 64] [--threads 1 2] [--rounds 5] [--time 3]
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import tempfile
import time

import numpy as np

import adam


def optimize_rate(args, threads, tmp):
    """optimize's evaluations per second, and the points and scores of its trace."""
    trace = os.path.join(tmp, "trace.csv")
    cmd = [args.adam, "optimize", args.robot, "--params", args.params, "--algorithm", "random", "--evals",
           str(args.evals), "--threads", str(threads), "--time", str(args.time), "--quiet", "--force", "--json",
           "--out", os.path.join(tmp, "o.adam"), "--trace", trace]
    summary = json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
    with open(trace) as f:
        rows = list(csv.reader(f))
    d = len(rows[0]) - 5  # evaluation, fitness, valid, best, the values, reason
    X = np.array([[float(v) for v in r[4:4 + d]] for r in rows[1:]])
    scores = np.array([float(r[1]) for r in rows[1:]])
    return summary["evaluations"] / summary["wall_time_s"], X, scores


def problem_rate(problem, X, threads):
    t0 = time.perf_counter()
    problem.evaluate(X, threads=threads)
    return len(X) / (time.perf_counter() - t0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--adam", default="build/adam")
    ap.add_argument("--robot", default="data/quadruped.adam")
    ap.add_argument("--params", default="phase,amplitude")
    ap.add_argument("--evals", type=int, default=64)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--time", type=float, default=3.0)
    args = ap.parse_args()

    problem = adam.Problem(adam.load(args.robot), params=args.params.split(","), time=args.time)
    print(f"{args.robot}, {problem.dimension} parameters, {args.evals} evaluations of 8 trials x {args.time} s, "
          f"{args.rounds} rounds")
    with tempfile.TemporaryDirectory() as tmp:
        for threads in args.threads:
            cli, py = [], []
            for _ in range(args.rounds):
                rate, X, scores = optimize_rate(args, threads, tmp)
                cli.append(rate)
                py.append(problem_rate(problem, X, threads))
                # The same points score the same: the comparison is of one computation.
                assert np.array_equal(problem.evaluate(X[:4], threads=threads), scores[:4])
            c, p = statistics.median(cli), statistics.median(py)
            print(f"threads {threads}: adam optimize {c:.2f} evals/s [{min(cli):.2f}, {max(cli):.2f}], "
                  f"Problem.evaluate {p:.2f} evals/s [{min(py):.2f}, {max(py):.2f}]: ratio {p / c:.2f}")


if __name__ == "__main__":
    main()
