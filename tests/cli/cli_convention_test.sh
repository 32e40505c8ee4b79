#!/usr/bin/env bash
# The command-line convention of docs/cli.md (issue 14), the parts outside the simulation
# commands: check --json on errors, messages that say which file and why, standard input,
# hints for mistyped options, discovery of subcommands, render/view refusals and outputs,
# the script's warnings and canonical form. Chromium is replaced by small fake programs,
# so this runs without a browser (tests/browser renders for real).
# usage: cli_convention_test.sh ADAM DATA_DIR
set -u
ADAM=$1
DATA=$2
# check, check_in, contains, lacks
. "$(dirname "$0")/assert.sh"

same() {  # same NAME FILE1 FILE2
  if cmp -s "$2" "$3"; then pass=$((pass + 1)); else
    fail=$((fail + 1))
    echo "FAIL $1: files differ"
    diff "$2" "$3" | sed 's/^/  | /' | head -20
  fi
}

# ---- check --json: one object whatever happens -------------------------------------------
printf 'STRUCTURE Ha\nPARAMETERS H.soft(true, 10, 1) Ha.soft(false)\n' >"$T/bad.adam"
check "check --json on a parse error exits 2" 2 "$ADAM" check --json "$T/bad.adam"
json_ok "check --json parse error is JSON" "$T/out"
contains "json parse error valid false" "$T/out" '"valid": false'
contains "json parse error line" "$T/out" '"line": 2'
contains "json parse error column" "$T/out" '"column": 45'
contains "json parse error message" "$T/out" '"message": "expected '"','"' found '"')'"'"'
contains "json parse error file" "$T/out" "bad.adam"
check "check --json on a missing file exits 2" 2 "$ADAM" check --json "$T/nope.adam"
json_ok "check --json missing file is JSON" "$T/out"
contains "json missing file valid false" "$T/out" '"valid": false'
check "check --json valid robot" 0 "$ADAM" check --json "$DATA/quadruped.adam"
lacks "json valid robot has no reason" "$T/out" '"reason"'
lacks "json valid robot has no error" "$T/out" '"error"'
# Vectors in metres name the unit; the old names stay as aliases with the same values.
if python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
d = j["descriptors"]
for k in ("center_of_mass", "bbox_min", "bbox_max", "extents"):
    assert d[k + "_m"] == d[k], k
assert all(c["center_m"] == c["center"] for c in j["cubes"]), "center"
' "$T/out"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL check --json vectors with _m and their aliases"; fi
printf 'STRUCTURE\n  Ha\n    P1(Hc)\n    P5(Hb)\nPARAMETERS\n  Hb.initAngle(-90)\n' >"$T/folded.adam"
check "check --json invalid robot exits 1" 1 "$ADAM" check --json "$T/folded.adam"
json_ok "check --json invalid robot is JSON" "$T/out"
contains "json invalid robot error" "$T/out" "modules 'Hc' and 'Hb' intersect"

# ---- bench sim --json: one JSON value on stdout, keys with units, errors as an object -----
# (Every build has bench sim and the suite, the sanitizer build too.)
if "$ADAM" bench suite --help >/dev/null 2>&1; then
  check "bench sim --json" 0 "$ADAM" bench sim --json --steps 2 --repeats 1
  json_ok "bench sim --json is one JSON value" "$T/out"
  if python3 -c '
import json, sys
rows = json.load(open(sys.argv[1]))
assert isinstance(rows, list) and rows, "rows"
for r in rows:
    assert r["dt_s"] == r["dt"] > 0 and r["steps"] == 2, r
    for k in ("adam_steps_per_s", "raw_ode_steps_per_s", "mujoco_steps_per_s", "adam_displacement_m"):
        assert k in r, k
