#!/usr/bin/env bash
# adam bench suite's statistics (docs/suite.md): every method runs every seed (deterministic
# ones too: each seed draws its own trials); runs.csv keeps each run's held-out scores at
# 1, 2, 5, 10 evaluations; stats.csv has the issue's columns; optim/suite/suite_recompute.py
# recomputes every p-value and A12 of table.md and stats.csv from runs.csv with scipy (9
# seeds: the normal approximation, with ties from runs that never improve) and notices a
# changed one; each run's robot is kept and adam fidelity reproduces its held-out score;
# report.html has the fixed-budget and ECDF charts; a folder from before held-out scores is
# refused with the file named. (~15 s: 1 s robots, one trial.)
# usage: cli_suite_test.sh ADAM DATA_DIR PYTHON RECOMPUTE_SCRIPT
set -u
ADAM=$(realpath "$1")
DATA=$(realpath "$2")
PY=$3
RECOMPUTE=$(realpath "$4")
. "$(dirname "$0")/assert.sh"

if ! "$ADAM" bench suite --help >/dev/null 2>&1; then
  echo "this adam has no suite (adam bench suite --help fails): nothing to test"
  echo "0 passed, 0 failed"
  exit 0
fi
S="$T/suite"
check "suite: 2 tasks, 4 methods, 9 seeds" 0 "$ADAM" bench suite --data "$DATA" --tasks quad_phase,worm_phase \
  --methods random,pagmo_cmaes,LN_BOBYQA,GN_DIRECT_L --seeds 9 --evals 10 --time 1 --settle 0 --trials 1 --quiet --out "$S"
ok "runs.csv: every method ran every seed (4 x 2 x 9)" test "$(tail -n +2 "$S/runs.csv" | wc -l)" -eq 72
ok "runs.csv: a deterministic method ran 9 seeds" test "$(grep -c '^quad_phase,LN_BOBYQA,' "$S/runs.csv")" -eq 9
contains "runs.csv: the heldout column" "$S/runs.csv" "best_per_evaluation,heldout"
ok "runs.csv: held-out scores at 1, 2, 5 and 10 evaluations" \
  test "$(grep '^quad_phase,random,1,' "$S/runs.csv" | awk -F, '{print $8}' | sed 's/=[^;]*//g')" = "1;2;5;10"
ok "stats.csv: the columns" test "$(head -1 "$S/stats.csv" | cut -d, -f1-10)" = \
  "task,method,budget,n,median,ci_lo,ci_hi,p_vs_peer,p_holm,a12_vs_peer"
ok "stats.csv: a row per task, method and budget" test "$(tail -n +2 "$S/stats.csv" | wc -l)" -eq 8
check "scipy recomputes table.md and stats.csv from runs.csv" 0 "$PY" "$RECOMPUTE" "$S"
contains "recomputation: all agree" "$T/out" "8 rows recomputed from runs.csv with scipy: all agree"
# A changed p-value is noticed.
cp -r "$S" "$T/tampered"
awk -F'|' 'BEGIN{OFS="|"} /^\| LN_BOBYQA/ && !done {$7=" 0.5 "; done=1} {print}' "$S/table.md" >"$T/tampered/table.md"
check "a changed p-value in table.md is found" 1 "$PY" "$RECOMPUTE" "$T/tampered"
contains "the changed value is named" "$T/out" "LN_BOBYQA"
# Each run's final robot is kept, and adam fidelity's held-out median of it (same trials:
# trial seed k for run seed k) is the suite's held-out score at the budget.
ok "robots/: one robot per run" test "$(ls "$S/robots" | wc -l)" -eq 72
check "adam fidelity on a suite robot" 0 "$ADAM" fidelity "$S/robots/quad_phase_GN_DIRECT_L_3.adam" --time 1 --settle 0 \
  --protocol-trials 1 --trial-seed 3 --json
WANT=$(grep '^quad_phase,GN_DIRECT_L,3,' "$S/runs.csv" | awk -F, '{print $8}' | tr ';' '\n' | grep '^10=' | cut -d= -f2)
ok "fidelity's held-out median is the suite's held-out score" "$PY" -c "
import json, sys
got = json.load(open('$T/out'))['variants'][0]['median_m']
sys.exit(0 if abs(got - float('$WANT')) < 1e-9 else 1)"
contains "table.md: tests against the peer, Holm" "$S/table.md" "Holm p"
contains "table.md: the best NLopt method against CMA-ES" "$S/table.md" "Best NLopt method:"
for f in quad_phase_fixed_budget.svg worm_phase_fixed_budget.svg ecdf.svg quad_phase.svg; do
  ok "plot $f" test -s "$S/$f"
