#!/usr/bin/env bash
# Command-line behaviour of `adam`: exit codes, messages with file:line:column, --help on
# every subcommand, the seed's aliases, fmt -i rewriting atomically and only when needed.
# usage: cli_test.sh ADAM DATA_DIR
set -u
ADAM=$1
DATA=$2
# check, check_in, contains, lacks
. "$(dirname "$0")/assert.sh"


check "no arguments" 2 "$ADAM"
check "help" 0 "$ADAM" --help
contains "help lists check" "$T/out" "check"
for sub in check fmt; do
  check "$sub --help" 0 "$ADAM" "$sub" --help
  contains "$sub --help usage" "$T/out" "FILE"
done
check "unknown command" 2 "$ADAM" fly
contains "unknown command message" "$T/err" "unknown command 'fly'"
check "missing file argument" 2 "$ADAM" check
check "unknown option" 2 "$ADAM" check "$DATA/worm.adam" --frobnicate

check "check quadruped" 0 "$ADAM" check "$DATA/quadruped.adam"
contains "check counts modules" "$T/out" "14 modules"
check "check --json" 0 "$ADAM" check --json "$DATA/quadruped.adam"
contains "json modules" "$T/out" '"modules": 14'
contains "json cubes" "$T/out" '"cubes"'
printf 'STRUCTURE\n  Ha\n    P1(Hc)\n    P5(Hb)\nPARAMETERS\n  Hb.initAngle(-90)\n' >"$T/folded.adam"
check "intersecting robot exits 1" 1 "$ADAM" check "$T/folded.adam"
contains "names the modules" "$T/out" "modules 'Hc' and 'Hb' intersect"
contains "error has the place" "$T/err" "folded.adam:4:8: modules 'Hc' and 'Hb' intersect"
check "intersecting robot --json exits 1" 1 "$ADAM" check --json "$T/folded.adam"
contains "json valid false" "$T/out" '"valid": false'
check "check --sweep" 0 "$ADAM" check --sweep "$DATA/quadruped.adam"
contains "sweep reports" "$T/out" "hinge sweep: 8 jointed hinges"
check "seed alias -open" 0 "$ADAM" -open "$DATA/worm.adam"

printf 'STRUCTURE Ha\nPARAMETERS H.soft(true, 10, 1) Ha.soft(false)\n' >"$T/bad.adam"
check "parse error exits 2" 2 "$ADAM" check "$T/bad.adam"
contains "parse error location" "$T/err" "bad.adam:2:45: expected ',' found ')'"
check "seed -debug trace" 2 "$ADAM" -open "$T/bad.adam" -debug
contains "trace shows progress" "$T/err" "Ha . soft ( false --> "
check "missing file" 2 "$ADAM" check "$T/nope.adam"
contains "missing file message" "$T/err" "nope.adam: cannot open the file"
check "directory as file" 2 "$ADAM" check "$T"

# fmt: prints canonical text; -i rewrites only what changed, atomically, keeping comments.
printf '// keep me\nSTRUCTURE Ha   P5( Hb )\n PARAMETERS Hb.initAngle( 30 )' >"$T/messy.adam"
check "fmt prints" 0 "$ADAM" fmt "$T/messy.adam"
cp "$T/out" "$T/expected.adam"
contains "fmt keeps comment" "$T/out" "// keep me"
check "fmt --check on messy" 1 "$ADAM" fmt --check "$T/messy.adam"
check "fmt -i" 0 "$ADAM" fmt -i "$T/messy.adam"
if cmp -s "$T/messy.adam" "$T/expected.adam"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL fmt -i content"; fi
check "fmt --check after -i" 0 "$ADAM" fmt --check "$T/messy.adam"
check "fmt is a fixed point" 0 "$ADAM" fmt "$T/messy.adam"
if cmp -s "$T/out" "$T/expected.adam"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL fmt fixed point"; fi
cp "$T/bad.adam" "$T/bad_copy.adam"
check "fmt -i on a bad file fails" 2 "$ADAM" fmt -i "$T/bad.adam"
if cmp -s "$T/bad.adam" "$T/bad_copy.adam"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL fmt -i touched a bad file"; fi
if ls -a "$T" | grep -q 'adam-fmt.tmp'; then fail=$((fail + 1)); echo "FAIL temporary file left behind"; else pass=$((pass + 1)); fi
check "fmt --expand" 0 "$ADAM" fmt --expand "$DATA/quadruped.adam"
contains "expanded names" "$T/out" "H_leg__leg4"

