#!/usr/bin/env bash
# adam export (docs/export.md): both formats of the quadruped, -o and --force, stdin, the
# model options, refusals (bad --format, a script that does not parse, an intersecting
# robot), the same bytes twice; check_urdf (Debian's liburdfdom-tools) on the URDF of every
# example robot and of a 50-module worm when it is installed (SKIP otherwise).
# usage: cli_export_test.sh ADAM DATA_DIR
set -u
ADAM=$1
DATA=$2
# check, check_in, contains, lacks
. "$(dirname "$0")/assert.sh"

check "export --help" 0 "$ADAM" export --help
contains "help names --format" "$T/out" "--format"
check "help lists export" 0 "$ADAM" --help
contains "help lists export" "$T/out" "export"

# Both formats on standard output.
check "export mjcf" 0 "$ADAM" export "$DATA/quadruped.adam" --format mjcf
contains "mjcf model named after the file" "$T/out" '<mujoco model="quadruped">'
contains "mjcf has the head's body" "$T/out" '<body name="H_body0"'
cp "$T/out" "$T/quadruped.xml"
check "export urdf" 0 "$ADAM" export "$DATA/quadruped.adam" --format urdf
contains "urdf robot named after the file" "$T/out" '<robot name="quadruped">'
contains "urdf revolute joints" "$T/out" 'type="revolute"'
contains "urdf continuous joints (the soft feet)" "$T/out" 'type="continuous"'
contains "urdf spring as a comment" "$T/out" '<!-- spring 50 N m/rad'
cp "$T/out" "$T/quadruped.urdf"
check "export urdf again" 0 "$ADAM" export "$DATA/quadruped.adam" --format urdf
if cmp -s "$T/out" "$T/quadruped.urdf"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL urdf not the same bytes twice"; fi
check "export mjcf again" 0 "$ADAM" export "$DATA/quadruped.adam" --format mjcf
if cmp -s "$T/out" "$T/quadruped.xml"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL mjcf not the same bytes twice"; fi

# -o writes the file (the same bytes), nothing on stdout; an existing file needs --force.
check "export -o" 0 "$ADAM" export "$DATA/quadruped.adam" --format urdf -o "$T/q.urdf"
if cmp -s "$T/q.urdf" "$T/quadruped.urdf"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL -o file differs from stdout"; fi
if [ -s "$T/out" ]; then fail=$((fail + 1)); echo "FAIL -o also printed on stdout"; else pass=$((pass + 1)); fi
echo keep >"$T/kept.xml"
check "existing -o refused" 2 "$ADAM" export "$DATA/quadruped.adam" --format mjcf -o "$T/kept.xml"
contains "refusal says --force" "$T/err" "--force"
contains "refused file untouched" "$T/kept.xml" "keep"
check "existing --out with --force" 0 "$ADAM" export "$DATA/quadruped.adam" --format mjcf --out "$T/kept.xml" --force
if cmp -s "$T/kept.xml" "$T/quadruped.xml"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL --force did not write"; fi
if ls -a "$T" | grep -q '\.tmp'; then fail=$((fail + 1)); echo "FAIL a temporary file was left"; else pass=$((pass + 1)); fi

# Usage errors: exit 2, the option named.
check "bad --format" 2 "$ADAM" export "$DATA/quadruped.adam" --format sdf
contains "bad --format names the option" "$T/err" "--format"
check "missing --format" 2 "$ADAM" export "$DATA/quadruped.adam"
contains "missing --format names the option" "$T/err" "--format"
check "bad --cube-mass" 2 "$ADAM" export "$DATA/quadruped.adam" --format urdf --cube-mass -1
contains "bad --cube-mass names the option" "$T/err" "--cube-mass"
check "unknown option" 2 "$ADAM" export "$DATA/quadruped.adam" --format urdf --fromat urdf
contains "unknown option suggests" "$T/err" "did you mean --format?"

