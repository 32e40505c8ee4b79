// Browser tests of the pages Adam writes (docs/viewer.md), in Debian's headless Chromium
// driven by playwright-core (pinned in web/package.json; it never downloads a browser).
//
//   node tests/browser/browser_test.mjs ADAM DATA_DIR WEB_DIR OUT_DIR
//
// It makes a replay page (adam view data/quadruped.adam) and an evolution report (a short
// adam evolve run, then adam view RUN_DIR), opens each, waits for the first frame and
// asserts: no console errors, the canvas is not blank, the robot covers a plausible share
// of it (a mask pass renders only the robot's cubes), the head's path ends where the
// simulation says, and moving the time slider changes the picture. A tiny adam bench suite
// gives a report of anytime charts: log x axes and interquartile bands are drawn. Screenshots
// are kept in OUT_DIR. Exit 0 when every check passed; the last line reads "N passed, M failed".
import { execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';

const [adam, dataDir, webDir, outDir] = process.argv.slice(2);
if (!outDir) {
  console.error('usage: node browser_test.mjs ADAM DATA_DIR WEB_DIR OUT_DIR');
  process.exit(2);
}
const { chromium } = createRequire(path.resolve(webDir, 'package.json'))('playwright-core');
const executablePath = process.env.ADAM_CHROMIUM || '/usr/bin/chromium';
fs.mkdirSync(outDir, { recursive: true });

let passed = 0, failed = 0;
function check(name, ok, detail = '') {
  if (ok) { passed += 1; console.log(`ok    ${name}${detail ? ' (' + detail + ')' : ''}`); }
  else { failed += 1; console.log(`FAIL  ${name}${detail ? ' (' + detail + ')' : ''}`); }
}

// ---- PNG decoding (8-bit RGB or RGBA, not interlaced: what Chromium writes) -------------
function decodePng(buf) {
  let pos = 8, width = 0, height = 0, colorType = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos), type = buf.toString('ascii', pos + 4, pos + 8);
    const body = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0); height = body.readUInt32BE(4); colorType = body[9];
      if (body[8] !== 8 || body[12] !== 0 || (colorType !== 2 && colorType !== 6))
        throw new Error(`unsupported PNG: depth ${body[8]}, colour type ${colorType}, interlace ${body[12]}`);
    } else if (type === 'IDAT') idat.push(body);
    pos += 12 + len;
  }
  const bpp = colorType === 6 ? 4 : 3, stride = width * bpp;
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const px = Buffer.alloc(width * height * 3);
  const prev = Buffer.alloc(stride), cur = Buffer.alloc(stride);
  for (let y = 0; y < height; ++y) {
    const f = raw[y * (stride + 1)];
    raw.copy(cur, 0, y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let i = 0; i < stride; ++i) {
      const a = i >= bpp ? cur[i - bpp] : 0, b = prev[i], c = i >= bpp ? prev[i - bpp] : 0;
      let v = cur[i];
      if (f === 1) v += a;
      else if (f === 2) v += b;
      else if (f === 3) v += (a + b) >> 1;
      else if (f === 4) { const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
                          v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c; }
      cur[i] = v & 255;
    }
    for (let x = 0; x < width; ++x) for (let k = 0; k < 3; ++k) px[(y * width + x) * 3 + k] = cur[x * bpp + k];
    cur.copy(prev);
  }
  return { width, height, px };
}
function imageStats(img) {
  const colors = new Set();
  let sum = 0, sum2 = 0;
  const n = img.width * img.height;
  for (let i = 0; i < n; ++i) {
    const r = img.px[3 * i], g = img.px[3 * i + 1], b = img.px[3 * i + 2];
    colors.add((r >> 3) << 10 | (g >> 3) << 5 | (b >> 3));
    const l = 0.299 * r + 0.587 * g + 0.114 * b;
    sum += l; sum2 += l * l;
  }
  return { colors: colors.size, stddev: Math.sqrt(Math.max(0, sum2 / n - (sum / n) ** 2)) };
}
function differingShare(a, b) {
  if (a.width !== b.width || a.height !== b.height) return 1;
  let d = 0;
  for (let i = 0; i < a.width * a.height; ++i) {
    const e = Math.abs(a.px[3 * i] - b.px[3 * i]) + Math.abs(a.px[3 * i + 1] - b.px[3 * i + 1]) + Math.abs(a.px[3 * i + 2] - b.px[3 * i + 2]);
    if (e > 24) ++d;
  }
  return d / (a.width * a.height);
}