' "$T/out"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL bench sim --json rows (dt_s, units)"; fi
  # A measurement that fails (MuJoCo's model cannot be written: no temporary folder).
  check "bench sim --json failure exits 1" 1 env TMPDIR="$T/no-such-folder" "$ADAM" bench sim --json --steps 2 --repeats 1
  json_ok "bench sim --json failure is one JSON value" "$T/out"
  contains "bench sim --json failure: error object" "$T/out" '"error": {'
  contains "bench sim --json failure: message on stderr" "$T/err" "adam bench sim: "
  check "bench sim --json bad value exits 2" 2 "$ADAM" bench sim --json --steps 0
  json_ok "bench sim --json bad value is one JSON value" "$T/out"
  contains "bench sim --json bad value: the option named" "$T/out" '--steps'
  contains "bench sim --json bad value: message on stderr" "$T/err" '--steps'
fi

# ---- messages: which file and why; standard input ----------------------------------------
check "missing file" 2 "$ADAM" check "$T/nope.adam"
contains "missing file says which and why" "$T/err" "nope.adam: cannot open the file: No such file or directory"
check "directory as file" 2 "$ADAM" check "$T"
contains "directory says so" "$T/err" "it is a directory"
check "fmt missing file" 2 "$ADAM" fmt "$T/nope.adam"
contains "fmt missing file says why" "$T/err" "No such file or directory"
check_in "check - reads stdin" 0 "$DATA/worm.adam" "$ADAM" check -
contains "check - names stdin" "$T/out" "<stdin>: valid, 6 modules"
check_in "check - parse error" 2 "$T/bad.adam" "$ADAM" check -
contains "stdin error has the place" "$T/err" "<stdin>:2:45: expected ',' found ')'"
check_in "fmt - prints canonical text" 0 "$DATA/quadruped.adam" "$ADAM" fmt -
same "fmt - equals the canonical file" "$T/out" "$DATA/quadruped.adam"
check_in "fmt --check - on canonical text" 0 "$DATA/worm.adam" "$ADAM" fmt --check -
check_in "fmt -i - refused" 2 "$DATA/worm.adam" "$ADAM" fmt -i -
check_in "simulate - reads stdin" 0 "$DATA/worm.adam" "$ADAM" simulate - --time 0.5

# ---- simulate --fitness: the score evolve --fitness would give --------------------------
check "simulate --fitness efficiency --json" 0 "$ADAM" simulate "$DATA/worm.adam" --time 1 --settle 0 --trials 3 \
  --fitness efficiency --json
json_ok "simulate --fitness --json is JSON" "$T/out"
if python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
per = [t for t in d["trial_scores_m_per_j"]]
# One score, its key naming its unit: no second "fitness" number beside it.
ok = (d["fitness"] == "efficiency" and d["score_unit"] == "m/J" and len(per) == 3
      and abs(d["score_m_per_j"] - min(per)) < 1e-12 and 0 < d["score_m_per_j"] < 1
      and not any(k in d for k in ("score", "score_m", "fitness_m", "trials_m", "score_trials")))
sys.exit(0 if ok else 1)' "$T/out"; then pass=$((pass + 1)); else
  fail=$((fail + 1)); echo "FAIL simulate --fitness efficiency: score is not the min of the trials' m/J"; fi
check "simulate --fitness nope" 2 "$ADAM" simulate "$DATA/worm.adam" --time 1 --fitness nope
contains "simulate --fitness nope names the functions" "$T/err" "expected one of distance"

# ---- mistyped options and values (the shared parse helper) --------------------------------
check "--tim" 2 "$ADAM" simulate "$DATA/worm.adam" --tim 5
contains "--tim hint" "$T/err" "unknown option '--tim' (did you mean --time?)"
check "--modles" 2 "$ADAM" check "$DATA/worm.adam" --modles
contains "--modles hint" "$T/err" "did you mean --modules?"
check "--frobnicate" 2 "$ADAM" check "$DATA/worm.adam" --frobnicate
contains "--frobnicate unknown" "$T/err" "unknown option '--frobnicate'"
lacks "--frobnicate no far-fetched hint" "$T/err" "did you mean"
check "--time abc" 2 "$ADAM" simulate "$DATA/worm.adam" --time abc
contains "--time abc not a number" "$T/err" "--time: 'abc' is not a number"
check "--time=abc" 2 "$ADAM" simulate "$DATA/worm.adam" --time=abc
contains "--time=abc not a number" "$T/err" "is not a number"
check "--time -5" 2 "$ADAM" simulate "$DATA/worm.adam" --time -5
contains "--time -5 bound" "$T/err" "expected a finite time >= 0"
if awk 'length($0) > 200 { exit 1 }' "$T/err"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL --time -5 prints a 309-digit bound"; fi
check "--cube-size 0" 2 "$ADAM" check "$DATA/worm.adam" --cube-size 0
contains "--cube-size 0 positive" "$T/err" "expected a number > 0"
check "--sweep-samples 1" 2 "$ADAM" check "$DATA/worm.adam" --sweep-samples 1
contains "--sweep-samples range" "$T/err" "out of range [2, 1000]"

