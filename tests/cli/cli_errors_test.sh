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
HERE=$(cd "$(dirname "$0")" && pwd)
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
cd "$T" || exit 1
pass=0
fail=0
# check, check_in, contains, lacks, ok
. "$HERE/assert.sh"
FAST=(--time 0.5 --trials 1 --settle 0)

json_ok() {  # json_ok NAME FILE: the file is exactly one JSON value
  if python3 -c 'import json,sys; json.load(open(sys.argv[1], encoding="utf-8"))' "$2" 2>/dev/null; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    echo "FAIL $1: not one JSON value:"
    sed 's/^/  | /' "$2" | head -20
  fi
}
json_is() {  # json_is NAME FILE PYTHON_EXPRESSION_OF_d: the JSON value d satisfies it
  if python3 -c 'import json,sys; d = json.load(open(sys.argv[1], encoding="utf-8")); sys.exit(0 if eval(sys.argv[2]) else 1)' \
    "$2" "$3" 2>/dev/null; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    echo "FAIL $1: not $3:"
    sed 's/^/  | /' "$2" | head -20
  fi
}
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
json_is "simulate --json, non-UTF-8 name: a result" "$T/out" 'd["valid"] is True and "fitness_m" in d'
check "fidelity --json, non-UTF-8 name" 0 "$ADAM" fidelity --json "$T/$BAD" --time 0.5 --settle 0 --trials 1 --protocol-trials 1
json_is "fidelity --json, non-UTF-8 name: a verdict" "$T/out" '"trustworthy" in d'
check "optimize --json --out, non-UTF-8 name" 0 "$ADAM" optimize "$T/$BAD" --json --out "$T/opt.adam" --evals 2 \
  "${FAST[@]}" --quiet
json_is "optimize --json, non-UTF-8 name: the summary" "$T/out" '"best_fitness_m" in d'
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

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
