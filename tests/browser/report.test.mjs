// Browser test of `tetherland report`: headless Debian Chromium, driven by playwright-core
// (from report/node_modules), opens the report of a `paper` run from file:// and checks
// that the 3D canvas draws, that the scrubber moves the helicopter, and that a plotted
// value at a sampled time equals trajectory.csv's. Then the report of a 300 s run, which the
// page decimates: it says so, its plotted values at kept rows equal the CSV's, and its
// plots keep every column's extremes. Saves a screenshot.
//   node --test tests/browser/report.test.mjs   (env TL_BINARY_DIR: the build folder)
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const source = path.resolve(here, '../..');
const require = createRequire(path.join(source, 'report/package.json'));
const { chromium } = require('playwright-core');
const binDir = process.env.TL_BINARY_DIR ?? path.join(source, 'build');
const tetherland = path.join(binDir, 'tetherland');
const chromiumPath = process.env.TL_CHROMIUM ?? '/usr/bin/chromium';
const screenshot = process.env.TL_SCREENSHOT ?? path.join(binDir, 'browser', 'report.png');

let work, browser, page, csv, longPage, longCsv;

// trajectory.csv as {name: [numbers]}.
function readCsv(file) {
  const [header, ...rows] = fs.readFileSync(file, 'utf8').trim().split('\n');
  const names = header.split(',');
  const cols = Object.fromEntries(names.map((n) => [n, []]));
  for (const row of rows) row.split(',').forEach((v, i) => cols[names[i]].push(Number(v)));
  return cols;
}

// Pixels of the canvas's centre region (half its width and height), RGBA.
async function centrePixels() {
  return page.evaluate(() => {
    const src = window.tetherland.canvas;
    const w = src.width, h = src.height;
    const c = document.createElement('canvas');
    c.width = Math.floor(w / 2);
    c.height = Math.floor(h / 2);
    const g = c.getContext('2d');
    g.drawImage(src, Math.floor(w / 4), Math.floor(h / 4), c.width, c.height, 0, 0, c.width, c.height);
    return Array.from(g.getImageData(0, 0, c.width, c.height).data);
  });
}

// Moves the scrubber (the real control) to frame i and waits until that frame is drawn.
async function scrubTo(i, p = page) {
  await p.locator('#scrubber').fill(String(i));
  await p.waitForFunction((k) => window.tetherland.index === k && window.tetherland.renderedIndex === k, i);
  const f = await p.evaluate(() => window.tetherland.frames);
  await p.waitForFunction((n) => window.tetherland.frames >= n + 2, f);
}

before(async () => {
  assert.ok(fs.existsSync(chromiumPath), `${chromiumPath} missing: run scripts/install-deps.sh`);
  work = fs.mkdtempSync(path.join(os.tmpdir(), 'tl_browser_'));
  const out = path.join(work, 'paper');
  execFileSync(tetherland, ['run', 'paper', '--out', out], { stdio: 'pipe' });
  execFileSync(tetherland, ['report', out], { stdio: 'pipe' });
  csv = readCsv(path.join(out, 'trajectory.csv'));
  // A fresh profile folder: Playwright passes it to Chromium as --user-data-dir.
  browser = await chromium.launchPersistentContext(path.join(work, 'profile'), {
    executablePath: chromiumPath,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
    viewport: { width: 1280, height: 1000 },
  });
  page = await openReport(out);
  const long = path.join(work, 'long');
  execFileSync(tetherland, ['run', 'paper', '--set', 'sim.duration_s=300', '--out', long], { stdio: 'pipe' });
  execFileSync(tetherland, ['report', long], { stdio: 'pipe' });
  longCsv = readCsv(path.join(long, 'trajectory.csv'));
  longPage = await openReport(long);
});

// Opens dir/report.html in a new page; waits until it is ready, with no error.
async function openReport(dir) {
  const p = await browser.newPage();
  const errors = [];
  p.on('pageerror', (e) => errors.push(e.message));
  await p.goto(pathToFileURL(path.join(dir, 'report.html')).href);
  await p.waitForFunction(() => window.tetherland?.ready === true || window.tetherland?.error, null, { timeout: 20000 });
  assert.deepEqual(errors, []);
  assert.equal(await p.evaluate(() => window.tetherland.error ?? null), null);
  return p;
}

after(async () => {
  await browser?.close();
  if (work) fs.rmSync(work, { recursive: true, force: true });
});

test('the 3D canvas draws: many non-background pixels in its centre region', async () => {
  assert.ok(await page.evaluate(() => window.tetherland.canvas !== null), 'no WebGL canvas');
  await scrubTo(0);
  const px = await centrePixels();
  // Background #dfe9f3; a pixel differs when any channel is off by more than 8.
  let differ = 0;
  for (let k = 0; k < px.length; k += 4) {
    if (Math.abs(px[k] - 0xdf) > 8 || Math.abs(px[k + 1] - 0xe9) > 8 || Math.abs(px[k + 2] - 0xf3) > 8) differ++;
  }
  const fraction = differ / (px.length / 4);
  assert.ok(fraction > 0.05, `only ${(100 * fraction).toFixed(2)}% of the centre is drawn`);
});