# ---- discovery ---------------------------------------------------------------------------
check "bench --help" 0 "$ADAM" bench --help
for sub in sim accuracy suite mpi; do contains "bench --help lists $sub" "$T/out" "  $sub "; done
check "bench nope" 2 "$ADAM" bench nope
contains "bench nope message" "$T/err" "unknown bench subcommand 'nope'"
contains "bench nope lists" "$T/err" "sim, accuracy, suite and mpi"
check "bench alone" 2 "$ADAM" bench
contains "bench alone lists" "$T/err" "sim, accuracy, suite and mpi"
check "-open without a file" 2 "$ADAM" -open
contains "-open needs a FILE" "$T/err" "-open needs a FILE"
lacks "-open not an unknown command" "$T/err" "unknown command"
check "check --help" 0 "$ADAM" check --help
for opt in "--cube-size" "--cube-mass" "--tolerance" "--sweep-samples"; do
  if grep -F -- "$opt " "$T/out" | grep -qE '=[0-9]' ; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL check --help: $opt has no default"; fi
done
contains "check --help cube size unit" "$T/out" "in metres"
contains "check --help cube mass unit" "$T/out" "in kilograms"
contains "check --help tolerance unit" "$T/out" "fraction of the cube edge"
check "view --help" 0 "$ADAM" view --help
if grep -F -- "--at" "$T/out" | grep -q 'seconds' && grep -F -- "--at" "$T/out" | grep -q '=0'; then pass=$((pass + 1)); else
  fail=$((fail + 1)); echo "FAIL view --help: --at without unit or default"; fi
for sub in check fmt simulate evolve view render optimize bench; do
  check "$sub --help" 0 "$ADAM" $sub --help
  if grep -qiE 'issue [0-9]' "$T/out"; then fail=$((fail + 1)); echo "FAIL $sub --help names an issue"; else pass=$((pass + 1)); fi
done

