#!/usr/bin/env python3
"""Issue 17's goal "every champion passes adam fidelity in both engines", as a command.

For each complete task of a suite folder (every method with every seed, as table.md counts
it; the others are named), its champion is the run with the best held-out score at the
budget (ties: the lower seed). The champion's robot (robots/TASK_METHOD_SEED.adam) is checked
with `adam fidelity` in ODE and in MuJoCo, each engine's own verdict, on that run's trials
(--trial-seed: the suite's rule, trial_seed + seed - 1) and in its task's environment
(--target / --terrain, read from `adam bench suite --list`), with the suite's recorded
simulation time and settling. Writes champions.csv and champions.md into the folder and
prints the table; exit 1 when a champion fails in either engine.

usage: champions.py ADAM RESULTS_DIR [BUDGET]   (default budget: the longest held-out budget)
"""
import csv
import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "optim", "suite"))
from suite_recompute import read_runs, task_runs  # noqa: E402  (the suite's runs.csv reader: the first line of a run counts)


def environments(adam, data_dir):
    """task -> its environment's fidelity flags (--target, --terrain), from `adam bench suite --list`."""
    cmd = [adam, "bench", "suite", "--list"] + (["--data", data_dir] if data_dir else [])
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    env = {}
    for line in out.splitlines():
        m = re.match(r"task\s+(\S+)\s+\((.*)\)$", line)
        if not m:
            continue
        flags = []
        for opt in ("--target", "--terrain"):
            f = re.search(re.escape(opt) + r" ([^,;)\s]+)", m.group(2))
            if f:
                flags += [opt, f.group(1)]
        env[m.group(1)] = flags
    return env


# The suite's recorded simulation options that adam fidelity takes as flags. After each check
# the protocol fidelity reports is compared with the recorded one, so an option missing here
# is an error, not a silently different physics.
FLAGS = {"time_s": "--time", "settle_s": "--settle", "trials": "--protocol-trials", "dt_s": "--dt",
         "control_hz": "--control-hz", "sensor_noise": "--sensor-noise", "motor_noise_deg": "--motor-noise",
         "statistic": "--statistic", "trial_friction": "--trial-friction", "max_motor_torque_nm": "--max-torque",
         "max_motor_speed_rad_s": "--max-speed",
         "max_motor_speed_rps": "--max-speed"}  # its name in folders made before it named its unit (rad/s)
# Set per task or per engine, not by the suite's record.
OWN = {"engine", "trial_seed", "target_distance_m", "terrain"}


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    adam, folder = sys.argv[1], sys.argv[2]
    settings = json.load(open(os.path.join(folder, "settings.json")))
    sim = settings.get("simulation", settings)
    trial_seed = int(sim.get("trial_seed", 1))
    runs = read_runs(os.path.join(folder, "runs.csv"))  # (task, method, seed) -> {budget: held-out}
    if not runs:
        print(folder + "/runs.csv: no runs", file=sys.stderr)
        return 2
    budget = int(sys.argv[3]) if len(sys.argv) > 3 else max(next(iter(runs.values())))
    env = environments(adam, os.environ.get("ADAM_DATA"))
    counts = task_runs(runs)  # a task still running has no champion yet
    skipped = ["%s (%d of %d runs)" % (t, n, full) for t, (n, full) in sorted(counts.items()) if n < full]
    best = {}  # task -> (held-out, method, seed): the highest score, then the lowest seed
    for (task, method, seed), heldout in runs.items():
        if counts[task][0] == counts[task][1] and budget in heldout and (task not in best or (heldout[budget], -seed) > (best[task][0], -best[task][2])):
            best[task] = (heldout[budget], method, seed)
    rows = []
    failed = False
    for task, (h, method, seed) in sorted(best.items()):
        robot = os.path.join(folder, "robots", "%s_%s_%d.adam" % (task, method, seed))
        row = {"task": task, "method": method, "seed": seed, "heldout": h}
        trials_seed = trial_seed + seed - 1  # the run's trials
        for engine in ("ode", "mujoco"):
            cmd = [adam, "fidelity", robot, "--engine", engine, "--trial-seed", str(trials_seed), "--json"]
            for key, flag in FLAGS.items():
                if key in sim:
                    cmd += [flag, repr(sim[key]) if isinstance(sim[key], float) else str(sim[key])]
            cmd += env.get(task, [])
            p = subprocess.run(cmd, capture_output=True, text=True)
            if p.returncode not in (0, 1):
                print("%s: adam fidelity failed (exit %d): %s" % (robot, p.returncode, p.stderr.strip()), file=sys.stderr)
                return 2
            j = json.loads(p.stdout)
            differ = sorted(k for k in sim if k not in OWN and k in j["protocol"] and j["protocol"][k] != sim[k])
            if differ:
                print("%s: the check's physics differs from the suite's in %s (add the flags to FLAGS)"
                      % (robot, ", ".join("%s %r, recorded %r" % (k, j["protocol"][k], sim[k]) for k in differ)),
                      file=sys.stderr)
                return 2
            default = next(v for v in j["variants"] if v["name"] == "default")
            dt4 = [v for v in j["variants"] if "dt/4" in v["name"]]
            row[engine + "_trustworthy"] = int(j["trustworthy"])
            row[engine + "_heldout"] = default["median_m"]
            row[engine + "_dt4"] = dt4[0]["median_m"] if dt4 else float("nan")
            row[engine + "_reasons"] = "; ".join(j["reasons"])
            failed = failed or not j["trustworthy"]
        rows.append(row)
    fields = ["task", "method", "seed", "heldout", "ode_trustworthy", "ode_heldout", "ode_dt4", "mujoco_trustworthy",
              "mujoco_heldout", "mujoco_dt4", "ode_reasons", "mujoco_reasons"]
    with open(os.path.join(folder, "champions.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    lines = ["# Champions in both engines", "",
             "Each task's run with the best held-out score at %d evaluations, checked by `adam fidelity` in ODE" % budget,
             "and in MuJoCo (each engine's own verdict) on that run's trials. Made by papers/closed-loop/champions.py.", "",
             "| task | champion | suite held-out | ODE: trustworthy, held-out, dt/4 | MuJoCo: trustworthy, held-out, dt/4 |",
             "|---|---|---|---|---|"]
    for r in rows:
        lines.append("| %s | %s seed %s | %.3f m | %s, %.3f m, %.3f m | %s, %.3f m, %.3f m |" % (
            r["task"], r["method"], r["seed"], r["heldout"], "yes" if r["ode_trustworthy"] else "no", r["ode_heldout"],
            r["ode_dt4"], "yes" if r["mujoco_trustworthy"] else "no", r["mujoco_heldout"], r["mujoco_dt4"]))
    reasons = [(r["task"], e, r[e + "_reasons"]) for r in rows for e in ("ode", "mujoco") if r[e + "_reasons"]]
    if reasons:
        lines += ["", "Reasons of the failed checks:", ""]
        lines += ["- %s, %s: %s" % x for x in reasons]
    if skipped:
        lines += ["", "Not checked (incomplete): " + ", ".join(skipped) + "."]
    text = "\n".join(lines) + "\n"
    open(os.path.join(folder, "champions.md"), "w").write(text)
    print(text, end="")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
