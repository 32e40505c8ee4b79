// Entry point of every page Adam writes (docs/viewer.md). The page carries its data as JSON
// in <script id="adam-data" type="application/json">; data.page says which page it is:
//   "replay": one simulation run (replay.js)
//   "report": charts, facts, a population scatter plot and optionally a replay (the
//             evolution report of `adam evolve`, or any other chart page)
// Options in the address's fragment: #t=SECONDS&play=0&camera=orbit|follow&still=1&speed=X
//   still=1 hides the controls (for `adam render` and pictures): paused at t.
// window.adam exposes the state to tests: {ready, page, replay, errors, data, charts}.
import { createReplay, KIND_COLORS } from './replay.js';
import { archiveMap, lineChart, scatterPlot } from './plots.js';

const errors = [];
window.addEventListener('error', e => errors.push(String(e.message)));
window.adam = { ready: false, errors };

const params = Object.fromEntries(new URLSearchParams(location.hash.slice(1)));

function h(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}
const num = (v, d = 3) => (Number.isFinite(v) ? (+v.toFixed(d)).toString() : '–');

/// Builds a replay with its controls into `root`; returns the controller. `ids` prefixes the
/// ids of its controls (a second replay on one page).
function replayPanel(root, data, still, titled = true, ids = '') {
  const stage = h('div', { class: 'stage' });
  const hud = h('div', { class: 'hud' });
  const r = data.result || {};
  const title = h('div', { class: 'hud-title' }, data.title || 'Adam replay');
  const tline = h('div', { class: 'hud-line', id: ids + 'hud-time' });
  const fline = h('div', { class: 'hud-line', id: ids + 'hud-fitness' },
                  // The replay is one trial: its own distance (or progress), not the protocol's score over
                  // every trial (adam simulate prints that).
                  r.valid === false ? `INVALID: ${r.reason}`
                                    : `trial 0: ${r.has_target ? 'progress' : 'distance'} ${num(r.fitness)} m`);
  const dline = h('div', { class: 'hud-line', id: ids + 'hud-distance' });
  // In a report's card the card's heading names the replay: the HUD does not repeat it.
  if (titled) hud.append(title);
  hud.append(fline, tline, dline);
  const legend = h('div', { class: 'legend' });
  const kinds = new Set(data.modules.map(m => m.kind));
  for (const [kind, color] of Object.entries(KIND_COLORS)) {
    if (!kinds.has(kind)) continue;
    legend.append(h('span', { class: 'swatch', style: `background:#${color.toString(16).padStart(6, '0')}` }), `${kind} `);
  }
  legend.append(h('span', { class: 'swatch head' }), 'head');
  const panel = h('div', { class: 'replay' + (still ? ' still' : '') }, stage, hud, legend);
  root.append(panel);

  const viewer = createReplay(stage, data, {
    time: parseFloat(params.t || data.start_time || 0),
    autoplay: !still && params.play !== '0',
    camera: params.camera || data.camera || 'follow',
  });
  const play = h('button', { class: 'play', id: ids + 'play', title: 'play / pause (space)' });
  const slider = h('input', { type: 'range', id: ids + 'time', min: 0, max: viewer.duration, step: 'any', value: viewer.state.t });
  const tlabel = h('span', { class: 'tlabel' });
  const speed = h('select', { id: ids + 'speed', title: 'playback speed' });
  for (const x of [0.1, 0.25, 0.5, 1, 2, 4]) speed.append(h('option', { value: x }, `${x}×`));
  speed.value = params.speed || '1';
  viewer.setSpeed(parseFloat(speed.value));
  const cam = h('select', { id: ids + 'camera', title: 'camera' });
  for (const c of ['follow', 'orbit']) cam.append(h('option', { value: c }, c));
  cam.value = params.camera || data.camera || 'follow';
  const trail = h('input', { type: 'checkbox', id: ids + 'trail', checked: '' });
  const controls = h('div', { class: 'controls' }, play, slider, tlabel,
                     h('label', {}, 'speed ', speed), h('label', {}, 'camera ', cam), h('label', {}, trail, ' trail'));
  panel.append(controls);

  const sync = st => {
    play.textContent = st.playing ? '❚❚' : '▶';
    if (document.activeElement !== slider) slider.value = st.t;
    tlabel.textContent = `${st.t.toFixed(2)} / ${viewer.duration.toFixed(2)} s`;
    tline.textContent = `t = ${st.t.toFixed(2)} s`;
    const hs = viewer.headPath[0];
    if (st.head && hs) dline.textContent = `head moved ${num(Math.hypot(st.head.x - hs[0], st.head.y - hs[1]), 2)} m`;
  };
  viewer.onFrame(sync);
  play.addEventListener('click', () => { viewer.state.playing ? viewer.pause() : viewer.play(); sync(viewer.state); });
  slider.addEventListener('input', () => { viewer.pause(); viewer.setTime(parseFloat(slider.value)); });
  speed.addEventListener('change', () => viewer.setSpeed(parseFloat(speed.value)));
  cam.addEventListener('change', () => viewer.setCamera(cam.value));
  trail.addEventListener('change', () => viewer.setTrail(trail.checked));
  window.addEventListener('keydown', e => {
    if (e.code === 'Space' && e.target.tagName !== 'INPUT') { e.preventDefault(); play.click(); }
  });
  sync(viewer.state);
  return viewer;
}

