// End-to-end: the built page (web/dist) served by the real `tauex serve`, driven by Debian's
// Chromium headless through playwright-core. Skips (with the reason) when the server binary,
// the built page or Chromium is missing. Screenshots go to $TAUEX_E2E_ARTIFACTS (default
// build/e2e-artifacts).
//
//   TAUEX_BIN=build/release/bin/tauex npm test      (in tests/e2e, after npm ci)

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readdirSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const artifacts = process.env.TAUEX_E2E_ARTIFACTS || join(root, 'build/e2e-artifacts');
const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';

/** Whether `bin serve --help` works (older builds have no server). */
function serves(bin) {
  return existsSync(bin) && spawnSync(bin, ['serve', '--help'], { stdio: 'ignore', timeout: 10000 }).status === 0;
}

function findServer() {
  if (process.env.TAUEX_BIN) return process.env.TAUEX_BIN;
  const buildDir = join(root, 'build');
  if (!existsSync(buildDir)) return null;
  for (const preset of ['ci', 'release', ...readdirSync(buildDir)]) {
    const p = join(buildDir, preset, 'bin/tauex');
    if (serves(p)) return p;
  }
  return null;
}

const server = findServer();
const webDist = join(root, 'web/dist/index.html');
const missing = !server ? 'no tauex binary (set TAUEX_BIN)' : !existsSync(webDist) ? 'web/dist not built'
  : !existsSync(chromiumPath) ? `no Chromium at ${chromiumPath}` : '';

let proc, url, browser, page, dataDir;
const consoleErrors = [];

function startServer() {
  return new Promise((ok, fail) => {
    dataDir = mkdtempSync(join(tmpdir(), 'tauex-e2e-'));
    proc = spawn(server, ['serve', '--port', '0', '--data-dir', dataDir, '--web-dir', join(root, 'web/dist')],
                 { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    const timer = setTimeout(() => fail(new Error(`server did not print its URL: ${out}`)), 30000);
    proc.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/listening on (http:\/\/[^\s]+?)\/?\s/);
      if (m) {
        clearTimeout(timer);
        ok(m[1]);
      }
    });
    proc.stderr.on('data', (d) => { out += d; });
    proc.on('exit', (code) => fail(new Error(`server exited with ${code}: ${out}`)));
  });
}

/** Standard deviation of the canvas' pixel values: near 0 for a blank canvas. */
async function canvasVariance() {
  return page.evaluate(() => {
    const src = document.querySelector('#view canvas');
    const c = document.createElement('canvas');
    c.width = 200;
    c.height = 120;
    const ctx = c.getContext('2d');
    ctx.drawImage(src, 0, 0, c.width, c.height);
    const d = ctx.getImageData(0, 0, c.width, c.height).data;
    let s = 0, s2 = 0, n = 0;
    for (let i = 0; i < d.length; i += 4) {
      const v = (d[i] + d[i + 1] + d[i + 2]) / 3;
      s += v;
      s2 += v * v;
      ++n;
    }
    return Math.sqrt(s2 / n - (s / n) ** 2);
  });
}

const shot = (name) => page.screenshot({ path: join(artifacts, `${name}.png`) });

before(async () => {
  if (missing) return;
  mkdirSync(artifacts, { recursive: true });
  url = await startServer();
  const { chromium } = await import('playwright-core');
  browser = await chromium.launch({
    executablePath: chromiumPath,
    args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--disable-background-networking',
           '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'],
  });
  page = await browser.newPage({ viewport: { width: 1366, height: 800 } });
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(e.message));
});

after(async () => {
  if (browser) await browser.close();
  if (proc) proc.kill('SIGTERM');
  if (dataDir) rmSync(dataDir, { recursive: true, force: true });
});

test('the page loads the catalogue and previews E1', { skip: missing || false }, async () => {
  await page.goto(`${url}/`);
  await page.waitForSelector('[data-path="params.K"] input', { timeout: 20000 });
  await page.selectOption('[data-path="scene"] select', 'E1');
  await page.waitForTimeout(1500);
  assert.ok(await canvasVariance() > 5, 'the 3-D view is blank');
  await shot('01_preview');
});

test('an E1 run with a small K streams voxels and energy and ends with a stop reason', { skip: missing || false }, async () => {
  await page.fill('[data-path="params.K"] input', '10');
  await page.fill('[data-path="budget.time_max"] input', '20');
  await page.click('text=Start run');
  await page.waitForFunction(() => window.tauex.explore.live && window.tauex.explore.live.voxels &&
                               window.tauex.explore.live.voxels.counts().occupied > 0, null, { timeout: 120000 });
  const first = await page.evaluate(() => window.tauex.explore.live.voxels.index.stateOf.size);
  await shot('02_running');
  await page.waitForSelector('[data-note="finished"]', { timeout: 300000 });
  const end = await page.evaluate(() => ({ voxels: window.tauex.explore.live.voxels.index.stateOf.size,
                                           energyPoints: window.tauex.explore.live.energyChart.length,
                                           reason: document.querySelector('[data-note="finished"]').textContent }));
  assert.ok(end.voxels >= first && end.voxels > 0, `voxels ${first} → ${end.voxels}`);
  assert.ok(end.energyPoints > 0, 'the energy chart has no points');
  assert.match(end.reason, /finished: \S+/);
  assert.ok(await canvasVariance() > 5);
  await shot('03_finished');
});

test('the runs list compares runs', { skip: missing || false }, async () => {
  await page.click('[data-tab="runs"]');
  await page.waitForSelector('tr[data-run]', { timeout: 20000 });
  const boxes = await page.$$('tr[data-run] input[type=checkbox]');
  for (const b of boxes.slice(0, 2)) await b.check();
  await page.click('text=Compare selected');
  await page.waitForSelector('#charts .chart', { timeout: 20000 });
  await shot('04_runs');
});

test('the plan playground plans with both costs', { skip: missing || false }, async () => {
  await page.click('[data-tab="plan"]');
  await page.waitForSelector('[data-joint="goal.0"]', { timeout: 20000 });
  await page.fill('[data-path="iterations"] input', '300');
  await page.click('text=Plan with');
  await page.waitForSelector('[data-plan-results]', { timeout: 120000 });
  const cells = await page.$$eval('[data-plan-results] tbody tr', (rows) => rows.map((r) => r.textContent));
  assert.equal(cells.length, 5);
  await shot('05_plan');
});

test('no console errors', { skip: missing || false }, () => {
  assert.deepEqual(consoleErrors, []);
});
