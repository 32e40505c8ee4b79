#!/usr/bin/env bash
# A robot file carries its protocol (issue 29, findings 3, 5 and 13): best.adam, the archive's
# elites and optimize's output record the fitness and every simulation option in a
# `// protocol:` line; `adam fidelity FILE` and `adam simulate FILE` score by it unless told
# otherwise and say so; evolve says when its champion failed the check, and the hint in
# best.adam reproduces the check exactly. Keys name their units (one score per evaluation),
# and evolve's progress line names its unit.
# Kept short: a population of 6, 2 generations, 1 s trials.
# usage: cli_protocol_test.sh ADAM DATA_DIR
set -u
ADAM=$(realpath "$1")
DATA=$(realpath "$2")
# check, check_in, contains, lacks, ok, json_ok, json_is
. "$(dirname "$0")/assert.sh"
cd "$T" || exit 1

# old_speed_keys SETTINGS_JSON: the speed keys renamed back to those of before they named
# their unit (rps), as a folder made then has them.
old_speed_keys() {
  python3 - "$1" <<'PY'
import json, sys
p = sys.argv[1]
d = json.load(open(p))
d["simulation"]["max_motor_speed_rps"] = d["simulation"].pop("max_motor_speed_rad_s")
d["simulation"]["max_angular_speed_rps"] = d["simulation"].pop("max_angular_speed_rad_s")
json.dump(d, open(p, "w"), indent=2)
PY
}

same_json() {  # same_json NAME FILE_A FILE_B PYTHON_EXPR_OF_d: the expression agrees on both files
  if python3 -c 'import json,sys
a = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2]))
f = lambda d: eval(sys.argv[3])
sys.exit(0 if f(a) == f(b) else 1)' "$2" "$3" "$4" 2>/dev/null; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    echo "FAIL $1: $4 differs between $(basename "$2") and $(basename "$3")"
  fi
}

# ---- finding 3: the champion's check can be reproduced ----------------------------------
# --dt 0.02 is above the convergence study's step: the check fails whatever the robot, so the
# champion is certainly NOT trustworthy. A target, rough ground, a neural controller and a
# fitness that is not the task's default: every part of the protocol that decides the score.
check "evolve, a champion that fails its check" 0 "$ADAM" evolve --pop 6 --generations 2 --time 1 --trials 2 --settle 0.2 \
  --dt 0.02 --target 5 --terrain rough:0.3 --controller neural --fitness distance --out run --no-report --progress --json
