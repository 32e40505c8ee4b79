#!/usr/bin/env bash
# The README's "Using it" block and docs/cli.md's examples run from a folder outside the
# clone (issue 29, the goal): every `build/adam ...` line of the README block is extracted
# and run as written, with `build/adam` the built program, `data/` the clone's data folder
# (the --data-style option bench suite needs outside the clone) and the budgets made tiny
# (the values are replaced, never added twice: a repeated option is refused). Then the
# README's promise is checked: the block writes only under runs/. docs/cli.md's examples
# are a maintained list below; each is looked up in docs/cli.md first, so that an example
# changed there without changing the list fails here.
# usage: cli_docs_examples_test.sh ADAM SOURCE_DIR
set -u
ADAM=$(realpath "$1")
SRC=$(realpath "$2")
# check, check_in, contains, lacks, ok (their files go to $T, outside the folder checked)
. "$(dirname "$0")/assert.sh"
WORK="$T/elsewhere"
mkdir "$WORK"
cd "$WORK" || exit 1

# set_option WORDS... : in the array CMD, give option $1 the value $2 (replace it, or append it).
set_option() {
  local name=$1 value=$2 i
  for i in "${!CMD[@]}"; do
    if [ "${CMD[$i]}" = "$name" ]; then CMD[$((i + 1))]=$value; return; fi
  done
  CMD+=("$name" "$value")
}

# The README block: the indented lines of "## Using it" up to the next paragraph.
sed -n '/^## Using it/,/^The whole refinement suite/p' "$SRC/README.md" | grep '^    build/adam ' |
  sed 's/^    //; s/ \{2,\}#.*$//' >"$T/readme_commands"
n=$(wc -l <"$T/readme_commands")
ok "the README block has its commands ($n)" test "$n" -ge 15

# Every build has `adam bench` (the sanitizer build too); an adam without it skips its lines.
HAS_BENCH=1
"$ADAM" bench suite --help >/dev/null 2>&1 || HAS_BENCH=0
[ "$HAS_BENCH" = 1 ] || echo "this adam has no adam bench suite: the README's bench lines skipped"
while IFS= read -r line; do
  read -r -a CMD <<<"$line"
  [ "$HAS_BENCH" = 0 ] && [ "${CMD[1]}" = bench ] && continue
  CMD[0]=$ADAM
  for i in "${!CMD[@]}"; do CMD[$i]=${CMD[$i]/#data\//$SRC/data/}; done
  sub=${CMD[1]}
  [ "$sub" = bench ] && sub="bench ${CMD[2]}"
  # Tiny budgets, per command (what the line means is kept: its options, files and outputs).
  case "$sub" in
    simulate | view) set_option --time 0.5; set_option --trials 1; set_option --settle 0 ;;
    fidelity) set_option --time 0.5; set_option --trials 2; set_option --protocol-trials 1; set_option --settle 0 ;;
    evolve)
      set_option --pop 4; set_option --time 0.5; set_option --trials 1; set_option --settle 0
      if printf '%s\n' "${CMD[@]}" | grep -qx -- --evals; then set_option --evals 8; else set_option --generations 2; fi
      if printf '%s\n' "${CMD[@]}" | grep -qx -- --refine; then set_option --refine-evals 3; set_option --refine-every 1; fi
      CMD+=(--quiet) ;;
    optimize) set_option --evals 3; set_option --time 0.5; set_option --trials 1; set_option --settle 0 ;;
    "bench sim") set_option --steps 20; set_option --repeats 1 ;;
    "bench accuracy") set_option --time 0.02; set_option --trials 1 ;;
    "bench suite")
      set_option --seeds 1; set_option --evals 2; set_option --time 0.5; set_option --trials 1; set_option --settle 0
      set_option --data "$SRC/data"; CMD+=(--quiet) ;;
  esac
  "${CMD[@]}" >"$T/out" 2>"$T/err"
  rc=$?
  # fidelity's exit 1 is its verdict (untrustworthy at half a second), not a failure to run.
  if [ "$rc" -eq 0 ] || { [ "$sub" = fidelity ] && [ "$rc" -eq 1 ] && grep -q '^verdict: ' "$T/out"; }; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    echo "FAIL README: $line"
    echo "  ran: ${CMD[*]} (exit $rc)"
    sed 's/^/  | /' "$T/out" "$T/err" | head -20
  fi
  lacks "README, no surprise on stderr: $line" "$T/err" "terminate called"
done <"$T/readme_commands"
# "every command below writes only under runs/": nothing else appeared in the folder.
ok "the README block wrote only runs/ ($(ls -A | tr '\n' ' '))" test "$(ls -A)" = runs
ok "the block's outputs are there" test -f runs/first/best.adam -a -f runs/worm.html -a -f runs/quadruped.urdf \
  -a -f runs/tuned.adam -a -f runs/map/archive.csv
