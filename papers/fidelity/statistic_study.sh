#!/bin/sh
# Which statistic should score the K trials of one evaluation? (docs/simulation.md,
# "Choosing the statistic"). For each statistic and seed: a default evolution run
# (population 60, 30 generations, K = 4 trials), then `adam fidelity` of its champion on
# 8 held-out trials at dt, dt/2 and dt/4. The comparison is by held-out figures only.
#
#   papers/fidelity/statistic_study.sh                   seeds 21 22 23 24, all statistics
#   STATS="mean min" SEEDS="21 22" THREADS=2 papers/fidelity/statistic_study.sh
# Output: $OUT/statistic_study.csv (one row per statistic and seed) and the run folders
# under $RUNS (not kept in git: large).
set -eu
cd "$(dirname "$0")/../.."
ADAM=${ADAM:-build/adam}
OUT=${OUT:-papers/fidelity/results}
RUNS=${RUNS:-runs/statistic_study}
THREADS=${THREADS:-2}
SEEDS=${SEEDS:-21 22 23 24}
STATS=${STATS:-mean median min}
mkdir -p "$OUT" "$RUNS"
CSV=${CSV:-$OUT/statistic_study.csv}
[ -f "$CSV" ] || echo "statistic,seed,training_m,held_out_median_m,held_out_q1_m,held_out_min_m,median_dt2_m,median_dt4_m,lowest_retention,trustworthy,wall_s" > "$CSV"
for st in $STATS; do
  for s in $SEEDS; do
    if grep -q "^$st,$s," "$CSV"; then continue; fi   # resumable: a finished row is kept
    dir="$RUNS/${st}_seed$s"
    t0=$(date +%s)
    "$ADAM" evolve --pop 60 --generations 30 --seed "$s" --statistic "$st" --threads "$THREADS" \
      --out "$dir" --force --quiet --no-report
    t1=$(date +%s)
    # The same held-out check for every statistic: the median over 8 held-out trials.
    "$ADAM" fidelity "$dir/best.adam" --statistic "$st" --threads "$THREADS" --json > "$dir/fidelity_check.json" || true
    python3 - "$dir/fidelity_check.json" "$st" "$s" "$((t1 - t0))" >> "$CSV" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
v = {x["name"]: x for x in d["variants"]}
ret = min(x["retention"] for x in d["variants"])
print(",".join(str(x) for x in [sys.argv[2], sys.argv[3], "%.4f" % d["score_m"],
      "%.4f" % v["default"]["median_m"], "%.4f" % v["default"]["q1_m"], "%.4f" % v["default"]["min_m"],
      "%.4f" % v["dt/2"]["median_m"], "%.4f" % v["dt/4"]["median_m"], "%.3f" % ret,
      int(d["trustworthy"]), sys.argv[4]]))
PY
    tail -n 1 "$CSV"
  done
done
