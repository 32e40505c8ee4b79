#!/usr/bin/env python3
"""The figures of papers/closed-loop/README.md that table.md does not hold, from a suite
folder's runs.csv: per task and method, the median over seeds of the held-out score at every
recorded budget (the "untuned" column is budget 1, the start), the median training score (the
best seen) at the same budgets, how many runs' training score never rose above the start's,
and the median training gain (final best minus start).

usage: budgets.py RESULTS_DIR
"""
import csv
import os
import statistics
import sys
from collections import defaultdict

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "optim", "suite"))
from suite_recompute import read_runs  # noqa: E402  (the suite's runs.csv reader: the first line of a run counts)


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    path = os.path.join(sys.argv[1], "runs.csv")
    heldout = read_runs(path)  # (task, method, seed) -> {budget: held-out}
    csv.field_size_limit(sys.maxsize)
    training = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            key = (row["task"], row["method"], int(row["seed"]))
            if key in heldout and key not in training:
                training[key] = [float(x) for x in row["best_per_evaluation"].split(";")]
    groups = defaultdict(list)
    for key in heldout:
        groups[key[:2]].append(key)
    for (task, method), keys in sorted(groups.items()):
        budgets = sorted(heldout[keys[0]])
        held = " ".join("%d:%.2f" % (b, statistics.median([heldout[k][b] for k in keys])) for b in budgets)
        train = " ".join("%d:%.2f" % (b, statistics.median([training[k][b - 1] for k in keys])) for b in budgets)
        stuck = sum(1 for k in keys if max(training[k]) <= training[k][0])
        gain = statistics.median([training[k][-1] - training[k][0] for k in keys])
        print("%s %s (%d runs)" % (task, method, len(keys)))
        print("  held-out median  " + held)
        print("  training median  " + train)
        print("  runs never above their start: %d; median training gain %.2f m" % (stuck, gain))
    return 0


if __name__ == "__main__":
    sys.exit(main())
