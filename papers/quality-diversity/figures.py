#!/usr/bin/env python3
"""Figures of a quality-diversity study made by papers/quality-diversity/run.sh, as SVG.

    python3 papers/quality-diversity/figures.py RESULTS_DIR [--out DIR]

RESULTS_DIR/METHOD/seedS is one `adam evolve` run; only complete runs (archive.json written)
count, as in summarize.py. Writes into DIR (default RESULTS_DIR/figures) and prints each path:

- best_so_far.svg: training best-so-far fitness (running maximum over the valid evaluations
  of evaluations.csv) against evaluations: median over seeds and interquartile band;
- qd_score.svg, coverage.svg: the archive's training QD-score and coverage after each
  generation (log.csv) against evaluations, median and interquartile band;
- archive_METHOD.svg: per method, the grid archive over its first two features (modules x
  limbs by default), each cell coloured by the median over seeds of its elite's held-out
  fitness (archive.csv held_out) among the seeds that filled it, the number in the cell the
  seeds that filled it; one colour scale for every method. CVT archives are skipped;
- modules_of_elites.svg: how many elites of each module count an archive holds (archive.csv),
  per run (mean over seeds), elites that move >= 2 m on held-out trials shown apart.

Only the Python standard library: the SVG is written by hand (no matplotlib).
"""
import csv
import json
import math
import os
import sys
from xml.sax.saxutils import escape

MOVE_M = 2.0  # as summarize.py: a robot that moves less than 2 cube edges in 10 s "cannot move"

# Each feature's own range and bins (docs/quality-diversity.md), for archive.json files
# written before the layout was recorded.
DEFAULT_LAYOUT = {
    "modules": (1.0, 21.0, 20), "limbs": (0.0, 10.0, 10), "depth": (0.0, 10.0, 10),
    "powered": (0.0, 1.0, 5), "jointed": (0.0, 1.0, 5), "proportion": (0.0, 1.0, 5),
    "coverage": (0.0, 1.0, 5), "height": (0.0, 1.0, 5), "symmetry": (0.0, 1.0, 5),
}

# Okabe & Ito's colour-blind-safe palette; each known method keeps its colour in every figure.
METHOD_ORDER = ["random", "ga", "ga-retry", "ga-children-random", "ga-children", "afpo", "map-elites"]
METHOD_COLOUR = {
    "random": "#000000", "ga": "#E69F00", "ga-retry": "#D55E00", "ga-children-random": "#56B4E9",
    "ga-children": "#0072B2", "afpo": "#CC79A7", "map-elites": "#009E73",
}
# Further methods: Paul Tol's colour-blind-safe extras, each with a dash pattern as well.
EXTRA_COLOURS = ["#882255", "#44AA99", "#999933", "#332288", "#888888", "#AA4499"]
EXTRA_DASHES = ["6,3", "2,2", "8,3,2,3", "4,4"]

# matplotlib's viridis (perceptually uniform, colour-blind safe), 11 anchors.
VIRIDIS = ["#440154", "#482475", "#414487", "#355f8d", "#2a788e", "#21918c",
           "#22a884", "#44bf70", "#7ad151", "#bddf26", "#fde725"]

FONT = "DejaVu Sans, Helvetica, Arial, sans-serif"


# ---------------------------------------------------------------------------- data

def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return math.nan


def load_runs(root):
    """{method: {seed: run}} of the complete runs; notes about the others on stderr."""
    runs = {}
    for m in sorted(os.listdir(root)):
        md = os.path.join(root, m)
        if not os.path.isdir(md) or m == "figures":
            continue
        for s in sorted(os.listdir(md)):
            d = os.path.join(md, s)
            if not (s.startswith("seed") and os.path.isdir(d)):
                continue
            if not os.path.exists(os.path.join(d, "archive.json")):
                print(f"figures: {m}/{s} is not complete (no archive.json): left out", file=sys.stderr)
                continue
            try:
                runs.setdefault(m, {})[s] = read_run(d)
            except (OSError, KeyError, ValueError) as e:
                print(f"figures: {m}/{s} could not be read ({e}): left out", file=sys.stderr)
    return runs


