#!/usr/bin/env bash
# Crash safety of `adam evolve` (docs/reliability.md): SIGKILL at random moments, then
# --resume, many times; every completed run must equal the uninterrupted one.
#
#   kill_resume_test.sh ADAM WORKDIR [KILLS] [SEED] [MAX_DELAY_MS] [FILE_KILLS]
#
# A reference run goes uninterrupted (1 thread). Then the same run (2 threads) is started
# with --out, killed with SIGKILL after a random delay, resumed with --resume, killed
# again, ... When a run gets to its end it is compared with the reference: best.adam, every
# best_genNNNN.adam, population/ and log.csv (all columns but the two wall-clock ones) must
# be identical. The folder is then removed and the next run starts, until KILLS kills have
# hit a live process. One kill in four comes 0-20 ms after the start (settings and checkpoint
# being read); the others 1-3 generations later, counted in log.csv rows so that the machine's
# load does not matter: half of them 0-2 ms after a new row (while best.adam and
# checkpoint.json are written), half 0-MAX_DELAY_MS ms after it. A kill that leaves a
# temporary file (NAME.tmpPID of write_file_atomically) hit a file write: counted too.
#
# Then FILE_KILLS (default KILLS) kills land exactly on a file operation: the process runs
# under strace, which sends it SIGKILL on entry to its k-th rename, write or openat system
# call (k random in 1..60), i.e. with a temporary file written but not renamed, a log row
# not yet appended, a file just created... (skipped with a note when strace is missing).
# Fails when a resume fails, a run's result differs, or a kill loses settings.json.
set -uo pipefail

USAGE="usage: kill_resume_test.sh ADAM WORKDIR [KILLS] [SEED] [MAX_DELAY_MS] [FILE_KILLS]"
ADAM=${1:?$USAGE}
WORK=${2:?$USAGE}
KILLS=${3:-40}
RANDOM=${4:-1}
MAX_DELAY_MS=${5:-50}
FILE_KILLS=${6:-$KILLS}
# Small, fast generations with big checkpoints: many checkpoint writes per second.
# Short evaluations (the run, not the physics, is what is tested): two trials, no settling.
ARGS=(--pop 60 --generations 40 --seed 11 --time 0.05 --trials 2 --settle 0 --quiet)

fail() {
  echo "kill_resume_test: FAILED: $*" >&2
  [ -f "$WORK/out.log" ] && { echo "--- last adam output:" >&2; cat "$WORK/out.log" >&2; }
  exit 1
}

rm -rf "$WORK"
mkdir -p "$WORK"
REF="$WORK/ref"
RUN="$WORK/run"
start=$(date +%s)
"$ADAM" evolve "${ARGS[@]}" --threads 1 --out "$REF" >"$WORK/out.log" 2>&1 || fail "the reference run failed"
ref_s=$(($(date +%s) - start))

# Everything of a finished run that must not depend on interruptions.
compare_with_ref() {
  cmp -s "$REF/best.adam" "$RUN/best.adam" || fail "best.adam differs from the uninterrupted run's"
  diff <(cd "$REF" && ls best_gen*.adam) <(cd "$RUN" && ls best_gen*.adam) >/dev/null ||
    fail "the best_genNNNN.adam files differ"
  for f in "$REF"/best_gen*.adam; do
    cmp -s "$f" "$RUN/$(basename "$f")" || fail "$(basename "$f") differs"
  done
  [ "$(tmp_files)" -eq 0 ] || fail "temporary files left behind: $(find "$RUN" -name '*.tmp[0-9]*')"
  diff -r "$REF/population" "$RUN/population" >/dev/null || fail "population/ differs"
  diff <(cut -d, -f1-12 "$REF/log.csv") <(cut -d, -f1-12 "$RUN/log.csv") >/dev/null ||
    fail "log.csv differs: $(diff <(cut -d, -f1-12 "$REF/log.csv") <(cut -d, -f1-12 "$RUN/log.csv") | head -5)"
}