contains "evolve says so on stderr" "$T/err" "the champion FAILED its fidelity check (NOT trustworthy)"
contains "evolve names the reason" "$T/err" "dt 0.02 s is above 0.01 s"
contains "evolve gives the check's command" "$T/err" "the same check: adam fidelity run/best.adam"
json_is "evolve --json: the verdict" "$T/out" 'd["fidelity"]["trustworthy"] is False and d["fidelity"]["reasons"]'
json_is "evolve --json: the fitness" "$T/out" 'd["fitness"] == "distance" and d["score_unit"] == "m" and "best_score_m" in d'
# finding 13: the progress line names the unit.
ok "evolve's progress line names the unit" grep -qE 'best [-0-9.e+]+ m  mean [-0-9.e+]+ m' "$T/err"
contains "best.adam: the verdict" run/best.adam "NOT trustworthy; the same check: adam fidelity FILE"
contains "best.adam: the protocol line" run/best.adam '// protocol: {"fitness":"distance","simulation":{'
contains "best.adam: the protocol's target" run/best.adam '"target_distance_m":5.0'
contains "best.adam: the protocol's terrain" run/best.adam '"terrain":"rough:0.3"'
ELITE=$(ls run/archive/*.adam | head -1)
contains "an archive elite carries the protocol too" "$ELITE" '// protocol: {"fitness":"distance"'

# The hint, as written: `adam fidelity FILE`, nothing else.
check "adam fidelity best.adam: fails as evolve's check did" 1 "$ADAM" fidelity run/best.adam --json
cp "$T/out" fid.json
contains "fidelity says which protocol" "$T/err" "scored by the protocol run/best.adam records (line 5): fitness distance;"
contains "fidelity names the recorded options" "$T/err" "--target 5 --terrain rough:0.3"
json_is "fidelity: the recorded line" fid.json 'd["protocol_line"] == 5 and d["protocol"]["terrain"] == "rough:0.3"'
# The same numbers as the run's own check (fidelity.json): the check is reproduced exactly.
same_json "the same score" fid.json run/fidelity.json 'd["score_m"]'
same_json "the same retentions" fid.json run/fidelity.json '[v["retention"] for v in d["variants"]]'
same_json "the same held-out trials" fid.json run/fidelity.json '[v["trials_m"] for v in d["variants"]]'
same_json "the same verdict" fid.json run/fidelity.json '(d["trustworthy"], d["reasons"])'
# Options given on the command line win, and are named.
check "fidelity --dt 0.01 overrides the recorded step" 0 "$ADAM" fidelity run/best.adam --dt 0.01 --json
contains "fidelity names what was given" "$T/err" "given here instead: --dt"
json_is "fidelity: the given step, the recorded terrain" "$T/out" \
  'd["protocol"]["dt_s"] == 0.01 and d["protocol"]["terrain"] == "rough:0.3" and d["protocol"]["target_distance_m"] == 5'
check "fidelity --ignore-protocol" 0 "$ADAM" fidelity run/best.adam --ignore-protocol --time 1 --trials 2 --json
contains "--ignore-protocol is said" "$T/err" "is set aside"
json_is "--ignore-protocol: the defaults" "$T/out" 'd["protocol_line"] is None and d["protocol"]["terrain"] == "flat"'
# simulate scores by the protocol too, and gives evolve's training score.
check "simulate best.adam" 0 "$ADAM" simulate run/best.adam --json
contains "simulate says which protocol" "$T/err" "scored by the protocol run/best.adam records (line 5)"
WANT=$(sed -n 's|^// fitness (distance) \([^ ]*\) m.*|\1|p' run/best.adam)
contains "simulate gives the training score" "$T/out" "\"score_m\": $WANT,"
check "a robot without a protocol" 0 "$ADAM" fidelity "$DATA/worm.adam" --time 0.5 --trials 1 --protocol-trials 1 --settle 0
contains "the defaults are said" "$T/err" "records no protocol: scored by the defaults"

# --fitness efficiency: the final check scores efficiency (it scored distance before), the
# keys carry m/J, and fidelity has --fitness.
check "evolve --fitness efficiency" 0 "$ADAM" evolve --pop 6 --generations 1 --time 1 --trials 1 --settle 0 \
  --fitness efficiency --out eff --quiet --no-report
json_is "evolve's check scored efficiency" eff/fidelity.json \
  'd["fitness"] == "efficiency" and d["score_unit"] == "m/J" and "score_m_per_j" in d and "score_m" not in d and "median_m_per_j" in d["variants"][0]'
contains "the reproduce line names the fitness" eff/best.adam "// reproduce: adam simulate FILE --time 1 --fitness efficiency"
check "fidelity of it: efficiency" 0 "$ADAM" fidelity eff/best.adam --json
same_json "fidelity reproduces the efficiency check" "$T/out" eff/fidelity.json '(d["score_m_per_j"], [v["retention"] for v in d["variants"]])'
check "fidelity --fitness distance overrides" 0 "$ADAM" fidelity eff/best.adam --fitness distance --json
json_is "fidelity --fitness distance: metres" "$T/out" 'd["fitness"] == "distance" and "score_m" in d'
check "fidelity --fitness efficiency, text" 0 "$ADAM" fidelity eff/best.adam --fitness efficiency
contains "fidelity's text names the unit" "$T/out" "m/J (fitness efficiency, min of 1 training trial"
check "fidelity --fitness nope" 2 "$ADAM" fidelity eff/best.adam --fitness nope
contains "fidelity --fitness nope: the names" "$T/err" "unknown fitness function 'nope'"
check "fidelity --fitness progress without a target" 2 "$ADAM" fidelity eff/best.adam --fitness progress
contains "fidelity: progress needs targets" "$T/err" "--fitness progress needs targets"

# A protocol line that cannot be read names its place.
{ printf '// protocol: {"fitness": "distance", "simulation": {"time_s": }}\n'; cat "$DATA/worm.adam"; } >bad.adam
check "a broken protocol line" 2 "$ADAM" fidelity bad.adam
contains "its place" "$T/err" "bad.adam:1:"
contains "what it is" "$T/err" "protocol comment: not JSON"
{ printf '// protocol: {"fitness": "speed", "simulation": {}}\n'; cat "$DATA/worm.adam"; } >bad2.adam
check "an unknown recorded fitness" 2 "$ADAM" simulate bad2.adam
contains "unknown recorded fitness: named" "$T/err" "bad2.adam:1:14: protocol comment: unknown fitness function 'speed'"

# optimize's robot records its protocol (what optimize scores: progress with a target).
check "optimize with a target" 0 "$ADAM" optimize "$DATA/quadruped.adam" --params phase --evals 2 --time 0.5 --trials 1 \
  --settle 0 --target 3 --out tuned.adam --json
contains "optimize's protocol line" tuned.adam '// protocol: {"fitness":"progress"'
json_is "optimize --json: one score named with its unit" "$T/out" \
  'd["fitness"] == "progress" and "best_score_m" in d and "start_score_m" in d and "best_fitness_m" not in d'
check "simulate the tuned robot: its protocol" 0 "$ADAM" simulate tuned.adam --json
json_is "simulate: the recorded target and fitness" "$T/out" 'd["fitness"] == "progress" and d["protocol_line"] == 3'

# ---- finding 5: one score per evaluation, named with its unit ---------------------------
check "simulate --target --json" 0 "$ADAM" simulate "$DATA/worm.adam" --target 5 --time 1 --trials 2 --settle 0 --json
json_is "simulate --target: one score, progress" "$T/out" \
  'd["fitness"] == "progress" and "score_m" in d and not any(k in d for k in ("fitness_m", "score", "fitness_kind", "trials_m"))'
json_is "simulate --target: the score is the statistic of the trial scores" "$T/out" 'd["score_m"] == min(d["trial_scores_m"])'
check "simulate --target --fitness distance" 0 "$ADAM" simulate "$DATA/worm.adam" --target 5 --time 1 --trials 2 --settle 0 \
  --fitness distance --json
json_is "simulate --fitness distance: still one score" "$T/out" 'd["fitness"] == "distance" and d["score_m"] >= 0'
json_is "settings.json names rad/s" run/settings.json \
  '"max_motor_speed_rad_s" in d["simulation"] and "max_motor_speed_rps" not in d["simulation"]'
# A folder made before the key named its unit resumes with its recorded speed.
old_speed_keys run/settings.json
check "resume a folder with the old key" 0 "$ADAM" evolve --resume run --quiet --no-report
contains "resumed: complete" "$T/err" "is complete"

# A bench suite recorded with the old keys continues (its physics is the same). Only where
# this adam has the suite (every build has it since it is a product library, optim/suite).
if "$ADAM" bench suite --help >/dev/null 2>&1; then
SUITE=(bench suite --tasks quad_phase --methods random --seeds 1 --evals 2 --time 0.5 --trials 1 --settle 0
       --data "$DATA" --out suite --quiet)
check "a small suite" 0 "$ADAM" "${SUITE[@]}"
old_speed_keys suite/settings.json
SUITE[7]=2  # --seeds 2: one more run in the same folder
check "the suite with old keys continues" 0 "$ADAM" "${SUITE[@]}"
lacks "no difference claimed" "$T/err" "max_motor_speed"
else
  echo "this adam has no bench suite: the old-keys suite check skipped"
fi

finish
