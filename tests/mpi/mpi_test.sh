#!/usr/bin/env bash
# Evaluation over MPI on localhost (docs/mpi.md): `mpirun -np 3 --oversubscribe`.
#
#   mpi_test.sh CASE ADAM SOURCE_DIR WORKDIR
#
# CASE:
#   equals_local            adam evolve --mpi at 3 ranks, 1 rank (mpirun -np 1) and as a singleton
#                           equals the local run bit for bit (log.csv without its two wall-clock
#                           columns, best files, population/, checkpoint.json without wall_s)
#   search_equals_local     adam evolve --algorithm map-elites (uniform and curiosity) and afpo with --evals over MPI at 3
#                           ranks equal the local runs: the same run files, archive.csv and
#                           evaluations.csv
#   worker_killed           SIGKILL of rank 2 mid-run under plain mpirun: mpirun ends the job,
#                           rank 0 says so and how to resume, the checkpoint is intact, and a
#                           local --resume finishes with the uninterrupted run's result
#   worker_killed_recovery  the same under mpirun --enable-recovery: rank 0 moves the dead
#                           rank's work and the run finishes (equal result) without a resume
#   worker_hung             SIGSTOP of rank 2: rank 0's deadline (--mpi-timeout 2) marks it lost,
#                           the run finishes with the equal result and the job ends (rank 0
#                           resumes the stopped rank, which says goodbye; MPI_Abort if it did not)
#   worker_hung_recovery    the same under --enable-recovery (rank 0 kills the local rank if it
#                           stays silent)
#   interrupt_resume        Ctrl-C (SIGINT to mpirun) mid-run, then --resume under mpirun: equal
#   suite                   adam bench suite --mpi equals the local suite (runs.csv sorted,
#                           wall_s removed)
#   optimize                adam optimize --restarts 3 --mpi equals the local restarts
#   bench_mpi               adam bench mpi at 2 ranks finds every rank count's results identical
#                           (each trial's wall time, a measurement, aside) and exits 0
#   stop_cancels            SIGINT to rank 0 of bench suite --mpi / optimize --mpi: the runs on
#                           the workers are cancelled, the command stops within 5 s
#   root_message            as root without Open MPI's opt-in, scripts/adam-mpirun explains how
#                           to allow it (exit 2); skipped (77) when not root
# Every mpirun is bounded by `timeout`, so a hang fails the test instead of stalling CI.
set -uo pipefail

CASE=${1:?case}
ADAM=${2:?adam}
SRC=${3:?source dir}
WORK=${4:?workdir}
rm -rf "$WORK"
mkdir -p "$WORK"
cd "$WORK" || exit 1