# killed RC WHEN: whether the run that ended with status RC was killed (137), after the checks
# of what it left: settings.json, when the run had one, is still there; a run that finished (0)
# equals the reference run, and the next one starts afresh; any other status fails. WHEN says
# which kill it was, in the failure messages.
killed() {
  if [ "$1" -eq 137 ]; then
    [ "$had_settings" -eq 1 ] && [ ! -f "$RUN/settings.json" ] && fail "a kill lost settings.json ($2)"
    return 0
  fi
  [ "$1" -eq 0 ] || fail "adam evolve exited with $1 ($2)"
  compare_with_ref
  completed=$((completed + 1))
  rm -rf "$RUN"
  return 1
}

tmp_files() { find "$RUN" -name '*.tmp[0-9]*' 2>/dev/null | wc -l; }
log_rows() { if [ -f "$RUN/log.csv" ]; then wc -l <"$RUN/log.csv"; else echo 0; fi; }

kills=0 during_write=0 completed=0 early=0
while [ "$kills" -lt "$KILLS" ]; do
  had_settings=0
  if [ -f "$RUN/settings.json" ]; then
    had_settings=1
    "$ADAM" evolve --resume "$RUN" --quiet >"$WORK/out.log" 2>&1 &
  else
    # Killed before settings.json was written (or never started): nothing to resume.
    [ -d "$RUN" ] && early=$((early + 1))
    "$ADAM" evolve "${ARGS[@]}" --threads 2 --out "$RUN" --force >"$WORK/out.log" 2>&1 &
  fi
  pid=$!
  tmp_before=$(tmp_files)
  if [ $((RANDOM % 4)) -eq 0 ]; then
    # While starting: reading settings and the checkpoint, or creating the folder.
    delay=$((RANDOM % 21))
  else
    # The moment the log gets its next row(s) the best files and the checkpoint are being
    # written: wait for 1-3 new rows (whatever the machine's load), then 0-MAX_DELAY_MS ms.
    rows=$(log_rows)
    want=$((rows + 1 + RANDOM % 3))
    while kill -0 "$pid" 2>/dev/null && [ "$(log_rows)" -lt "$want" ]; do sleep 0.002; done
    if [ $((RANDOM % 2)) -eq 0 ]; then delay=$((RANDOM % 3)); else delay=$((RANDOM % (MAX_DELAY_MS + 1))); fi
  fi
  sleep "$(printf '%d.%03d' $((delay / 1000)) $((delay % 1000)))"
  kill -KILL "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  if killed $? "kill $((kills + 1)), after ${delay} ms"; then
    kills=$((kills + 1))
    [ "$(tmp_files)" -gt "$tmp_before" ] && during_write=$((during_write + 1))
  fi
done

# Kills on file operations.
file_kills=0
if [ "$FILE_KILLS" -gt 0 ] && ! command -v strace >/dev/null; then
  echo "kill_resume_test: strace not found: the $FILE_KILLS kills on file operations are skipped"
  FILE_KILLS=0
fi
syscalls=(rename write openat)
while [ "$file_kills" -lt "$FILE_KILLS" ]; do
  sc=${syscalls[$((RANDOM % 3))]}
  k=$((1 + RANDOM % 60))
  on=(strace -f -qq -o /dev/null -e trace="$sc" -e inject="$sc":signal=KILL:when="$k")
  had_settings=0
  if [ -f "$RUN/settings.json" ]; then
    had_settings=1
    "${on[@]}" "$ADAM" evolve --resume "$RUN" --quiet >"$WORK/out.log" 2>&1
  else
    "${on[@]}" "$ADAM" evolve "${ARGS[@]}" --threads 2 --out "$RUN" --force >"$WORK/out.log" 2>&1
  fi
  killed $? "killed at $sc #$k" && file_kills=$((file_kills + 1))
done

# Finish the interrupted run and compare it too.
if [ -f "$RUN/settings.json" ]; then
  "$ADAM" evolve --resume "$RUN" --quiet >"$WORK/out.log" 2>&1 || fail "the last resume failed"
else
  "$ADAM" evolve "${ARGS[@]}" --threads 2 --out "$RUN" --force >"$WORK/out.log" 2>&1 || fail "the last run failed"
fi
compare_with_ref
completed=$((completed + 1))
echo "kill_resume_test: $((kills + file_kills)) kills survived: $kills at random moments ($during_write during a file write, $early before settings.json), $file_kills on a rename, write or openat; $completed runs completed, all equal to the uninterrupted run (reference ${ref_s} s, total $(($(date +%s) - start)) s)"
rm -rf "$WORK"
