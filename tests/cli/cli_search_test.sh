#!/usr/bin/env bash
# adam evolve's search algorithms (docs/quality-diversity.md): --algorithm, the budget
# --evals (never exceeded, by any algorithm), the archive's files and options, and the
# refusals of combinations that cannot work. Tiny runs: 1 s robots, one trial.
# usage: cli_search_test.sh ADAM DATA_DIR
set -u
ADAM=$(realpath "$1")
DATA=$(realpath "$2")
. "$(dirname "$0")/assert.sh"
cd "$T" || exit 1
FAST=(--time 1 --trials 1 --quiet --no-report)

for a in ga random map-elites afpo; do
  check "evolve --algorithm $a --evals 10" 0 "$ADAM" evolve --algorithm "$a" --evals 10 --pop 4 --seed 3 "${FAST[@]}" \
    --out "run-$a" --json
  contains "$a: the budget is spent exactly" "$T/out" '"evaluations": 10,'
  contains "$a: the summary names the algorithm" "$T/out" "\"algorithm\": \"$a\""
  ok "$a: evaluations.csv has a row per evaluation" test "$(($(wc -l <"run-$a/evaluations.csv") - 1))" -eq 10
  ok "$a: archive.csv and archive.json" test -f "run-$a/archive.csv" -a -f "run-$a/archive.json"
done
head -1 run-map-elites/archive.csv >"$T/h"
contains "archive.csv's columns" "$T/h" "cell,modules,limbs,fitness,held_out,evaluation,file"
contains "log.csv has the QD columns" run-ga/log.csv "best_held_out,qd_score,coverage,"
contains "archive.json has the held-out QD-score" run-map-elites/archive.json '"qd_score_held_out"'
contains "settings.json records the algorithm" run-afpo/settings.json '"algorithm": "afpo"'

check "a CVT archive over three features" 0 "$ADAM" evolve --algorithm map-elites --archive cvt --cells 20 \
  --features modules,limbs,symmetry --evals 8 --pop 4 "${FAST[@]}" --out cvt
head -1 cvt/archive.csv >"$T/h"
contains "cvt: a column per feature, and the robot's size" "$T/h" "cell,modules,limbs,symmetry,fitness,held_out,evaluation,file"
check "the same run again gives the same archive" 0 "$ADAM" evolve --algorithm map-elites --archive cvt --cells 20 \
  --features modules,limbs,symmetry --evals 8 --pop 4 "${FAST[@]}" --out cvt2
ok "cvt runs are reproducible" cmp -s cvt/archive.csv cvt2/archive.csv

check "map-elites with curiosity selection" 0 "$ADAM" evolve --algorithm map-elites --selection curiosity --evals 12 --pop 4 \
  --seed 3 "${FAST[@]}" --out curious
contains "settings.json records the selection" curious/settings.json '"selection": "curiosity"'
contains "the checkpoint keeps each elite's curiosity" curious/checkpoint.json '"curiosity"'
check "map-elites with rank selection" 0 "$ADAM" evolve --algorithm map-elites --selection rank --evals 12 --pop 4 \
  --seed 3 "${FAST[@]}" --out ranked
contains "settings.json records rank selection" ranked/settings.json '"selection": "rank"'
check "an unknown selection" 2 "$ADAM" evolve --algorithm map-elites --selection fittest "${FAST[@]}" --out sel
contains "unknown selection: names the choices" "$T/err" "curiosity"
contains "unknown selection: names rank" "$T/err" "rank"

# A finished budget is extended by --resume --evals; when the first budget ended with a whole
# generation (12 = 3 x 4), the longer run equals one made whole.
check "a budget of whole generations" 0 "$ADAM" evolve --algorithm map-elites --evals 12 --pop 4 --seed 3 "${FAST[@]}" --out part
check "resume with a larger budget" 0 "$ADAM" evolve --resume part --evals 22 --json --quiet --no-report
contains "resume --evals: the new budget is spent" "$T/out" '"evaluations": 22,'
check "the whole budget at once" 0 "$ADAM" evolve --algorithm map-elites --evals 22 --pop 4 --seed 3 "${FAST[@]}" --out whole
ok "extended budget = whole budget (archive)" cmp -s part/archive.csv whole/archive.csv
ok "extended budget = whole budget (evaluations)" cmp -s part/evaluations.csv whole/evaluations.csv
ok "curiosity selection changes the run" sh -c '! cmp -s curious/evaluations.csv whole/evaluations.csv'
ok "rank selection changes the run" sh -c '! cmp -s ranked/evaluations.csv whole/evaluations.csv'
check "resume of a spent budget" 0 "$ADAM" evolve --resume whole --quiet --no-report
contains "a spent budget says how to go on" "$T/err" "--evals) continues it"

check "unknown algorithm" 2 "$ADAM" evolve --algorithm hillclimb "${FAST[@]}"
contains "unknown algorithm: names the choices" "$T/err" "map-elites"
check "a budget below the population" 2 "$ADAM" evolve --evals 3 --pop 4 "${FAST[@]}" --out small
contains "budget below the population: says why" "$T/err" "expected at least the population (4), got 3"
ok "the refused run leaves no folder" test ! -e small
check "an unknown feature" 2 "$ADAM" evolve --features modules,legs "${FAST[@]}" --out f
contains "unknown feature: names the known ones" "$T/err" "expected one of modules, limbs"
check "--bins with a CVT archive" 2 "$ADAM" evolve --archive cvt --bins 4 "${FAST[@]}" --out b
check "--bins of the wrong count" 2 "$ADAM" evolve --features modules,limbs --bins 4 "${FAST[@]}" --out b2
contains "bins: one per feature" "$T/err" "expected one per feature (2), got 1"
check "refinement needs the GA" 2 "$ADAM" evolve --algorithm random --refine GN_DIRECT_L "${FAST[@]}" --out r
check "map-elites needs an evolving structure" 2 "$ADAM" evolve --algorithm map-elites --from "$DATA/worm.adam" \
  --evolve phase "${FAST[@]}" --out m
contains "map-elites and --evolve: says why" "$T/err" "expected an evolving structure"

finish
