# Assertions shared by the CLI test scripts: each counts into $pass / $fail and prints what
# it saw when it fails. Sourcing this file starts the count (pass=0, fail=0) and makes T, the
# script's scratch folder, removed when the script exits; the script ends with `finish`.
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0
fail=0

finish() {  # finish: prints the counts; the script's exit status, 0 when nothing failed
  echo "$pass passed, $fail failed"
  [ "$fail" -eq 0 ]
}

check() {  # check NAME EXPECTED_RC COMMAND...: stdout in $T/out, stderr in $T/err
  local name=$1 want=$2
  shift 2
  "$@" >"$T/out" 2>"$T/err"
  local rc=$?
  if [ "$rc" -eq "$want" ]; then pass=$((pass + 1)); else
    fail=$((fail + 1))
    echo "FAIL $name: exit $rc, expected $want"
    sed 's/^/  | /' "$T/out" "$T/err" | head -20
  fi
}
check_in() {  # check_in NAME EXPECTED_RC INPUT_FILE COMMAND...: like check, with stdin from INPUT_FILE
  local name=$1 want=$2 input=$3
  shift 3
  "$@" <"$input" >"$T/out" 2>"$T/err"
  local rc=$?
  if [ "$rc" -eq "$want" ]; then pass=$((pass + 1)); else
    fail=$((fail + 1))
    echo "FAIL $name: exit $rc, expected $want"
    sed 's/^/  | /' "$T/out" "$T/err" | head -20
  fi
}
contains() {  # contains NAME FILE TEXT
  if grep -qF -- "$3" "$2"; then pass=$((pass + 1)); else
    fail=$((fail + 1))
    echo "FAIL $1: '$3' not in $(basename "$2"):"
    sed 's/^/  | /' "$2" | head -20
  fi
}
lacks() {  # lacks NAME FILE TEXT
  if grep -qF -- "$3" "$2"; then
    fail=$((fail + 1))
    echo "FAIL $1: '$3' in $(basename "$2"):"
    sed 's/^/  | /' "$2" | head -20
  else pass=$((pass + 1)); fi
}
ok() {  # ok NAME CONDITION...
  local name=$1
  shift
  if "$@"; then pass=$((pass + 1)); else
    fail=$((fail + 1))
    echo "FAIL $name"
  fi
}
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
