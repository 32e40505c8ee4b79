#!/bin/sh
# Reproduces the seed's chapter 6 claim: the simple tree GA evolves locomotion from random
# robots, with the default settings of `adam evolve` (population 100, mutation rate 0.01,
# 10 children per generation, fitness = planar head distance after 10 s).
#
#   papers/evolution/run.sh [GENERATIONS] [SEED ...]
#   ADAM=build/adam OUT=papers/evolution/results THREADS=2 papers/evolution/run.sh 100 1 2 3
#   EXTRA="--invalid retry" OUT=papers/evolution/results_retry papers/evolution/run.sh 100 1 2 3
#
# For each seed: OUT/seedS/ (settings.json, log.csv, best.adam, best_genNNNN.adam,
# population/), and the wall time in OUT/seedS/wall_time.txt. Then OUT/curves.csv holds
# the best fitness per generation, one column per seed, and OUT/summary.csv one row per seed.
set -eu
ADAM=${ADAM:-build/adam}
OUT=${OUT:-papers/evolution/results}
THREADS=${THREADS:-0}
EXTRA=${EXTRA:-}
SUMMARY_ONLY=${SUMMARY_ONLY:-0}   # 1: only rebuild curves.csv and summary.csv from OUT
GEN=${1:-100}
[ $# -gt 0 ] && shift
SEEDS=${*:-1 2 3}

mkdir -p "$OUT"
for s in $SEEDS; do
  [ "$SUMMARY_ONLY" = 1 ] && continue
  dir="$OUT/seed$s"
  start=$(date +%s.%N)
  # shellcheck disable=SC2086
  "$ADAM" evolve --seed "$s" --generations "$GEN" --threads "$THREADS" --out "$dir" --force --quiet $EXTRA
  end=$(date +%s.%N)
  echo "$start $end" | awk '{printf "%.1f\n", $2 - $1}' > "$dir/wall_time.txt"
  rm -f "$dir/checkpoint.json"   # large and only needed to resume
done

# curves.csv: generation, then best and mean of each seed (columns 3 and 4 of log.csv).
header="generation"
for s in $SEEDS; do header="$header,best_seed$s"; done
for s in $SEEDS; do header="$header,mean_seed$s"; done
echo "$header" > "$OUT/curves.csv"
files=""
for s in $SEEDS; do files="$files $OUT/seed$s/log.csv"; done
# shellcheck disable=SC2086
awk -F, 'FNR == 1 { f++; next } { best[$1, f] = $3; mean[$1, f] = $4; if ($1 > g) g = $1 }
         END { for (i = 0; i <= g; i++) { line = i
                 for (k = 1; k <= f; k++) line = line "," best[i, k]
                 for (k = 1; k <= f; k++) line = line "," mean[i, k]
                 print line } }' \
    $files >> "$OUT/curves.csv"

echo "seed,generations,evaluations,best_initial,best_final,best_generation,modules,wall_s" > "$OUT/summary.csv"
for s in $SEEDS; do
  dir="$OUT/seed$s"
  first=$(sed -n 2p "$dir/log.csv" | cut -d, -f3)
  last=$(tail -1 "$dir/log.csv")
  bestgen=$(ls "$dir"/best_gen*.adam | tail -1 | sed 's/.*best_gen0*\([0-9]*\)\.adam/\1/')
  modules=$(sed -n '/^STRUCTURE/,/^PARAMETERS/p' "$dir/best.adam" | grep -o 'H[A-Za-z0-9_]*' | wc -l)
  echo "$s,$(echo "$last" | cut -d, -f1),$(echo "$last" | cut -d, -f2),$first,$(echo "$last" | cut -d, -f3),${bestgen:-0},$modules,$(cat "$dir/wall_time.txt")" >> "$OUT/summary.csv"
done
cat "$OUT/summary.csv"
