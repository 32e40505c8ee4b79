#!/usr/bin/env bash
# What the command line does when something is wrong (issue 29, the third pass): a file name
# that is not UTF-8 is no crash (JSON escapes it); --json prints one JSON value on errors
# too; output paths are checked before the work; an invalid robot gets check's one message
# (file:line:column) in every command and no figures; the smaller refusals (--fitness
# progress without a target, a negative seed, --time inf, mistyped subcommands).
# Kept short: robots of half a second, one trial.
# usage: cli_errors_test.sh ADAM DATA_DIR
set -u
ADAM=$(realpath "$1")
DATA=$(realpath "$2")
# check, check_in, contains, lacks, ok, json_ok, json_is
. "$(dirname "$0")/assert.sh"
cd "$T" || exit 1
FAST=(--time 0.5 --trials 1 --settle 0)

quick() {  # quick NAME SECONDS: the last check took at most SECONDS (the work was not done)
  local took=$(($(date +%s) - started))
  ok "$1 (took ${took} s)" test "$took" -le "$2"
}

printf 'STRUCTURE\n  Ha\n    P1(Hc)\n    P5(Hb)\nPARAMETERS\n  Hb.initAngle(-90)\n' >"$T/folded.adam"
WHERE="folded.adam:4:8: modules 'Hc' and 'Hb' intersect"

# ---- 1. a file name that is not UTF-8: names are bytes ------------------------------------
BAD=$(printf 'n\xe9pas.adam')
check "check --json, missing non-UTF-8 name" 2 "$ADAM" check --json "$T/$BAD"
json_ok "check --json, missing non-UTF-8 name: JSON" "$T/out"
lacks "check --json, missing non-UTF-8 name: no abort" "$T/err" "terminate called"
contains "check --json, missing non-UTF-8 name: U+FFFD for the byte" "$T/out" "n�pas.adam"
contains "stderr keeps the bytes" "$T/err" "$BAD: cannot open the file"
cp "$DATA/worm.adam" "$T/$BAD"
check "check --json, non-UTF-8 name" 0 "$ADAM" check --json "$T/$BAD"
json_is "check --json, non-UTF-8 name: valid" "$T/out" 'd["valid"] is True and d["file"].endswith("n\ufffdpas.adam")'
check "simulate --json, non-UTF-8 name" 0 "$ADAM" simulate --json "$T/$BAD" "${FAST[@]}"
json_is "simulate --json, non-UTF-8 name: a result" "$T/out" 'd["valid"] is True and "score_m" in d'
check "fidelity --json, non-UTF-8 name" 0 "$ADAM" fidelity --json "$T/$BAD" --time 0.5 --settle 0 --trials 1 --protocol-trials 1
json_is "fidelity --json, non-UTF-8 name: a verdict" "$T/out" '"trustworthy" in d'
check "optimize --json --out, non-UTF-8 name" 0 "$ADAM" optimize "$T/$BAD" --json --out "$T/opt.adam" --evals 2 \
  "${FAST[@]}" --quiet
json_is "optimize --json, non-UTF-8 name: the summary" "$T/out" '"best_score_m" in d'
check "evolve --from a non-UTF-8 name" 0 "$ADAM" evolve --from "$T/$BAD" --pop 2 --generations 0 "${FAST[@]}" \
  --out "$T/ev-bad" --quiet --no-report
json_is "evolve: settings.json names the file" "$T/ev-bad/settings.json" 'd["from_file"].endswith("n\ufffdpas.adam")'
ok "evolve: best.adam written" test -s "$T/ev-bad/best.adam"

