#!/bin/sh
# Phase-only tuning of the seed's quadruped under the evaluation protocol (docs/simulation.md),
# judged on held-out trials and by `adam fidelity`.
#
#   papers/refinement/run_protocol.sh                 trial seeds 1 2 3 4 5
#   ADAM=build/adam OUT=papers/refinement/results_protocol papers/refinement/run_protocol.sh 1 2
#   TRIALS=8 OUT=papers/refinement/results_protocol_k8 papers/refinement/run_protocol.sh
#   ALGORITHM=GN_CRS2_LM TRIALS=8 OUT=papers/refinement/results_protocol_k8_crs2 papers/refinement/run_protocol.sh
#
# For each trial seed S: `adam optimize data/quadruped.adam --params phase --evals 200
# --trial-seed S --algorithm ALGORITHM` (default GN_DIRECT_L, optimize's default when the
# results_protocol* folders were made; optimize's default is GN_CRS2_LM now, seed 1, so
# ALGORITHM=GN_CRS2_LM is the user's plain command; the trial seed changes the training trials,
# so each run tunes against other perturbations), then `adam fidelity` of the tuned robot
# (8 held-out trials at dt, dt/2, dt/4). The untuned quadruped (equal phases: push-ups) gets
# the same check. OUT/summary.csv has one row per run.
set -eu
cd "$(dirname "$0")/../.."
ADAM=${ADAM:-build/adam}
OUT=${OUT:-papers/refinement/results_protocol}
THREADS=${THREADS:-2}
ALGORITHM=${ALGORITHM:-GN_DIRECT_L}
SEEDS=${*:-1 2 3 4 5}
TRIALS=${TRIALS:-4}   # K of the tuning runs (and of the score fidelity checks them against)
mkdir -p "$OUT"
"$ADAM" fidelity data/quadruped.adam --threads "$THREADS" --json > "$OUT/pushups_fidelity.json" || true
for s in $SEEDS; do
  robot="$OUT/quad_phase_trialseed$s.adam"
  if [ ! -f "$OUT/quad_phase_trialseed$s.fidelity.json" ]; then
    t0=$(date +%s)
    "$ADAM" optimize data/quadruped.adam --params phase --evals 200 --algorithm "$ALGORITHM" --trial-seed "$s" --trials "$TRIALS" \
      --threads "$THREADS" --out "$robot" --force --quiet --json > "$OUT/quad_phase_trialseed$s.json"
    t1=$(date +%s)
    echo "$((t1 - t0))" > "$OUT/quad_phase_trialseed$s.wall_s"
    # Held-out check with the same trial seed the run trained on (fidelity remixes it).
    "$ADAM" fidelity "$robot" --trial-seed "$s" --protocol-trials "$TRIALS" --threads "$THREADS" --json > "$OUT/quad_phase_trialseed$s.fidelity.json" || true
  fi
done
python3 - "$OUT" $SEEDS <<'PY'
import json, sys
out, seeds = sys.argv[1], sys.argv[2:]
def row(name, fid, training, wall):
    d = json.load(open(fid))
    v = {x["name"]: x for x in d["variants"]}
    ret = min(x["retention"] for x in d["variants"] if x.get("in_verdict", True))  # not MuJoCo's (reported beside)
    return [name, "%.4f" % training, "%.4f" % v["default"]["median_m"], "%.4f" % v["default"]["q1_m"],
            "%.4f" % v["default"]["min_m"], "%.4f" % v["dt/4"]["median_m"], "%.3f" % ret,
            "%.3f" % (d["audit"]["ground_work_j"] / max(d["audit"]["motor_work_j"], 1)), int(d["trustworthy"]), wall]
rows = [["run", "training_m", "held_out_median_m", "held_out_q1_m", "held_out_min_m", "median_dt4_m",
         "lowest_retention", "ground_work_share", "trustworthy", "wall_s"]]
p = json.load(open(out + "/pushups_fidelity.json"))
rows.append(row("pushups (untuned)", out + "/pushups_fidelity.json", p["score_m"], ""))
for s in seeds:
    j = json.load(open("%s/quad_phase_trialseed%s.json" % (out, s)))
    # optimize --json's best_score_m; the names before the keys and units were made one (best_fitness_m, ...).
    training = j.get("best_score_m", j.get("fitness_m", j.get("best_fitness_m", j.get("best_fitness"))))
    rows.append(row("trial seed " + s, "%s/quad_phase_trialseed%s.fidelity.json" % (out, s), training,
                    open("%s/quad_phase_trialseed%s.wall_s" % (out, s)).read().strip()))
with open(out + "/summary.csv", "w") as f:
    for r in rows:
        f.write(",".join(str(x) for x in r) + "\n")
for r in rows:
    print(",".join(str(x) for x in r))
PY
