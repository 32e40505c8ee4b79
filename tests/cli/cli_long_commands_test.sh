#!/usr/bin/env bash
# The long commands of docs/cli.md (issue 14): evolve, optimize and bench suite stop within
# a second or two of SIGINT/SIGTERM, keep what is finished, exit 130 and say how to
# continue; runs without --out go to a new folder under runs/ (never into the source tree);
# --resume of a finished run or of a folder without a checkpoint says so; the summaries
# round what people read and name units; simulate --record refuses overwrites and foreign
# extensions; the convention's aliases (init_angle, --workers, --budget) are accepted.
# Kept short: robots of 1 s, one trial, tiny populations.
# usage: cli_long_commands_test.sh ADAM DATA_DIR
set -u
ADAM=$(realpath "$1")
DATA=$(realpath "$2")
# check, check_in, contains, lacks, ok
. "$(dirname "$0")/assert.sh"
cd "$T" || exit 1
FAST=(--time 1 --trials 1)

# interrupt NAME SIGNAL WAIT_FOR_FILE COMMAND...: starts COMMAND (stdout $T/out, stderr
# $T/err), waits until WAIT_FOR_FILE has 2 more lines (at most 20 s; "-": 1 s), sends SIGNAL,
# and sets rc and took_ms (from the signal to the exit).
interrupt() {
  local name=$1 sig=$2 file=$3
  shift 3
  local want=2
  [ -f "$file" ] && want=$(($(wc -l <"$file") + 2))
  "$@" >"$T/out" 2>"$T/err" &
  local pid=$! i=0
  [ "$file" = "-" ] && sleep 1
  while [ "$file" != "-" ] && [ "$i" -lt 400 ] && kill -0 "$pid" 2>/dev/null; do
    [ -f "$file" ] && [ "$(wc -l <"$file")" -ge "$want" ] && break
    sleep 0.05
    i=$((i + 1))
  done
  local t0
  t0=$(date +%s%N)
  kill "-$sig" "$pid" 2>/dev/null
  wait "$pid"
  rc=$?
  took_ms=$((($(date +%s%N) - t0) / 1000000))
  if [ "$rc" -eq 130 ]; then pass=$((pass + 1)); else
    fail=$((fail + 1))
    echo "FAIL $name: exit $rc, expected 130"
    sed 's/^/  | /' "$T/out" "$T/err" | head -20
  fi
  if [ "$took_ms" -le 3000 ]; then pass=$((pass + 1)); else
    fail=$((fail + 1))
    echo "FAIL $name: took $took_ms ms to stop after SIG$sig"
  fi
}

# evolve without --out: a new folder under runs/, said on stderr; the summary rounds and
# names the unit, gives the held-out median and the README's --record best.html.
check "evolve without --out" 0 "$ADAM" evolve --pop 4 --generations 1 "${FAST[@]}" --quiet --no-report
contains "evolve says where the run goes" "$T/err" "no --out given; the run goes to runs/evolve-"
RUN=$(ls -d runs/evolve-* 2>/dev/null | head -1)
ok "evolve made runs/evolve-*" test -n "$RUN" -a -f "$RUN/checkpoint.json"
ok "best fitness rounded, with its unit and fitness" grep -qE '^best fitness [0-9.e+-]{1,10} m \(distance, generation [0-9]+, [0-9]+ evaluations, ' "$T/out"
contains "held-out median" "$T/out" "held-out median "
contains "record hint" "$T/out" "--record best.html"
lacks "no run.json hint" "$T/out" "run.json"

# --resume of a finished run: nothing runs, settings.json keeps its generations, and the
# message says that a larger --generations continues it.
cp "$RUN/settings.json" "$T/settings.before"
check "resume a finished run" 0 "$ADAM" evolve --resume "$RUN" --quiet --no-report
contains "finished: generations and evaluations" "$T/err" "is complete: it ran 1 generation and "
contains "finished: larger --generations" "$T/err" "nothing to do. A larger --generations (or, for a run with a budget, --evals) continues it"
check "resume with fewer generations" 0 "$ADAM" evolve --resume "$RUN" --generations 0 --quiet --no-report
contains "fewer generations: said" "$T/err" "(--generations 0 is not above that)"
ok "settings.json not lowered" cmp -s "$RUN/settings.json" "$T/settings.before"
check "resume --json" 0 "$ADAM" evolve --resume "$RUN" --generations 2 --quiet --no-report --json
if command -v python3 >/dev/null; then
  ok "evolve --json is one JSON object" python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["generations"] == 2 and d["score_unit"] == "m" and "best_score_m" in d and "best_fitness" not in d' "$T/out"
fi
# A folder without a checkpoint: said, then the run starts again from generation 0.
rm "$RUN/checkpoint.json"
check "resume without a checkpoint" 0 "$ADAM" evolve --resume "$RUN" --quiet --no-report
contains "no checkpoint: said" "$T/err" "has no checkpoint"

