#!/bin/sh
# Memetic evolution against the plain GA at equal numbers of simulations (issue 6).
#
#   papers/memetic/run.sh [SEED ...]            default seeds 1 2 3
#   ADAM=build/adam OUT=papers/memetic/results THREADS=2 papers/memetic/run.sh 1 2 3
#   METHODS=memetic papers/memetic/run.sh      only (re)run the memetic side, then summarise
#
# Two tasks, each run by the plain GA and by the GA with `--refine GN_DIRECT_L
# --refine-evals 50 --refine-every 10` (the best robot not refined before, refined every
# 10 generations), and the same with the local method LN_SBPLX (method `sbplx`), which
# starts from the robot's own values where DIRECT-L samples the whole box:
#   cogen   co-evolution from random robots, default settings (population 100, 10 s)
#   quad    the seed's quadruped with frozen structure, phases only (--from --evolve phase)
# The memetic runs have 100 generations; the plain run has 150, which gives it more
# simulations than either. OUT/summary.csv compares the best fitness each reached within the
# same number of simulations (the smallest of the final counts), read from the `evaluations`
# column of each log.csv.
set -eu
ADAM=${ADAM:-build/adam}
OUT=${OUT:-papers/memetic/results}
THREADS=${THREADS:-0}
SEEDS=${*:-1 2 3}
METHODS=${METHODS:-ga memetic sbplx}
MEMETIC="--refine GN_DIRECT_L --refine-evals 50 --refine-every 10"
SBPLX="--refine LN_SBPLX --refine-evals 50 --refine-every 10"
QUAD="--from data/quadruped.adam --evolve phase"

mkdir -p "$OUT"
run() {  # run DIR GENERATIONS ARGS...
  dir=$1 gen=$2
  shift 2
  start=$(date +%s.%N)
  # shellcheck disable=SC2068
  "$ADAM" evolve --generations "$gen" --threads "$THREADS" --out "$dir" --force --quiet --no-report $@
  end=$(date +%s.%N)
  echo "$start $end" | awk '{printf "%.1f\n", $2 - $1}' > "$dir/wall_time.txt"
  rm -rf "$dir/checkpoint.json" "$dir/population"   # only needed to resume / large
}
for s in $SEEDS; do
  for m in $METHODS; do
    case $m in
      ga)
        run "$OUT/cogen_ga_seed$s" 150 --seed "$s"
        run "$OUT/quad_ga_seed$s" 150 --seed "$s" $QUAD ;;
      memetic)
        run "$OUT/cogen_memetic_seed$s" 100 --seed "$s" $MEMETIC
        run "$OUT/quad_memetic_seed$s" 100 --seed "$s" $QUAD $MEMETIC ;;
      sbplx)
        run "$OUT/cogen_sbplx_seed$s" 100 --seed "$s" $SBPLX
        run "$OUT/quad_sbplx_seed$s" 100 --seed "$s" $QUAD $SBPLX ;;
      *) echo "run.sh: unknown method $m (expected ga, memetic, sbplx)" >&2; exit 2 ;;
    esac
  done
done

# Best fitness within E simulations: the best column of the last log row with evaluations <= E.
best_within() {  # best_within LOG E
  awk -F, -v e="$2" 'NR > 1 && $2 <= e { b = $3 } END { print b }' "$1"
}
last_evals() { tail -n 1 "$1" | cut -d, -f2; }
echo "task,seed,simulations,ga_best,memetic_best,sbplx_best,ga_wall_s,memetic_wall_s,sbplx_wall_s,memetic_improved,sbplx_improved" \
  > "$OUT/summary.csv"
for task in cogen quad; do
  for s in $SEEDS; do
    ga=$OUT/${task}_ga_seed$s memetic=$OUT/${task}_memetic_seed$s sbplx=$OUT/${task}_sbplx_seed$s
    e=$(last_evals "$ga/log.csv")
    for d in "$memetic" "$sbplx"; do
      x=$(last_evals "$d/log.csv")
      [ "$x" -lt "$e" ] && e=$x
    done
    improved() { awk -F, 'NR > 1 && $6 == 1' "$1/refine.csv" | wc -l; }
    echo "$task,$s,$e,$(best_within "$ga/log.csv" "$e"),$(best_within "$memetic/log.csv" "$e"),$(best_within "$sbplx/log.csv" "$e"),$(cat "$ga/wall_time.txt"),$(cat "$memetic/wall_time.txt"),$(cat "$sbplx/wall_time.txt"),$(improved "$memetic"),$(improved "$sbplx")" \
      >> "$OUT/summary.csv"
  done
done
cat "$OUT/summary.csv"