def read_run(d):
    with open(os.path.join(d, "archive.json")) as f:
        arch = json.load(f)
    ev = read_csv(os.path.join(d, "evaluations.csv"))
    log = read_csv(os.path.join(d, "log.csv"))
    elites = read_csv(os.path.join(d, "archive.csv"))
    # Training best so far after each evaluation (evaluations numbered from 1).
    best, steps = -math.inf, []
    for e in ev:
        if e["valid"] == "1":
            f = num(e["fitness"])
            if f > best:
                best = f
                steps.append((int(e["evaluation"]), f))
    n_evals = max((int(e["evaluation"]) for e in ev), default=0)
    training = None
    try:
        with open(os.path.join(d, "settings.json")) as f:
            st = json.load(f)
        sim = st.get("simulation", {})
        training = (st.get("fitness"), sim.get("statistic"), sim.get("trials"))
    except (OSError, ValueError, AttributeError):
        pass
    return {
        "training": training,
        "dir": d,
        "archive": arch,
        "evaluations": max(n_evals, int(arch.get("evaluations", 0) or 0)),
        "best_steps": steps,
        "qd_steps": [(int(r["evaluations"]), num(r["qd_score"])) for r in log],
        "coverage_steps": [(int(r["evaluations"]), num(r["coverage"])) for r in log],
        "elites": elites,
    }


def quantile(sorted_v, q):
    """Linear interpolation between order statistics (numpy's default)."""
    if not sorted_v:
        return math.nan
    p = q * (len(sorted_v) - 1)
    lo = int(math.floor(p))
    hi = min(lo + 1, len(sorted_v) - 1)
    return sorted_v[lo] + (sorted_v[hi] - sorted_v[lo]) * (p - lo)


def step_values(steps, budget):
    """A step function given by (x, y) change points, held until the next, at x = 0..budget
    (None before its first point)."""
    out = [None] * (budget + 1)
    steps = sorted(steps)
    k, cur = 0, None
    for x in range(budget + 1):
        while k < len(steps) and steps[k][0] <= x:
            cur = steps[k][1]
            k += 1
        out[x] = cur
    return out


def band(step_lists, budget):
    """[(x, q25, median, q75)] at the x where any of the three changes (and at the budget),
    over the runs that have a value at x."""
    cols = [step_values(s, budget) for s in step_lists]
    pts, last = [], None
    for x in range(budget + 1):
        v = sorted(c[x] for c in cols if c[x] is not None and not math.isnan(c[x]))
        if not v:
            continue
        q = (quantile(v, 0.25), quantile(v, 0.5), quantile(v, 0.75))
        if q != last or x == budget:
            pts.append((x,) + q)
            last = q
    return pts


def order_methods(methods):
    known = [m for m in METHOD_ORDER if m in methods]
    return known + sorted(m for m in methods if m not in METHOD_ORDER)


def styles(methods):
    """{method: (colour, dash)}: known methods their own colour, others the extras."""
    out, k = {}, 0
    for m in methods:
        if m in METHOD_COLOUR:
            out[m] = (METHOD_COLOUR[m], None)
        else:
            out[m] = (EXTRA_COLOURS[k % len(EXTRA_COLOURS)], EXTRA_DASHES[k % len(EXTRA_DASHES)])
            k += 1
    return out


def seeds_phrase(runs, where="the legend"):
    ns = sorted({len(v) for v in runs.values()})
    if len(ns) == 1:
        return f"{ns[0]} seed{'s' if ns[0] != 1 else ''} per method"
    return f"{ns[0]}-{ns[-1]} seeds per method, n in {where}"


# ---------------------------------------------------------------------------- SVG

def nice_step(span, n=6):
    if span <= 0:
        return 1.0
    raw = span / n
    mag = 10 ** math.floor(math.log10(raw))
    for m in (1, 2, 2.5, 5, 10):
        if raw <= m * mag:
            return m * mag
    return 10 * mag


def ticks(lo, hi, n=6):
    st = nice_step(hi - lo, n)
    t = math.ceil(lo / st - 1e-9) * st
    out = []
    while t <= hi + 1e-9 * max(1.0, abs(hi)):
        out.append(round(t, 10))
        t += st
    return out, st


def nice_max(v, n=6):
    if not v or v <= 0 or math.isnan(v):
        return 1.0
    st = nice_step(v, n)
    return math.ceil(v / st - 1e-9) * st