test('moving the scrubber moves the helicopter: the canvas changes', async () => {
  await scrubTo(0);
  const before0 = await centrePixels();
  const h0 = await page.evaluate(() => window.tetherland.replayInfo.heli);
  const i = Math.floor(csv.t.length / 2) + 7;  // mid-run, away from a half-period
  await scrubTo(i);
  const after0 = await centrePixels();
  const h1 = await page.evaluate(() => window.tetherland.replayInfo.heli);
  // The replay placed the helicopter at the CSV's position for that row (float32 matrices).
  for (const [k, n] of ['x', 'y', 'z'].entries()) assert.ok(Math.abs(h1[k] - csv[n][i]) < 1e-6, `${n}`);
  assert.ok(Math.hypot(h1[0] - h0[0], h1[1] - h0[1], h1[2] - h0[2]) > 0.05, 'helicopter did not move');
  let changed = 0;
  for (let k = 0; k < before0.length; k += 4) {
    if (Math.abs(before0[k] - after0[k]) + Math.abs(before0[k + 1] - after0[k + 1]) + Math.abs(before0[k + 2] - after0[k + 2]) > 24) changed++;
  }
  assert.ok(changed > 200, `only ${changed} pixels changed`);
});

test('a plotted value at a sampled time equals the CSV value at that time', async () => {
  assert.equal(await page.locator('#decimation').textContent(), `All ${csv.t.length} rows of trajectory.csv are drawn.`);
  for (const i of [0, 737, csv.t.length - 1]) await checkPlottedValues(i, page, csv);
});

// The legends show F and z at the CSV row of frame i (6 significant digits), and its time.
async function checkPlottedValues(i, p, table) {
  await scrubTo(i, p);
  const row = await p.evaluate((k) => window.tetherland.run.frameRows[k], i);
  assert.equal(await p.locator('#time').textContent(), `t = ${table.t[row].toFixed(2)} s`);
  for (const [plot, label, col] of [['tension', 'F', 'F'], ['position', 'z', 'z']]) {
    const shown = await p.evaluate(([pl, l]) => {
      for (const r of document.querySelectorAll(`#plot-${pl} .u-legend .u-series`)) {
        if (r.querySelector('.u-label')?.textContent === l) return r.querySelector('.u-value').textContent;
      }
      return null;
    }, [plot, label]);
    assert.notEqual(shown, null, `${plot}: no legend entry ${label}`);
    const expected = table[col][row];
    assert.ok(Math.abs(Number(shown) - expected) <= 5e-6 * Math.abs(expected) + 1e-12,
      `${col} at t = ${table.t[row]} (row ${row}): plot shows ${shown}, CSV has ${expected}`);
  }
  const tShown = await p.evaluate(() => document.querySelector('#plot-tension .u-legend .u-series .u-value').textContent);
  assert.ok(Math.abs(Number(tShown) - table.t[row]) < 1e-9, `plot time ${tShown}, row ${row} is ${table.t[row]}`);
}

test('a 300 s run is decimated: the page says so, and shows CSV values at the rows it keeps', async () => {
  const n = longCsv.t.length;
  const info = await longPage.evaluate(() => ({
    frames: window.tetherland.run.length, rows: window.tetherland.run.frameRows,
    note: document.querySelector('#decimation').textContent }));
  assert.ok(info.frames < n / 5, `${info.frames} frames of ${n} rows`);
  assert.match(info.note, new RegExp(`^Decimated for this page: ${info.frames} of ${n} rows`));
  assert.equal(info.rows[0], 0);
  assert.equal(info.rows[info.rows.length - 1], n - 1);
  // Frames away from the ends, whose CSV rows are not frame indices.
  for (const i of [0, 333, Math.floor(info.frames / 2) + 1, info.frames - 1]) {
    assert.ok(info.rows[i] !== i || i === 0, `frame ${i} is row ${info.rows[i]}`);
    await checkPlottedValues(i, longPage, longCsv);
  }
});

test('a decimated page plots every column\'s extremes: max and min equal the CSV\'s', async () => {
  const plotted = await longPage.evaluate(() => window.tetherland.plots.map((u) => u.series.slice(1).map((s, k) => {
    const ys = u.data[k + 1].filter((v) => v != null);
    return { column: s.column, min: Math.min(...ys), max: Math.max(...ys) };
  })).flat());
  const DEG = 180 / Math.PI;
  assert.ok(plotted.length >= 16, `${plotted.length} series`);
  for (const { column, min, max } of plotted) {
    const scale = ['phi', 'theta', 'psi', 'phi_s', 'theta_s', 'psi_s'].includes(column) ? DEG : 1;
    const vals = longCsv[column].filter(Number.isFinite);
    const lo = Math.min(...vals) * scale, hi = Math.max(...vals) * scale;
    const tol = (v) => 1e-9 * Math.max(1, Math.abs(v));
    assert.ok(Math.abs(min - lo) <= tol(lo), `${column}: plotted min ${min}, CSV ${lo}`);
    assert.ok(Math.abs(max - hi) <= tol(hi), `${column}: plotted max ${max}, CSV ${hi}`);
  }
});

test('play advances the time, pause holds it; screenshot saved', async () => {
  await scrubTo(100);
  await page.selectOption('#speed', '4');
  await page.click('#play');
  await page.waitForFunction(() => window.tetherland.index > 130, null, { timeout: 10000 });
  await page.click('#play');
  const held = await page.evaluate(() => window.tetherland.index);
  await page.waitForTimeout(300);
  assert.equal(await page.evaluate(() => window.tetherland.index), held);
  assert.equal(await page.evaluate(() => window.tetherland.playing), false);
  await scrubTo(Math.floor(csv.t.length * 0.6));
  fs.mkdirSync(path.dirname(screenshot), { recursive: true });
  await page.screenshot({ path: screenshot, fullPage: true });
  assert.ok(fs.statSync(screenshot).size > 10000);
});
