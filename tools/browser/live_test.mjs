// Browser test of `sextant live --web`: replays the shared walk (IMU as a VectorNav binary
// stream, GNSS as NMEA) through the GNSS/INS at 10x its recorded pace with the dashboard on,
// opens the page in headless Chromium and checks that
//   - the page logs no console error and throws no exception;
//   - every panel drew data (each panel counts its draws, each canvas has drawn pixels);
//   - the page reflects the replayed input: at the end its latitude and longitude are those
//     of the last row of the run's own CSV output, to the 7 decimals it shows;
//   - the latency from an input chunk's read to its values in the DOM (both on this machine's
//     clock; measured by the page when it has written the view's text, before its canvases
//     redraw) is at most 200 ms for every live view of the steady state: the views shown from
//     STEADY_AFTER_MS after the page's load event on (the first second is the page compiling
//     its script and laying itself out once); median, p95 and the excluded views' maximum
//     are printed.
// A screenshot is kept in $ARTIFACTS (default target/browser-artifacts/live.png).
//
// Usage: node tools/browser/live_test.mjs [path/to/sextant]   (from the repository root)
import { spawn, execFileSync } from 'node:child_process';
import { mkdtempSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { launch } from './chromium.mjs';

const bin = process.argv[2] || 'target/release/sextant';
const walk = '../shared/data/real/rtklibexplorer-walk_0827';
const artifacts = process.env.ARTIFACTS || 'target/browser-artifacts';
const work = mkdtempSync(join(tmpdir(), 'sextant-live-web-'));
// Views shown within this long after the page's load event are not the steady state.
const STEADY_AFTER_MS = 1000;
const fail = (msg) => { console.error(`live web test failed: ${msg}`); process.exitCode = 1; };

execFileSync(bin, ['convert', `${walk}/sextant-csv/imu.csv`, '-o', join(work, 'walk_imu.vnb')], { stdio: 'ignore' });
execFileSync(bin, ['live', '--replay', `${walk}/gnss_1730.ubx`, '-o', `nmea=${join(work, 'walk.nmea')}`], { stdio: 'ignore' });
writeFileSync(join(work, 'walk.toml'), 'align_min_speed_m_s = 0.8\n');

const csv = join(work, 'ins.csv');
const live = spawn(bin, [
  'live', '--ins', '--config', join(work, 'walk.toml'),
  '--replay', join(work, 'walk_imu.vnb'), join(work, 'walk.nmea'), '--replay-speed', '10',
  '-o', `csv=${csv}`, '--web', '127.0.0.1:0', '--web-wait-viewers', '1', '--web-hold-s', '60',
], { stdio: ['ignore', 'ignore', 'pipe'] });
let stderr = '';
const waiters = [];
live.stderr.on('data', (d) => { stderr += d; waiters.forEach((w) => w()); });
const waitFor = (re, ms) => new Promise((resolve, reject) => {
  const timer = setTimeout(() => reject(new Error(`no ${re} on stderr within ${ms} ms`)), ms);
  const check = () => { const m = stderr.match(re); if (m) { clearTimeout(timer); resolve(m); } };
  waiters.push(check);
  check();
});
const urlSeen = waitFor(/dashboard on (http:\/\/\S+)/, 30000);
const endSeen = waitFor(/solutions_written=(\d+)/, 120000);

const context = await launch();
try {
  const [, url] = await urlSeen;
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url);
  const loadedAtMs = await page.evaluate(() => performance.getEntriesByType('navigation')[0].loadEventEnd);
  const [, written] = await endSeen;
  // The last view is published at the end of the run; give it time to arrive and draw.
  await page.waitForTimeout(1000);
  const conn = await page.textContent('#conn');
  if (conn !== 'connected') fail(`page connection: ${conn}`);

  const panels = await page.$$eval('section', (s) => s.map((p) => [p.id, Number(p.dataset.drawn)]));
  for (const [id, n] of panels) if (!(n > 0)) fail(`panel ${id} drew nothing`);
  const inked = await page.$$eval('canvas', (cs) => cs.map((c) => {
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let k = 3; k < d.length; k += 4) if (d[k] > 0) n += 1;
    return [c.id, n];
  }));
  for (const [id, n] of inked) if (n < 100) fail(`canvas ${id} has ${n} drawn pixels`);

  const rows = readFileSync(csv, 'utf8').trim().split('\n');
  const header = rows[0].split(',');
  const last = rows[rows.length - 1].split(',').map(Number);
  const col = (name) => last[header.indexOf(name)];
  const want = { lat: col('lat_deg').toFixed(7) + '°', lon: col('lon_deg').toFixed(7) + '°' };
  const got = { lat: await page.textContent('#lat'), lon: await page.textContent('#lon') };
  if (got.lat !== want.lat || got.lon !== want.lon) fail(`page shows ${JSON.stringify(got)}, CSV ends at ${JSON.stringify(want)}`);
  const solutions = Number(await page.textContent('#solutions'));
  if (solutions !== Number(written)) fail(`page counts ${solutions} solutions, the run wrote ${written}`);
  const status = await page.textContent('#status');
  if (!status.startsWith('INS aligned')) fail(`status: ${status}`);

  const { latencies, atMs } = await page.evaluate(() => ({
    latencies: window.sextantLive.latencies, atMs: window.sextantLive.latencyAtMs,
  }));
  const views = await page.evaluate(() => window.sextantLive.views);
  const steady = latencies.filter((_, k) => atMs[k] >= loadedAtMs + STEADY_AFTER_MS);
  const warmup = latencies.filter((_, k) => atMs[k] < loadedAtMs + STEADY_AFTER_MS);
  const lat = steady.slice().sort((a, b) => a - b);
  if (lat.length < 50) fail(`only ${lat.length} steady-state views measured`);
  const q = (p) => lat[Math.min(lat.length - 1, Math.floor(p * lat.length))];
  const max = lat[lat.length - 1];
  const warmMax = warmup.length ? Math.max(...warmup).toFixed(1) : '–';
  console.log(`live dashboard: ${views} views, ${rows.length - 1} CSV rows; input-to-DOM latency over ${lat.length} steady-state views (from ${STEADY_AFTER_MS} ms after load): median ${q(0.5).toFixed(1)} ms, p95 ${q(0.95).toFixed(1)} ms, max ${max.toFixed(1)} ms (${warmup.length} earlier views, max ${warmMax} ms)`);
  if (!(max <= 200)) fail(`input-to-DOM latency max ${max.toFixed(1)} ms > 200 ms over the steady state`);
  if (errors.length) fail(`console errors: ${errors.join('; ')}`);

  mkdirSync(artifacts, { recursive: true });
  await page.setViewportSize({ width: 1400, height: 1000 });
  await page.screenshot({ path: join(artifacts, 'live.png'), fullPage: true });
  console.log(`screenshot: ${join(artifacts, 'live.png')}`);
} catch (e) {
  fail(e.message);
} finally {
  await context.close();
  live.kill();
}
if (process.exitCode) console.error(`sextant live stderr:\n${stderr.split('\n').slice(-12).join('\n')}`);
if (!process.exitCode) console.log('live_web: 1 passed, 0 failed');