def fmt_tick(t, st):
    if st >= 1 and abs(t - round(t)) < 1e-9:
        return f"{int(round(t))}"
    dec = max(0, -int(math.floor(math.log10(st))) + (1 if st / 10 ** math.floor(math.log10(st)) == 2.5 else 0))
    return f"{t:.{dec}f}"


def text_width(s, size):
    """Rough width of sans-serif text (average advance 0.56 em)."""
    return 0.56 * size * len(s)


def wrap(s, width, size):
    words, lines, cur = s.split(), [], ""
    for w in words:
        cand = (cur + " " + w).strip()
        if cur and text_width(cand, size) > width:
            lines.append(cur)
            cur = w
        else:
            cur = cand
    if cur:
        lines.append(cur)
    return lines


class Svg:
    def __init__(self, w, h):
        self.w, self.h, self.parts = w, h, []

    def add(self, s):
        self.parts.append(s)

    def text(self, x, y, s, size=12, anchor="start", weight="normal", fill="#000", rotate=None, extra=""):
        tr = f' transform="rotate({rotate} {x:.1f} {y:.1f})"' if rotate is not None else ""
        self.add(f'<text x="{x:.1f}" y="{y:.1f}" font-size="{size}" text-anchor="{anchor}" '
                 f'font-weight="{weight}" fill="{fill}"{tr}{extra}>{escape(str(s))}</text>')

    def title(self, title, subtitle, x=20, width=None):
        """A bold title and a wrapped subtitle from the top; returns the y below them."""
        width = width or self.w - 40
        y = 24
        for line in wrap(title, width, 16):
            self.text(x, y, line, 16, weight="bold")
            y += 20
        for line in wrap(subtitle, width, 12):
            self.text(x, y, line, 12, fill="#333")
            y += 16
        return y + 6

    def save(self, path):
        body = "\n".join(self.parts)
        with open(path, "w") as f:
            f.write(f'<?xml version="1.0" encoding="UTF-8"?>\n'
                    f'<svg xmlns="http://www.w3.org/2000/svg" width="{self.w}" height="{self.h}" '
                    f'viewBox="0 0 {self.w} {self.h}" font-family="{FONT}">\n'
                    f'<rect width="100%" height="100%" fill="#fff"/>\n{body}\n</svg>\n')


def axes(svg, x0, y0, w, h, xlo, xhi, ylo, yhi, xlabel, ylabel, xticks=None, yticks=None):
    """Frame, grid lines, ticks and labels of a plot whose area is (x0, y0, w, h)."""
    sx = lambda v: x0 + (v - xlo) / (xhi - xlo) * w  # noqa: E731
    sy = lambda v: y0 + h - (v - ylo) / (yhi - ylo) * h  # noqa: E731
    xt, xst = xticks or ticks(xlo, xhi, 8)
    yt, yst = yticks or ticks(ylo, yhi, 6)
    svg.add('<g class="axes">')
    for t in yt:
        svg.add(f'<line x1="{x0}" y1="{sy(t):.1f}" x2="{x0 + w}" y2="{sy(t):.1f}" stroke="#e4e4e4"/>')
        svg.add(f'<line x1="{x0 - 5}" y1="{sy(t):.1f}" x2="{x0}" y2="{sy(t):.1f}" stroke="#000"/>')
        svg.text(x0 - 8, sy(t) + 4, fmt_tick(t, yst), 11, "end")
    for t in xt:
        svg.add(f'<line x1="{sx(t):.1f}" y1="{y0 + h}" x2="{sx(t):.1f}" y2="{y0 + h + 5}" stroke="#000"/>')
        svg.text(sx(t), y0 + h + 18, fmt_tick(t, xst), 11, "middle")
    svg.add(f'<rect x="{x0}" y="{y0}" width="{w}" height="{h}" fill="none" stroke="#000"/>')
    svg.text(x0 + w / 2, y0 + h + 38, xlabel, 12, "middle")
    svg.text(x0 - 52, y0 + h / 2, ylabel, 12, "middle", rotate=-90)
    svg.add('</g>')
    return sx, sy