# ---- 4. --json prints one JSON value on errors too ----------------------------------------
check "simulate --json, missing file" 2 "$ADAM" simulate --json "$T/nofile.adam"
json_is "simulate --json, missing file: error" "$T/out" 'd["valid"] is False and "cannot open" in d["error"]["message"]'
check "simulate --json --time -1" 2 "$ADAM" simulate --json "$DATA/worm.adam" --time -1
json_is "simulate --json --time -1: error" "$T/out" '"--time" in d["error"]["message"]'
contains "simulate --json --time -1: message on stderr" "$T/err" "--time"
check "simulate --json --dt too large for --time" 2 "$ADAM" simulate --json "$DATA/worm.adam" --time 1e8 --dt 1e-6
json_is "simulate --json, option check: error" "$T/out" '"--time / --dt" in d["error"]["message"]'
check "simulate --json --record x.txt" 2 "$ADAM" simulate --json "$DATA/worm.adam" --record "$T/x.txt"
json_ok "simulate --json --record x.txt: JSON" "$T/out"
check "fidelity --json, missing file" 2 "$ADAM" fidelity --json "$T/nofile.adam"
json_ok "fidelity --json, missing file: JSON" "$T/out"
check "fidelity --json, invalid robot" 1 "$ADAM" fidelity --json "$T/folded.adam"
json_is "fidelity --json, invalid robot: where" "$T/out" 'd["valid"] is False and d["error"]["line"] == 4 and d["error"]["column"] == 8'
check "check --json --cube-size 0" 2 "$ADAM" check --json "$DATA/worm.adam" --cube-size 0
json_is "check --json, option error: error" "$T/out" '"--cube-size" in d["error"]["message"]'
check "check --json --frobnicate" 2 "$ADAM" check --json "$DATA/worm.adam" --frobnicate
json_ok "check --json, unknown option: JSON" "$T/out"
check "evolve --json --pop 0" 2 "$ADAM" evolve --json --pop 0
json_is "evolve --json --pop 0: error" "$T/out" '"--pop" in d["error"]["message"]'
check "evolve --json --fitness progress without a target" 2 "$ADAM" evolve --json --fitness progress --out "$T/ev-np"
json_is "evolve --json, refused setting: error" "$T/out" '"--target" in d["error"]["message"]'
check "evolve --json --resume with --pop" 2 "$ADAM" evolve --json --resume "$T/ev-bad" --pop 3
json_ok "evolve --json --resume with --pop: JSON" "$T/out"
check "optimize --json without --out" 2 "$ADAM" optimize --json "$DATA/worm.adam"
json_ok "optimize --json without --out: JSON" "$T/out"
check "without --json, nothing on stdout" 2 "$ADAM" simulate "$T/nofile.adam"
ok "without --json, stdout empty" test ! -s "$T/out"

# ---- 7. output paths are checked before the work -----------------------------------------
started=$(date +%s)
check "optimize --out in no folder" 2 "$ADAM" optimize "$DATA/worm.adam" --evals 100000 --out "$T/no/such/dir/x.adam" --quiet
quick "optimize --out in no folder: refused before the evaluations" 5
contains "optimize --out: names the folder" "$T/err" "--out $T/no/such/dir/x.adam: the folder $T/no/such/dir does not exist"
check "optimize --trace in no folder" 2 "$ADAM" optimize "$DATA/worm.adam" --evals 2 --trace "$T/no/t.csv" --quiet
contains "optimize --trace: names the folder" "$T/err" "the folder $T/no does not exist"
started=$(date +%s)
check "view -o in no folder" 2 "$ADAM" view "$DATA/worm.adam" -o "$T/no/dir/w.html"
quick "view -o in no folder: refused before the simulation" 5
contains "view -o: names the folder" "$T/err" "-o $T/no/dir/w.html: the folder $T/no/dir does not exist"
lacks "view -o: no temporary file named" "$T/err" ".tmp"
check "view -o a folder" 2 "$ADAM" view "$DATA/worm.adam" -o "$T/ev-bad" --force
contains "view -o a folder: says so" "$T/err" "it is a folder"
check "simulate --record in no folder" 2 "$ADAM" simulate "$DATA/worm.adam" --record "$T/no/r.html"
contains "simulate --record: names the folder" "$T/err" "the folder $T/no does not exist"
check "export -o in no folder" 2 "$ADAM" export "$DATA/worm.adam" --format urdf -o "$T/no/w.urdf"
contains "export -o: names the folder" "$T/err" "the folder $T/no does not exist"
printf '#!/bin/sh\nexit 0\n' >"$T/chromium-ok"
chmod +x "$T/chromium-ok"
check "render -o in no folder" 2 "$ADAM" render "$DATA/worm.adam" -o "$T/no/w.png" --chromium "$T/chromium-ok"
contains "render -o: names the folder" "$T/err" "-o $T/no/w.png: the folder $T/no does not exist"
# A folder that exists but cannot be written to (a read-only mount; root may write anywhere else).
if ! touch /sys/adam-probe 2>/dev/null; then
  check "render -o /sys/w.png" 2 "$ADAM" render "$DATA/worm.adam" -o /sys/w.png --chromium "$T/chromium-ok"
  contains "render -o /sys: cannot write there" "$T/err" "-o /sys/w.png: cannot write in the folder /sys"
  lacks "render -o /sys: not Chromium's error" "$T/err" "chromium"
