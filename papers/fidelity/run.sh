#!/bin/sh
# The convergence study behind the simulation defaults (docs/simulation.md, "Convergence
# study"), and the old champions under the old and the new physics.
#
#   papers/fidelity/run.sh            # prints the study table to papers/fidelity/results/study.txt
#   STUDY=build/benchmarks/adam_fidelity_study ADAM=build/adam papers/fidelity/run.sh
set -eu
cd "$(dirname "$0")/../.."
STUDY=${STUDY:-build/benchmarks/adam_fidelity_study}
ADAM=${ADAM:-build/adam}
OUT=${OUT:-papers/fidelity/results}
mkdir -p "$OUT"
R="data/worm.adam data/snake.adam data/quadruped.adam data/evolved.adam
   papers/fidelity/robots/legacy_evolution_seed1.adam
   papers/fidelity/robots/quick_seed11.adam papers/fidelity/robots/quick_seed13.adam
   papers/fidelity/robots/quick_quad_tuned.adam
   papers/fidelity/robots/exact_cap_seed11.adam papers/fidelity/robots/exact_cap_seed12.adam
   papers/fidelity/robots/exact_cap_quad_tuned.adam"
# shellcheck disable=SC2086
"$STUDY" --random 4 --seed 11 --threads 2 \
  --config "exact_cap:cmcv=0.1" --config "default" \
  --config "quick005:exact=0,dt=0.005,cmcv=0.1" --config "quick01:exact=0,cmcv=0.1" $R > "$OUT/study.txt"
# The old champion, old physics against the protocol.
"$ADAM" fidelity --legacy-physics papers/fidelity/robots/legacy_evolution_seed1.adam > "$OUT/legacy_seed1_old_physics.txt" || true
"$ADAM" fidelity papers/fidelity/robots/legacy_evolution_seed1.adam > "$OUT/legacy_seed1_protocol.txt" || true
grep SUMMARY "$OUT/study.txt"