def legend(svg, x, y, entries, title=None):
    """entries: (method, label, colour, dash); one row each."""
    svg.add('<g class="legend">')
    if title:
        svg.text(x, y, title, 12, weight="bold")
        y += 18
    for m, label, colour, dash in entries:
        da = f' stroke-dasharray="{dash}"' if dash else ""
        svg.add(f'<g class="legend-entry" data-method="{escape(m)}">'
                f'<rect x="{x}" y="{y - 9}" width="26" height="12" fill="{colour}" fill-opacity="0.2"/>'
                f'<line x1="{x}" y1="{y - 3}" x2="{x + 26}" y2="{y - 3}" stroke="{colour}" stroke-width="2.5"{da}/>'
                f'</g>')
        svg.text(x + 34, y + 1, label, 12)
        y += 20
    svg.add('</g>')
    return y


def step_path(pts, sx, sy, idx):
    d = f"M{sx(pts[0][0]):.1f},{sy(pts[0][idx]):.1f}"
    for a, b in zip(pts, pts[1:]):
        d += f" H{sx(b[0]):.1f} V{sy(b[idx]):.1f}"
    return d


def band_path(pts, sx, sy):
    """The region between the q25 and q75 step functions."""
    d = step_path(pts, sx, sy, 3)
    rev = list(reversed(pts))
    d += f" L{sx(rev[0][0]):.1f},{sy(rev[0][1]):.1f}"
    for a, b in zip(rev, rev[1:]):
        d += f" V{sy(b[1]):.1f} H{sx(b[0]):.1f}"
    # The reversed walk of a step function goes vertical then horizontal; close it.
    return d + " Z"


def line_figure(path, runs, key, title, subtitle, ylabel, st, ymax_hint=None):
    methods = order_methods(runs)
    budget = max(r["evaluations"] for rs in runs.values() for r in rs.values())
    bands = {m: band([r[key] for r in runs[m].values()], budget) for m in methods}
    ymax = max([p[3] for b in bands.values() for p in b] + [0.0])
    ymax = ymax_hint if ymax_hint else nice_max(ymax * 1.02)
    W, H = 960, 560
    svg = Svg(W, H)
    top = svg.title(title, subtitle, width=W - 40)
    lw = max(text_width(f"{m} (n = 99)", 12) for m in methods) + 50
    x0, w = 90, W - 90 - 30 - lw
    y0, h = top + 8, H - top - 8 - 60
    sx, sy = axes(svg, x0, y0, w, h, 0, budget, 0, ymax, "evaluations (robots simulated)", ylabel)
    svg.add(f'<clipPath id="plot"><rect x="{x0}" y="{y0}" width="{w}" height="{h}"/></clipPath>')
    for m in methods:  # bands first, so no band hides a line
        pts = bands[m]
        if pts:
            svg.add(f'<path class="band" data-method="{escape(m)}" d="{band_path(pts, sx, sy)}" '
                    f'fill="{st[m][0]}" fill-opacity="0.16" stroke="none" clip-path="url(#plot)"/>')
    for m in methods:
        pts = bands[m]
        colour, dash = st[m]
        da = f' stroke-dasharray="{dash}"' if dash else ""
        svg.add(f'<g class="series" data-method="{escape(m)}" data-seeds="{len(runs[m])}">')
        if pts:
            svg.add(f'<path d="{step_path(pts, sx, sy, 2)}" fill="none" stroke="{colour}" stroke-width="2.2"'
                    f'{da} stroke-linejoin="round" clip-path="url(#plot)"/>')
        svg.add('</g>')
    legend(svg, x0 + w + 20, y0 + 14,
           [(m, f"{m} (n = {len(runs[m])})", st[m][0], st[m][1]) for m in methods],
           "median, IQR band")
    svg.save(path)
    return path


# ---------------------------------------------------------------------------- archive maps

def viridis(t):
    t = min(1.0, max(0.0, t)) * (len(VIRIDIS) - 1)
    i = min(int(t), len(VIRIDIS) - 2)
    f = t - i
    a = [int(VIRIDIS[i][k:k + 2], 16) for k in (1, 3, 5)]
    b = [int(VIRIDIS[i + 1][k:k + 2], 16) for k in (1, 3, 5)]
    c = [round(a[k] + (b[k] - a[k]) * f) for k in range(3)]
    return "#%02x%02x%02x" % tuple(c), (0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2]) / 255


def layout_of(arch):
    """[(name, lo, hi, bins)] of a grid archive; the documented defaults for old files."""
    if arch.get("layout"):
        return [(f["name"], float(f["lo"]), float(f["hi"]), int(f["bins"])) for f in arch["layout"]], False
    feats = arch.get("features") or ["modules", "limbs"]
    if not all(f in DEFAULT_LAYOUT for f in feats):
        return None, True
    lay = [(f,) + DEFAULT_LAYOUT[f] for f in feats]
    total = 1
    for f in lay:
        total *= f[3]
    if arch.get("cells") not in (None, total):
        return None, True
    return lay, True


