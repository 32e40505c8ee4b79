#!/usr/bin/env bash
# The unit tests under AddressSanitizer + UndefinedBehaviorSanitizer, in a second build
# directory (build-asan/, the Google Benchmark programs off; adam bench and its libraries are
# built and tested like the rest). Any report fails: UBSan does not recover, ASan
# aborts, LeakSanitizer runs at exit. docs/reliability.md.
#
#   scripts/ci_sanitizers.sh            configure (once), build, run ctest -LE 'soak|browser|mpi'
#
# Build type RelWithDebInfo at -O1 -g without NDEBUG, so assertions stay on. Third-party
# libraries (ODE, FCL, CGAL, NLopt) are Debian's uninstrumented builds; header-only code of
# theirs (Eigen, CGAL, FCL's templates) is instrumented with ours. A report that comes from
# a third-party library's own code is suppressed by name in scripts/sanitizers/ (each entry
# says why), never by turning a check off.
set -euo pipefail

cd "$(dirname "$0")/.."
ROOT=$(pwd)
BUILD="${ADAM_ASAN_BUILD_DIR:-$ROOT/build-asan}"
JOBS="${ADAM_JOBS:-2}"
SAN="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
# Eigen allocates by hand (a pointer shifted in a malloc'd block) when __SANITIZE_ADDRESS__ is
# set, and with malloc itself otherwise, as Debian's uninstrumented libpagmo does: a
# pagmo::cmaes built in libpagmo and destroyed in our code (adam bench suite) was freed
# 8 bytes off (heap-buffer-overflow in handmade_aligned_free). One convention for all:
# glibc's and ASan's malloc both return 16-byte aligned blocks on x86-64, and Eigen's
# assertion (on in this build) checks it.
EIGEN_ABI="-DEIGEN_MALLOC_ALREADY_ALIGNED=1"

start=$(date +%s)
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  mkdir -p "$BUILD"
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
    -DCMAKE_C_FLAGS="$SAN" -DCMAKE_CXX_FLAGS="$SAN $EIGEN_ABI" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DADAM_BUILD_TESTS=ON -DADAM_BUILD_BENCHMARKS=OFF -DADAM_BUILD_PYTHON=OFF \
    >"$BUILD/configure.log" 2>&1 || { cat "$BUILD/configure.log" >&2; exit 1; }
fi
cmake --build "$BUILD" -j "$JOBS" >"$BUILD/build.log" 2>&1 || { tail -50 "$BUILD/build.log" >&2; exit 1; }
built=$(date +%s)
echo "ci_sanitizers: built in $((built - start)) s"

SUPP="$ROOT/scripts/sanitizers"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1:suppressions=$SUPP/ubsan.supp}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$SUPP/lsan.supp:print_suppressions=0}"

set +e
ctest --test-dir "$BUILD" --output-on-failure -j "$JOBS" -LE 'soak|browser|mpi|crash' >"$BUILD/ctest.log" 2>&1
rc=$?
set -e
tail -15 "$BUILD/ctest.log"
echo "ci_sanitizers: tests ran in $(($(date +%s) - built)) s; total $(($(date +%s) - start)) s"
if [ $rc -ne 0 ]; then
  echo "ci_sanitizers: FAILED; sanitizer reports:" >&2
  grep -n -A30 -E "ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:" "$BUILD/ctest.log" | head -200 >&2 || true
  exit 1
fi
