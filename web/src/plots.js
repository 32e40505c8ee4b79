// Small 2-D charts on a canvas (no library): line charts for the evolution log and a
// scatter plot of the population's morphology descriptors. A line chart may have a
// logarithmic x axis (anytime plots over evaluations) and a band per series (e.g. the
// interquartile range over seeds), filled translucent under the lines.

export const PALETTE = ['#d62828', '#1d6fb8', '#2a9d8f', '#e9a23b', '#6a4c93', '#555555'];

function niceTicks(lo, hi, n) {
  if (!(hi > lo)) { hi = lo + 1; }
  const raw = (hi - lo) / n, mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map(m => m * mag).find(st => st >= raw);
  const ticks = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) ticks.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return ticks;
}
const fmt = v => (Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-3 && v !== 0)) ? v.toExponential(1) : String(+v.toPrecision(4));
// A log axis' labels are 1, 2 or 5 times a power of ten: "5e4" rather than "5.0e+4".
const fmtLog = v => (v >= 1e4 || v < 1e-3) ? v.toExponential(0).replace('+', '') : String(+v.toPrecision(4));

// Ticks of a log10 axis over [lo, hi] (exponents): 1, 2, 5 times each power of ten, as
// [exponent, value]; linear nice ticks when the range holds fewer than two of them.
function logTicks(lo, hi) {
  const ticks = [];
  for (let k = Math.floor(lo); k <= Math.ceil(hi); ++k)
    for (const m of [1, 2, 5]) {
      const v = m * Math.pow(10, k), e = Math.log10(v);
      if (e >= lo - 1e-9 && e <= hi + 1e-9) ticks.push([e, +v.toPrecision(6)]);
    }
  if (ticks.length >= 2) return ticks;
  return niceTicks(Math.pow(10, lo), Math.pow(10, hi), 4).filter(v => v > 0).map(v => [Math.log10(v), v]);
}

function setup(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const w = canvas.clientWidth || 480, h = canvas.clientHeight || 260;
  canvas.width = Math.round(w * dpr);
  canvas.height = Math.round(h * dpr);
  const g = canvas.getContext('2d');
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  g.clearRect(0, 0, w, h);
  g.font = '12px system-ui, sans-serif';
  return { g, w, h };
}

function frame(g, w, h, xr, yr, labels) {
  // The legend takes `legend` rows (true: one) under the title.
  const rows = labels.legend === true ? 1 : (labels.legend || 0);
  const m = { l: 58, r: 12, t: rows ? 26 + 16 * rows : 26, b: 38 };
  const X = v => m.l + (v - xr[0]) / (xr[1] - xr[0] || 1) * (w - m.l - m.r);
  const Y = v => h - m.b - (v - yr[0]) / (yr[1] - yr[0] || 1) * (h - m.t - m.b);
  g.strokeStyle = '#e3e3e3';
  g.fillStyle = '#444';
  g.lineWidth = 1;
  g.textAlign = 'right';
  g.textBaseline = 'middle';
  for (const v of niceTicks(yr[0], yr[1], 5)) {
    g.beginPath(); g.moveTo(m.l, Y(v)); g.lineTo(w - m.r, Y(v)); g.stroke();
    g.fillText(fmt(v), m.l - 6, Y(v));
  }
  g.textAlign = 'center';
  g.textBaseline = 'top';
  const xTicks = [];  // the labels written under the x axis
  if (labels.xLog) {
    // Every tick gets a grid line; when the labels would overlap, only powers of ten keep one.
    const ticks = logTicks(xr[0], xr[1]);
    let last = -Infinity, crowded = false;
    for (const [e, v] of ticks) {
      const half = g.measureText(fmtLog(v)).width / 2 + 3;
      if (X(e) - half < last) crowded = true;
      last = X(e) + half;
    }
    for (const [e, v] of ticks) {
      g.beginPath(); g.moveTo(X(e), m.t); g.lineTo(X(e), h - m.b); g.stroke();
      if (!crowded || Math.abs(e - Math.round(e)) < 1e-9) { g.fillText(fmtLog(v), X(e), h - m.b + 5); xTicks.push(fmtLog(v)); }
    }
  } else {
    for (const v of niceTicks(xr[0], xr[1], 6)) {
      g.beginPath(); g.moveTo(X(v), m.t); g.lineTo(X(v), h - m.b); g.stroke();
      g.fillText(fmt(v), X(v), h - m.b + 5);
      xTicks.push(fmt(v));
    }
  }
  g.strokeStyle = '#888';
  g.strokeRect(m.l, m.t, w - m.l - m.r, h - m.t - m.b);
  g.fillText(labels.x || '', (m.l + w - m.r) / 2, h - 17);
  g.save();
  g.translate(13, (m.t + h - m.b) / 2);
  g.rotate(-Math.PI / 2);
  g.textBaseline = 'middle';
  g.fillText(labels.y || '', 0, 0);
  g.restore();
  g.textAlign = 'left';
  g.textBaseline = 'top';
  g.font = 'bold 13px system-ui, sans-serif';
  g.fillText(labels.title || '', m.l, 5);
  g.font = '12px system-ui, sans-serif';
  return { X, Y, m, xTicks };
}