def cell_bins(cell, lay):
    """Mixed radix, the first feature most significant."""
    out = []
    for _, _, _, bins in reversed(lay):
        out.append(cell % bins)
        cell //= bins
    return list(reversed(out))


def bin_labels(name, lo, hi, bins):
    width = (hi - lo) / bins
    if abs(width - 1) < 1e-9 and abs(lo - round(lo)) < 1e-9:
        labels = [str(int(round(lo)) + i) for i in range(bins)]
        if name in ("modules", "limbs", "depth"):  # the last bin holds the larger values too
            labels[-1] += "+"
        return labels, "centre"
    return [fmt_tick(lo + i * width, width) for i in range(bins + 1)], "edge"


def archive_maps(out, runs, st):
    """One map per method; returns the paths written."""
    maps, skipped = {}, []
    for m in order_methods(runs):
        cells, lay0, n = {}, None, 0
        for s, r in runs[m].items():
            arch = r["archive"]
            if arch.get("kind", "grid") != "grid":
                skipped.append(f"{m}/{s} ({arch.get('kind')})")
                continue
            lay, guessed = layout_of(arch)
            if lay is None:
                print(f"figures: {m}/{s}: archive.json has no layout and features without a documented "
                      f"default ({arch.get('features')}): left out of the maps", file=sys.stderr)
                continue
            if guessed:
                print(f"figures: {m}/{s}: archive.json has no layout (an older run): the documented "
                      f"ranges and bins of {', '.join(f[0] for f in lay)} assumed", file=sys.stderr)
            if len(lay) < 2:
                skipped.append(f"{m}/{s} (one feature)")
                continue
            if lay0 is None:
                lay0 = lay
            elif lay != lay0:
                print(f"figures: {m}/{s}: another grid than the method's other runs: left out of the map",
                      file=sys.stderr)
                continue
            n += 1
            for e in r["elites"]:
                b = cell_bins(int(e["cell"]), lay)
                # A cross-check of the layout with the elite's own feature values.
                for (name, lo, hi, bins), bi in zip(lay, b):
                    if name in e and e[name] != "":
                        v = num(e[name])
                        want = min(bins - 1, max(0, int(math.floor((v - lo) / (hi - lo) * bins + 1e-9))))
                        if want != bi:
                            print(f"figures: {m}/{s}: cell {e['cell']} has {name} = {e[name]}, not in bin {bi}",
                                  file=sys.stderr)
                key = (b[0], b[1])
                h = num(e["held_out"])
                if not math.isnan(h):
                    cells.setdefault(key, []).append(h)
        if n:
            maps[m] = (lay0, n, {k: sorted(v) for k, v in cells.items()})
    if skipped:
        print("figures: not a grid archive, no map: " + ", ".join(skipped), file=sys.stderr)
    if not maps:
        return []
    vmax = nice_max(max([quantile(v, 0.5) for _, _, c in maps.values() for v in c.values()] + [1.0]), 5)
    paths = []
    for m, (lay, n, cells) in maps.items():
        p = os.path.join(out, f"archive_{safe(m)}.svg")
        draw_map(p, m, lay, n, cells, vmax, len(runs[m]))
        paths.append(p)
    return paths


def safe(m):
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in m)