else
  rm -f /sys/adam-probe
fi
if "$ADAM" bench accuracy --help >/dev/null 2>&1 && "$ADAM" bench suite --help >/dev/null 2>&1; then
  started=$(date +%s)
  check "bench accuracy --svg in no folder" 2 "$ADAM" bench accuracy --svg "$T/no/dir/a.svg"
  quick "bench accuracy --svg: refused before the benchmark" 5
  contains "bench accuracy --svg: names the folder" "$T/err" "the folder $T/no/dir does not exist"
fi
ok "nothing was written in the missing folders" test ! -e "$T/no"

# ---- 6. one invalid robot, one message ---------------------------------------------------
check "simulate an invalid robot" 1 "$ADAM" simulate "$T/folded.adam" "${FAST[@]}"
contains "simulate: check's message" "$T/err" "$WHERE"
lacks "simulate: no block of figures" "$T/out" "fitness"
check "simulate --json an invalid robot" 1 "$ADAM" simulate --json "$T/folded.adam" "${FAST[@]}"
json_is "simulate --json, invalid robot: where" "$T/out" \
  'd["valid"] is False and d["error"]["line"] == 4 and d["error"]["column"] == 8 and "score_m" not in d'
check "fidelity an invalid robot" 1 "$ADAM" fidelity "$T/folded.adam" "${FAST[@]}"
contains "fidelity: check's message" "$T/err" "$WHERE"
check "evolve --from an invalid robot" 1 "$ADAM" evolve --from "$T/folded.adam" --pop 2 --generations 0 "${FAST[@]}" \
  --out "$T/ev-folded" --quiet --no-report
contains "evolve --from: check's message" "$T/err" "$WHERE"
ok "evolve --from an invalid robot: no settings.json" test ! -e "$T/ev-folded/settings.json"
check "evolve --from an invalid robot, again" 1 "$ADAM" evolve --from "$T/folded.adam" --pop 2 --generations 0 \
  "${FAST[@]}" --out "$T/ev-folded" --quiet --no-report
lacks "evolve --from, again: not refused as an existing run" "$T/err" "exists"

# ---- 13. the smaller ones ----------------------------------------------------------------
check "simulate --fitness progress without a target" 2 "$ADAM" simulate "$DATA/worm.adam" --fitness progress "${FAST[@]}"
contains "simulate --fitness progress: as evolve says it" "$T/err" "--fitness progress needs targets: give --target DISTANCE"
check "simulate --fitness progress with a target" 0 "$ADAM" simulate "$DATA/worm.adam" --fitness progress --target 5 "${FAST[@]}"
check "--trial-seed -1" 2 "$ADAM" simulate "$DATA/worm.adam" --trial-seed -1 "${FAST[@]}"
contains "--trial-seed -1: the range" "$T/err" "--trial-seed: -1 is out of range: expected a number >= 0"
check "evolve --seed -1" 2 "$ADAM" evolve --seed -1
contains "evolve --seed -1: the range" "$T/err" "expected a number >= 0"
check "optimize --seed -1" 2 "$ADAM" optimize "$DATA/worm.adam" --seed -1
contains "optimize --seed -1: the range" "$T/err" "expected a number >= 0"
check "--time inf" 2 "$ADAM" simulate "$DATA/worm.adam" --time inf
contains "--time inf: not finite" "$T/err" "--time: inf is not a finite number"
lacks "--time inf: no range" "$T/err" "out of range"
check "adam simulte" 2 "$ADAM" simulte "$DATA/worm.adam"
contains "adam simulte: did you mean" "$T/err" "unknown command 'simulte' (did you mean simulate?)"
check "adam fly: no far-fetched hint" 2 "$ADAM" fly
lacks "adam fly: no hint" "$T/err" "did you mean"
check "adam bench acuracy" 2 "$ADAM" bench acuracy
contains "adam bench acuracy: did you mean" "$T/err" "(did you mean accuracy?)"
check "export --format MJCF" 0 "$ADAM" export "$DATA/worm.adam" --format MJCF
contains "export --format MJCF: an MJCF model" "$T/out" "<mujoco"
check "export --format Urdf" 0 "$ADAM" export "$DATA/worm.adam" --format Urdf
contains "export --format Urdf: a URDF model" "$T/out" "<robot"
check "simulate --engine MuJoCo" 0 "$ADAM" simulate "$DATA/worm.adam" --engine MuJoCo "${FAST[@]}"
check "evolve --threads 100000" 2 "$ADAM" evolve --threads 100000
contains "evolve --threads: the range" "$T/err" "--threads: 100000 is out of range [0, 4096]"
check "fidelity --threads 100000" 2 "$ADAM" fidelity "$DATA/worm.adam" --threads 100000
contains "fidelity --threads: the range" "$T/err" "out of range [0, 4096]"
check "--terrain bogus" 2 "$ADAM" simulate "$DATA/worm.adam" --terrain bogus
contains "--terrain bogus: the option named" "$T/err" "adam simulate: --terrain: expected flat"
check "top-level help names bench accuracy" 0 "$ADAM" --help
contains "top-level help: accuracy" "$T/out" "accuracy"

