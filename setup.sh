#!/usr/bin/env bash
# Sets Adam up on a Debian machine and runs one job.
#
#   ./setup.sh demo    install what is missing, build (Release), run the main job
#   ./setup.sh test    install what is missing, build (Release), run the whole test suite
#   ./setup.sh build   install what is missing and build
#
# Idempotent: packages are installed only when missing (apt-get, as root or with sudo),
# and the build is incremental. Quiet when everything is already there.
# scripts/setup_web.sh does the same for the web side (Node.js, npm, Chromium, web/'s
# pinned npm packages, which the build embeds into the replay pages).
set -euo pipefail

cd "$(dirname "$0")"
ROOT=$(pwd)
BUILD="${ADAM_BUILD_DIR:-$ROOT/build}"
JOBS="${ADAM_JOBS:-$(nproc)}"

# Debian packages of every dependency (cmake/Dependencies.cmake lists how each is found).
PACKAGES=(
  build-essential cmake pkg-config
  libode-dev libfcl-dev libeigen3-dev libnlopt-cxx-dev libcgal-dev
  libopenmpi-dev openmpi-bin
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev
  libmujoco-dev libpagmo-dev
  clang-14 libclang-rt-14-dev strace liburdfdom-tools
  python3 python3-scipy   # python3-scipy: the suite's statistics are recomputed by scipy in a test
  python3-dev pybind11-dev python3-numpy python3-pytest   # the Python module (src/python, docs/python.md)
)

install_missing() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "setup: installing ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 2; }
    sudo="sudo"
  fi
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

build() {
  if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >"$BUILD.configure.log" 2>&1 ||
      { cat "$BUILD.configure.log" >&2; exit 1; }
  fi
  cmake --build "$BUILD" -j "$JOBS" >"$BUILD.build.log" 2>&1 || { tail -50 "$BUILD.build.log" >&2; exit 1; }
}

demo() {
  # The main job: a short evolution from random robots (the seed's chapter 6) under the
  # evaluation protocol (docs/simulation.md), its champion's fidelity check, then where to
  # find the best robot and how to look at it.
  local adam="$BUILD/adam"
  local out="runs/demo-$(date +%Y%m%d-%H%M%S)"
  echo "== adam check data/quadruped.adam (the seed's quadruped: parse, place, validate)"
  "$adam" check data/quadruped.adam
  echo
  echo "== adam evolve --pop 60 --generations 30 --seed 1 --out $out"
  "$adam" evolve --pop 60 --generations 30 --seed 1 --out "$out" --progress
  echo
  echo "== adam fidelity $out/best.adam   (held-out trials, finer steps, the exact solver, energy audit)"
  "$adam" fidelity "$out/best.adam" || true
  echo
  echo "Look at the best robot:"
  echo "  $adam simulate $out/best.adam --record $out/best.html   # then open $out/best.html"
  echo "  open $out/report.html                                     # fitness curves and the best robot"
}

run_tests() {
  # The default suite; long suites carry CTest labels (soak: a million robots, crash: 400
  # kills) and stay out of it (docs/reliability.md runs them).
  ctest --test-dir "$BUILD" --output-on-failure -j "$JOBS" -LE 'soak|crash'
}

case "${1:-demo}" in
  demo) install_missing; bash scripts/setup_web.sh; build; demo ;;
  test) install_missing; bash scripts/setup_web.sh; build; run_tests ;;
  build) install_missing; bash scripts/setup_web.sh; build ;;
  *) echo "usage: ./setup.sh [demo|test|build]" >&2; exit 2 ;;
esac
