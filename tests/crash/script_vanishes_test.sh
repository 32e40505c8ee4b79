#!/usr/bin/env bash
# Fault injection (docs/reliability.md): the script of `adam evolve --from FILE` disappears.
#
#   script_vanishes_test.sh ADAM DATA_DIR WORKDIR
#
#  1. FILE missing, or cut in half, at the start: exit 2 with the file named, no output folder.
#  2. FILE removed while the run goes on: the run finishes and equals an uninterrupted run
#     (the robot is in settings.json, the file is never read again).
#  3. FILE removed, the run killed with SIGKILL, then resumed: the same result again.
set -uo pipefail

ADAM=${1:?usage: script_vanishes_test.sh ADAM DATA_DIR WORKDIR}
DATA=${2:?usage}
ADAM=$(realpath "$ADAM")
DATA=$(realpath "$DATA")
WORK=${3:?usage}
ARGS=(--from seed.adam --pop 12 --generations 30 --seed 3 --time 0.5 --trials 2 --settle 0 --mut 0.05 --quiet --threads 2)

fail() {
  echo "script_vanishes_test: FAILED: $*" >&2
  exit 1
}
same_run() {  # same_run DIR_A DIR_B: equal results (wall-clock columns aside)
  cmp -s "$1/best.adam" "$2/best.adam" || fail "best.adam differs ($1, $2)"
  diff -r "$1/population" "$2/population" >/dev/null || fail "population/ differs ($1, $2)"
  diff <(cut -d, -f1-12 "$1/log.csv") <(cut -d, -f1-12 "$2/log.csv") >/dev/null || fail "log.csv differs ($1, $2)"
}
log_rows() { if [ -f "$1/log.csv" ]; then wc -l <"$1/log.csv"; else echo 0; fi; }

rm -rf "$WORK"
mkdir -p "$WORK/ref" "$WORK/missing" "$WORK/cut" "$WORK/goes_on" "$WORK/killed"

# 1. Missing or truncated at the start: a clean usage error, nothing written.
(cd "$WORK/missing" && "$ADAM" evolve "${ARGS[@]}" --out out >out.log 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "a missing --from file exits $rc, expected 2"
grep -q "seed.adam" "$WORK/missing/out.log" || fail "the error does not name the file: $(cat "$WORK/missing/out.log")"
[ ! -e "$WORK/missing/out" ] || fail "a failed start left an output folder"
head -c 200 "$DATA/quadruped.adam" >"$WORK/cut/seed.adam"
(cd "$WORK/cut" && "$ADAM" evolve "${ARGS[@]}" --out out >out.log 2>&1)
rc=$?
[ $rc -eq 2 ] || fail "a truncated --from file exits $rc, expected 2"
grep -q "seed.adam:[0-9]*:[0-9]*:" "$WORK/cut/out.log" || fail "no file:line:column in: $(cat "$WORK/cut/out.log")"
[ ! -e "$WORK/cut/out" ] || fail "a failed start left an output folder"

# The uninterrupted reference (same relative --from path, so settings.json is identical).
cp "$DATA/quadruped.adam" "$WORK/ref/seed.adam"
(cd "$WORK/ref" && "$ADAM" evolve "${ARGS[@]}" --out out >out.log 2>&1) || fail "reference run failed"

# 2. Removed while the run goes on.
cp "$DATA/quadruped.adam" "$WORK/goes_on/seed.adam"
(cd "$WORK/goes_on" && exec "$ADAM" evolve "${ARGS[@]}" --out out >out.log 2>&1) &
pid=$!
while kill -0 $pid 2>/dev/null && [ "$(log_rows "$WORK/goes_on/out")" -lt 3 ]; do sleep 0.01; done
rm -f "$WORK/goes_on/seed.adam"
wait $pid || fail "the run stopped after its script disappeared: $(cat "$WORK/goes_on/out.log")"
[ "$(log_rows "$WORK/goes_on/out")" -ge 3 ] || fail "the run ended before the script was removed (too fast to test)"
same_run "$WORK/ref/out" "$WORK/goes_on/out"

# 3. Removed, killed, resumed without the file.
cp "$DATA/quadruped.adam" "$WORK/killed/seed.adam"
(cd "$WORK/killed" && exec "$ADAM" evolve "${ARGS[@]}" --out out >out.log 2>&1) &
pid=$!
while kill -0 $pid 2>/dev/null && [ "$(log_rows "$WORK/killed/out")" -lt 3 ]; do sleep 0.01; done
rm -f "$WORK/killed/seed.adam"
kill -KILL $pid 2>/dev/null
wait $pid 2>/dev/null
(cd "$WORK/killed" && "$ADAM" evolve --resume out --quiet >out.log 2>&1) ||
  fail "resume without the script failed: $(cat "$WORK/killed/out.log")"
same_run "$WORK/ref/out" "$WORK/killed/out"

echo "script_vanishes_test: missing and truncated scripts refused cleanly; a script removed mid-run (and a kill) changed nothing"
rm -rf "$WORK"