# ---- 9. the replay page names what it shows: trial 0's distance, not the score ----------
check "view a robot" 0 "$ADAM" view "$DATA/worm.adam" "${FAST[@]}" -o "$T/w.html"
contains "view: the page says trial 0" "$T/w.html" "trial 0: "
contains "view: the page knows there is no target" "$T/w.html" '"has_target":false'

# ---- 11. optimize's robot says where it came from ----------------------------------------
check "optimize --out" 0 "$ADAM" optimize "$DATA/quadruped.adam" --evals 2 "${FAST[@]}" --out "$T/q.adam" --quiet
ok "optimize: provenance first" test "$(head -c 26 "$T/q.adam")" = "// refined by adam optimiz"
contains "optimize: how to reproduce it" "$T/q.adam" "// reproduce: adam simulate FILE --time 0.5 --trials 1 --settle 0"
contains "optimize: the input's comments are marked as such" "$T/q.adam" "the comments below are the input's"
check "optimize's robot parses" 0 "$ADAM" check "$T/q.adam"
check "optimize --params feedback" 0 "$ADAM" optimize "$DATA/cpg_worm.adam" --params feedback --evals 3 "${FAST[@]}" \
  --out "$T/c.adam" --quiet
contains "optimize --params feedback: says the comments are gone" "$T/c.adam" "the input's comments are not kept"

# ---- 12. bench and view say what is missing ----------------------------------------------
mkdir -p "$T/runs"
check "view a folder that is no run" 2 "$ADAM" view "$T/runs"
contains "view a folder that is no run: says so" "$T/err" "is not an evolve run folder"
lacks "view a folder that is no run: not log.csv's error" "$T/err" "cannot read"
check "bench accuracy --threads -1" 2 "$ADAM" bench accuracy --threads -1
contains "bench accuracy --threads: 0 is all cores" "$T/err" "out of range [0, 4096]"
if "$ADAM" bench suite --help >/dev/null 2>&1; then
  check "bench suite outside the clone" 2 "$ADAM" bench suite --tasks worm_phase --methods random --seeds 1 --out "$T/suite"
  contains "bench suite: names --data" "$T/err" "give --data CLONE/data"
fi

# ---- 14. --help in the same groups, in the same order, everywhere ------------------------
for cmd in simulate evolve optimize fidelity view render; do
  "$ADAM" $cmd --help >"$T/help.txt" 2>&1
  ok "$cmd --help: groups in order" test "$(grep -E '^[A-Z][A-Za-z ()]*:$' "$T/help.txt" | grep -v Positionals | tr '\n' ' ')" \
    = "Options: Protocol (how a robot is scored): Task: Physics: Output: "
