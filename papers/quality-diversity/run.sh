#!/usr/bin/env bash
# Runs the study of papers/quality-diversity/README.md: each method of METHODS on each seed
# at an equal budget of evaluations, one `adam evolve` folder per run (OUT/METHOD/seedS).
# Resumable: a complete run (archive.json written) is skipped, an interrupted one resumed,
# so the same command continues a study stopped by Ctrl-C or a reboot. Niced. A complete
# run's checkpoint.json and population/ are deleted (KEEP=1 keeps them): they are 60 % of a
# run folder and only `--resume DIR --evals N`, extending a budget, needs them.
#
#   EVALS=1000 POP=60 SEEDS="101 102" METHODS="random ga map-elites" OUT=papers/quality-diversity/pilot \
#     papers/quality-diversity/run.sh [extra adam evolve options, e.g. --terrain rough:0.6]
#
# Methods: random, ga (the seed's GA: --mutate all --invalid random, the defaults before the
# pilot), ga-retry (--invalid retry alone), ga-mut05 (--mut 0.05 alone),
# ga-children (--mutate children --invalid retry: parents survive unmutated), ga-children-random
# (--mutate children alone), afpo (age-fitness Pareto),
# map-elites (grid over modules x limbs), map-elites-mut05 (--mut 0.05), map-elites-cx0 (mutation
# only), map-elites-curiosity (parents by curiosity), map-elites-rank (parents by fitness rank),
# map-elites-emitters (8 improvement emitters), map-elites-cvt (CVT, 5 features, 200 cells).
set -euo pipefail
ADAM="${ADAM:-build/adam}"
EVALS="${EVALS:-1000}"
POP="${POP:-60}"
SEEDS="${SEEDS:-101 102 103}"
METHODS="${METHODS:-random ga map-elites}"
OUT="${OUT:-papers/quality-diversity/results}"
THREADS="${THREADS:-2}"

options_of() {
  case "$1" in
    random) echo "--algorithm random" ;;
    ga) echo "--algorithm ga --mutate all --invalid random" ;;
    ga-retry) echo "--algorithm ga --mutate all --invalid retry" ;;
    ga-mut05) echo "--algorithm ga --mutate all --invalid random --mut 0.05" ;;
    ga-children) echo "--algorithm ga --mutate children --invalid retry" ;;
    ga-children-random) echo "--algorithm ga --mutate children --invalid random" ;;
    afpo) echo "--algorithm afpo" ;;
    map-elites) echo "--algorithm map-elites" ;;
    map-elites-mut05) echo "--algorithm map-elites --mut 0.05" ;;
    map-elites-cx0) echo "--algorithm map-elites --crossover-rate 0" ;;
    map-elites-curiosity) echo "--algorithm map-elites --selection curiosity" ;;
    map-elites-rank) echo "--algorithm map-elites --selection rank" ;;
    map-elites-emitters) echo "--algorithm map-elites --emitters 8" ;;
    map-elites-cvt) echo "--algorithm map-elites --archive cvt --cells 200 --features modules,limbs,powered,proportion,height" ;;
    *) echo "run.sh: unknown method '$1'" >&2; exit 2 ;;
  esac
}

for m in $METHODS; do options_of "$m" >/dev/null; done
for s in $SEEDS; do
  for m in $METHODS; do
    dir="$OUT/$m/seed$s"
    if [ -f "$dir/archive.json" ]; then continue; fi
    echo "== $m seed $s ($(date +%H:%M:%S))"
    if [ -f "$dir/settings.json" ]; then
      nice "$ADAM" evolve --resume "$dir" --threads "$THREADS" --quiet --no-report >/dev/null
    else
      mkdir -p "$OUT/$m"
      # shellcheck disable=SC2046
      nice "$ADAM" evolve $(options_of "$m") --evals "$EVALS" --pop "$POP" --seed "$s" --threads "$THREADS" \
        --out "$dir" --quiet --no-report "$@" >/dev/null
    fi
    if [ "${KEEP:-0}" != 1 ]; then rm -rf "$dir/checkpoint.json" "$dir/population"; fi
  done
done
echo "done: $OUT"