# SIGINT and SIGTERM of evolve: exit 130, the checkpoint kept, how to continue.
interrupt "evolve SIGINT" INT "$T/ev/log.csv" "$ADAM" evolve --pop 20 --generations 100000 "${FAST[@]}" --quiet --no-report --out "$T/ev"
contains "evolve SIGINT: how to continue" "$T/err" "continue with: adam evolve --resume $T/ev"
ok "evolve SIGINT: checkpoint kept" test -f "$T/ev/checkpoint.json"
interrupt "evolve --resume SIGTERM" TERM "$T/ev/log.csv" "$ADAM" evolve --resume "$T/ev" --quiet --no-report
contains "evolve SIGTERM: how to continue" "$T/err" "continue with: adam evolve --resume $T/ev"

# bench suite with a huge budget: stops at once, removes .lock, keeps runs.csv, says how to
# continue; without --out it writes under runs/.
# (Every build has the suite, the sanitizer build too.)
if "$ADAM" bench suite --help >/dev/null 2>&1; then
interrupt "suite SIGINT" INT - "$ADAM" bench suite --data "$DATA" --budget 100000 --tasks quad_phase \
  --methods random,pagmo_cmaes --seeds 1 --time 1 --quiet
SUITE=$(ls -d runs/suite-* 2>/dev/null | head -1)
ok "suite without --out: runs/suite-*" test -n "$SUITE" -a -f "$SUITE/runs.csv"
ok "suite SIGINT: .lock removed" test ! -e "$SUITE/.lock"
contains "suite SIGINT: how to continue" "$T/err" "continue with: adam bench suite"
contains "suite SIGINT: the same --out" "$T/err" "--out $SUITE"
interrupt "suite SIGTERM (--workers, ga)" TERM - "$ADAM" bench suite --data "$DATA" --evals 100000 \
  --tasks quad_phase --methods ga,LN_BOBYQA --seeds 1 --time 1 --workers 2 --quiet --out "$T/s2"
ok "suite SIGTERM: .lock removed" test ! -e "$T/s2/.lock"
check "suite --report-only needs --out" 2 "$ADAM" bench suite --report-only
# The shared simulation options: recorded in settings.json; run seed k uses trial seed S + k - 1
# (seed 2 of --trial-seed 5 scores as seed 1 of --trial-seed 6); a suite continued with
# other physics is refused before it runs anything; a folder from before settings.json is
# continued with a warning.
SOPT=(--data "$DATA" --tasks worm_phase --methods random --evals 2 --time 1 --settle 0 --quiet --seeds)
check "suite --trials 2 --trial-seed 5" 0 "$ADAM" bench suite "${SOPT[@]}" 2 --trials 2 --trial-seed 5 --out "$T/st"
contains "suite settings: --trials" "$T/st/settings.json" '"trials": 2'
contains "suite settings: --trial-seed" "$T/st/settings.json" '"trial_seed": 5'
contains "suite settings: --settle" "$T/st/settings.json" '"settle_s": 0.0'
contains "suite settings: the trial seeds' rule" "$T/st/settings.json" "trial seed trial_seed + k - 1"
check "suite --trial-seed 6, one seed" 0 "$ADAM" bench suite "${SOPT[@]}" 1 --trials 2 --trial-seed 6 --out "$T/st6"
ok "suite: seed 2 of S = 5 draws the trials of seed 1 of S = 6" \
  test "$(grep ',random,2,' "$T/st/runs.csv" | cut -d, -f4)" = "$(grep ',random,1,' "$T/st6/runs.csv" | cut -d, -f4)"
ok "suite: seeds 1 and 2 draw other trials" \
  test "$(grep ',random,1,' "$T/st/runs.csv" | cut -d, -f4)" != "$(grep ',random,2,' "$T/st/runs.csv" | cut -d, -f4)"
cp "$T/st/runs.csv" "$T/st.runs.before"
check "suite continued with other --trials" 2 "$ADAM" bench suite "${SOPT[@]}" 2 --trials 3 --trial-seed 5 --out "$T/st"
contains "other physics: the option named" "$T/err" "--trials: recorded 2, given 3"
check "suite continued with other --dt and --quick" 2 "$ADAM" bench suite "${SOPT[@]}" 2 --trials 2 --trial-seed 5 --dt 0.005 \
  --quick --out "$T/st"