def draw_map(path, method, lay, n, cells, vmax, n_runs):
    (fx, xlo, xhi, xb), (fy, ylo, yhi, yb) = lay[0], lay[1]
    cw, ch = 36, 30
    W = 90 + xb * cw + 150
    svg = Svg(max(W, 760), 0)
    W = svg.w
    extra = f" (of {len(lay)} features, the others pooled)" if len(lay) > 2 else ""
    top = svg.title(
        f"{method}: final archive over {fx} x {fy}{extra}, held-out fitness of the elites, {n} seed{'s' if n != 1 else ''}",
        "Colour: median over the seeds that filled the cell of its elite's held-out fitness (m; the median of "
        f"8 held-out trials; elites were chosen on training trials). Number: seeds that filled the cell, of {n}"
        f"{'' if n == n_runs else f' grid runs ({n_runs} runs)'}. One colour scale for every method.",
        width=W - 40)
    x0, y0 = 80, top + 10
    w, h = xb * cw, yb * ch
    fillable = fx == "modules" and fy == "limbs" and xlo == 1 and ylo == 0
    svg.add('<defs><pattern id="hatch" width="6" height="6" patternUnits="userSpaceOnUse" '
            'patternTransform="rotate(45)"><rect width="6" height="6" fill="#f2f2f2"/>'
            '<line x1="0" y1="0" x2="0" y2="6" stroke="#c8c8c8" stroke-width="2"/></pattern></defs>')
    svg.add(f'<g class="series" data-method="{escape(method)}">')
    for i in range(xb):
        for j in range(yb):
            x, y = x0 + i * cw, y0 + h - (j + 1) * ch
            v = cells.get((i, j))
            if v:
                colour, lum = viridis(quantile(v, 0.5) / vmax)
                svg.add(f'<rect x="{x}" y="{y}" width="{cw}" height="{ch}" fill="{colour}" stroke="#fff" '
                        f'stroke-width="1"><title>{escape(fx)} bin {i}, {escape(fy)} bin {j}: median held-out '
                        f'{quantile(v, 0.5):.2f} m over {len(v)} seeds</title></rect>')
                svg.text(x + cw / 2, y + ch / 2 + 4, len(v), 11, "middle", fill="#000" if lum > 0.5 else "#fff")
            else:
                impossible = fillable and j > i  # a robot of m modules has at most m - 1 limbs
                svg.add(f'<rect x="{x}" y="{y}" width="{cw}" height="{ch}" '
                        f'fill="{"url(#hatch)" if impossible else "#fff"}" stroke="#ddd" stroke-width="1"/>')
    svg.add('</g>')
    svg.add(f'<rect x="{x0}" y="{y0}" width="{w}" height="{h}" fill="none" stroke="#000"/>')
    for k, (name, lo, hi, bins, horizontal) in enumerate([(fx, xlo, xhi, xb, True), (fy, ylo, yhi, yb, False)]):
        labels, where = bin_labels(name, lo, hi, bins)
        for q, lab in enumerate(labels):
            pos = q + (0.5 if where == "centre" else 0.0)
            if horizontal:
                xx = x0 + pos * cw
                svg.add(f'<line x1="{xx:.1f}" y1="{y0 + h}" x2="{xx:.1f}" y2="{y0 + h + 4}" stroke="#000"/>')
                svg.text(xx, y0 + h + 17, lab, 11, "middle")
            else:
                yy = y0 + h - pos * ch
                svg.add(f'<line x1="{x0 - 4}" y1="{yy:.1f}" x2="{x0}" y2="{yy:.1f}" stroke="#000"/>')
                svg.text(x0 - 7, yy + 4, lab, 11, "end")
    unit = {"modules": "hinge modules", "limbs": "modules attached at a face other than P9"}
    svg.text(x0 + w / 2, y0 + h + 36, f"{fx} ({unit.get(fx, 'feature value')})", 12, "middle")
    svg.text(x0 - 40, y0 + h / 2, f"{fy}", 12, "middle", rotate=-90)
    # Colour bar.
    bx, bw = x0 + w + 30, 16
    steps = 64
    for k in range(steps):
        colour, _ = viridis((k + 0.5) / steps)
        yy = y0 + h - (k + 1) * h / steps
        svg.add(f'<rect x="{bx}" y="{yy:.2f}" width="{bw}" height="{h / steps + 0.6:.2f}" fill="{colour}"/>')
    svg.add(f'<rect x="{bx}" y="{y0}" width="{bw}" height="{h}" fill="none" stroke="#000"/>')
    bt, bst = ticks(0, vmax, 5)
    for t in bt:
        yy = y0 + h - t / vmax * h
        svg.add(f'<line x1="{bx + bw}" y1="{yy:.1f}" x2="{bx + bw + 4}" y2="{yy:.1f}" stroke="#000"/>')
        svg.text(bx + bw + 7, yy + 4, fmt_tick(t, bst), 11)
    svg.text(bx + bw + 46, y0 + h / 2, "held-out fitness (m), median over seeds", 12, "middle", rotate=-90)
    ly = y0 + h + 58
    if fillable:
        svg.add(f'<rect x="{x0}" y="{ly - 10}" width="18" height="12" fill="url(#hatch)" stroke="#ddd"/>')
        svg.text(x0 + 24, ly, "cannot be filled: a robot of m modules has at most m - 1 limbs", 11)
        svg.add(f'<rect x="{x0}" y="{ly + 8}" width="18" height="12" fill="#fff" stroke="#ddd"/>')
        svg.text(x0 + 24, ly + 18, "filled by no seed", 11)
        ly += 18
    svg.h = int(ly + 16)
    svg.save(path)


