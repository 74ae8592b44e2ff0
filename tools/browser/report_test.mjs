// Opens one Sextant HTML report in headless Chromium and checks it:
//   - the file is at most --max-bytes (default 5 MB);
//   - no console error and no uncaught exception while loading, zooming and hovering;
//   - every panel has drawn data: each section.panel has data-drawn = 1 and data-points > 0
//     (the non-null points inside the chart's current view, counted by the page's draw hook,
//     or a table's rows);
//   - still true after zooming every chart to half its x range (and y for scatter charts)
//     and after a mouse drag-zoom on the first time-series chart;
//   - every panel drawn once scrolled into view (charts are built as they near the viewport);
//   - for each --panel TEXT, a panel whose title contains TEXT (so that a run's own panels,
//     e.g. the tight-coupling innovations, are checked to be there and drawn, not just absent);
//   - load to the first drawing of every chart of the first screen (window.sextantReadyMs,
//     from navigation start; the median of three loads) within --max-ready-ms (default 5000 ms; the one-hour
//     report of .ci/report_test.sh is held to 2000 ms).
// Full-page screenshots are written to target/report-screenshots/<name>.png (as loaded) and
// <name>_zoomed.png (after the zooms), and one JSON line
// with the measurements to standard output.
//
//   node tools/browser/report_test.mjs REPORT.html NAME [--min-panels N] [--max-bytes B] [--max-ready-ms MS] [--panel TEXT]…
import { statSync, mkdirSync } from 'node:fs';
import { resolve, dirname, join } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { launch } from './chromium.mjs';

const [file, name, ...rest] = process.argv.slice(2);
if (!file || !name) {
  console.error('usage: node report_test.mjs REPORT.html NAME [--min-panels N] [--max-bytes B] [--max-ready-ms MS]');
  process.exit(2);
}
const opt = (key, dflt) => {
  const i = rest.indexOf(key);
  return i >= 0 ? Number(rest[i + 1]) : dflt;
};
const maxBytes = opt('--max-bytes', 5e6);
const maxReadyMs = opt('--max-ready-ms', 5000);
const minPanels = opt('--min-panels', 1);
const required = rest.flatMap((v, i) => (rest[i - 1] === '--panel' ? [v] : []));
const repo = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
const shots = join(repo, 'target', 'report-screenshots');
mkdirSync(shots, { recursive: true });

const failures = [];
const bytes = statSync(file).size;
if (bytes > maxBytes) failures.push(`file is ${bytes} bytes, more than ${maxBytes}`);

