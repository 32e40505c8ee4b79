#!/usr/bin/env python3
"""Tables of a quality-diversity study made by papers/quality-diversity/run.sh.

    python3 papers/quality-diversity/summarize.py OUT [--baseline random] [--markdown]

For each method folder OUT/METHOD/seedS (one `adam evolve` run each) it reads log.csv (the
last row's best_held_out: the held-out median of 8 trials of the run's best robot),
archive.json (QD-scores, training and held-out, and coverage of the run's archive),
evaluations.csv (how the budget was spent) and best.adam. Per method: medians over seeds
(with the quartiles), and each method against the baseline: the two-sided Mann-Whitney U
p-value (scipy.stats.mannwhitneyu, exact for small samples), Vargha-Delaney A12 (the chance
that a run of the method beats one of the baseline) and Holm's correction over the family of
tests of each measure. Only complete runs (archive.json written) are counted.
"""
import csv
import json
import math
import os
import sys

import numpy as np
from scipy.stats import mannwhitneyu

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "optim", "suite"))
from suite_recompute import holm  # noqa: E402  (the suite's Holm, one definition)

MOVE_M = 2.0  # a robot that moves less than 2 cube edges in 10 s "cannot move"


def last_row(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows[-1], rows


def read_run(d):
    row, rows = last_row(os.path.join(d, "log.csv"))
    with open(os.path.join(d, "archive.json")) as f:
        arch = json.load(f)
    with open(os.path.join(d, "evaluations.csv"), newline="") as f:
        ev = list(csv.DictReader(f))
    best_gen = None
    best = -math.inf
    for r in rows:
        if float(r["best"]) > best:
            best, best_gen = float(r["best"]), int(r["generation"])
    # The best robot is the first evaluation of the largest valid training score.
    top = max((e for e in ev if e["valid"] == "1"), key=lambda e: (float(e["fitness"]), -int(e["evaluation"])), default=None)
    modules = int(top["modules"]) if top else math.nan
    n = len(ev)
    trustworthy = math.nan
    if os.path.exists(os.path.join(d, "fidelity.json")):
        with open(os.path.join(d, "fidelity.json")) as f:
            trustworthy = 1.0 if json.load(f).get("trustworthy") else 0.0
    return {
        "trustworthy": trustworthy,
        "held_out": float(row["best_held_out"]),
        # A figure is a claim about physics: the champion's score when `adam fidelity` trusts
        # it, 0 when it does not (the run found no robot to report).
        "held_out_trust0": float(row["best_held_out"]) if trustworthy == 1.0 else 0.0,
        # log.csv's best is the generation's population's best: for map-elites and random
        # the generation's new robots, so the run's training best is the maximum over rows.
        "training": best,
        "evaluations": int(row["evaluations"]),
        "qd": arch["qd_score"],
        "qd_held_out": arch["qd_score_held_out"],
        "coverage": arch["coverage"],
        "filled": arch["filled"],
        "best_generation": best_gen,
        "generations": int(row["generation"]),
        "stuck_share": sum(1 for e in ev if float(e["distance_m"]) < MOVE_M) / n if n else math.nan,
        "invalid_sim_share": sum(1 for e in ev if e["valid"] == "0") / n if n else math.nan,
        "mean_modules_evaluated": sum(int(e["modules"]) for e in ev) / n if n else math.nan,
        "intersections": sum(int(r["invalid_intersection"]) for r in rows),
        "modules_best": modules,
    }


def a12(x, y):
    """P(X > Y) + 0.5 P(X = Y)."""
    gt = sum(1 for a in x for b in y if a > b)
    eq = sum(1 for a in x for b in y if a == b)
    return (gt + 0.5 * eq) / (len(x) * len(y))


def quart(v):
    return np.percentile(v, 25), np.median(v), np.percentile(v, 75)


def main():
    argv = sys.argv[1:]
    base = "random"
    if "--baseline" in argv:
        at = argv.index("--baseline")
        if at + 1 >= len(argv):
            sys.exit("summarize: --baseline: expected a method name")
        base = argv[at + 1]
        del argv[at:at + 2]  # its value is not the folder (it was taken for one before)
    args = [a for a in argv if not a.startswith("--")]
    if len(args) != 1:
        sys.exit(__doc__)
    out = args[0]
    runs = {}
    for m in sorted(os.listdir(out)):
        md = os.path.join(out, m)
        if not os.path.isdir(md):
            continue
        for s in sorted(os.listdir(md)):
            d = os.path.join(md, s)
            if os.path.exists(os.path.join(d, "archive.json")):
                runs.setdefault(m, {})[s] = read_run(d)
    if base not in runs:
        sys.exit(f"summarize: no complete runs of the baseline '{base}' in {out}")
    trusted = lambda r: r["trustworthy"] == 1.0  # noqa: E731
    measures = [("held_out", "held-out best (m)", None),
                ("held_out_trust0", "held-out best, an untrustworthy champion as 0 (m)", None),
                ("held_out", "held-out best, trustworthy champions only (m)", trusted),
                ("qd_held_out", "held-out QD-score", None), ("coverage", "coverage", None)]
    print(f"# {out}: medians over seeds [quartiles]; tests against {base} (Mann-Whitney, Holm per measure)\n")
    print("| method | runs | evaluations | held-out best (m) | training best (m) | modules of best | best found at gen | "
          "QD-score training | QD-score held-out | coverage | evals on robots < 2 m | evals invalid in sim | "
          "self-intersecting children per run | champions trustworthy |")
    print("|" + "---|" * 14)
    for m, rs in runs.items():
        v = list(rs.values())
        def med(k, fmt="{:.2f}"):
            q = quart([r[k] for r in v])
            return fmt.format(q[1]) + " [" + fmt.format(q[0]) + ", " + fmt.format(q[2]) + "]"
        print(f"| {m} | {len(v)} | {int(np.median([r['evaluations'] for r in v]))} | {med('held_out')} | {med('training')} | "
              f"{med('modules_best', '{:.0f}')} | {med('best_generation', '{:.0f}')} | {med('qd', '{:.0f}')} | "
              f"{med('qd_held_out', '{:.0f}')} | {med('coverage', '{:.3f}')} | {med('stuck_share', '{:.2f}')} | "
              f"{med('invalid_sim_share', '{:.3f}')} | {med('intersections', '{:.0f}')} | "
              f"{sum(1 for r in v if r['trustworthy'] == 1.0)} of {len(v)} |")
    print()
    print("| measure | method | runs | median | baseline runs | baseline median | ratio | p | Holm p | A12 |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for key, label, keep in measures:
        def values(m):
            return [r[key] for r in runs[m].values() if keep is None or keep(r)]
        others = [m for m in runs if m != base]
        b = values(base)
        ps, rows = [], []
        for m in others:
            x = values(m)
            p = mannwhitneyu(x, b, alternative="two-sided").pvalue if len(x) > 0 and len(b) > 0 else math.nan
            ps.append(p)
            rows.append((m, len(x), np.median(x) if x else math.nan, len(b), np.median(b) if b else math.nan, a12(x, b) if x and b else math.nan))
        for (m, nx, mx, nb, mb, a), p, hp in zip(rows, ps, holm(ps)):
            ratio = mx / mb if mb else math.nan
            print(f"| {label} | {m} | {nx} | {mx:.3f} | {nb} | {mb:.3f} | {ratio:.2f} | {p:.3g} | {hp:.3g} | {a:.2f} |")
    # The issue's second goal: MAP-Elites against the GAs' evaluated robots placed in the same
    # archive (every run fills it), on the held-out QD-score, coverage and the best robot.
    qd_methods = [m for m in runs if m.startswith("map-elites")]
    ga_methods = [m for m in runs if m.startswith("ga")]
    if qd_methods and ga_methods:
        print()
        print("| measure | MAP-Elites | GA | MAP-Elites median | GA median | ratio | p | Holm p | A12 |")
        print("|---|---|---|---|---|---|---|---|---|")
        for key, label in [("qd_held_out", "held-out QD-score"), ("coverage", "coverage"), ("held_out", "held-out best (m)")]:
            pairs = [(q, g) for q in qd_methods for g in ga_methods]
            ps, rows = [], []
            for q, g in pairs:
                x = [r[key] for r in runs[q].values()]
                y = [r[key] for r in runs[g].values()]
                ps.append(mannwhitneyu(x, y, alternative="two-sided").pvalue)
                rows.append((q, g, np.median(x), np.median(y), a12(x, y)))
            for (q, g, mx, my, a), p, hp in zip(rows, ps, holm(ps)):
                ratio = mx / my if my else math.nan
                print(f"| {label} | {q} | {g} | {mx:.3f} | {my:.3f} | {ratio:.2f} | {p:.3g} | {hp:.3g} | {a:.2f} |")


if __name__ == "__main__":
    main()
