#!/bin/sh
# Does cutting each body's ground contacts to its support (docs/simulation.md, "Ground
# contacts") keep every robot's fidelity? `adam fidelity` of every robot of data/ and every
# champion of engines.sh, once with every contact and once reduced: verdict, training score,
# held-out medians at dt, dt/2, dt/4, the lowest retention, the ground's and the motors' work.
#
#   papers/fidelity/ground_contacts.sh     # results/ground_contacts_all.csv and _reduced.csv
#   ADAM=build/adam OUT=/tmp/x papers/fidelity/ground_contacts.sh
# ADAM, OUT, CHAMPIONS; the working folder is the clone's root.
. "$(dirname "$0")/common.sh"
R="$(ls data/*.adam) $CHAMPIONS"
for MODE in all reduced; do
  CSV="$OUT/ground_contacts_$MODE.csv"
  echo "robot,score_m,heldout_median_m,dt2_median_m,dt4_median_m,min_retention,ground_work_j,motor_work_j,trustworthy,mujoco_median_m,wall_s" > "$CSV.tmp"
  for f in $R; do
    # The quadruped's phases were tuned with 8 training trials (optimize's default).
    case "$f" in *quad_phase*) K=8 ;; *) K=4 ;; esac
    t0=$(date +%s.%N)
    "$ADAM" fidelity "$f" --json --protocol-trials "$K" --threads 1 --ground-contacts "$MODE" > "$OUT/gc_fidelity.json" || true
    t1=$(date +%s.%N)
    python3 - "$f" "$OUT/gc_fidelity.json" "$t0" "$t1" >> "$CSV.tmp" <<'PY'
import json, sys
name, path, t0, t1 = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
r = json.load(open(path))
v = {x["name"]: x for x in r["variants"]}
ret = min(x["retention"] for x in r["variants"] if x.get("in_verdict", True))
g = lambda k: v[k]["median_m"] if k in v else float("nan")
print(f'{name},{r["score_m"]:.4f},{g("default"):.4f},{g("dt/2"):.4f},{g("dt/4"):.4f},{ret:.3f},'
      f'{r["audit"]["ground_work_j"]:.1f},{r["audit"]["motor_work_j"]:.1f},{str(r["trustworthy"]).lower()},'
      f'{g("mujoco"):.4f},{t1 - t0:.1f}')
PY
    echo "$MODE $f done" >&2
  done
  mv "$CSV.tmp" "$CSV"
done
rm -f "$OUT/gc_fidelity.json"