done
contains "report.html: the fixed-budget chart" "$S/report.html" "quad_phase: held-out score, fixed budget"
contains "report.html: the ECDF" "$S/report.html" "ECDF over tasks"
# --report-only rewrites the same numbers.
cp "$S/stats.csv" "$T/stats.before"
check "suite --report-only" 0 "$ADAM" bench suite --data "$DATA" --tasks quad_phase,worm_phase \
  --methods random,pagmo_cmaes,LN_BOBYQA,GN_DIRECT_L --seeds 9 --evals 10 --report-only --out "$S"
ok "--report-only: the same stats.csv" cmp -s "$S/stats.csv" "$T/stats.before"
# The report is the folder's: a command naming one task and one method (as --fidelity
# --tasks X does) still tables every task and method with runs, with the same numbers.
check "suite --report-only naming a subset" 0 "$ADAM" bench suite --data "$DATA" --tasks worm_phase \
  --methods random --seeds 9 --evals 10 --report-only --out "$S"
ok "a subset command keeps every row of stats.csv" cmp -s <(sort "$S/stats.csv") <(sort "$T/stats.before")
contains "a subset command keeps the other task's table" "$S/table.md" "## quad_phase ("
# A task with a run missing (an interrupted suite) is not tabled: named with its count, and
# the complete task's statistics stay what scipy recomputes.
cp -r "$S" "$T/partial"
grep -v '^worm_phase,random,9,' "$S/runs.csv" >"$T/partial/runs.csv"
check "suite --report-only with a run missing" 0 "$ADAM" bench suite --data "$DATA" --tasks quad_phase,worm_phase \
  --methods random,pagmo_cmaes,LN_BOBYQA,GN_DIRECT_L --seeds 9 --evals 10 --report-only --out "$T/partial"
contains "an incomplete task is named with its count" "$T/partial/table.md" "worm_phase (35 of 36 runs)"
ok "an incomplete task has no statistics" test "$(grep -c '^worm_phase,' "$T/partial/stats.csv")" -eq 0
ok "the complete task keeps its rows" test "$(grep -c '^quad_phase,' "$T/partial/stats.csv")" -eq 4
check "scipy recomputes the complete task" 0 "$PY" "$RECOMPUTE" "$T/partial"
# A folder recorded before a newer simulation option (control_hz here) continues while the
# option is at its default, and is refused when it is given another value.
/usr/bin/python3 - "$S/settings.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
del j["simulation"]["control_hz"]
open(sys.argv[1], "w").write(json.dumps(j, indent=2) + "\n")
PY
SUITE=("$ADAM" bench suite --data "$DATA" --tasks quad_phase,worm_phase --methods random,pagmo_cmaes,LN_BOBYQA,GN_DIRECT_L
       --seeds 9 --evals 10 --time 1 --settle 0 --trials 1 --quiet --out "$S")
check "an option newer than the folder, at its default, continues it" 0 "${SUITE[@]}"
check "the same option at another value is refused" 2 "${SUITE[@]}" --control-hz 25
contains "the refusal names the option" "$T/err" "--control-hz: recorded (none), given 25"
# A results folder of the old format (no heldout column) is refused, the file named.
mkdir -p "$T/old"
printf 'task,method,seed,start_fitness,wall_s,status,best_per_evaluation\nquad_phase,random,1,0,1,BUDGET,0;0\n' \
  >"$T/old/runs.csv"
check "a runs.csv without held-out scores is refused" 2 "$ADAM" bench suite --data "$DATA" --tasks quad_phase \
  --methods random --seeds 1 --evals 2 --time 1 --quiet --out "$T/old"
contains "refusal names the file and line" "$T/err" "$T/old/runs.csv:1:"
# Progress into a file (nohup): --progress writes a line per finished run; without it a
# non-terminal stderr gets none; --quiet and --progress together are refused.
check "suite --progress into a file" 0 "$ADAM" bench suite --data "$DATA" --tasks quad_phase --methods random \
  --seeds 2 --evals 2 --time 1 --settle 0 --trials 1 --progress --out "$T/progress"
ok "a line per finished run" test "$(grep -c '^suite: [12]/2 runs  last quad_phase/random/' "$T/err")" -eq 2
ok "no carriage return in a file" test "$(tr -cd '\r' <"$T/err" | wc -c)" -eq 0
check "suite without --progress into a file" 0 "$ADAM" bench suite --data "$DATA" --tasks quad_phase --methods random \
  --seeds 3 --evals 2 --time 1 --settle 0 --trials 1 --out "$T/progress"
