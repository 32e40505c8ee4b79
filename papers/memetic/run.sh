#!/bin/sh
# Memetic evolution against the plain GA at equal numbers of simulations, under the
# evaluation protocol (docs/simulation.md: servo limits, settling, K = 4 perturbed trials,
# the exact solver), judged on held-out trials.
#
#   papers/memetic/run.sh [SEED ...]            default seeds 1 2 3 4 5
#   ADAM=build/adam OUT=papers/memetic/results_protocol THREADS=2 papers/memetic/run.sh 1 2
#   METHODS="ga memetic sbplx" TASKS=quad papers/memetic/run.sh     also LN_SBPLX; one task
#
# Two tasks, each run by the plain GA and by the GA with `--refine GN_DIRECT_L
# --refine-evals 50 --refine-every 10` (the best robot not refined before gets 50
# evaluations of refinement every 10 generations; optionally LN_SBPLX, method `sbplx`):
#   cogen   co-evolution from random robots (the demo's settings: population 60)
#   quad    the seed's quadruped with frozen structure, phases only (--from --evolve phase)
# The plain GA runs GA_GENS generations (default 45), the memetic ones MEM_GENS (default 30),
# which gives the plain GA at least as many evaluations. Every evaluation is K = 4
# simulations for every method, refinement included. summary.py compares, at the smallest of
# the final evaluation counts of a task and seed, the training best and its held-out median
# (log.csv's `best_held_out`: 8 trials it was not selected on), and tests the held-out
# medians of the methods (exact two-sided Mann-Whitney U). A finished run folder is skipped,
# so an interrupted script continues.
set -eu
cd "$(dirname "$0")/../.."
ADAM=${ADAM:-build/adam}
OUT=${OUT:-papers/memetic/results_protocol}
THREADS=${THREADS:-2}
POP=${POP:-60}
GA_GENS=${GA_GENS:-45}
MEM_GENS=${MEM_GENS:-30}
SEEDS=${*:-1 2 3 4 5}
METHODS=${METHODS:-ga memetic}
TASKS=${TASKS:-quad cogen}
MEMETIC="--refine GN_DIRECT_L --refine-evals 50 --refine-every 10"
SBPLX="--refine LN_SBPLX --refine-evals 50 --refine-every 10"
QUAD="--from data/quadruped.adam --evolve phase"

mkdir -p "$OUT"
run() {  # run DIR GENERATIONS ARGS...
  dir=$1 gen=$2
  shift 2
  if [ -f "$dir/fidelity.json" ] && [ -f "$dir/wall_time.txt" ]; then return 0; fi
  start=$(date +%s.%N)
  # shellcheck disable=SC2068
  "$ADAM" evolve --pop "$POP" --generations "$gen" --threads "$THREADS" --out "$dir" --force --quiet --no-report $@
  end=$(date +%s.%N)
  echo "$start $end" | awk '{printf "%.1f\n", $2 - $1}' > "$dir/wall_time.txt"
  rm -rf "$dir/checkpoint.json" "$dir/population"   # only needed to resume / large
}
for t in $TASKS; do
  for s in $SEEDS; do
    case $t in
      cogen) extra="" ;;
      quad) extra=$QUAD ;;
      *) echo "run.sh: unknown task $t (expected cogen, quad)" >&2; exit 2 ;;
    esac
    for m in $METHODS; do
      case $m in
        # shellcheck disable=SC2086
        ga) run "$OUT/${t}_ga_seed$s" "$GA_GENS" --seed "$s" $extra ;;
        # shellcheck disable=SC2086
        memetic) run "$OUT/${t}_memetic_seed$s" "$MEM_GENS" --seed "$s" $extra $MEMETIC ;;
        # shellcheck disable=SC2086
        sbplx) run "$OUT/${t}_sbplx_seed$s" "$MEM_GENS" --seed "$s" $extra $SBPLX ;;
        *) echo "run.sh: unknown method $m (expected ga, memetic, sbplx)" >&2; exit 2 ;;
      esac
    done
  done
done
python3 papers/memetic/summary.py "$OUT"