function reportPage(root, data) {
  root.append(h('h1', {}, data.title || 'Adam report'));
  if (data.subtitle) root.append(h('p', { class: 'subtitle' }, data.subtitle));
  if (data.facts && data.facts.length) {
    const facts = h('dl', { class: 'facts' });
    for (const [k, v] of data.facts) facts.append(h('div', {}, h('dt', {}, k), h('dd', {}, v)));
    root.append(facts);
  }
  const charts = h('div', { class: 'charts' });
  root.append(charts);
  const draws = [];
  window.adam.charts = [];  // per line chart, what its last drawing drew (plots.js lineChart)
  (data.charts || []).forEach((c, i) => {
    const canvas = h('canvas', { class: 'chart' });
    charts.append(h('div', { class: 'card' }, canvas));
    draws.push(() => { window.adam.charts[i] = lineChart(canvas, c); });
  });
  let viewer = null;
  if (data.replay) {
    const card = h('div', { class: 'card wide' }, h('h2', {}, data.replay.title || 'best robot'));
    root.append(card);
    viewer = replayPanel(card, data.replay, params.still === '1', false);
  }
  const pop = data.population;
  if (pop && pop.points && pop.points.length) {
    const keys = pop.keys;  // [[key, label], ...]
    const canvas = h('canvas', { class: 'chart scatter', id: 'scatter' });
    const pick = (id, value) => {
      const s = h('select', { id });
      for (const [k, label] of keys) s.append(h('option', { value: k }, label));
      s.value = value;
      return s;
    };
    const xs = pick('scatter-x', pop.x || keys[0][0]), ys = pick('scatter-y', pop.y || keys[1][0]);
    const label = k => keys.find(e => e[0] === k)[1];
    const draw = () => scatterPlot(canvas, pop.points, xs.value, ys.value, 'fitness',
                                   { title: `${pop.title || 'population'}: ${pop.points.length} robots, colour = fitness (blue low, red high), grey = invalid`,
                                     x: label(xs.value), y: label(ys.value) });
    xs.addEventListener('change', draw);
    ys.addEventListener('change', draw);
    root.append(h('div', { class: 'card wide' }, h('div', { class: 'axes' }, 'x ', xs, ' y ', ys), canvas));
    draws.push(draw);
  }
  const arch = data.archive;
  if (arch && arch.elites && arch.elites.length) {
    const canvas = h('canvas', { class: 'chart map', id: 'archive-map' });
    const info = h('p', { class: 'archive-info', id: 'archive-info' },
                   `QD-score ${num(arch.qd_score_held_out, 4)} on held-out trials (${num(arch.qd_score, 4)} training), ` +
                   `coverage ${num(100 * arch.coverage, 3)} %. Click a cell to replay its robot.`);
    const holder = h('div', { id: 'archive-replay' });
    root.append(h('div', { class: 'card wide' }, h('h2', {}, 'archive'), canvas, info, holder));
    let selected = null, shapes = [];
    const draw = () => { shapes = archiveMap(canvas, arch, selected); window.adam.archiveShapes = shapes; };
    canvas.addEventListener('click', ev => {
      const r = canvas.getBoundingClientRect(), x = ev.clientX - r.left, y = ev.clientY - r.top;
      const hit = shapes.find(s => x >= s.x && x <= s.x + s.w && y >= s.y && y <= s.y + s.h);
      if (!hit) return;
      const e = selected = hit.elite;
      draw();
      const f = arch.axes.map((a, k) => `${a.name} ${num(e.features[k])}`).join(', ');
      info.textContent = `cell ${e.cell} (${f}): fitness ${num(e.fitness)}, held-out ${num(e.held_out)}` +
                         `${e.modules ? `, ${e.modules} modules` : ''}; ${e.file}`;
      const old = window.adam.archiveReplay;
      if (old) { old.pause(); old.renderer.dispose(); old.renderer.forceContextLoss(); }
      holder.replaceChildren();
      window.adam.archiveReplay = null;
      if (e.replay) window.adam.archiveReplay = replayPanel(holder, e.replay, params.still === '1', true, 'archive-');
      else info.textContent += ' (the replay is made when the run ends, or by adam view RUN_DIR)';
    });
    draws.push(draw);
  }
  const redraw = () => draws.forEach(d => d());
  redraw();
  new ResizeObserver(redraw).observe(charts);

  // A running evolution rewrites the page every generation: reload it, keeping the place.
  if (data.refresh_s > 0 && params.refresh !== '0') {
    const key = 'adam-report-' + location.pathname;
    const saved = JSON.parse(sessionStorage.getItem(key) || 'null');
    if (saved) { window.scrollTo(0, saved.y); if (viewer) viewer.setTime(saved.t); }
    setTimeout(() => {
      sessionStorage.setItem(key, JSON.stringify({ y: window.scrollY, t: viewer ? viewer.state.t : 0 }));
      location.reload();
    }, data.refresh_s * 1000);
  }
  return viewer;
}

function start() {
  const data = JSON.parse(document.getElementById('adam-data').textContent);
  const root = document.getElementById('app');
  document.body.classList.add('page-' + data.page);
  const still = params.still === '1';
  if (still) document.body.classList.add('still');
  const viewer = data.page === 'replay' ? replayPanel(root, data, still) : reportPage(root, data);
  Object.assign(window.adam, { page: data.page, replay: viewer, data });
  // Ready once the first frame is on screen.
  requestAnimationFrame(() => requestAnimationFrame(() => {
    window.adam.ready = true;
    document.body.dataset.ready = '1';
  }));
}

try {
  start();
} catch (e) {
  errors.push(String(e && e.stack || e));
  document.body.append(h('pre', { class: 'fatal' }, 'Adam page error: ' + (e && e.stack || e)));
  throw e;
}