function range(values, pad) {
  let lo = Infinity, hi = -Infinity;
  for (const v of values) if (Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
  if (lo === Infinity) return [0, 1];
  if (hi === lo) { lo -= 0.5 * (Math.abs(lo) || 1); hi += 0.5 * (Math.abs(hi) || 1); }
  const p = (hi - lo) * pad;
  return [lo - p, hi + p];
}

/// chart: {title, x_label, y_label, x: [..], series: [{name, y: [..], lo?: [..], hi?: [..]}],
///         y_from_zero, x_log, y_range?}. With x_log the x axis is log10 and points at x <= 0 are
/// not drawn; lo/hi, when there, are a band filled under the lines. null (NaN) leaves a gap.
/// y_range [lo, hi], when there, fixes the y axis (a share on [0, 1]).
/// Returns what was drawn, for tests: {xTicks: [label, ..], bands: polygons filled, yRange}.
export function lineChart(canvas, chart) {
  const { g, w, h } = setup(canvas);
  // Positions along x in axis units (exponents on a log axis); NaN: the point is not drawn.
  const xs = chart.x_log ? chart.x.map(v => (v > 0 ? Math.log10(v) : NaN)) : chart.x;
  const shown = j => !chart.x_log || Number.isFinite(xs[j]);
  const all = chart.series.flatMap(s => [s.y, s.lo || [], s.hi || []].flatMap(a => a.filter((v, j) => shown(j))));
  const yr = chart.y_range ? chart.y_range.slice() : range(all, 0.06);
  if (!chart.y_range && chart.y_from_zero && yr[0] > 0) yr[0] = 0;
  const xr = range(xs, 0);
  // Legend entries left to right, wrapped onto more rows when a name would be cut at the edge.
  const place = [];
  let lx = 58, row = 0;
  for (const s of chart.series) {
    const width = g.measureText(s.name).width + 18;
    if (lx > 58 && lx + width > w - 12) { lx = 58; row += 1; }
    place.push([lx, row]);
    lx += width + 16;
  }
  const { X, Y, xTicks } = frame(g, w, h, xr, yr, { title: chart.title, x: chart.x_label, y: chart.y_label, legend: row + 1,
                                             xLog: !!chart.x_log });
  // Bands first, so that every line lies on top of every band: each run of points where
  // x, lo and hi are all finite is one filled polygon (along lo, back along hi).
  let bands = 0;
  chart.series.forEach((s, i) => {
    if (!s.lo || !s.hi) return;
    g.fillStyle = PALETTE[i % PALETTE.length];
    g.globalAlpha = 0.18;
    let run = [];
    const fill = () => {
      if (run.length > 1) {
        g.beginPath();
        run.forEach((j, k) => (k ? g.lineTo(X(xs[j]), Y(s.lo[j])) : g.moveTo(X(xs[j]), Y(s.lo[j]))));
        for (let k = run.length - 1; k >= 0; --k) g.lineTo(X(xs[run[k]]), Y(s.hi[run[k]]));
        g.closePath();
        g.fill();
        bands += 1;
      }
      run = [];
    };
    s.lo.forEach((v, j) => {
      if (Number.isFinite(xs[j]) && Number.isFinite(v) && Number.isFinite(s.hi[j])) run.push(j); else fill();
    });
    fill();
    g.globalAlpha = 1;
  });
  chart.series.forEach((s, i) => {
    const color = PALETTE[i % PALETTE.length];
    g.strokeStyle = color;
    g.lineWidth = i === 0 ? 2.2 : 1.5;
    g.beginPath();
    let started = false;
    s.y.forEach((v, j) => {
      if (!Number.isFinite(v) || !shown(j)) { started = false; return; }
      if (started) g.lineTo(X(xs[j]), Y(v)); else g.moveTo(X(xs[j]), Y(v));
      started = true;
    });
    if (chart.x.length === 1 && Number.isFinite(s.y[0]) && shown(0)) g.arc(X(xs[0]), Y(s.y[0]), 2.5, 0, 7);
    g.stroke();
    // Legend: under the title, in the order of the series.
    const [px, pr] = place[i];
    g.fillStyle = color;
    g.fillRect(px, 26 + 16 * pr, 14, 3);
    g.fillStyle = '#333';
    g.fillText(s.name, px + 18, 21 + 16 * pr);
  });
  return { xTicks, bands, yRange: yr };
}

/// points: [{...numbers}], axes chosen by key; colour by `colorKey` (blue low .. red high).
export function scatterPlot(canvas, points, xKey, yKey, colorKey, labels) {
  const { g, w, h } = setup(canvas);
  const jitter = (key, i) => (points.every(p => Number.isInteger(p[key])) ? ((i * 0.618034) % 1 - 0.5) * 0.35 : 0);
  const xs = points.map((p, i) => p[xKey] + jitter(xKey, i)), ys = points.map((p, i) => p[yKey] + jitter(yKey, i * 7 + 3));
  const { X, Y } = frame(g, w, h, range(xs, 0.06), range(ys, 0.08), labels);
  const cr = range(points.map(p => p[colorKey]), 0);
  points.forEach((p, i) => {
    const u = (p[colorKey] - cr[0]) / (cr[1] - cr[0] || 1);
    g.fillStyle = p.valid === false ? 'rgba(120,120,120,0.5)' : `hsla(${240 - 240 * u}, 75%, 45%, 0.8)`;
    g.beginPath();
    g.arc(X(xs[i]), Y(ys[i]), p.best ? 6 : 4, 0, 2 * Math.PI);
    g.fill();
    if (p.best) { g.strokeStyle = '#000'; g.lineWidth = 1.5; g.stroke(); }
  });
}

// The archive of a quality-diversity run as a map over its first two features: a grid
// archive draws each elite's cell as a tile, a CVT archive each elite as a dot at its
// features; colour = held-out fitness (blue low, red high). With more than two features
// the tile shows the best held-out elite of the cells it stands for. Returns the drawn
// shapes [{x, y, w, h, elite}] (canvas pixels) for picking.
export function archiveMap(canvas, archive, selected) {
  const { g, w, h } = setup(canvas);
  const ax = archive.axes, grid = archive.kind === 'grid';
  const xa = ax[0], ya = ax[1] || { name: '', lo: 0, hi: 1, bins: 1 };
  const fx = e => e.features[0], fy = e => (ax[1] ? e.features[1] : 0.5);
  const unit = archive.fitness_unit ? ` (${archive.fitness_unit})` : '';
  const { X, Y } = frame(g, w, h, [xa.lo, xa.hi], [ya.lo, ya.hi],
                         { title: `archive: ${archive.elites.length} of ${archive.cells} cells, colour = held-out fitness${unit}`,
                           x: xa.name, y: ya.name || '' });
  const hr = range(archive.elites.map(e => e.held_out), 0);
  const colour = e => `hsl(${240 - 240 * ((e.held_out - hr[0]) / (hr[1] - hr[0] || 1))}, 75%, 48%)`;
  const bin = (v, a) => Math.min(a.bins - 1, Math.max(0, Math.floor((v - a.lo) / (a.hi - a.lo) * a.bins)));
  const shapes = [];
  if (grid) {
    const tiles = new Map();
    for (const e of archive.elites) {
      const key = bin(fx(e), xa) + ',' + (ax[1] ? bin(fy(e), ya) : 0);
      const t = tiles.get(key);
      if (!t || e.held_out > t.held_out) tiles.set(key, e);
    }
    const bw = (xa.hi - xa.lo) / xa.bins, bh = (ya.hi - ya.lo) / (ax[1] ? ya.bins : 1);
    for (const [key, e] of tiles) {
      const [i, j] = key.split(',').map(Number);
      const x0 = X(xa.lo + i * bw), x1 = X(xa.lo + (i + 1) * bw), y0 = Y(ya.lo + (j + 1) * bh), y1 = Y(ya.lo + j * bh);
      g.fillStyle = colour(e);
      g.fillRect(x0 + 0.5, y0 + 0.5, x1 - x0 - 1, y1 - y0 - 1);
      if (e === selected) { g.strokeStyle = '#000'; g.lineWidth = 2; g.strokeRect(x0 + 1, y0 + 1, x1 - x0 - 2, y1 - y0 - 2); }
      shapes.push({ x: x0, y: y0, w: x1 - x0, h: y1 - y0, elite: e });
    }
  } else {
    for (const e of archive.elites) {
      const x = X(fx(e)), y = Y(fy(e));
      g.fillStyle = colour(e);
      g.beginPath(); g.arc(x, y, 5, 0, 2 * Math.PI); g.fill();
      if (e === selected) { g.strokeStyle = '#000'; g.lineWidth = 2; g.stroke(); }
      shapes.push({ x: x - 6, y: y - 6, w: 12, h: 12, elite: e });
    }
  }
  return shapes;
}
