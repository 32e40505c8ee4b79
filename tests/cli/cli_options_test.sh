#!/usr/bin/env bash
# Walks every subcommand's --help and checks that the options they share are spelled, and
# default, as docs/cli.md says (issue 14): the simulation options on every command that
# simulates, --threads where workers run, -o/--out and --force where files are written,
# --json, --evals, --seed 1, --time 10, one --mpi-timeout default, no issue numbers.
# usage: cli_options_test.sh ADAM
set -u
ADAM=$1
. "$(dirname "$0")/assert.sh"

help_of() {  # help_of SUBCOMMAND...: the help text in $T/help.txt (each command asked once)
  local cache="$T/help-${*// /_}.txt"
  if [ ! -f "$cache" ]; then
    "$ADAM" "$@" --help >"$cache" 2>&1
    local rc=$?
    if [ "$rc" -ne 0 ]; then
      fail=$((fail + 1))
      echo "FAIL adam $* --help: exit $rc"
    fi
  fi
  cp "$cache" "$T/help.txt"
}
has() {  # has COMMAND OPTION [DEFAULT]: OPTION (one of its names) is in the help, with =DEFAULT
  local cmd=$1 opt=$2 def=${3-}
  local line
  line=$(grep -E "^ +(-[a-zA-Z],)?(--[a-z-]+,)*${opt}([ ,]|$)" "$T/help.txt" | head -1)
  if [ -z "$line" ]; then
    fail=$((fail + 1))
    echo "FAIL adam $cmd: no $opt in --help"
    return
  fi
  if [ -n "$def" ] && ! grep -qE "=${def}( |$)" <<<"$line"; then
    fail=$((fail + 1))
    echo "FAIL adam $cmd: $opt does not default to $def: $line"
    return
  fi
  pass=$((pass + 1))
}
no_issue_numbers() {
  if grep -qiE "issue [0-9]" "$T/help.txt"; then
    fail=$((fail + 1))
    echo "FAIL adam $1: --help names an issue: $(grep -iE 'issue [0-9]' "$T/help.txt" | head -1)"
  else pass=$((pass + 1)); fi
}

# Every command that simulates a robot: the shared simulation options, spelled alike.
for cmd in simulate evolve optimize view render fidelity; do
  help_of "$cmd"
  has "$cmd" --time 10
  has "$cmd" --dt 0.01
  has "$cmd" --trials
  has "$cmd" --trial-seed 1
  has "$cmd" --settle
  has "$cmd" --statistic
  has "$cmd" --max-torque
  has "$cmd" --legacy-physics
  no_issue_numbers "$cmd"
done
# --seed: the trials' seed on the commands without a random search of their own, the
# search's seed (default 1) on evolve and optimize.
for cmd in simulate view render; do help_of "$cmd"; has "$cmd" --seed 1; done
for cmd in evolve optimize; do help_of "$cmd"; has "$cmd" --seed 1; done

# Workers: --threads (0: all cores); the suite keeps --workers as an alias.
for cmd in evolve fidelity; do help_of "$cmd"; has "$cmd" --threads 0; done
# Every build has the suite (adam_suite, optim/suite); the check guards an adam without it.
HAVE_SUITE=0
"$ADAM" bench suite --help >/dev/null 2>&1 && HAVE_SUITE=1
if [ "$HAVE_SUITE" = 1 ]; then
  help_of bench suite
  has "bench suite" --threads 0
  has "bench suite" --workers 0
  has "bench suite" --time 10
  has "bench suite" --evals 200
  has "bench suite" --budget 200
  has "bench suite" -o
  no_issue_numbers "bench suite"
fi
help_of optimize
has optimize --evals
has optimize --budget

# Outputs: -o/--out where a command writes a file or folder; --force to overwrite.
for cmd in view render evolve optimize; do help_of "$cmd"; has "$cmd" --out; has "$cmd" -o; has "$cmd" --force; done
help_of simulate
has simulate --record
has simulate -o
has simulate --out
has simulate --force

# --json where a command prints a result.
for cmd in check simulate evolve optimize fidelity; do help_of "$cmd"; has "$cmd" --json; done
help_of bench sim
has "bench sim" --json

# One --mpi-timeout default.
MPI_CMDS=(evolve optimize)
[ "$HAVE_SUITE" = 1 ] && MPI_CMDS+=("bench suite")
for cmd in "${MPI_CMDS[@]}"; do
  # shellcheck disable=SC2086
  help_of $cmd
  has "$cmd" --mpi-timeout 60
done

# The gene table (optim/include/adam/genes.hpp, issue 30 item 4): adam evolve --range lists
# every GA range with its default interval, adam optimize --params every tunable gene with
# its search bounds and the groups. Today's numbers, written out.
help_names() {  # help_names COMMAND ENTRY...: each ENTRY is a fixed string of the help
  local cmd=$1 entry
  shift
  for entry in "$@"; do
    if grep -qF -- "$entry" "$T/help.txt"; then
      pass=$((pass + 1))
    else
      fail=$((fail + 1))
      echo "FAIL adam $cmd --help does not name '$entry'"
    fi
  done
}
help_of evolve
help_names evolve "init_angle=-150:150 degrees" "stop=0:150 degrees" "fmax=0:200 N·m" "amplitude=0:180 degrees" \
  "frequency=0.1:3 Hz" "phase=0:360 degrees" "spring=0:1000 N·m/rad" "damping=0:100 N·m·s/rad" \
  "coupling=0:10 1/s" "phase_bias=-180:180 degrees" "feedback=-10:10 rad/s" "tau=0.02:1 s" "bias=-2:2" \
  "weight=-3:3"
help_of optimize
help_names optimize "init_angle [-150, 150] degrees" "lo_stop [0, 150] degrees" "hi_stop [0, 150] degrees" \
  "fmax [0, 10000] N·m" "amplitude [0, 180] degrees" "frequency [0, 5] Hz" "phase [-180, 180) degrees, periodic" \
  "coupling [0, 10] 1/s" "phase_bias [-180, 180) degrees, periodic" "feedback [-10, 10] rad/s" "tau [0.02, 2] s" \
  "bias [-3, 3]" "weight [-5, 5]" "couplings = coupling,phase_bias" "weights = bias,weight" "initAngle" "loStop" \
  "hiStop"

# The rest of the subcommands answer --help without naming issues.
for cmd in check fmt bench "bench sim" "bench mpi"; do
  # shellcheck disable=SC2086
  help_of $cmd
  no_issue_numbers "$cmd"
done

finish