const context = await launch();
const page = await context.newPage();
await page.setViewportSize({ width: 1280, height: 900 });
const errors = [];
page.on('console', (m) => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
page.on('pageerror', (e) => errors.push(`exception: ${e.message}`));
page.on('request', (r) => {
  if (!r.url().startsWith('file:') && !r.url().startsWith('data:')) errors.push(`network request: ${r.url()}`);
});

// Three loads in a fresh page each; the median is checked (one load on a machine busy with
// other work can take twice as long), every one is reported.
const loads = [];
for (let k = 0; k < 3; k++) {
  await page.goto(pathToFileURL(resolve(file)).href, { waitUntil: 'load' });
  await page.waitForFunction(() => window.sextantReadyMs !== undefined, null, { timeout: 30000 });
  loads.push(await page.evaluate(() => ({
    readyMs: window.sextantReadyMs,
    firstPaintMs: (performance.getEntriesByName('first-contentful-paint')[0] || {}).startTime,
  })));
}
const median = (key) => loads.map((l) => l[key]).sort((a, b) => a - b)[1];
const timing = { readyMs: median('readyMs'), firstPaintMs: median('firstPaintMs') };
if (!(timing.readyMs <= maxReadyMs)) failures.push(`load to first screen drawn ${timing.readyMs} ms (median of 3), more than ${maxReadyMs} ms`);

const panels = () => page.evaluate(() => [...document.querySelectorAll('section.panel')].map((s) => ({
  id: s.id, title: s.querySelector('h2').textContent, drawn: s.dataset.drawn, points: Number(s.dataset.points),
})));
const checkPanels = (when, list) => {
  if (list.length < minPanels) failures.push(`${when}: ${list.length} panels, fewer than ${minPanels}`);
  for (const text of required) {
    if (!list.some((p) => p.title.includes(text))) failures.push(`${when}: no panel titled "…${text}…"`);
  }
  for (const p of list) {
    if (p.drawn !== '1' || !(p.points > 0)) failures.push(`${when}: panel "${p.title}" drew no data (points ${p.points})`);
  }
};
// Charts are built as they come near the viewport: scroll to each panel, wait for it to draw.
const count = await page.locator('section.panel').count();
for (let i = 0; i < count; i++) {
  const section = page.locator('section.panel').nth(i);
  await section.scrollIntoViewIfNeeded();
  const id = await section.getAttribute('id');
  await page.waitForFunction((id) => document.getElementById(id).dataset.drawn === '1', id, { timeout: 10000 })
    .catch(() => failures.push(`panel ${id} was not drawn when scrolled into view`));
}
await page.evaluate(() => window.scrollTo(0, 0));
const loaded = await panels();
checkPanels('after load', loaded);
await page.screenshot({ path: join(shots, `${name}.png`), fullPage: true });

// Zoom every time series to the middle half of its x range, every scatter chart to half its
// ranges around the middle point of its first series (a track's middle may be empty).
await page.evaluate(() => {
  for (const u of window.sextantCharts) {
    const zoom = (key, centre) => {
      const s = u.scales[key];
      if (s.min == null || s.max == null) return;
      const log = s.distr === 3;
      const f = (v) => (log ? Math.log10(v) : v);
      const a = f(s.min), b = f(s.max);
      const c = centre == null ? (a + b) / 2 : f(centre);
      const lo = c - (b - a) / 4, hi = c + (b - a) / 4;
      u.setScale(key, log ? { min: 10 ** lo, max: 10 ** hi } : { min: lo, max: hi });
    };
    if (u.sextantScatter) {
      const [xs, ys] = u.data[1];
      const i = Math.floor(xs.length / 2);
      zoom('x', xs[i]);
      zoom('y', ys[i]);
    } else {
      zoom('x', null);
    }
  }
});
checkPanels('after zoom', await panels());

// A real drag-zoom and hover on the first time-series chart.
const first = await page.evaluate(() => window.sextantCharts.findIndex((u) => !u.sextantScatter));
let dragged = null;
if (first >= 0) {
  await page.evaluate((i) => window.sextantCharts[i].setScale('x', {
    min: window.sextantCharts[i].data[0][0],
    max: window.sextantCharts[i].data[0][window.sextantCharts[i].data[0].length - 1],
  }), first);
  const over = page.locator('.u-over').nth(first);
  await over.scrollIntoViewIfNeeded();
  const box = await over.boundingBox();
  const before = await page.evaluate((i) => [window.sextantCharts[i].scales.x.min, window.sextantCharts[i].scales.x.max], first);
  await page.mouse.move(box.x + box.width * 0.3, box.y + box.height * 0.5);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width * 0.6, box.y + box.height * 0.5, { steps: 8 });
  await page.mouse.up();
  await page.mouse.move(box.x + box.width * 0.45, box.y + box.height * 0.5);
  const after = await page.evaluate((i) => [window.sextantCharts[i].scales.x.min, window.sextantCharts[i].scales.x.max], first);
  dragged = { before, after };
  if (!(after[1] - after[0] < 0.5 * (before[1] - before[0]))) failures.push(`drag-zoom did not zoom: ${JSON.stringify(dragged)}`);
  checkPanels('after drag-zoom', await panels());
}

await page.screenshot({ path: join(shots, `${name}_zoomed.png`), fullPage: true });
await context.close();
failures.push(...errors);
const result = {
  name, bytes, panels: loaded.length,
  readyMs: Math.round(timing.readyMs), firstPaintMs: Math.round(timing.firstPaintMs),
  loadsReadyMs: loads.map((l) => Math.round(l.readyMs)), ok: failures.length === 0,
};
console.log(JSON.stringify(result));
if (failures.length) {
  for (const f of failures) console.error(`${name}: ${f}`);
  process.exit(1);
}