done
"$ADAM" simulate --help >"$T/help.txt" 2>&1
ok "simulate --help: --time under Protocol" test "$(awk '/^Protocol/{p=1} /^Task:/{p=0} p && /--time /' "$T/help.txt" | wc -l)" -eq 1


# ---- 8. writing a robot by hand: names of copies, intersections at the use -------------
printf 'leg {\n  STRUCTURE\n    H_l\n  PARAMETERS\n    H_l.initAngle(90)\n}\nSTRUCTURE\n  H_body\n    P1(leg)\n    P5(leg)\nPARAMETERS\n' >two.adam
check "two uses of a part intersect" 1 "$ADAM" check two.adam
contains "reported at the second use" "$T/err" "two.adam:10:8: modules 'H_l__leg1' and 'H_l__leg2' intersect (depth 0.5 m)"
contains "the part's module named" "$T/err" "'H_l__leg2' is written at two.adam:3:5 in a body part used here"
contains "the other use named" "$T/err" "'H_l__leg1' comes from the use at two.adam:9:8"
check "simulate: the same place" 1 "$ADAM" simulate two.adam "${FAST[@]}"
contains "simulate: at the use" "$T/err" "two.adam:10:8: modules 'H_l__leg1' and 'H_l__leg2' intersect"
check "check --json: the use's line and column" 1 "$ADAM" check --json two.adam
json_is "check --json: at the use" "$T/out" 'd["error"]["line"] == 10 and d["error"]["column"] == 8'
# Inside one copy: at the module of the part, and the use named.
printf 'leg {\n  STRUCTURE\n    Ha\n      P1(Hc)\n      P5(Hb)\n  PARAMETERS\n    Hb.initAngle(-90)\n}\nSTRUCTURE\n  H_body\n    P5(leg)\nPARAMETERS\n' >inside.adam
check "an intersection inside one copy" 1 "$ADAM" check inside.adam
contains "inside one copy: at the part's module" "$T/err" "inside.adam:5:10: modules 'Hc__leg1' and 'Hb__leg1' intersect"
contains "inside one copy: the use" "$T/err" "(in the body part used at inside.adam:11:8)"
printf 'leg {\n  STRUCTURE\n    H_l\n  PARAMETERS\n}\nSTRUCTURE\n  H_body\n    P1(leg)\n    P5(leg)\nPARAMETERS\n  H_l__leg3.initAngle(0)\n' >names.adam
check "an expanded name that does not exist" 2 "$ADAM" check names.adam
contains "did you mean: the copies" "$T/err" "names.adam:11:3: unknown module 'H_l__leg3' (did you mean H_l__leg1? the copies of H_l are H_l__leg1, H_l__leg2"
sed -i 's/H_l__leg3/H_l/' names.adam
check "a part's own name in the main section" 2 "$ADAM" check names.adam
contains "did you mean: the copies of the bare name" "$T/err" "unknown module 'H_l' (did you mean H_l__leg1?"
sed -i 's/H_l\.initAngle/H_bdy.initAngle/' names.adam
check "a misspelt module" 2 "$ADAM" check names.adam
contains "did you mean: the nearest" "$T/err" "unknown module 'H_bdy' (did you mean H_body?)"
sed -i 's/H_bdy\.initAngle/Hzzzzzz.initAngle/' names.adam
check "a name far from every module" 2 "$ADAM" check names.adam
lacks "nothing far-fetched" "$T/err" "did you mean"
printf 'leg {\n  STRUCTURE\n    H_leg H_mid\n  PARAMETERS\n    H_lag.initAngle(0)\n}\nSTRUCTURE\n  H_body\n    P1(leg)\nPARAMETERS\n' >inpart.adam
check "an unknown module in a part" 2 "$ADAM" check inpart.adam
contains "did you mean, in a part" "$T/err" "inpart.adam:5:5: unknown module 'H_lag' in body part 'leg' (did you mean H_leg?)"
# The docs the repository points at are in it.
ok "no DESIGN.md cited" test -z "$(grep -rl 'DESIGN\.md' "$DATA/../docs" "$DATA/../src" "$DATA/../geometry" "$DATA" 2>/dev/null)"
contains "docs/script.md draws the faces" "$DATA/../docs/script.md" "## The hinge module and its faces"

finish
