#!/bin/sh
# Do trials that vary the friction make champions that survive the other engine? Default
# evolutions (pop 60, 30 generations) on seeds 31-35, without and with --trial-friction 2, then
# `adam fidelity` of each champion with the defaults (mu 1, 8 held-out trials, the MuJoCo row).
# About 20 minutes on 2 free cores. Writes results/friction_study.csv and prints the tests.
#
#   papers/fidelity/friction_study.sh
#   ADAM=build/adam RUNS=/tmp/fs OUT=/tmp/x papers/fidelity/friction_study.sh
set -eu
cd "$(dirname "$0")/../.."
ADAM=${ADAM:-build/adam}
RUNS=${RUNS:-runs/friction_study}
OUT=${OUT:-papers/fidelity/results}
mkdir -p "$RUNS" "$OUT"
for s in 31 32 33 34 35; do
  for arm in off f2; do
    extra=""; [ "$arm" = f2 ] && extra="--trial-friction 2"
    [ -f "$RUNS/${arm}_$s/best.adam" ] || "$ADAM" evolve --pop 60 --generations 30 --seed "$s" $extra \
      --out "$RUNS/${arm}_$s" > "$RUNS/${arm}_$s.log" 2>&1
    "$ADAM" fidelity "$RUNS/${arm}_$s/best.adam" --json > "$RUNS/${arm}_$s.fid.json" || true
    echo "$arm $s done" >&2
  done
done
python3 - "$RUNS" "$OUT/friction_study.csv" <<'PY'
import itertools, json, sys
runs, csv = sys.argv[1], sys.argv[2]
rows = {}
for arm in ("off", "f2"):
    for s in (31, 32, 33, 34, 35):
        r = json.load(open(f"{runs}/{arm}_{s}.fid.json"))
        v = {x["name"]: x for x in r["variants"]}
        ode, mj = v["default"]["median_m"], v["mujoco"]["median_m"]
        rows[(arm, s)] = (ode, mj, mj / ode if ode > 0 else 0.0, r["trustworthy"])
with open(csv, "w") as f:
    f.write("arm,seed,ode_heldout_median_m,mujoco_heldout_median_m,kept,trustworthy\n")
    for (arm, s), (o, m, k, t) in sorted(rows.items()):
        f.write(f"{arm},{s},{o:.4f},{m:.4f},{k:.3f},{str(t).lower()}\n")
def exact_mwu(a, b):
    """Two-sided exact Mann-Whitney U over all splits, and Vargha-Delaney A12 of a over b."""
    u = lambda x, y: sum((p > q) + 0.5 * (p == q) for p in x for q in y)
    pool, n = a + b, len(a)
    obs, mid = u(a, b), len(a) * len(b) / 2
    null = [u([pool[i] for i in c], [pool[i] for i in range(len(pool)) if i not in c])
            for c in itertools.combinations(range(len(pool)), n)]
    return sum(abs(x - mid) >= abs(obs - mid) - 1e-12 for x in null) / len(null), obs / (len(a) * len(b))
print(open(csv).read(), end="")
for key, name in ((2, "kept in MuJoCo"), (1, "MuJoCo held-out median"), (0, "ODE held-out median")):
    a = [rows[("f2", s)][key] for s in (31, 32, 33, 34, 35)]
    b = [rows[("off", s)][key] for s in (31, 32, 33, 34, 35)]
    p, a12 = exact_mwu(a, b)
    print(f"{name}: median {sorted(a)[2]:.3f} with --trial-friction 2, {sorted(b)[2]:.3f} without; "
          f"exact MWU p {p:.3f}, A12 {a12:.2f}")
PY