# Script errors: file:line:column, exit 2; an intersecting robot as check refuses it, exit 1.
printf 'STRUCTURE Ha\nPARAMETERS H.soft(true, 10, 1) Ha.soft(false)\n' >"$T/bad.adam"
check "parse error exits 2" 2 "$ADAM" export "$T/bad.adam" --format urdf
contains "parse error location" "$T/err" "bad.adam:2:45: expected ',' found ')'"
if [ -s "$T/out" ]; then fail=$((fail + 1)); echo "FAIL parse error printed a model"; else pass=$((pass + 1)); fi
check "missing file" 2 "$ADAM" export "$T/nope.adam" --format mjcf
contains "missing file message" "$T/err" "nope.adam: cannot open the file"
printf 'STRUCTURE\n  Ha\n    P1(Hc)\n    P5(Hb)\nPARAMETERS\n  Hb.initAngle(-90)\n' >"$T/folded.adam"
check "intersecting robot exits 1" 1 "$ADAM" export "$T/folded.adam" --format urdf -o "$T/folded.urdf"
contains "intersection as check says it" "$T/err" "folded.adam:4:8: modules 'Hc' and 'Hb' intersect"
if [ -e "$T/folded.urdf" ]; then fail=$((fail + 1)); echo "FAIL an intersecting robot was written"; else pass=$((pass + 1)); fi

# Standard input; the model's options.
check_in "stdin" 0 "$DATA/worm.adam" "$ADAM" export - --format urdf
contains "stdin robot name" "$T/out" '<robot name="stdin">'
printf 'STRUCTURE Ha Hb\nPARAMETERS Hb.powered(true, 30, 45, 100, 20, 1, 0)\n' >"$T/two.adam"
check "model options" 0 "$ADAM" export "$T/two.adam" --format urdf --cube-mass 2 --max-speed inf --max-torque 50
contains "--cube-mass" "$T/out" '<mass value="2"/>'
contains "--max-speed inf is a large finite velocity" "$T/out" 'velocity="1000000"'
contains "--max-torque caps effort" "$T/out" 'effort="50"'
contains "stops" "$T/out" 'upper="0.78539816339744828"'
check "mjcf options" 0 "$ADAM" export "$T/two.adam" --format mjcf --motor-gain 5 --friction 0.5 --dt 0.005 --cube-size 0.1
contains "--motor-gain" "$T/out" '<numeric name="adam.motor_gain" data="5"/>'
contains "--friction" "$T/out" 'friction="0.5 0 0"'
# MuJoCo steps 4 times per control step --dt (--mujoco-substeps).
contains "--dt" "$T/out" 'timestep="0.00125"'
contains "--dt control step" "$T/out" 'controls every 0.0050000000000000001 s (4 MuJoCo steps)'
contains "--cube-size" "$T/out" 'size="0.050000000000000003 0.050000000000000003 0.050000000000000003"'