ok "no progress line" test "$(grep -c '^suite:' "$T/err")" -eq 0
check "--quiet with --progress is refused" 2 "$ADAM" bench suite --quiet --progress --out "$T/progress"
# Closed-loop tasks (docs/suite.md): listed, run only when named, each in its environment; a
# directed run's robot keeps its controller and adam fidelity with the task's --target
# reproduces its held-out progress.
check "suite --list" 0 "$ADAM" bench suite --data "$DATA" --list
contains "the list names the closed-loop tasks" "$T/out" "directed_neural  ($DATA/neural_snake.adam, weights, --target 20"
contains "the list names the rough tasks" "$T/out" "rough_cpg  ($DATA/cpg_snake.adam, couplings,feedback, --terrain rough:0.6"
C="$T/closed"
check "suite: closed-loop tasks" 0 "$ADAM" bench suite --data "$DATA" --tasks directed_neural,directed_sine,rough_sine \
  --methods random --seeds 3 --evals 2 --time 1 --settle 0 --trials 1 --quiet --out "$C"
ok "closed-loop runs.csv: 3 tasks x 3 seeds" test "$(tail -n +2 "$C/runs.csv" | wc -l)" -eq 9
contains "table.md compares the controllers" "$C/table.md" "| directed | random | 2 | neural | 3 |"
ok "controllers.csv: one comparison (directed, neural against sine)" test "$(tail -n +2 "$C/controllers.csv" | wc -l)" -eq 1
check "scipy recomputes the controller comparison" 0 "$PY" "$RECOMPUTE" "$C"
contains "recomputation: controllers agree" "$T/out" "3 rows and 1 controller comparisons recomputed from runs.csv with scipy: all agree"
contains "the directed robot keeps its controller" "$C/robots/directed_neural_random_2.adam" "CONTROLLER(neural)"
check "adam fidelity on a directed robot" 0 "$ADAM" fidelity "$C/robots/directed_neural_random_2.adam" --time 1 --settle 0 \
  --protocol-trials 1 --trial-seed 2 --target 20 --json
WANT=$(grep '^directed_neural,random,2,' "$C/runs.csv" | awk -F, '{print $8}' | tr ';' '\n' | grep '^2=' | cut -d= -f2)
ok "fidelity's held-out progress is the suite's held-out score" "$PY" -c "
import json, sys
got = json.load(open('$T/out'))['variants'][0]['median_m']
sys.exit(0 if abs(got - float('$WANT')) < 1e-9 else 1)"
# --fidelity checks every final robot on its run's trials into fidelity.csv (resumable) and
# table.md; its held-out median is the suite's held-out score; other settings are refused.
FID=("$ADAM" bench suite --data "$DATA" --tasks directed_neural,directed_sine,rough_sine --methods random --seeds 3
     --evals 2 --time 1 --settle 0 --trials 1 --quiet --workers 2 --out "$C")
check "suite --fidelity" 0 "${FID[@]}" --fidelity
contains "--fidelity: the count" "$T/out" "9 robots checked"
ok "fidelity.csv: one line per run" test "$(tail -n +2 "$C/fidelity.csv" | wc -l)" -eq 9
ok "fidelity.csv: the columns" test "$(head -1 "$C/fidelity.csv")" = \
  "task,method,seed,trustworthy,score,heldout,dt2,dt4,other_engine,min_retention,reasons"
GOT=$(grep '^directed_neural,random,2,' "$C/fidelity.csv" | cut -d, -f6)
ok "fidelity.csv: the held-out median is the suite's held-out score" "$PY" -c "
import sys
sys.exit(0 if abs(float('$GOT') - float('$WANT')) < 1e-9 else 1)"
ok "fidelity.csv: dt/4 and the other engine are measured" test -n "$(grep '^rough_sine,random,1,' "$C/fidelity.csv" | cut -d, -f8-9 | tr -d ,)"
contains "fidelity.md: the table" "$C/fidelity.md" "# Fidelity of the final robots"
contains "fidelity.md: a row per task and method" "$C/fidelity.md" "| rough_sine | random | 3 |"
contains "table.md points at fidelity.md" "$C/table.md" "fidelity.md"
check "scipy still recomputes table.md after --fidelity" 0 "$PY" "$RECOMPUTE" "$C"
# papers/refinement/readme_tables.py (the README's tables) reads stats.csv and fidelity.csv.
TABLES="$(dirname "$RECOMPUTE")/../../papers/refinement/readme_tables.py"
check "readme_tables.py" 0 "$PY" "$TABLES" "$C" 2
contains "readme_tables.py: a task's table" "$T/out" "### rough_sine, 2 evaluations"
contains "readme_tables.py: the fidelity columns" "$T/out" "| trustworthy | dt/4 median | dt/4 A12 | dt/4 Holm p |"
# Its dt/4 test, on a folder made by hand: the peer's three robots keep 1, 2, 3 m at dt/4, the
# other method's 4, 5, 6 m: exact two-sided Mann-Whitney p = 2/20, A12 = 1, one test (Holm = p).
mkdir -p "$T/dt4"
printf 'task,method,budget,n,median,ci_lo,ci_hi,p_vs_peer,p_holm,a12_vs_peer,training_median\n' >"$T/dt4/stats.csv"
printf 'x,pagmo_cmaes,2,3,2,1,3,,,,2\nx,random,2,3,5,4,6,0.1,0.1,1,5\n' >>"$T/dt4/stats.csv"
printf 'task,method,seed,trustworthy,score,heldout,dt2,dt4,other_engine,min_retention,reasons\n' >"$T/dt4/fidelity.csv"
for s in 1 2 3; do
  printf 'x,pagmo_cmaes,%d,1,%d,%d,%d,%d,,1,\nx,random,%d,1,%d,%d,%d,%d,,1,\n' $s $s $s $s $s $s $((s + 3)) $((s + 3)) \
    $((s + 3)) $((s + 3)) >>"$T/dt4/fidelity.csv"
