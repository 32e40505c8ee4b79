#!/usr/bin/env python3
"""Checks every elite of an evolve run's archive with `adam fidelity` (held-out trials, dt/2,
dt/4, MuJoCo, the energy audit) and counts the trustworthy robots that move.

    python3 papers/quality-diversity/check_archive.py RUN_DIR [--adam build/adam] [--min-m 2]
                                                      [--threads 2] [-- FIDELITY OPTIONS]

Writes RUN_DIR/archive_fidelity.csv (cell, modules, limbs, held_out_m: the default variant's
held-out median, dt4_median_m, trustworthy, reasons) and is resumable: cells already in it
are not checked again. Only elites whose archive held-out score is at least --min-m (2 cube
edges) are checked: the others cannot count as moving robots. Options after `--` go to
`adam fidelity` (the run's own task options, e.g. --terrain rough:0.6).
Prints: elites, checked, trustworthy movers, and those of >= 8 modules and >= 3 limbs.
"""
import csv
import json
import os
import subprocess
import sys


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        extra = argv[argv.index("--") + 1:]
        argv = argv[:argv.index("--")]
    opts = {"--adam": "build/adam", "--min-m": "2", "--threads": "2"}
    pos = []
    i = 0
    while i < len(argv):
        if argv[i] in opts:
            opts[argv[i]] = argv[i + 1]
            i += 2
        else:
            pos.append(argv[i])
            i += 1
    if len(pos) != 1:
        sys.exit(__doc__)
    run = pos[0]
    with open(os.path.join(run, "archive.csv"), newline="") as f:
        elites = list(csv.DictReader(f))
    out = os.path.join(run, "archive_fidelity.csv")
    done = {}
    if os.path.exists(out):
        with open(out, newline="") as f:
            done = {r["cell"]: r for r in csv.DictReader(f)}
    fields = ["cell", "modules", "limbs", "held_out_m", "dt4_median_m", "trustworthy", "reasons"]
    if not done:
        with open(out, "w", newline="") as f:
            csv.writer(f).writerow(fields)
    for e in elites:
        if e["cell"] in done or float(e["held_out"]) < float(opts["--min-m"]):
            continue
        path = os.path.join(run, e["file"])
        p = subprocess.run([opts["--adam"], "fidelity", "--json", "--threads", opts["--threads"], *extra, path],
                           capture_output=True, text=True)
        if p.returncode not in (0, 1):
            sys.exit(f"check_archive: adam fidelity {path} failed (exit {p.returncode}): {p.stderr.strip()}")
        j = json.loads(p.stdout)
        var = {v["name"]: v for v in j["variants"]}
        modules = e.get("modules") or ""
        row = {"cell": e["cell"], "modules": modules, "limbs": e.get("limbs", ""),
               "held_out_m": var["default"]["median_m"], "dt4_median_m": var["dt/4"]["median_m"],
               "trustworthy": int(bool(j["trustworthy"])), "reasons": "; ".join(j["reasons"])}
        with open(out, "a", newline="") as f:
            csv.DictWriter(f, fieldnames=fields).writerow(row)
        done[e["cell"]] = {k: str(v) for k, v in row.items()}
    min_m = float(opts["--min-m"])
    rows = list(done.values())
    movers = [r for r in rows if r["trustworthy"] == "1" and float(r["held_out_m"]) >= min_m]
    big = [r for r in movers if r["modules"] and int(r["modules"]) >= 8 and r["limbs"] and int(r["limbs"]) >= 3]
    print(f"{run}: {len(elites)} elites, {len(rows)} checked (held-out >= {min_m:g} m), "
          f"{len(movers)} trustworthy movers, {len(big)} of them with >= 8 modules and >= 3 limbs")


if __name__ == "__main__":
    main()
