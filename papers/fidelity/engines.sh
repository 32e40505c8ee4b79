#!/bin/sh
# Do the champions of the fidelity goals walk in MuJoCo too? (docs/simulation.md, "The MuJoCo
# engine".) For each champion, `adam fidelity` with the defaults: the ODE held-out median (the
# figure the papers report) and the MuJoCo row's held-out median on the same trials.
#
#   papers/fidelity/engines.sh        # writes papers/fidelity/results/engines.csv
#   ADAM=build/adam OUT=/tmp/x papers/fidelity/engines.sh
# ADAM, OUT, CHAMPIONS; the working folder is the clone's root.
. "$(dirname "$0")/common.sh"
R="data/worm.adam data/snake.adam $CHAMPIONS"
CSV="$OUT/engines.csv"
echo "robot,score_m,ode_heldout_median_m,mujoco_heldout_median_m,mujoco_over_ode,mujoco_retention,mujoco_valid,trustworthy" > "$CSV.tmp"
for f in $R; do
  # The quadruped's phases were tuned with 8 training trials (optimize's default).
  case "$f" in *quad_phase*) K=8 ;; *) K=4 ;; esac
  "$ADAM" fidelity "$f" --json --protocol-trials "$K" > "$OUT/engine_fidelity.json" || true
  python3 - "$f" "$OUT/engine_fidelity.json" >> "$CSV.tmp" <<'PY'
import json, sys
name, path = sys.argv[1], sys.argv[2]
r = json.load(open(path))
v = {x["name"]: x for x in r["variants"]}
ode, mj = v["default"]["median_m"], v["mujoco"]["median_m"]
print(f'{name},{r["score_m"]:.4f},{ode:.4f},{mj:.4f},{mj / ode if ode > 0 else 0:.3f},'
      f'{v["mujoco"]["retention"]:.3f},{str(v["mujoco"]["valid"]).lower()},{str(r["trustworthy"]).lower()}')
PY
  echo "$f done" >&2
done
rm -f "$OUT/engine_fidelity.json"
mv "$CSV.tmp" "$CSV"
cat "$CSV"