# Our tests run as root in CI; they opt in to Open MPI's root mode themselves.
if [ "$(id -u)" -eq 0 ] && [ "$CASE" != root_message ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
MPIRUN=(mpirun --oversubscribe --mca btl self,vader,tcp)
# Small, quick generations (about 5 s for the whole run on one core).
# The farm is what is tested here, not the physics: the old single-run physics keeps a run
# short, and 2 trials per evaluation make the trials travel over the wire.
# The seed's GA (--mutate all --invalid random) evaluates most of its population every
# generation, which keeps the farm busy (the default GA evaluates only its few children).
ARGS=(--pop 30 --generations 40 --seed 3 --time 10 --legacy-physics --trials 2 --mutate all --invalid random --quiet --no-report)

fail() {
  echo "mpi_test $CASE: FAILED: $*" >&2
  for f in "$WORK"/*.out; do [ -f "$f" ] && { echo "--- $f:" >&2; tail -30 "$f" >&2; }; done
  exit 1
}

# Everything of a run that must not depend on where it was evaluated.
same_run() {
  local a=$1 b=$2
  [ -f "$b/log.csv" ] || fail "$b has no log.csv"
  diff <(cut -d, -f1-12 "$a/log.csv") <(cut -d, -f1-12 "$b/log.csv") >/dev/null ||
    fail "log.csv of $b differs from $a: $(diff <(cut -d, -f1-12 "$a/log.csv") <(cut -d, -f1-12 "$b/log.csv") | head -4)"
  cmp -s "$a/best.adam" "$b/best.adam" || fail "best.adam of $b differs"
  for f in "$a"/best_gen*.adam; do cmp -s "$f" "$b/$(basename "$f")" || fail "$(basename "$f") of $b differs"; done
  diff -r "$a/population" "$b/population" >/dev/null || fail "population/ of $b differs"
  diff <(grep -v '"wall_s"' "$a/checkpoint.json") <(grep -v '"wall_s"' "$b/checkpoint.json") >/dev/null ||
    fail "checkpoint.json of $b differs"
}

# A stopped or stray rank of a failed case must not outlive the test.
victim=
cleanup() { [ -n "$victim" ] && kill -CONT "$victim" 2>/dev/null && kill -KILL "$victim" 2>/dev/null; return 0; }
trap cleanup EXIT

rows() { if [ -f "$1/log.csv" ]; then wc -l <"$1/log.csv"; else echo 0; fi; }

# PID of MPI rank $2 among the descendants of process $1 (timeout -> mpirun -> ranks).
rank_pid() {
  local p
  for p in $(pgrep -P "$1"); do
    if tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$2"; then
      echo "$p"
      return 0
    fi
    rank_pid "$p" "$2" && return 0
  done
  return 1
}

# Waits until run folder $1 has at least $2 log rows (header included); fails after 90 s.
wait_rows() {
  local i
  for i in $(seq 1 900); do
    [ "$(rows "$1")" -ge "$2" ] && return 0
    sleep 0.1
  done
  fail "$1 did not reach $2 log rows in 90 s"
}

reference() { "$ADAM" evolve "${ARGS[@]}" --threads 2 --out ref >ref.out 2>&1 || fail "the local reference run failed"; }

case "$CASE" in
search_equals_local)
  for a in map-elites afpo curiosity; do
    if [ "$a" = curiosity ]; then S=(--algorithm map-elites --selection curiosity); else S=(--algorithm "$a"); fi
    S+=(--evals 90 --pop 15 --seed 5 --time 10 --legacy-physics --trials 2 --quiet --no-report)
    "$ADAM" evolve "${S[@]}" --threads 2 --out "ref-$a" >"ref-$a.out" 2>&1 || fail "the local $a run failed"
    timeout -k 10 120 "${MPIRUN[@]}" -np 3 "$ADAM" evolve "${S[@]}" --threads 1 --mpi --out "np3-$a" >"np3-$a.out" 2>&1 ||
      fail "mpirun -np 3 $a failed (exit $?)"
    same_run "ref-$a" "np3-$a"
    for f in archive.csv evaluations.csv archive.json; do cmp -s "ref-$a/$f" "np3-$a/$f" || fail "$f of np3-$a differs"; done
    diff -r "ref-$a/archive" "np3-$a/archive" >/dev/null || fail "archive/ of np3-$a differs"
  done
  ;;
equals_local)
  reference
  timeout -k 10 120 "${MPIRUN[@]}" -np 3 "$ADAM" evolve "${ARGS[@]}" --threads 1 --mpi --out np3 >np3.out 2>&1 ||
    fail "mpirun -np 3 failed (exit $?)"
  same_run ref np3
  timeout -k 10 120 "${MPIRUN[@]}" -np 1 "$ADAM" evolve "${ARGS[@]}" --mpi --out np1 >np1.out 2>&1 || fail "mpirun -np 1 failed"
  same_run ref np1
  timeout 120 "$ADAM" evolve "${ARGS[@]}" --mpi --out single >single.out 2>&1 || fail "the singleton --mpi run failed"
  same_run ref single
  grep -q "not started by mpirun" single.out || fail "the singleton did not say it is one rank"
  # Started by mpirun without --mpi: refused (every rank would run the whole evolution).
  timeout -k 10 60 "${MPIRUN[@]}" -np 2 "$ADAM" evolve "${ARGS[@]}" --out nompi >nompi.out 2>&1 && fail "mpirun without --mpi was accepted"
  grep -q "without --mpi" nompi.out || fail "no message for mpirun without --mpi"
  ;;
worker_killed | worker_killed_recovery | worker_hung | worker_hung_recovery)
  reference
  extra=()
  signal=KILL
  case "$CASE" in *_recovery) extra=(--enable-recovery) ;; esac
  case "$CASE" in worker_hung*) signal=STOP ;; esac
  # The job's end after a death is mpirun's Ctrl-C path (interrupt_resume): 3 s for the note.
  [ "$CASE" = worker_killed ] && extra=(--mca odls_base_sigkill_timeout 3)
  timeout -k 10 150 "${MPIRUN[@]}" "${extra[@]}" -np 3 "$ADAM" evolve "${ARGS[@]}" --threads 1 --mpi --mpi-timeout 2 \
    --out run >run.out 2>&1 &
  mpirun_pid=$!
  wait_rows run 8
  victim=$(rank_pid "$mpirun_pid" 2) || fail "rank 2 not found"
  kill -"$signal" "$victim"
  start=$(date +%s)
  wait "$mpirun_pid"
  rc=$?
  took=$(($(date +%s) - start))
  [ "$rc" -eq 124 ] || [ "$rc" -eq 137 -a "$took" -gt 100 ] && fail "mpirun hung (killed by timeout)"
  echo "mpirun exit $rc, $took s after SIGKILL/SIGSTOP of rank 2 (pid $victim)"
  if [ "$CASE" = worker_killed ]; then
    # Plain mpirun ends the job when a rank dies: rank 0 gets SIGTERM and says what to do.
    if [ "$(rows run)" -lt 42 ]; then
      [ "$rc" -ne 0 ] || fail "an interrupted job exited 0"
      grep -q "got SIGTERM" run.out || fail "rank 0 did not say why it stopped"
      grep -q "evolve --resume run" run.out || fail "rank 0 did not say how to resume (mpirun exit $rc)"
      [ -f run/checkpoint.json ] || fail "no checkpoint after the kill"
      "$ADAM" evolve --resume run --quiet --no-report >resume.out 2>&1 || fail "the local --resume failed"
    fi
  else
    [ "$rc" -eq 0 ] || fail "the run did not finish on the live ranks (mpirun exit $rc)"
    grep -q "rank 2 (host .*marked lost" run.out || fail "rank 0 did not report the lost rank 2"
    # On a loaded machine the healthy rank may be lost too (its work then goes to rank 0):
    # the result must not change either way.
    grep -q "went on without [12] rank" run.out || fail "no end-of-run summary of the lost rank"
  fi
  same_run ref run
  ;;
interrupt_resume)
  reference
  # Open MPI 4.1.4 answers Ctrl-C by waiting odls_base_sigkill_timeout (1 s by default),
  # then SIGTERM to every rank, then SIGKILL after the same time again (measured; docs/mpi.md).
  # With 1 s, rank 0 once failed to get its note out within that second on a loaded CI
  # machine (parallel ctest beside Chromium) and run.out stayed empty. 3 s keep the test
  # about our note, not the scheduler; interrupted at generation 5 the SIGTERM still comes
  # well before the run's end (6.6 s for 40 generations when idle, longer when loaded).
  timeout -k 10 120 "${MPIRUN[@]}" --mca odls_base_sigkill_timeout 3 -np 3 "$ADAM" evolve "${ARGS[@]}" --threads 1 --mpi --out run >run.out 2>&1 &
  mpirun_pid=$!
  wait_rows run 5
  kill -INT "$(pgrep -P "$mpirun_pid" -x mpirun || echo "$mpirun_pid")"
  wait "$mpirun_pid"
  rc=$?
  [ "$rc" -eq 124 ] && fail "mpirun hung after Ctrl-C"
  [ "$(rows run)" -lt 42 ] || fail "the run finished before the interrupt; make it longer"
  [ -f run/checkpoint.json ] || fail "no checkpoint after Ctrl-C"
  grep -q "evolve --resume run" run.out || fail "rank 0 did not say how to resume (mpirun exit $rc)"
  timeout -k 10 120 "${MPIRUN[@]}" -np 3 "$ADAM" evolve --resume run --threads 1 --mpi --quiet --no-report >resume.out 2>&1 ||
    fail "--resume under mpirun failed"
  same_run ref run
  ;;
suite)
  # --trials and --trial-seed travel with each job (the shared simulation options).
  SARGS=(--data "$SRC/data" --tasks quad_phase --methods LN_BOBYQA,GN_CRS2_LM,random --seeds 2 --budget 12 --time 2
         --trials 2 --trial-seed 3 --quiet)
  "$ADAM" bench suite "${SARGS[@]}" --workers 1 --out local >local.out 2>&1 || fail "the local suite failed"
  timeout -k 10 150 "${MPIRUN[@]}" -np 3 "$ADAM" bench suite "${SARGS[@]}" --workers 1 --mpi --out mpi >mpi.out 2>&1 ||
    fail "the MPI suite failed"
  strip() { tail -n +2 "$1/runs.csv" | cut -d, -f1-4,6- | sort; }
  [ "$(strip local | wc -l)" -ge 5 ] || fail "the local suite recorded too few runs"
  diff <(strip local) <(strip mpi) >/dev/null || fail "runs.csv differs: $(diff <(strip local) <(strip mpi) | head -4)"
  diff local/table.md mpi/table.md >/dev/null || fail "table.md differs"
  cmp -s local/settings.json mpi/settings.json || fail "settings.json differs"
  grep -q '"trials": 2' mpi/settings.json || fail "settings.json does not record --trials"
  ;;
optimize)
  OARGS=("$SRC/data/quadruped.adam" --params phase --algorithm LN_BOBYQA --evals 15 --time 2 --restarts 4 --seed 9 --quiet)
  "$ADAM" optimize "${OARGS[@]}" --threads 2 --out local.adam --trace local.csv >local.out 2>&1 || fail "local restarts failed"
  timeout -k 10 150 "${MPIRUN[@]}" -np 3 "$ADAM" optimize "${OARGS[@]}" --mpi --out mpi.adam --trace mpi.csv >mpi.out 2>&1 ||
    fail "restarts over MPI failed"
  cmp -s local.adam mpi.adam || fail "the refined robot differs"
  cmp -s local.csv mpi.csv || fail "the trace differs"
  ;;
bench_mpi)
  timeout -k 10 150 "${MPIRUN[@]}" -np 2 "$ADAM" bench mpi --pop 4 --time 0.5 --repeats 1 --generations 1 \
    >bench.out 2>&1 || fail "bench mpi failed"
  grep -q "results identical at every rank count: yes" bench.out || fail "bench mpi found results that differ"
  ;;
stop_cancels)
  # SIGINT to rank 0 alone (mpirun's own Ctrl-C SIGTERMs every rank): rank 0 cancels the
  # jobs its workers are running, so runs of a huge budget stop within seconds, not at
  # their end; nothing cut short is recorded, and the same command continues.
  SARGS=(--data "$SRC/data" --tasks quad_phase --methods random --seeds 4 --evals 100000 --time 1 --settle 0 --trials 1
         --workers 1 --quiet)
  # interrupt_root WHAT: 4 s into the mpirun started last, SIGINT to its rank 0; sets rc and
  # took_ms. Without the cancel a run of this budget takes minutes; 15 s leaves room for a
  # loaded machine's MPI teardown (2 s when quiet).
  interrupt_root() {
    mpirun_pid=$!
    sleep 4  # both workers deep in a run
    root=$(rank_pid "$mpirun_pid" 0) || fail "rank 0 of $1 not found"
    start=$(date +%s%N)
    kill -INT "$root"
    wait "$mpirun_pid"
    rc=$?
    took_ms=$((($(date +%s%N) - start) / 1000000))
    echo "$1 --mpi: mpirun exit $rc, $took_ms ms after SIGINT to rank 0"
    [ "$rc" -eq 124 ] && fail "$1 did not stop (killed by timeout)"
    [ "$took_ms" -le 15000 ] || fail "$1 took $took_ms ms to stop"
  }
  timeout -k 10 120 "${MPIRUN[@]}" -np 3 "$ADAM" bench suite "${SARGS[@]}" --mpi --out suite >suite.out 2>&1 &
  interrupt_root "bench suite"
  [ "$rc" -ne 0 ] || fail "an interrupted suite exited 0"
  grep -q "continue with: adam bench suite" suite.out || fail "rank 0 did not say how to continue"
  [ ! -e suite/.lock ] || fail ".lock left behind"
  [ "$(wc -l <suite/runs.csv)" -eq 1 ] || fail "runs cut short were recorded: $(tail -n +2 suite/runs.csv | cut -c1-80)"
  # The same for the restarts of adam optimize: the best so far is written.
  OARGS=("$SRC/data/quadruped.adam" --params phase --evals 100000 --time 1 --settle 0 --trials 1 --restarts 4 --threads 1
         --quiet)
  timeout -k 10 120 "${MPIRUN[@]}" -np 3 "$ADAM" optimize "${OARGS[@]}" --mpi --out tuned.adam >optimize.out 2>&1 &
  interrupt_root optimize
  [ -s tuned.adam ] || fail "optimize wrote no best so far"
  grep -q "interrupted after" optimize.out || fail "optimize did not say what is kept"
  ;;
root_message)
  [ "$(id -u)" -eq 0 ] || { echo "not root: nothing to test"; exit 77; }
  env -u OMPI_ALLOW_RUN_AS_ROOT -u OMPI_ALLOW_RUN_AS_ROOT_CONFIRM timeout 60 "$SRC/scripts/adam-mpirun" -np 2 \
    "$ADAM" evolve "${ARGS[@]}" --mpi --out never >root.out 2>&1
  rc=$?
  [ "$rc" -eq 2 ] || fail "expected exit 2, got $rc"
  grep -q -- "--allow-run-as-root" root.out || fail "the message does not name --allow-run-as-root"
  grep -q "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1" root.out || fail "the message does not name the variables"
  [ ! -e never ] || fail "a run started although mpirun could not"
  # With the opt-in the wrapper runs mpirun (with --enable-recovery) and the run works.
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 timeout 120 "$SRC/scripts/adam-mpirun" --oversubscribe \
    -np 2 "$ADAM" evolve --pop 10 --generations 3 --time 1 --quiet --no-report --mpi --out allowed >allowed.out 2>&1 ||
    fail "adam-mpirun with the opt-in failed"
  [ -f allowed/best.adam ] || fail "no result with the opt-in"
  ;;
*)
  echo "unknown case $CASE" >&2
  exit 2
  ;;
esac
echo "mpi_test $CASE: ok"
