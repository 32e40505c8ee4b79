# Assertions shared by the CLI test scripts: each counts into $pass / $fail and prints what
# it saw when it fails. The sourcing script sets T (its scratch folder), pass=0 and fail=0,
# and ends with `echo "$pass passed, $fail failed"`.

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
