#!/usr/bin/env python3
"""Prints the README's per-task tables (held-out medians at one budget, sorted, with the tests
against the peer) from a suite folder's stats.csv and, when there, fidelity.csv.

With fidelity.csv, each table also gives the share of trustworthy final robots, their median
at dt/4, and the test of that claim at dt/4: the final robots' dt/4 medians of a method
against CMA-ES's on the same task (two-sided Mann-Whitney U, A12, Holm over every such test
of the folder: a family of its own). A lead that holds at dt and vanishes at dt/4 lives in the
step, not in the physics.

usage: readme_tables.py RESULTS_DIR [BUDGET]   (default budget 200)
"""
import csv
import os
import statistics
import sys

from scipy.stats import mannwhitneyu

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "optim", "suite"))
from suite_recompute import holm  # noqa: E402  (the suite's Holm)

PEER = "pagmo_cmaes"


def num(x):
    return float(x) if x not in ("", None) else None


def p_text(p):
    if p is None or p != p:  # no test (no peer in the table) or NaN
        return "-"
    return "%.3g" % p


def a12_text(a):
    if a is None or a != a:
        return "-"
    return "%.2f" % a


def main():
    folder = sys.argv[1]
    budget = sys.argv[2] if len(sys.argv) > 2 else "200"
    stats = [r for r in csv.DictReader(open(os.path.join(folder, "stats.csv"))) if r["budget"] == budget]
    fidelity = {}
    fpath = os.path.join(folder, "fidelity.csv")
    if os.path.exists(fpath):
        with open(fpath) as f:
            for r in csv.DictReader(f):
                if r["trustworthy"] in ("0", "1") and r["heldout"]:
                    fidelity.setdefault((r["task"], r["method"]), {})[r["seed"]] = r
    tasks = []
    for r in stats:
        if r["task"] not in tasks:
            tasks.append(r["task"])

    def dt4_of(task, method):
        return [float(c["dt4"]) for c in fidelity.get((task, method), {}).values() if c["dt4"]]

    # The dt/4 tests against the peer, every (task, method) with checks on both sides.
    dt4_keys, dt4_p, dt4_a12 = [], [], {}
    for r in stats:
        k = (r["task"], r["method"])
        x, peer = dt4_of(*k), dt4_of(r["task"], PEER)
        if r["method"] == PEER or not x or not peer:
            continue
        res = mannwhitneyu(x, peer, alternative="two-sided")
        dt4_keys.append(k)
        dt4_p.append(float(res.pvalue))
        dt4_a12[k] = float(res.statistic) / (len(x) * len(peer))
    dt4_holm = dict(zip(dt4_keys, holm(dt4_p)))
    for task in tasks:
        rows = sorted((r for r in stats if r["task"] == task), key=lambda r: -float(r["median"]))
        has_fid = any((task, r["method"]) in fidelity for r in rows)
        print("### %s, %s evaluations\n" % (task, budget))
        head = "| method | held-out median [95 % CI] | training median | A12 vs CMA-ES | p | Holm p |"
        rule = "|---|---|---|---|---|---|"
        if has_fid:
            head += " trustworthy | dt/4 median | dt/4 A12 | dt/4 Holm p |"
            rule += "---|---|---|---|"
        print(head)
        print(rule)
        for r in rows:
            peer = r["method"] == "pagmo_cmaes"
            line = "| %s%s | %.2f [%.2f, %.2f] m | %.2f m | %s | %s | %s |" % (
                r["method"], " (peer)" if peer else "", float(r["median"]), float(r["ci_lo"]), float(r["ci_hi"]),
                float(r["training_median"]), "-" if peer else a12_text(num(r["a12_vs_peer"])),
                "-" if peer else p_text(num(r["p_vs_peer"])), "-" if peer else p_text(num(r["p_holm"])))
            if has_fid:
                checks = list(fidelity.get((task, r["method"]), {}).values())
                if checks:
                    trusted = sum(c["trustworthy"] == "1" for c in checks)
                    dt4 = dt4_of(task, r["method"])
                    line += " %d/%d | %s |" % (trusted, len(checks), "%.2f m" % statistics.median(dt4) if dt4 else "-")
                    k = (task, r["method"])
                    line += " %s | %s |" % (a12_text(dt4_a12.get(k)), p_text(dt4_holm.get(k)))
                else:
                    line += " - | - | - | - |"
            print(line)
        print()


if __name__ == "__main__":
    main()