// ---- The pages under test ---------------------------------------------------------------
const adamRun = args => execFileSync(adam, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] }).trim();
const replayPage = path.join(outDir, 'quadruped.html');
check('adam view writes the replay page and prints its path',
      adamRun(['view', path.join(dataDir, 'quadruped.adam'), '--out', replayPage, '--time', '6', '--force']) === path.resolve(replayPage));
const runDir = path.join(outDir, 'run');
adamRun(['evolve', '--pop', '8', '--generations', '3', '--time', '2', '--seed', '3', '--threads', '2', '--quiet', '--force', '--out', runDir]);
const reportPage = adamRun(['view', runDir]);
check('adam view RUN_DIR writes report.html', reportPage === path.resolve(runDir, 'report.html') && fs.existsSync(reportPage));
for (const p of [replayPage, reportPage]) {
  const html = fs.readFileSync(p, 'utf8');
  check(`${path.basename(p)} is self-contained (no external script, style or URL)`,
        !/<script[^>]+src=|<link[^>]+href=|https?:\/\/(?!www\.w3\.org)/.test(html.replace(/\/\*![\s\S]*?\*\//g, '')));
}

// adam render: a still picture made by the same page in headless Chromium.
const still = path.join(outDir, 'render.png');
adamRun(['render', path.join(dataDir, 'quadruped.adam'), still, '--at', '3', '--size', '640x400', '--chromium', executablePath,
         '--force']);
{
  const img = decodePng(fs.readFileSync(still));
  const st = imageStats(img);
  // A blank canvas has a handful of colours; a drawn scene 80-500 (fewer when Chromium runs
  // on a loaded machine: a test run beside two evolutions saw 81), so the bound is 40.
  check('adam render writes a picture that is not blank', img.width === 640 && img.height === 400 && st.colors > 40 && st.stddev > 8,
        `${img.width}x${img.height}, ${st.colors} colours, luma stddev ${st.stddev.toFixed(1)}`);
}

const browser = await chromium.launch({
  executablePath,
  args: ['--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--disable-quic',
         '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});

async function open(file, hash, viewport = { width: 960, height: 600 }) {
  const context = await browser.newContext({ viewport, offline: true });  // the page must need no network
  const page = await context.newPage();
  const errors = [];
  page.on('console', m => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', e => errors.push(e.message));
  page.on('requestfailed', r => errors.push('request failed: ' + r.url()));
  await page.goto('file://' + path.resolve(file) + hash);
  await page.waitForFunction(() => window.adam && window.adam.ready, null, { timeout: 30000 });
  return { page, errors, context };
}
async function shot(page, name) {
  const file = path.join(outDir, name);
  await page.screenshot({ path: file });
  return decodePng(fs.readFileSync(file));
}
// The share of each chart canvas of the page that is drawn on (pixels not transparent).
async function chartInk(page) {
  return page.evaluate(() => [...document.querySelectorAll('canvas.chart')].map(c => {
    const g = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let ink = 0;
    for (let i = 3; i < g.length; i += 4) if (g[i] > 0) ++ink;
    return ink / (c.width * c.height);
  }));
}

try {
  // ---- Replay page ----
  {
    const { page, errors, context } = await open(replayPage, '#play=0&t=0');
    const a = await shot(page, 'replay_t0.png');
    const st = imageStats(a);
    check('replay: the picture is not blank', st.colors > 200 && st.stddev > 8, `${st.colors} colours, luma stddev ${st.stddev.toFixed(1)}`);
    const share = await page.evaluate(() => window.adam.replay.robotShare());
    check('replay: the robot covers a plausible share of the canvas', share > 0.02 && share < 0.6, `${(100 * share).toFixed(1)} %`);
    const head = await page.evaluate(() => ({ path: window.adam.replay.headPath, end: window.adam.data.result.head_end,
                                              start: window.adam.data.result.head_start, frames: window.adam.replay.frameCount }));
    const last = head.path[head.path.length - 1];
    const dist = Math.hypot(last[0] - head.end[0], last[1] - head.end[1], last[2] - head.end[2]);
    check('replay: the head path ends where the simulation ended', head.frames > 100 && dist < 0.05, `${head.frames} frames, ${dist.toFixed(4)} m off`);
    const d0 = Math.hypot(head.path[0][0] - head.start[0], head.path[0][1] - head.start[1], head.path[0][2] - head.start[2]);
    check('replay: the head path starts at the head start', d0 < 0.05, `${d0.toFixed(4)} m off`);
    // Drag the time slider to 4.5 s, as a user would.
    const box = await page.locator('#time').boundingBox();
    await page.mouse.click(box.x + box.width * 0.75, box.y + box.height / 2);
    await page.waitForFunction(() => window.adam.replay.state.t > 3);
    const t = await page.evaluate(() => window.adam.replay.state.t);
    const b = await shot(page, 'replay_slider.png');
    const diff = differingShare(a, b);
    check('replay: moving the time slider changes the picture', diff > 0.005, `t = ${t.toFixed(2)} s, ${(100 * diff).toFixed(1)} % of pixels differ`);
    const hud = await page.locator('#hud-time').textContent();
    check('replay: the time is shown', hud.includes(t.toFixed(2)), hud);
    check('replay: trial 0\'s distance is shown as such', /trial 0: distance \d/.test(await page.locator('#hud-fitness').textContent()));
    // Play: the time advances by itself.
    await page.locator('#play').click();
    const t1 = await page.evaluate(() => window.adam.replay.state.t);
    await page.waitForTimeout(700);
    const t2 = await page.evaluate(() => window.adam.replay.state.t);
    check('replay: play advances the time', t2 !== t1 && (await page.evaluate(() => window.adam.replay.state.playing)), `${t1.toFixed(2)} -> ${t2.toFixed(2)} s`);
    await page.locator('#camera').selectOption('orbit');
    await page.locator('#speed').selectOption('2');
    check('replay: speed and camera controls', await page.evaluate(() => window.adam.replay.state.speed === 2));
    check('replay: no console errors', errors.length === 0, errors.join(' | '));
    await context.close();
  }
  // ---- Replay on a terrain, with a target (docs/simulation.md, "Terrains", "Targets") ----
  {
    const terrainPage = path.join(outDir, 'terrain.html');
    adamRun(['view', path.join(dataDir, 'cpg_worm.adam'), '--out', terrainPage, '--time', '4', '--terrain', 'steps:0.5',
             '--target', '6', '--force']);
    const { page, errors, context } = await open(terrainPage, '#play=0&t=3');
    const st = imageStats(await shot(page, 'terrain_t3.png'));
    check('terrain replay: the picture is not blank', st.colors > 40 && st.stddev > 8, `${st.colors} colours`);
    const info = await page.evaluate(() => ({ n: window.adam.data.terrain.samples, v: window.adam.replay.terrainVertices,
                                             target: window.adam.replay.hasTarget, z: window.adam.data.terrain.z,
                                             at: window.adam.replay.groundHeight(0.3, -0.2) }));
    check('terrain replay: the terrain mesh has a vertex per sample', info.v === info.n * info.n && info.n > 100, `${info.v} vertices`);
    check('terrain replay: the target is drawn', info.target);
    const lo = Math.min(...info.z);
    check('terrain replay: the ground is the terrain\'s (heights in [-0.5, 0])', lo >= -0.5 && lo < -0.4 && info.at <= 0 && info.at >= -0.5,
          `lowest ${lo}, at (0.3, -0.2): ${info.at}`);
    check('terrain replay: no console errors', errors.length === 0, errors.join(' | '));
    await context.close();
  }
  // ---- Evolution report ----
  {
    const { page, errors, context } = await open(reportPage, '#play=0&refresh=0', { width: 1100, height: 1600 });
    const full = await shot(page, 'report.png');
    const st = imageStats(full);
    check('report: the page is not blank', st.colors > 200 && st.stddev > 8, `${st.colors} colours`);
    const charts = await chartInk(page);
    check('report: fitness, invalid, evaluations/s, structure, diversity, QD-score, coverage charts, the scatter plot and the archive map are drawn',
          charts.length === 9 && charts.every(x => x > 0.01), charts.map(x => (100 * x).toFixed(1) + '%').join(' '));
    const titles = await page.evaluate(() => window.adam.data.charts.map(c => c.title + ':' + c.series.map(s => s.name).join('/')));
    check('report: the fitness chart has best, best on held-out trials, median and mean', titles[0] === 'fitness:best/best, held-out trials/median/mean', titles.join(', '));
    const points = await page.evaluate(() => window.adam.data.population.points.length);
    check('report: the scatter plot has the population', points === 8, `${points} robots`);
    await page.locator('.replay').scrollIntoViewIfNeeded();
    const share = await page.evaluate(() => window.adam.replay.robotShare());
    check('report: the best robot is in its replay', share > 0.005 && share < 0.6, `${(100 * share).toFixed(1)} %`);
    const canvas = page.locator('.replay canvas');
    const a = decodePng(await canvas.screenshot({ path: path.join(outDir, 'report_replay_t0.png') }));
    const box = await page.locator('#time').boundingBox();
    await page.mouse.click(box.x + box.width * 0.9, box.y + box.height / 2);
    await page.waitForFunction(() => window.adam.replay.state.t > 1);
    const b = decodePng(await canvas.screenshot({ path: path.join(outDir, 'report_replay_slider.png') }));
    const diff = differingShare(a, b);
    check('report: the replay slider changes the picture', diff > 0.002, `${(100 * diff).toFixed(2)} % of pixels differ`);
    const scatter = () => page.evaluate(() => document.getElementById('scatter').toDataURL());
    const before = await scatter();
    await page.locator('#scatter-x').selectOption('hull_volume_m3');
    check('report: changing a scatter axis redraws the plot', (await scatter()) !== before);
    // The archive map: a tile per elite; a click plays that elite in a second replay.
    const shapes = await page.evaluate(() => window.adam.archiveShapes.map(s => ({ x: s.x, y: s.y, w: s.w, h: s.h })));
    const elites = await page.evaluate(() => window.adam.data.archive.elites.length);
    check('report: the archive map has a shape per filled cell (at most)', shapes.length > 0 && shapes.length <= elites,
          `${shapes.length} shapes, ${elites} elites`);
    await page.locator('#archive-map').scrollIntoViewIfNeeded();
    const mapBox = await page.locator('#archive-map').boundingBox();
    await page.mouse.click(mapBox.x + shapes[0].x + shapes[0].w / 2, mapBox.y + shapes[0].y + shapes[0].h / 2);
    await page.waitForFunction(() => window.adam.archiveReplay !== null && window.adam.archiveReplay !== undefined);
    await page.locator('#archive-replay').scrollIntoViewIfNeeded();
    const cellShare = await page.evaluate(() => window.adam.archiveReplay.robotShare());
    check('report: clicking a cell replays its robot', cellShare > 0.001 && cellShare < 0.6, `${(100 * cellShare).toFixed(2)} %`);
    const infoText = await page.locator('#archive-info').textContent();
    check('report: the clicked cell is described', /^cell \d+ \(modules/.test(infoText), infoText);
    await shot(page, 'report_archive.png');
    check('report: no console errors', errors.length === 0, errors.join(' | '));
    await context.close();
  }
  // ---- Suite report: anytime charts (log x axis, a band per method) ----
  {
    const suiteDir = path.join(outDir, 'suite');
    fs.rmSync(suiteDir, { recursive: true, force: true });  // runs.csv is appended to: start afresh
    let made = '';
    try {
      adamRun(['bench', 'suite', '--data', dataDir, '--tasks', 'quad_phase', '--methods', 'random,pagmo_cmaes', '--seeds', '2',
               '--evals', '6', '--time', '1', '--settle', '0', '--trials', '1', '--quiet', '--out', suiteDir]);
    } catch (e) {
      made = String(e.stderr || e.message).trim();
    }
    const suitePage = path.join(suiteDir, 'report.html');
    check('suite: adam bench suite writes report.html', fs.existsSync(suitePage), made);
    if (fs.existsSync(suitePage)) {
      check('suite: report.html is self-contained (no external script, style or URL)',
            !/<script[^>]+src=|<link[^>]+href=|https?:\/\/(?!www\.w3\.org)/.test(fs.readFileSync(suitePage, 'utf8').replace(/\/\*![\s\S]*?\*\//g, '')));
      const { page, errors, context } = await open(suitePage, '#play=0&refresh=0', { width: 1100, height: 1600 });
      const st = imageStats(await shot(page, 'suite_report.png'));
      check('suite: the page is not blank', st.colors > 100 && st.stddev > 8, `${st.colors} colours`);
      const charts = await chartInk(page);
      const data = await page.evaluate(() => window.adam.data.charts.map((c, i) => ({
        title: c.title, x_log: c.x_log, banded: c.series.filter(s => s.lo && s.hi).length, series: c.series.length,
        drawn: window.adam.charts[i] })));
      check('suite: every chart is drawn', data.length > 0 && charts.length >= data.length && charts.every(x => x > 0.01),
            charts.map(x => (100 * x).toFixed(1) + '%').join(' '));
      // On a log axis the x labels are 1, 2 or 5 times a power of ten.
      const logLabels = d => d.drawn && d.drawn.xTicks.length >= 2 && d.drawn.xTicks.every(t => /^(0\.0*[125]|[125]0*|[125]e-?\d+)$/.test(t));
      const budget = data.filter(d => d.title.includes('fixed budget'));
      check('suite: a "fixed budget" chart: log x axis, labelled 1, 2, 5, ..., a band per method drawn',
            budget.length > 0 && budget.every(d => d.x_log === true && logLabels(d) && d.banded === d.series && d.drawn.bands >= d.banded),
            data.map(d => `${d.title} [${d.x_log ? 'log' : 'linear'}; ${d.banded}/${d.series} banded; ` +
                          `${d.drawn ? d.drawn.bands : 0} bands drawn; x ${d.drawn ? d.drawn.xTicks.join(' ') : ''}]`).join(', '));
      const ecdf = data.filter(d => d.title.includes('ECDF'));
      check('suite: an "ECDF" chart on a log x axis, its y axis the share from 0 to 1',
            ecdf.length > 0 && ecdf.every(d => d.x_log === true && logLabels(d) &&
                                               d.drawn.yRange[0] === 0 && d.drawn.yRange[1] === 1),
            data.map(d => `${d.title} [y ${d.drawn ? d.drawn.yRange.join('..') : ''}]`).join(', '));
      check('suite: no console errors', errors.length === 0, errors.join(' | '));
      await context.close();
    }
  }
} catch (e) {
  check('browser session ran to the end', false, String(e && e.stack || e));
} finally {
  await browser.close();
}
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 && passed > 0 ? 0 : 1);