contains "other physics: --dt named" "$T/err" "--dt: recorded 0.01, given 0.005"
ok "other physics: runs.csv untouched" cmp -s "$T/st/runs.csv" "$T/st.runs.before"
check "suite continued with the same options" 0 "$ADAM" bench suite "${SOPT[@]}" 2 --trials 2 --trial-seed 5 --out "$T/st"
contains "same options: nothing to run" "$T/out" "0 runs done"
rm "$T/st/settings.json"
check "suite from before settings.json" 0 "$ADAM" bench suite "${SOPT[@]}" 2 --trials 2 --trial-seed 5 --out "$T/st"
contains "no settings.json: warned" "$T/err" "has runs but no settings.json"
ok "no settings.json: recorded now" test -f "$T/st/settings.json"
check "suite --trials 0" 2 "$ADAM" bench suite "${SOPT[@]}" 2 --trials 0 --out "$T/st0"
ok "suite --trials 0: nothing written" test ! -e "$T/st0"
fi

# optimize --threads (--workers): the restarts in parallel, or the trials of each evaluation
# when there are fewer restarts than threads; the result is the one of --threads 1, bit for bit.
# GN_CRS2_LM draws from NLopt's generator, which must be per thread.
OPT=("$DATA/quadruped.adam" --params phase --algorithm GN_CRS2_LM --evals 6 --time 1 --settle 0 --quiet --trials)
check "optimize --restarts 3 --threads 1" 0 "$ADAM" optimize "${OPT[@]}" 2 --restarts 3 --threads 1 --out "$T/r1.adam" \
  --trace "$T/r1.csv"
check "optimize --restarts 3 --threads 3" 0 "$ADAM" optimize "${OPT[@]}" 2 --restarts 3 --threads 3 --out "$T/r3.adam" \
  --trace "$T/r3.csv"
ok "restarts in threads: the same robot" cmp -s "$T/r1.adam" "$T/r3.adam"
ok "restarts in threads: the same trace" cmp -s "$T/r1.csv" "$T/r3.csv"
check "optimize --trials 3 --threads 1" 0 "$ADAM" optimize "${OPT[@]}" 3 --threads 1 --out "$T/k1.adam" \
  --trace "$T/k1.csv"
check "optimize --trials 3 --workers 3" 0 "$ADAM" optimize "${OPT[@]}" 3 --workers 3 --out "$T/k3.adam" \
  --trace "$T/k3.csv" --json
ok "trials in threads: the same robot" cmp -s "$T/k1.adam" "$T/k3.adam"
ok "trials in threads: the same trace" cmp -s "$T/k1.csv" "$T/k3.csv"
contains "optimize --json: threads" "$T/out" '"threads": 3'
# The default algorithm (GN_CRS2_LM, docs/refinement.md) draws random numbers: the default
# seed makes two runs one, another seed another run, and the summary and --json name both.
DEF=("$DATA/quadruped.adam" --params phase --evals 8 --time 1 --settle 0 --trials 1 --quiet)
check "optimize's default" 0 "$ADAM" optimize "${DEF[@]}" --out "$T/d1.adam" --trace "$T/d1.csv" --json
contains "optimize's default: named" "$T/err" "GN_CRS2_LM (seed 1) tuned"
contains "optimize --json: the algorithm" "$T/out" '"algorithm": "GN_CRS2_LM"'
contains "optimize --json: the seed" "$T/out" '"seed": 1'
check "optimize's default again" 0 "$ADAM" optimize "${DEF[@]}" --out "$T/d2.adam" --trace "$T/d2.csv"
ok "optimize's default: the same trace twice" cmp -s "$T/d1.csv" "$T/d2.csv"
check "optimize's default, --seed 2" 0 "$ADAM" optimize "${DEF[@]}" --seed 2 --out "$T/d3.adam" --trace "$T/d3.csv"
ok "optimize --seed 2: another trace" test "$(cmp -s "$T/d1.csv" "$T/d3.csv"; echo $?)" -ne 0
check "optimize --threads -1" 2 "$ADAM" optimize "${OPT[@]}" 2 --threads -1
contains "optimize --threads -1: range" "$T/err" "--threads: -1 is out of range"

# optimize: SIGINT keeps the best so far in --out and exits 130; --time that cannot be run
# is refused with the options' names; init_angle is accepted; the trace's columns carry units.
interrupt "optimize SIGINT" INT - "$ADAM" optimize "$DATA/quadruped.adam" --params phase --evals 100000 \
  "${FAST[@]}" --quiet --out "$T/tuned.adam"
ok "optimize SIGINT: the best so far written" test -s "$T/tuned.adam"
contains "optimize SIGINT: what is kept" "$T/err" "interrupted after"
check "optimize --time 1e300" 2 "$ADAM" optimize "$DATA/quadruped.adam" --time 1e300 --evals 2
contains "optimize --time 1e300: options named" "$T/err" "--time / --dt: expected at most"
check "optimize init_angle" 0 "$ADAM" optimize "$DATA/quadruped.adam" --params init_angle,phase --evals 2 "${FAST[@]}" \
  --out "$T/ia.adam" --trace "$T/ia.csv" --quiet