# check_urdf on every example robot and on a 50-module worm of powered and soft hinges.
{
  printf 'STRUCTURE\n '
  for i in $(seq 1 50); do printf ' H%d' "$i"; done
  printf '\nPARAMETERS\n  H.powered(true, 60, 60, 100, 40, 1, 0)\n'
  for i in $(seq 2 5 50); do printf '  H%d.soft(true, 20, 1)\n  H%d.powered(false, 60, 60, 100, 40, 1, 0)\n' "$i" "$i"; done
} >"$T/worm50.adam"
check "worm50 exports" 0 "$ADAM" export "$T/worm50.adam" --format urdf -o "$T/worm50.urdf"
if command -v check_urdf >/dev/null; then
  for f in "$DATA"/*.adam "$T/worm50.adam"; do
    name=$(basename "$f" .adam)
    if ! "$ADAM" export "$f" --format urdf -o "$T/$name.urdf" --force 2>"$T/err"; then
      fail=$((fail + 1)); echo "FAIL export $name"; sed 's/^/  | /' "$T/err"; continue
    fi
    if check_urdf "$T/$name.urdf" >"$T/check_urdf.txt" 2>&1 && grep -q "Successfully Parsed XML" "$T/check_urdf.txt"; then
      pass=$((pass + 1))
    else
      fail=$((fail + 1)); echo "FAIL check_urdf rejects $name.urdf:"; sed 's/^/  | /' "$T/check_urdf.txt" | head -20
    fi
  done
  check_urdf "$T/quadruped.urdf" >"$T/check_urdf.txt" 2>&1
  contains "check_urdf root link" "$T/check_urdf.txt" "root Link: H_body0"
else
  echo "SKIP check_urdf: not installed (Debian: apt-get install liburdfdom-tools)"
fi

# Every data robot: the MJCF's bodies and total cube mass, and the URDF's links, are those
# `adam check --json` reports (bodies, mass_kg) -- the issue's check on hidden robots.
for f in "$DATA"/*.adam; do
  name=$(basename "$f" .adam)
  "$ADAM" check --json "$f" >"$T/check.json" 2>/dev/null
  "$ADAM" export "$f" --format mjcf >"$T/agree.xml" 2>/dev/null
  "$ADAM" export "$f" --format urdf >"$T/agree.urdf" 2>/dev/null
  if python3 - "$T/check.json" "$T/agree.xml" "$T/agree.urdf" <<'PY'
import json, re, sys
c = json.load(open(sys.argv[1]))
x = open(sys.argv[2]).read()
u = open(sys.argv[3]).read()
bodies = len(re.findall(r"<body ", x))
mass = sum(float(m) for m in re.findall(r'<geom name="[^"]*" type="box" size="[^"]*" mass="([^"]*)"', x))
links = len(re.findall(r"<link ", u))
ok = bodies == c["bodies"] == links and abs(mass - c["mass_kg"]) < 1e-9
if not ok:
    print(f"check {c['bodies']} bodies {c['mass_kg']} kg; MJCF {bodies} bodies {mass} kg; URDF {links} links")
sys.exit(0 if ok else 1)
PY
  then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL $name: export and check disagree"; fi
done


# A closed-loop controller (issue 29, finding 10): a warning naming what is lost, the genes in
# MJCF's custom fields and in a sidecar JSON beside -o; URDF: the sidecar only.
check "export a CPG robot, mjcf" 0 "$ADAM" export "$DATA/cpg_worm.adam" --format mjcf -o "$T/cw.xml"
contains "cpg: warned" "$T/err" "has CONTROLLER(cpg), which MJCF cannot run"
contains "cpg: what is lost" "$T/err" "Lost: the CPG's couplings, phase biases and touch feedback"
contains "cpg: where the genes are" "$T/err" "custom fields adam.controller and adam.cpg.<joint> and in $T/cw.controller.json"
contains "cpg: the MJCF names the controller" "$T/cw.xml" '<text name="adam.controller" data="cpg"/>'
contains "cpg: a hinge's genes in the MJCF" "$T/cw.xml" '<numeric name="adam.cpg.H2" data="'
ok "cpg: the sidecar holds every powered hinge's genes" python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
h = {x["joint"]: x for x in d["hinges"]}
assert d["format"] == "adam-controller" and d["controller"] == "cpg" and d["control_hz"] == 50
assert h["H1"]["ancestor"] is None and h["H2"]["ancestor"] == "H1"
assert h["H2"]["cpg"]["coupling_per_s"] == 2 and h["H2"]["cpg"]["phase_bias_deg"] == 60
' "$T/cw.controller.json"
cp "$T/cw.controller.json" "$T/cw2.controller.json"
check "a sidecar in the way" 2 "$ADAM" export "$DATA/cpg_worm.adam" --format mjcf -o "$T/cw2.xml"
contains "a sidecar in the way: named" "$T/err" "cw2.controller.json exists; give --force"
ok "nothing written when the sidecar is in the way" test ! -e "$T/cw2.xml"
check "a sidecar in the way, --force" 0 "$ADAM" export "$DATA/cpg_worm.adam" --format mjcf -o "$T/cw2.xml" --force
check "export a neural robot, urdf" 0 "$ADAM" export "$DATA/neural_snake.adam" --format urdf -o "$T/ns.urdf"
contains "neural: warned" "$T/err" "has CONTROLLER(neural), which URDF cannot run"
contains "neural: what is lost" "$T/err" "neurons' time constants, biases and sensor weights"
ok "neural: the sidecar holds the weights" python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["controller"] == "neural" and all(len(h["neuron"]["weights"]) == 14 for h in d["hinges"]) and d["hinges"]
' "$T/ns.controller.json"
check "export a neural robot to stdout" 0 "$ADAM" export "$DATA/neural_snake.adam" --format mjcf
contains "stdout: where to get the sidecar" "$T/err" "-o FILE also writes them as JSON in FILE's .controller.json"
contains "stdout: the genes in the MJCF" "$T/out" '<numeric name="adam.neuron.'
check "an open-loop robot: no warning" 0 "$ADAM" export "$DATA/worm.adam" --format mjcf -o "$T/plain.xml"
lacks "open loop: no warning" "$T/err" "CONTROLLER"
ok "open loop: no sidecar" test ! -e "$T/plain.controller.json"

finish
