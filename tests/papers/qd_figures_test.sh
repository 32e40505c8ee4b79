#!/usr/bin/env bash
# papers/quality-diversity/figures.py: the study's SVG figures (standard library only, no
# matplotlib). On the pilot's runs (7 methods x 2 seeds, committed): every figure written and
# printed, every SVG well-formed XML (xml.etree), one series per method in the curves and in
# the module counts, one archive map per method; on a small fixture made from the pilot: an
# incomplete run left out, a CVT run given no map, the default output folder. (~2 s.)
# usage: qd_figures_test.sh PYTHON PAPER_DIR
set -u
PY=$1
P=$(realpath "$2")
FIG="$P/figures.py"
. "$(dirname "$0")/../cli/assert.sh"

# Checks the SVGs of folder $1 for the methods $2 (comma-separated): prints what is wrong.
cat >"$T/check.py" <<'PY'
import os, sys
import xml.etree.ElementTree as ET
out, methods = sys.argv[1], sys.argv[2].split(",")
NS = "{http://www.w3.org/2000/svg}"
bad = []
for f in sorted(os.listdir(out)):
    if not f.endswith(".svg"):
        continue
    try:
        root = ET.parse(os.path.join(out, f)).getroot()
    except ET.ParseError as e:
        bad.append(f"{f}: not well-formed: {e}")
        continue
    if root.tag != NS + "svg":
        bad.append(f"{f}: root is {root.tag}")
    if not root.findall(f".//{NS}text"):
        bad.append(f"{f}: no text (title, labels)")
for f in ("best_so_far.svg", "qd_score.svg", "coverage.svg", "modules_of_elites.svg"):
    p = os.path.join(out, f)
    if not os.path.exists(p):
        bad.append(f"{f}: missing")
        continue
    series = [g.get("data-method") for g in ET.parse(p).getroot().iter(NS + "g") if g.get("class") == "series"]
    if sorted(series) != sorted(methods):
        bad.append(f"{f}: series {series}, expected one per method {methods}")
    if f != "modules_of_elites.svg":
        paths = [g.find(NS + "path") for g in ET.parse(p).getroot().iter(NS + "g") if g.get("class") == "series"]
        if any(q is None or len(q.get("d", "")) < 10 for q in paths):
            bad.append(f"{f}: a series without a curve")
        entries = [g.get("data-method") for g in ET.parse(p).getroot().iter(NS + "g") if g.get("class") == "legend-entry"]
        if sorted(entries) != sorted(methods):
            bad.append(f"{f}: legend {entries}")
print("\n".join(bad) if bad else "all well-formed")
PY

# The pilot: every complete run.
methods=$(cd "$P/pilot" && for m in *; do ls "$m"/seed*/archive.json >/dev/null 2>&1 && printf '%s,' "$m"; done | sed 's/,$//')
check "figures.py on the pilot" 0 "$PY" "$FIG" "$P/pilot" --out "$T/pilot"
ok "one printed path per figure (3 curves, 7 maps, module counts)" test "$(grep -c '\.svg$' "$T/out")" -eq 11
ok "every printed path exists" test "$(while read -r f; do [ -f "$f" ] && echo y; done <"$T/out" | wc -l)" -eq 11
check "the pilot's SVGs are well-formed, one series per method" 0 "$PY" "$T/check.py" "$T/pilot" "$methods"
contains "the pilot's SVGs: all well-formed" "$T/out" "all well-formed"
for m in ${methods//,/ }; do
  ok "an archive map of $m" test -s "$T/pilot/archive_$m.svg"
done
contains "best_so_far says it is training" "$T/pilot/best_so_far.svg" "Training best-so-far"
contains "best_so_far gives the seeds in its title" "$T/pilot/best_so_far.svg" "against evaluations (pilot, 2 seeds per method)"
contains "the maps are of held-out fitness" "$T/pilot/archive_map-elites.svg" "held-out fitness"
ok "nothing written into the pilot" test ! -e "$P/pilot/figures"

# A fixture from the pilot's files: two complete random runs, an incomplete one, a CVT run.
F="$T/study"
for s in seed201 seed202; do
  mkdir -p "$F/random/$s"
  cp "$P/pilot/random/$s"/{log.csv,evaluations.csv,archive.csv,archive.json} "$F/random/$s/"
done
mkdir -p "$F/random/seed203" "$F/cvt/seed201"
cp "$P/pilot/random/seed201"/{log.csv,evaluations.csv} "$F/random/seed203/"
cp "$P/pilot/map-elites/seed201"/{log.csv,evaluations.csv,archive.csv} "$F/cvt/seed201/"
sed 's/"kind": *"grid"/"kind": "cvt"/' "$P/pilot/map-elites/seed201/archive.json" >"$F/cvt/seed201/archive.json"
check "figures.py on the fixture, default output folder" 0 "$PY" "$FIG" "$F"
contains "the incomplete run is named" "$T/err" "random/seed203 is not complete"
contains "the CVT run gets no map, with a note" "$T/err" "not a grid archive"
ok "no map of the CVT run" test ! -e "$F/figures/archive_cvt.svg"
ok "a map of random" test -s "$F/figures/archive_random.svg"
check "the fixture's SVGs are well-formed, one series per method" 0 "$PY" "$T/check.py" "$F/figures" "cvt,random"
contains "the fixture's SVGs: all well-formed" "$T/out" "all well-formed"
contains "n = 2 for random (the incomplete run left out)" "$F/figures/best_so_far.svg" "random (n = 2)"

check "no folder: usage" 1 "$PY" "$FIG"
check "a folder without runs: refused" 1 "$PY" "$FIG" "$T/pilot"

finish