contains "trace header with units" "$T/ia.csv" "evaluation,fitness_m,valid,best_m,H_leg__leg1.initAngle_deg"
contains "optimize rounds its summary" "$T/err" "in 2 evaluations (2 simulations)"
lacks "optimize: no 17 digits on stderr" "$T/err" "0000000000"
check "optimize initAngle alias" 0 "$ADAM" optimize "$DATA/quadruped.adam" --params initAngle --budget 1 "${FAST[@]}" --quiet
contains "optimize: 1 evaluation" "$T/err" "in 1 evaluation ("
check "optimize --json" 0 "$ADAM" optimize "$DATA/quadruped.adam" --params phase --evals 2 "${FAST[@]}" --quiet \
  --out "$T/j.adam" --json
if command -v python3 >/dev/null; then
  ok "optimize --json is one JSON object" python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["evaluations"] == 2' "$T/out"
fi
# --progress into a file (a log under nohup): a line per update, never carriage returns
# (adam/progress_line.hpp; the terminal's line is drawn over instead).
check "optimize --progress into a file" 0 "$ADAM" optimize "$DATA/quadruped.adam" --params phase --evals 3 \
  "${FAST[@]}" --settle 0 --progress --out "$T/p.adam"
ok "optimize: a line per evaluation" test "$(grep -c '^LN_\|^GN_' "$T/err")" -ge 3
ok "optimize: no carriage return in a file" test "$(tr -cd '\r' <"$T/err" | wc -c)" -eq 0
check "optimize --restarts --progress into a file" 0 "$ADAM" optimize "$DATA/quadruped.adam" --params phase \
  --algorithm GN_CRS2_LM --evals 6 "${FAST[@]}" --settle 0 --restarts 2 --threads 2 --progress --out "$T/pr.adam"
ok "optimize restarts: a line per evaluation" test "$(grep -c 'evaluations, [0-2]/2 restarts done' "$T/err")" -ge 12
ok "optimize restarts: no carriage return" test "$(tr -cd '\r' <"$T/err" | wc -c)" -eq 0
check "evolve --progress into a file" 0 "$ADAM" evolve --pop 4 --generations 2 "${FAST[@]}" --progress --no-report \
  --out "$T/pe"
ok "evolve: a line per generation" test "$(grep -c '^gen [0-2]/2  best' "$T/err")" -ge 2
ok "evolve: no carriage return" test "$(tr -cd '\r' <"$T/err" | wc -c)" -eq 0
check "evolve --refine-params init_angle" 0 "$ADAM" evolve --from "$DATA/quadruped.adam" --evolve phase --pop 4 \
  --generations 1 "${FAST[@]}" --refine LN_SBPLX --refine-evals 2 --refine-every 1 --refine-params init_angle,phase \
  --out "$T/mem" --quiet --no-report

# optimize validates the robot first: an intersecting robot is refused like adam check does.
printf 'STRUCTURE\n  Ha\n    P1(Hc)\n    P5(Hb)\nPARAMETERS\n  Hb.initAngle(-90)\n' >"$T/folded.adam"
check "optimize an intersecting robot" 1 "$ADAM" optimize "$T/folded.adam" --evals 2 "${FAST[@]}" --quiet
contains "optimize: intersecting as check says it" "$T/err" "folded.adam:4:8: modules 'Hc' and 'Hb' intersect"

# simulate --record: an existing file needs --force; only .json and .html are written.
check "simulate --record x.txt" 2 "$ADAM" simulate "$DATA/worm.adam" "${FAST[@]}" --record "$T/x.txt"
contains "--record extension message" "$T/err" "give a file name ending in one of them"
ok "--record x.txt wrote nothing" test ! -e "$T/x.txt"
: >"$T/old.html"
check "simulate --record existing" 2 "$ADAM" simulate "$DATA/worm.adam" "${FAST[@]}" --record "$T/old.html"
contains "--record refuses" "$T/err" "exists; give --force to overwrite it"
check "simulate --record --force" 0 "$ADAM" simulate "$DATA/worm.adam" "${FAST[@]}" --record "$T/old.html" --force
ok "--record --force wrote the page" test -s "$T/old.html"
check "simulate --record .json" 0 "$ADAM" simulate "$DATA/worm.adam" "${FAST[@]}" --record "$T/traj.json"

# view takes the shared simulation options (trial 0 of the protocol; --seed is --trial-seed).
check "view with the protocol's options" 0 "$ADAM" view "$DATA/worm.adam" "${FAST[@]}" --seed 3 --settle 0 -o "$T/v.html"
check "view --time 1e17" 2 "$ADAM" view "$DATA/worm.adam" --time 1e17 -o "$T/v2.html"

finish