done
check "readme_tables.py: the dt/4 test" 0 "$PY" "$TABLES" "$T/dt4" 2
contains "readme_tables.py: dt/4 A12 and Holm p" "$T/out" "| 3/3 | 5.00 m | 1.00 | 0.1 |"
# papers/closed-loop/champions.py: each task's best run checked in both engines, with the
# suite's recorded physics (it refuses a check whose protocol differs from settings.json).
CHAMPIONS="$(dirname "$RECOMPUTE")/../../papers/closed-loop/champions.py"
"$PY" "$CHAMPIONS" "$ADAM" "$C" >"$T/out" 2>"$T/err"
ok "champions.py ran (0: all pass, 1: one fails)" test $? -le 1
contains "champions.md: a row per task" "$C/champions.md" "| rough_sine | random seed "
ok "champions.csv: three champions" test "$(tail -n +2 "$C/champions.csv" | wc -l)" -eq 3
ok "champions.csv: the ODE held-out median is the suite's" "$PY" -c "
import csv, sys
rows = {r['task']: r for r in csv.DictReader(open('$C/champions.csv'))}
r = rows['directed_neural']
sys.exit(0 if abs(float(r['ode_heldout']) - float(r['heldout'])) < 1e-9 else 1)"
# A task still running has no champion: it is named, the complete ones are checked.
cp -r "$C" "$T/cinc"
grep -v '^rough_sine,random,3,' "$C/runs.csv" >"$T/cinc/runs.csv"
"$PY" "$CHAMPIONS" "$ADAM" "$T/cinc" >"$T/out" 2>"$T/err"
ok "champions.py on a folder with a task running" test $? -le 1
contains "champions.md: the incomplete task named" "$T/cinc/champions.md" "Not checked (incomplete): rough_sine (2 of 3 runs)"
ok "champions.csv: the two complete tasks" test "$(tail -n +2 "$T/cinc/champions.csv" | wc -l)" -eq 2
# papers/refinement/default_choice.py (optimize's default) compares two methods task by task.
CHOICE="$(dirname "$RECOMPUTE")/../../papers/refinement/default_choice.py"
check "default_choice.py" 0 "$PY" "$CHOICE" "$S" GN_DIRECT_L LN_BOBYQA 10
contains "default_choice.py: quad_phase compared" "$T/out" "| quad_phase | 9 |"
contains "default_choice.py: worm_phase compared" "$T/out" "| worm_phase | 9 |"
check "suite --fidelity again checks nothing" 0 "${FID[@]}" --fidelity
contains "--fidelity again: none" "$T/out" "0 robots checked"
# A line cut by a kill is checked again.
{ head -n -1 "$C/fidelity.csv"; tail -n 1 "$C/fidelity.csv" | cut -c1-30 | tr -d '\n'; } >"$T/cut"
cp "$T/cut" "$C/fidelity.csv"
check "suite --fidelity after a cut line" 0 "${FID[@]}" --fidelity
contains "--fidelity after a cut line: that run again" "$T/out" "1 robot checked"
ok "fidelity.csv: the cut line and the new one are apart" test "$(tail -n +2 "$C/fidelity.csv" | grep -c ',')" -eq 10
check "--fidelity with other settings is refused" 2 "${FID[@]}" --fidelity --max-torque 100
contains "the fidelity refusal names the option" "$T/err" "--max-torque: recorded 200"
finish