# ---- render and view ---------------------------------------------------------------------
# Fake Chromiums: one fails loudly, one exits 0 without a picture, one writes the picture;
# all print the D-Bus noise a real headless Chromium prints in a container.
noise='[1:1:1215/070151.100161:ERROR:dbus/bus.cc:405] Failed to connect to the bus: Failed to connect to socket /run/dbus/system_bus_socket'
printf '#!/bin/sh\necho "%s" >&2\necho "the real reason" >&2\nexit 3\n' "$noise" >"$T/chromium-fails"
printf '#!/bin/sh\necho "%s" >&2\nexit 0\n' "$noise" >"$T/chromium-silent"
printf '#!/bin/sh\necho "%s" >&2\nfor a in "$@"; do case "$a" in --screenshot=*) printf PNG >"${a#--screenshot=}";; esac; done\n' "$noise" >"$T/chromium-ok"
chmod +x "$T"/chromium-*
check "render to .txt refused" 2 "$ADAM" render "$DATA/worm.adam" "$T/x.txt" --chromium "$T/chromium-ok"
contains "render .txt message" "$T/err" "ending in .png"
[ -e "$T/x.txt" ] && { fail=$((fail + 1)); echo "FAIL render wrote x.txt"; } || pass=$((pass + 1))
check "render --chromium /nonexistent" 2 "$ADAM" render "$DATA/worm.adam" "$T/x.png" --time 0.5 --chromium /nonexistent
contains "render names the missing program" "$T/err" "--chromium /nonexistent: program not found"
# render_fake NAME RC FAKE PNG: renders the worm to $T/PNG with $T/chromium-FAKE; whatever
# Chromium does, its D-Bus noise is left out of what adam prints.
render_fake() {
  check "$1" "$2" "$ADAM" render "$DATA/worm.adam" "$T/$4" --time 0.5 --chromium "$T/chromium-$3"
  lacks "$1: no D-Bus noise" "$T/err" "dbus"
}
render_fake "render ok" 0 ok ok.png
contains "render ok prints the picture" "$T/out" "ok.png"
render_fake "render failing Chromium" 1 fails f.png
contains "render failure says what happened" "$T/err" "exited with status 3"
contains "render failure shows the real output" "$T/err" "the real reason"
render_fake "render silent Chromium" 1 silent s.png
contains "render silent failure" "$T/err" "exited normally but wrote no picture"
lacks "render no status 0" "$T/err" "status 0"
check "render invalid robot exits 1" 1 "$ADAM" render "$T/folded.adam" "$T/folded.png" --time 0.5 --chromium "$T/chromium-ok"
contains "render invalid: check's message" "$T/err" "folded.adam:4:8: modules 'Hc' and 'Hb' intersect"
check "view invalid robot exits 1" 1 "$ADAM" view "$T/folded.adam" --time 0.5 -o "$T/folded.html"
contains "view invalid: check's message" "$T/err" "folded.adam:4:8: modules 'Hc' and 'Hb' intersect"
ok "view invalid: the page is written" test -s "$T/folded.html"
check "render --at past the run" 2 "$ADAM" render "$DATA/worm.adam" "$T/late.png" --time 1 --at 5 --chromium "$T/chromium-ok"
contains "render --at message" "$T/err" "after the end of the run"
check "view --at past the run" 2 "$ADAM" view "$DATA/worm.adam" --time 1 --at 5 -o "$T/late.html"
contains "view --at message" "$T/err" "after the end of the run"
[ -e "$T/late.html" ] && { fail=$((fail + 1)); echo "FAIL view --at wrote a page"; } || pass=$((pass + 1))
check "view --at within the run" 0 "$ADAM" view "$DATA/worm.adam" --time 1 --at 1 -o "$T/in.html"
# Overwriting needs --force (the convention of evolve and optimize).
check "view existing page refused" 2 "$ADAM" view "$DATA/worm.adam" --time 0.5 -o "$T/in.html"
contains "view existing page message" "$T/err" "exists; give --force"
check "view --force overwrites" 0 "$ADAM" view "$DATA/worm.adam" --time 0.5 -o "$T/in.html" --force
check "render existing picture refused" 2 "$ADAM" render "$DATA/worm.adam" "$T/ok.png" --time 0.5 --chromium "$T/chromium-ok"
contains "render existing picture message" "$T/err" "exists; give --force"
check "render -o" 0 "$ADAM" render "$DATA/worm.adam" -o "$T/dash-o.png" --time 0.5 --chromium "$T/chromium-ok"
[ -s "$T/dash-o.png" ] && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL render -o wrote no picture"; }
check "render without an output" 2 "$ADAM" render "$DATA/worm.adam" --chromium "$T/chromium-ok"
contains "render without an output message" "$T/err" "give the picture to write"
check "render --force overwrites" 0 "$ADAM" render "$DATA/worm.adam" "$T/ok.png" --time 0.5 --chromium "$T/chromium-ok" --force
# view RUN -o PAGE writes PAGE only.
# A run folder as adam evolve leaves it (written here, so this test does not depend on evolve).
mkdir -p "$T/run"
printf 'generation,evaluations,best,mean,median,worst\n0,4,0.68,0.21,0.08,0.001\n1,6,0.72,0.40,0.45,0.001\n' >"$T/run/log.csv"
cp "$DATA/worm.adam" "$T/run/best.adam"
check "view RUN -o other" 0 "$ADAM" view "$T/run" -o "$T/other.html"
contains "view RUN -o prints the page" "$T/out" "other.html"
[ -s "$T/other.html" ] && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL view RUN -o wrote no page"; }
[ -e "$T/run/report.html" ] && { fail=$((fail + 1)); echo "FAIL view RUN -o also wrote RUN/report.html"; } || pass=$((pass + 1))
check "view RUN rewrites its report" 0 "$ADAM" view "$T/run"
[ -s "$T/run/report.html" ] && pass=$((pass + 1)) || { fail=$((fail + 1)); echo "FAIL view RUN wrote no report.html"; }