# ---------------------------------------------------------------------------- modules of elites

def modules_figure(path, runs, st):
    methods = order_methods(runs)
    counts = {}
    mmax = 1
    for m in methods:
        c = {}
        for r in runs[m].values():
            for e in r["elites"]:
                k = int(num(e["modules"]))
                moves = num(e["held_out"]) >= MOVE_M
                c.setdefault(k, [0, 0])[0 if moves else 1] += 1
                mmax = max(mmax, k)
        counts[m] = c
    per_run = {m: {k: (a / len(runs[m]), b / len(runs[m])) for k, (a, b) in c.items()} for m, c in counts.items()}
    ymax = nice_max(max([a + b for c in per_run.values() for a, b in c.values()] + [1.0]), 3)
    W = 960
    ph, gap = 96, 54
    svg = Svg(W, 0)
    top = svg.title(
        f"Module counts of the elites in the final archive (archive.csv), per method ({seeds_phrase(runs, 'each panel')})",
        "Bars: elites of each module count per run (mean over the seeds), pooled over "
        f"seeds. Dark: the elite moves >= {MOVE_M:g} m on its 8 held-out trials; light: it moves less. "
        f"Module counts are the robots' own (the grid's last column holds 20 and more).", width=W - 40)
    x0, w = 90, W - 90 - 40
    xs = lambda k: x0 + (k - 0.5) / mmax * w  # noqa: E731
    bw = w / mmax
    y = top + 24 + 22  # each panel's label sits above it
    svg.add(f'<rect x="{W - 330}" y="{top - 2}" width="14" height="11" fill="#555"/>')
    svg.text(W - 310, top + 8, f"held-out >= {MOVE_M:g} m", 11)
    svg.add(f'<rect x="{W - 190}" y="{top - 2}" width="14" height="11" fill="#555" fill-opacity="0.3"/>')
    svg.text(W - 170, top + 8, f"held-out < {MOVE_M:g} m", 11)
    xt, xst = ticks(1, mmax, 12)
    if 1 not in xt:
        xt = [1] + xt
    for m in methods:
        colour = st[m][0]
        sy = lambda v: y + ph - v / ymax * ph  # noqa: E731
        yt, yst = ticks(0, ymax, 3)
        for t in yt:
            svg.add(f'<line x1="{x0}" y1="{sy(t):.1f}" x2="{x0 + w}" y2="{sy(t):.1f}" stroke="#e8e8e8"/>')
            svg.add(f'<line x1="{x0 - 4}" y1="{sy(t):.1f}" x2="{x0}" y2="{sy(t):.1f}" stroke="#000"/>')
            svg.text(x0 - 7, sy(t) + 4, fmt_tick(t, yst), 10, "end")
        svg.add(f'<g class="series" data-method="{escape(m)}" data-seeds="{len(runs[m])}">')
        for k, (a, b) in sorted(per_run[m].items()):
            bx = xs(k) - bw / 2 + 1
            if a > 0:
                svg.add(f'<rect x="{bx:.1f}" y="{sy(a):.1f}" width="{bw - 2:.1f}" height="{ph - (sy(a) - y):.1f}" '
                        f'fill="{colour}"><title>{k} modules: {a:.2f} elites per run move &gt;= {MOVE_M:g} m</title></rect>')
            if b > 0:
                svg.add(f'<rect x="{bx:.1f}" y="{sy(a + b):.1f}" width="{bw - 2:.1f}" height="{sy(a) - sy(a + b):.1f}" '
                        f'fill="{colour}" fill-opacity="0.3"><title>{k} modules: {b:.2f} elites per run move '
                        f'&lt; {MOVE_M:g} m</title></rect>')
        svg.add('</g>')
        svg.add(f'<rect x="{x0}" y="{y}" width="{w}" height="{ph}" fill="none" stroke="#000"/>')
        tot_a = sum(a for a, _ in per_run[m].values())
        tot = tot_a + sum(b for _, b in per_run[m].values())
        svg.add(f'<rect x="{x0}" y="{y - 16}" width="12" height="12" fill="{colour}"/>')
        svg.text(x0 + 18, y - 6, f"{m} (n = {len(runs[m])}): {tot:.1f} elites per run, "
                 f"{tot_a:.1f} moving >= {MOVE_M:g} m", 12, weight="bold")
        for t in xt:
            svg.add(f'<line x1="{xs(t):.1f}" y1="{y + ph}" x2="{xs(t):.1f}" y2="{y + ph + 4}" stroke="#000"/>')
        y += ph + gap
    for t in xt:
        svg.text(xs(t), y - gap + 16, fmt_tick(t, 1), 11, "middle")
    svg.text(x0 + w / 2, y - gap + 36, "modules of the elite (hinge modules)", 12, "middle")
    svg.text(24, top + 46 + (y - gap - top - 46) / 2, "elites per run", 12, "middle", rotate=-90)
    svg.h = int(y - gap + 50)
    svg.save(path)
    return path


