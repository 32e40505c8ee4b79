#!/usr/bin/env bash
# Builds Adam's libFuzzer targets with clang (ASan + UBSan) in build-fuzz/ and runs each one
# for a bounded time; fails on any crash, timeout or out-of-memory. docs/reliability.md.
#
#   scripts/ci_fuzz.sh [SECONDS_PER_TARGET]      default 60 (env ADAM_FUZZ_SECONDS)
#
# Each target starts from its working corpus build-fuzz/corpus/<target>/ (kept between local
# runs), the seeds data/*.adam, fuzz/seeds/<target>/ and fuzz/regressions/<target>/, with the
# dictionary fuzz/adam.dict. A failing input is left in build-fuzz/artifacts/<target>/: copy
# it into fuzz/regressions/<target>/ (it then runs as a CTest test in every build).
# Needs: clang-14 libclang-rt-14-dev (Debian).
set -euo pipefail

cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD="${ADAM_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
SECONDS_PER_TARGET="${1:-${ADAM_FUZZ_SECONDS:-60}}"
JOBS="${ADAM_JOBS:-2}"
TARGETS=(parse roundtrip validate)
CC_BIN="${ADAM_FUZZ_CC:-clang-14}"
CXX_BIN="${ADAM_FUZZ_CXX:-clang++-14}"

start=$(date +%s)
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  mkdir -p "$BUILD"
  # -O2 -g without NDEBUG: our assertions stay on; Eigen's per-coefficient index checks
  # (EIGEN_NO_DEBUG) are off: under coverage instrumentation they cost 10x the speed, and
  # AddressSanitizer still sees any out-of-bounds access.
  cmake -S "$ROOT" -B "$BUILD" \
    -DCMAKE_C_COMPILER="$CC_BIN" -DCMAKE_CXX_COMPILER="$CXX_BIN" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g -DEIGEN_NO_DEBUG" \
    -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=all -fno-omit-frame-pointer" \
    -DCMAKE_C_FLAGS="-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=all -fno-omit-frame-pointer" \
    -DADAM_BUILD_TESTS=OFF -DADAM_BUILD_BENCHMARKS=OFF -DADAM_BUILD_PYTHON=OFF -DADAM_FUZZ=ON \
    >"$BUILD/configure.log" 2>&1 || { cat "$BUILD/configure.log" >&2; exit 1; }
fi
cmake --build "$BUILD" -j "$JOBS" --target "${TARGETS[@]/#/adam_fuzz_}" >"$BUILD/build.log" 2>&1 ||
  { tail -50 "$BUILD/build.log" >&2; exit 1; }
built=$(date +%s)
echo "ci_fuzz: built in $((built - start)) s; ${SECONDS_PER_TARGET} s per target"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

failed=()
summary=()
for t in "${TARGETS[@]}"; do
  corpus="$BUILD/corpus/$t"
  artifacts="$BUILD/artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  seeds=("$ROOT/data" "$ROOT/fuzz/regressions/$t")
  [ -d "$ROOT/fuzz/seeds/$t" ] && seeds+=("$ROOT/fuzz/seeds/$t")
  log="$BUILD/fuzz_$t.log"
  set +e
  "$BUILD/fuzz/adam_fuzz_$t" -max_total_time="$SECONDS_PER_TARGET" -timeout=5 -rss_limit_mb=2048 \
    -max_len=8192 -dict="$ROOT/fuzz/adam.dict" -artifact_prefix="$artifacts/" -print_final_stats=1 \
    "$corpus" "${seeds[@]}" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || true)
  speed=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || true)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || true)
  files=$(find "$corpus" -type f | wc -l)
  line="$t: ${execs:-?} inputs executed (${speed:-?}/s), coverage ${cov:-?} edges, corpus $files files"
  if [ $rc -ne 0 ]; then
    line="$line: FAILED (exit $rc)"
    failed+=("$t")
    echo "---- $log (tail)" >&2
    tail -60 "$log" >&2
    echo "---- failing input(s) in $artifacts/: copy into fuzz/regressions/$t/" >&2
    ls -l "$artifacts" >&2
  fi
  summary+=("$line")
  echo "ci_fuzz: $line"
done
echo "ci_fuzz: total $(($(date +%s) - start)) s"
[ ${#failed[@]} -eq 0 ] || { echo "ci_fuzz: FAILED: ${failed[*]}" >&2; exit 1; }