# ---- the script --------------------------------------------------------------------------
printf 'STRUCTURE H1 P6(leg)\n' >"$T/noparams.adam"
check "missing PARAMETERS with an unknown part" 2 "$ADAM" check "$T/noparams.adam"
contains "the real error is reported" "$T/err" "noparams.adam:1:17: unknown body part 'leg'"
printf 'STRUCTURE H1 H2\n' >"$T/noparams2.adam"
check "missing PARAMETERS alone" 2 "$ADAM" check "$T/noparams2.adam"
contains "missing PARAMETERS message" "$T/err" "expected PARAMETERS found end of file"
printf 'STRUCTURE Ha Hb\nPARAMETERS\n  Ha.powered(true, 60, 60, 100, 30, 1, 0)\n  Ha.soft(true, 10, 1)\n' >"$T/both.adam"
check "powered and soft: check" 0 "$ADAM" check "$T/both.adam"
contains "powered and soft warning names the module" "$T/err" "warning: module 'Ha' is both powered and soft: powered wins"
contains "the warning has the place" "$T/err" "both.adam:1:11:"
lacks "only Ha warned" "$T/err" "'Hb'"
check "powered and soft: fmt" 0 "$ADAM" fmt "$T/both.adam"
contains "fmt warns too" "$T/err" "powered wins"
check "powered and soft: check --json" 0 "$ADAM" check --json "$T/both.adam"
contains "json warnings" "$T/out" '"warnings"'
printf 'STRUCTURE Ha Hb\nPARAMETERS\n' >"$T/chain.adam"
printf 'STRUCTURE Ha P9(Hb)\nPARAMETERS\n' >"$T/limb9.adam"
printf 'STRUCTURE Ha P9(P0 N Hb)\nPARAMETERS\n' >"$T/limb9b.adam"
check "fmt chain" 0 "$ADAM" fmt "$T/chain.adam"
cp "$T/out" "$T/chain.txt"
check "fmt P9 limb" 0 "$ADAM" fmt "$T/limb9.adam"
same "Ha Hb and Ha P9(Hb) print the same" "$T/chain.txt" "$T/out"
check "fmt P9(P0 N Hb)" 0 "$ADAM" fmt "$T/limb9b.adam"
same "Ha P9(P0 N Hb) prints the same" "$T/chain.txt" "$T/out"
printf 'STRUCTURE Ha P7(Hc) P3(Hb)\nPARAMETERS\n' >"$T/limbs73.adam"
printf 'STRUCTURE Ha P3(Hb) P7(Hc)\nPARAMETERS\n' >"$T/limbs37.adam"
check "fmt limbs 7 3" 0 "$ADAM" fmt "$T/limbs73.adam"
cp "$T/out" "$T/limbs.txt"
check "fmt limbs 3 7" 0 "$ADAM" fmt "$T/limbs37.adam"
same "limb order does not change the text" "$T/limbs.txt" "$T/out"

# --quiet and --progress contradict each other: the long commands refuse the pair alike.
check "evolve --quiet --progress" 2 "$ADAM" evolve --quiet --progress
contains "evolve: the pair named" "$T/err" "--quiet excludes --progress"
check "optimize --quiet --progress" 2 "$ADAM" optimize "$DATA/quadruped.adam" --quiet --progress
contains "optimize: the pair named" "$T/err" "--quiet excludes --progress"
finish