if [ "$HAS_BENCH" = 1 ]; then
  ok "bench accuracy's figure is there" test -f runs/accuracy.svg
  ok "bench suite went under runs/" test -n "$(ls -d runs/suite-* 2>/dev/null)"
fi
# The README's next step: continue the first run.
check "README: --resume runs/first continues" 0 "$ADAM" evolve --resume runs/first --generations 3 --quiet --no-report

# ---- docs/cli.md's examples: each is quoted from docs/cli.md and run -------------------
documented() {  # documented TEXT: the example is in docs/cli.md as written here
  if grep -qF -- "$1" "$SRC/docs/cli.md"; then pass=$((pass + 1)); else
    fail=$((fail + 1)); echo "FAIL docs/cli.md no longer says: $1"; fi
}
W="$SRC/data/worm.adam"
documented 'adam simulate: --time: -1 is out of range: expected a finite time >= 0'
check "cli.md: simulate --json --time -1" 2 "$ADAM" simulate --json --time -1 "$W"
contains "cli.md: the --json error" "$T/out" '"message": "adam simulate: --time: -1 is out of range: expected a finite time >= 0"'
documented "unknown option '--tim' (did you mean --time?)"
check "cli.md: --tim" 2 "$ADAM" simulate "$W" --tim 1
contains "cli.md: --tim hint" "$T/err" "unknown option '--tim' (did you mean --time?)"
documented "adam: unknown command 'simulte' (did you mean simulate?)"
check "cli.md: simulte" 2 "$ADAM" simulte "$W"
contains "cli.md: simulte hint" "$T/err" "adam: unknown command 'simulte' (did you mean simulate?)"
documented "adam bench: unknown bench subcommand 'acuracy' (did you mean accuracy?)"
check "cli.md: acuracy" 2 "$ADAM" bench acuracy
contains "cli.md: acuracy hint" "$T/err" "unknown bench subcommand 'acuracy' (did you mean accuracy?)"
documented '`--format MJCF`'
check "cli.md: --format MJCF" 0 "$ADAM" export "$W" --format MJCF
documented '`--trial-seed: -1 is out of range: expected a number >= 0`'
check "cli.md: --trial-seed -1" 2 "$ADAM" simulate "$W" --trial-seed -1
contains "cli.md: --trial-seed -1 message" "$T/err" "--trial-seed: -1 is out of range: expected a number >= 0"
documented '`--time: inf is not a finite number`'
check "cli.md: --time inf" 2 "$ADAM" simulate "$W" --time inf
contains "cli.md: --time inf message" "$T/err" "--time: inf is not a finite number"
documented '`--time: '"'"'abc'"'"' is not a number`'
check "cli.md: --time abc" 2 "$ADAM" simulate "$W" --time abc
contains "cli.md: --time abc message" "$T/err" "--time: 'abc' is not a number"
documented '`x.adam: cannot open the file: No such file or directory`'
check "cli.md: a missing file" 2 "$ADAM" check x.adam
contains "cli.md: a missing file's message" "$T/err" "x.adam: cannot open the file: No such file or directory"
documented '`--out no/dir/x.adam: the folder no/dir does not exist`'
check "cli.md: optimize --out no/dir" 2 "$ADAM" optimize "$W" --params phase --out no/dir/x.adam
contains "cli.md: --out no/dir message" "$T/err" "--out no/dir/x.adam: the folder no/dir does not exist"
documented 'for f in *.adam; do adam check "$f" \|\| echo "$f"; done'
cp "$SRC/data/worm.adam" "$SRC/data/snake.adam" .
printf 'STRUCTURE\n  Ha\n    P1(Hc)\n    P5(Hb)\nPARAMETERS\n  Hb.initAngle(-90)\n' >folded.adam
for f in *.adam; do "$ADAM" check "$f" >/dev/null 2>&1 || echo "$f"; done >"$T/loop"
ok "cli.md: the shell loop names the invalid robot only" test "$(cat "$T/loop")" = folded.adam
documented '`export PATH=$PWD/build:$PATH`'
documented '`adam view DIR` of a folder that is no run says `DIR is not an evolve run folder (no settings.json, no log.csv)`'
mkdir notarun
check "cli.md: view of a folder that is no run" 2 "$ADAM" view notarun
contains "cli.md: view's message" "$T/err" "notarun is not an evolve run folder (no settings.json, no log.csv)"
documented 'adam fidelity FILE'
# The check best.adam's hint gives reaches best.adam's own verdict (exit 1 when not trustworthy).
want=0
grep -q '^// fidelity: .*NOT trustworthy' runs/first/best.adam && want=1
check "cli.md: the champion's check, as best.adam says it" "$want" "$ADAM" fidelity runs/first/best.adam --threads 2
contains "cli.md: the check names the recorded protocol" "$T/err" "scored by the protocol runs/first/best.adam records"

finish