for f in "$DATA"/*.adam; do
  check "fmt --check $(basename "$f")" 0 "$ADAM" fmt --check "$f"
done

# Memetic evolution: --refine-* without --refine is a usage error; a short memetic run
# writes refine.csv and its best robot reproduces with the printed command.
check "refine options need --refine" 2 "$ADAM" evolve --refine-evals 5 --generations 1 --quiet
contains "refine options message" "$T/err" "--refine-evals needs --refine ALGO"
check "unknown refine algorithm" 2 "$ADAM" evolve --refine FOO --generations 1 --quiet
contains "unknown refine algorithm message" "$T/err" "got 'FOO'"
check "memetic evolve" 0 "$ADAM" evolve --from "$DATA/quadruped.adam" --evolve phase --pop 4 --generations 2 \
  --time 2 --refine LN_SBPLX --refine-evals 6 --refine-every 1 --out "$T/memetic" --quiet --no-report
contains "refine.csv rows" "$T/memetic/refine.csv" "1,1,"

# Gene ranges from the command line: recorded in settings.json; out-of-range refused.
check "evolve --range" 0 "$ADAM" evolve --range fmax=0:50 --range amplitude=10:20 --pop 4 --generations 1 --time 1 \
  --out "$T/ranges" --quiet --no-report
contains "range recorded" "$T/ranges/settings.json" '"fmax": ['
check "evolve --range outside the script" 2 "$ADAM" evolve --range fmax=0:20000 --generations 1 --quiet
contains "range message" "$T/err" "inside the script's range [0, 10000]"

# Directed task and noise (docs/simulation.md "Targets", docs/controllers.md "Noise").
check "simulate --target" 0 "$ADAM" simulate "$DATA/cpg_worm.adam" --target 10 --time 2 --trials 2
contains "the fitness is progress" "$T/out" "(fitness progress towards the targets"
contains "the target is named" "$T/out" "target (trial 0)"
check "simulate --target --json" 0 "$ADAM" simulate --json "$DATA/cpg_worm.adam" --target 10 --time 2 --trials 1
contains "json says progress" "$T/out" '"fitness": "progress"'
contains "json has the target" "$T/out" '"target_m"'
check "simulate with noise" 0 "$ADAM" simulate "$DATA/cpg_worm.adam" --sensor-noise 0.05 --motor-noise 2 --time 2 --trials 1
check "negative target distance" 2 "$ADAM" simulate "$DATA/worm.adam" --target -1
check "target bearing out of range" 2 "$ADAM" simulate "$DATA/worm.adam" --target 5 --target-bearing 200
check "sensor noise out of range" 2 "$ADAM" simulate "$DATA/worm.adam" --sensor-noise 11
check "progress without a target" 2 "$ADAM" evolve --fitness progress --generations 1 --quiet
contains "progress message" "$T/err" "--fitness progress needs targets"
check "evolve --controller neural --target" 0 "$ADAM" evolve --controller neural --target 8 --pop 4 --generations 1 \
  --time 1 --trials 1 --out "$T/neural" --quiet
contains "the champion is neural" "$T/neural/best.adam" "CONTROLLER(neural)"
contains "the run scores progress" "$T/neural/settings.json" '"fitness": "progress"'
contains "the run records the controller" "$T/neural/settings.json" '"controller": "neural"'
check "evolve --controller with --from" 2 "$ADAM" evolve --controller cpg --from "$DATA/worm.adam" --generations 1 --quiet
contains "controller message" "$T/err" "names its own (CONTROLLER in its script)"
check "evolve --controller unknown" 2 "$ADAM" evolve --controller fuzzy --generations 1 --quiet
check "memetic refinement of weights" 0 "$ADAM" evolve --controller neural --refine LN_BOBYQA --refine-params weights \
  --refine-evals 4 --refine-top 1 --refine-every 1 --pop 4 --generations 1 --time 1 --trials 1 --out "$T/memetic_weights" --quiet
contains "the weights were refined" "$T/memetic_weights/refine.csv" "MAXEVAL_REACHED"

# Terrains (docs/simulation.md, "Terrains").
for terrain in rough:0.2 steps:0.3; do
  for engine in ode mujoco; do
    check "simulate --terrain $terrain --engine $engine" 0 "$ADAM" simulate "$DATA/worm.adam" --terrain $terrain \
      --engine $engine --time 2 --trials 2
  done
done
check "unknown terrain" 2 "$ADAM" simulate "$DATA/worm.adam" --terrain hills:1
contains "terrain message" "$T/err" "expected flat, rough:HEIGHT or steps:HEIGHT, got 'hills:1'"
check "terrain without a height" 2 "$ADAM" simulate "$DATA/worm.adam" --terrain rough:
check "evolve on a terrain" 0 "$ADAM" evolve --terrain rough:0.2 --pop 4 --generations 1 --time 1 --trials 1 \
  --out "$T/rough" --quiet
contains "the run records the terrain" "$T/rough/settings.json" '"terrain": "rough:0.2"'
# The champion's reproduce line names every option simulate has, so it gives the fitness again.
check "evolve, directed on rough ground" 0 "$ADAM" evolve --controller neural --target 8 --terrain rough:0.2 --motor-noise 1 \
  --trials 2 --pop 4 --generations 1 --time 1 --out "$T/repro" --quiet --no-report
REPRO=$(grep '^// reproduce: ' "$T/repro/best.adam" | sed 's|^// reproduce: adam ||; s|FILE|'"$T/repro/best.adam"'|')
contains "the reproduce line names the new options" "$T/repro/best.adam" "--trials 2 --motor-noise 1 --target 8 --terrain rough:0.2"
WANT=$(sed -n 's|^// fitness (progress) \([^ ]*\) m.*|\1|p' "$T/repro/best.adam")
# shellcheck disable=SC2086
check "the reproduce line runs" 0 "$ADAM" $REPRO --json
contains "it reproduces the fitness" "$T/out" "\"score_m\": $WANT,"

# Each controller kind in a script written by hand (comments, odd spacing, genes off their
# defaults): it parses, fmt is a fixed point, and the formatted script simulates exactly as
# the hand-written one in ODE (issue 17's round trip), with a target and sensor noise so the
# CTRNN's target inputs and the noise draws are part of what must agree.
printf '// sine, said in so many words\nCONTROLLER( sine )\nSTRUCTURE Ha  Hb   Hc\nPARAMETERS H.powered( true,45,45,100,30,0.5,0 ) Hc.powered(true,45,45,100,30,0.5,120)\n' \
  >"$T/hand_sine.adam"
printf '// a CPG by hand\nCONTROLLER(cpg) STRUCTURE Ha Hb Hc\nPARAMETERS\n   H.powered(true,45,45,100,30,0.5,0)\n Hb.cpg( 2.5 , 45,0.3 )  Hc.cpg(1, -90, 0) // coupled\n' \
  >"$T/hand_cpg.adam"
printf '// a CTRNN by hand\nCONTROLLER(neural)\nSTRUCTURE Ha Hb Hc\nPARAMETERS H.powered(true,45,45,100,30,0.5,0)\n  H.neuron(0.05,0, 0,0,0,0,0,0,0,0,0,0,0,0,2,0)\n  Hc.neuron(0.2,-0.3, 1,0,0.5,0,0,0,0,0,0,0,1.5,-2,2,0.25)\n' \
  >"$T/hand_neural.adam"
for kind in sine cpg neural; do
  check "$kind by hand parses" 0 "$ADAM" check "$T/hand_$kind.adam"
  check "$kind by hand formats" 0 "$ADAM" fmt "$T/hand_$kind.adam"
  cp "$T/out" "$T/fmt_$kind.adam"
  contains "$kind keeps its controller" "$T/fmt_$kind.adam" "CONTROLLER($kind)"
  check "$kind: fmt is a fixed point" 0 "$ADAM" fmt --check "$T/fmt_$kind.adam"
  check "$kind by hand simulates" 0 "$ADAM" simulate "$T/hand_$kind.adam" --time 3 --target 5 --sensor-noise 0.05 --json
  grep -v '"file"\|"wall_time_s"' "$T/out" >"$T/sim_hand_$kind.json"
  check "$kind formatted simulates" 0 "$ADAM" simulate "$T/fmt_$kind.adam" --time 3 --target 5 --sensor-noise 0.05 --json
  grep -v '"file"\|"wall_time_s"' "$T/out" >"$T/sim_fmt_$kind.json"
  ok "$kind simulates the same after the round trip" cmp -s "$T/sim_hand_$kind.json" "$T/sim_fmt_$kind.json"
done
lacks "the CPG's genes are kept" "$T/fmt_cpg.adam" "Hb.cpg(0, 0, 0)"
contains "the CTRNN's weights are kept" "$T/fmt_neural.adam" "1.5, -2, 2, 0.25)"

finish