# ---------------------------------------------------------------------------- main

def main():
    args = sys.argv[1:]
    out = None
    if "--out" in args:
        i = args.index("--out")
        if i + 1 >= len(args):
            sys.exit(__doc__)
        out = args[i + 1]
        del args[i:i + 2]
    if len(args) != 1 or args[0].startswith("-"):
        sys.exit(__doc__)
    root = args[0]
    if not os.path.isdir(root):
        sys.exit(f"figures: {root} is not a folder")
    out = out or os.path.join(root, "figures")
    runs = load_runs(root)
    if not runs:
        sys.exit(f"figures: no complete runs (METHOD/seedS/archive.json) in {root}")
    os.makedirs(out, exist_ok=True)
    st = styles(order_methods(runs))
    budgets = sorted({r["evaluations"] for rs in runs.values() for r in rs.values()})
    if len(budgets) > 1:
        print(f"figures: the runs have different budgets ({budgets}): at each x the runs that reached it",
              file=sys.stderr)
    seeds = seeds_phrase(runs)
    name = os.path.basename(os.path.normpath(root))
    protocols = {r["training"] for rs in runs.values() for r in rs.values()}
    if len(protocols) == 1 and None not in protocols:
        fit, stat, trials = protocols.pop()
        stat = {"min": "minimum", "median": "median", "mean": "mean"}.get(stat, stat)
        training = f"the {stat} {fit} over {trials} training trials"
    else:
        training = "its training trials (settings.json differ or are missing)"
    cells = sorted({r["archive"].get("cells") for rs in runs.values() for r in rs.values()} - {None})
    written = [
        line_figure(os.path.join(out, "best_so_far.svg"), runs, "best_steps",
                    f"Training best-so-far fitness against evaluations ({name}, {seeds})",
                    f"Training: the fitness the search selected on ({training}), "
                    "running maximum over valid evaluations (evaluations.csv). Held-out bests (8 other trials) "
                    "are in summary.md. Median over seeds (line) and interquartile range (band).",
                    "training best so far (m)", st),
        line_figure(os.path.join(out, "qd_score.svg"), runs, "qd_steps",
                    f"QD-score of the archive (training) against evaluations ({name}, {seeds})",
                    "Training: sum over filled cells of the elite's training fitness, after each generation "
                    "(log.csv); held-out QD-scores of the final archives are in summary.md. Median over seeds "
                    "(line) and interquartile range (band).",
                    "QD-score, training (m summed over cells)", st),
        line_figure(os.path.join(out, "coverage.svg"), runs, "coverage_steps",
                    f"Coverage of the archive against evaluations ({name}, {seeds})",
                    f"Filled cells / {'/'.join(str(c) for c in cells) or 'all'} cells after each generation "
                    "(log.csv; a cell counts when any valid robot landed in it, so training and held-out "
                    "coverage are the same). Median over seeds (line) and interquartile range (band).",
                    f"coverage (share of the {'/'.join(str(c) for c in cells)} cells filled)", st),
    ]
    written += archive_maps(out, runs, st)
    written.append(modules_figure(os.path.join(out, "modules_of_elites.svg"), runs, st))
    for p in written:
        print(p)


if __name__ == "__main__":
    main()
