// The designer page in a real browser: headless Chromium (Debian's) driven by puppeteer-core,
// against `dodeca serve` on a free loopback port. Each step checks what the page shows against
// the server's own answer (/api/evaluate) or the CLI (`dodeca info`), and writes a screenshot
// under the build tree. Counts and waits are bounded; no step depends on machine speed beyond
// the stated generous timeouts.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import { existsSync, mkdirSync, mkdtempSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

const env = (k) => {
  if (!process.env[k]) throw new Error(`${k} is not set (the test is run by ctest)`);
  return process.env[k];
};
const CLI = env('DODECA_CLI');
const WEB_DIR = env('DODECA_WEB_DIR');
const SHOTS = env('DODECA_SCREENSHOTS');
const puppeteer = createRequire(join(env('DODECA_WEB_SRC'), 'package.json'))('puppeteer-core');

/** Generous bound for one page update (an evaluation takes milliseconds). */
const STEP_MS = 30000;
const SELECTED_RGB = [255, 180, 0];

function startServer() {
  return new Promise((resolve, reject) => {
    const proc = spawn(CLI, ['serve', '--port', '0', '--web-dir', WEB_DIR], { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    const timer = setTimeout(() => reject(new Error(`dodeca serve printed no URL: ${out}`)), STEP_MS);
    proc.stdout.on('data', (d) => {
      out += d;
      const m = /designer at (http:\/\/127\.0\.0\.1:\d+\/)/.exec(out);
      if (m) {
        clearTimeout(timer);
        resolve({ proc, url: m[1] });
      }
    });
    proc.on('exit', (code) => reject(new Error(`dodeca serve exited with ${code}: ${out}`)));
  });
}

async function evaluate(url, config) {
  const r = await fetch(`${url}api/evaluate`, { method: 'POST', body: JSON.stringify(config), headers: { 'Content-Type': 'application/json' } });
  assert.equal(r.status, 200);
  return r.json();
}

const settled = (page) => page.waitForFunction(() => window.dodecaDesigner && window.dodecaDesigner.settled(), { timeout: STEP_MS });
const text = (page, sel) => page.$eval(sel, (e) => e.textContent.trim());
const config = (page) => page.evaluate(() => window.dodecaDesigner.config());
const shot = (page, name) => page.screenshot({ path: join(SHOTS, `designer-${name}.png`) });

/** The panel's validity, DOF, hover and module count equal the server's evaluation of the page's configuration. */
async function panelMatchesServer(page, url) {
  const ev = await evaluate(url, await config(page));
  if (!ev.valid) {
    assert.equal(await text(page, '#validity'), ev.error.message);
    return ev;
  }
  assert.equal(await text(page, '#validity'), 'valid');
  assert.equal(await text(page, '#dof'), String(ev.info.dof));
  assert.equal(await text(page, '#modules'), String(ev.info.modules));
  assert.equal(await text(page, '#hover'), ev.info.hover_feasible ? 'feasible' : `not feasible: ${ev.info.hover.message}`);
  return ev;
}

/** Pixels of the 3-D view: the fraction unlike the background and the count near `rgb`. */
function canvasStats(page, rgb) {
  return page.evaluate((rgb) => {
    const src = document.getElementById('view');
    const c = document.createElement('canvas');
    c.width = src.width;
    c.height = src.height;
    const g = c.getContext('2d');
    g.drawImage(src, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let foreground = 0, near = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (Math.abs(d[i] - 251) + Math.abs(d[i + 1] - 252) + Math.abs(d[i + 2] - 254) > 24) foreground++;
      if (Math.abs(d[i] - rgb[0]) + Math.abs(d[i + 1] - rgb[1]) + Math.abs(d[i + 2] - rgb[2]) < 40) near++;
    }
    return { foreground: foreground / (d.length / 4), near };
  }, rgb);
}

/** The screen point farthest from every module among ghosts with a feasible rotor (a clean click). */
async function clearGhost(page) {
  const s = await page.evaluate(() => window.dodecaDesigner.screen());
  const r = await page.$eval('#view', (e) => { const b = e.getBoundingClientRect(); return { l: b.left, t: b.top, w: b.width, h: b.height }; });
  const inside = (p) => p.x > r.l + 20 && p.x < r.l + r.w - 20 && p.y > r.t + 40 && p.y < r.t + r.h - 40;
  let best = null, bestD = -1;
  for (const g of s.ghosts.filter((g) => g.rotors.length > 0 && inside(g))) {
    const d = Math.min(...s.modules.map((m) => Math.hypot(m.x - g.x, m.y - g.y)), ...s.ghosts.filter((o) => o !== g).map((o) => Math.hypot(o.x - g.x, o.y - g.y) * 2));
    if (d > bestD) (best = g), (bestD = d);
  }
  return best;
}

test('the designer page in Chromium', { timeout: 400000 }, async (t) => {
  mkdirSync(SHOTS, { recursive: true });
  const work = mkdtempSync(join(tmpdir(), 'dodeca-web-'));
  const { proc, url } = await startServer();
  const browser = await puppeteer.launch({
    executablePath: env('DODECA_CHROMIUM'),
    headless: true,
    userDataDir: join(work, 'profile'),
    args: ['--no-sandbox', '--headless', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--no-proxy-server', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
      '--window-size=1280,800'],
  });
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1280, height: 800 });
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));

    await t.test('loads and draws the default vehicle', async () => {
      await page.goto(url, { waitUntil: 'load', timeout: STEP_MS });
      await settled(page);
      await shot(page, '01-start');
      await panelMatchesServer(page, url);
      const s = await canvasStats(page, SELECTED_RGB);
      assert.ok(s.foreground > 0.05, `the view is nearly blank: ${s.foreground}`);
    });

    await t.test('loads the quadrotor', async () => {
      await page.select('#builtin', 'quadrotor');
      await page.waitForFunction(() => window.dodecaDesigner.config().name === 'quadrotor', { timeout: STEP_MS });
      await settled(page);
      await shot(page, '02-quadrotor');
      const ev = await panelMatchesServer(page, url);
      assert.equal(ev.info.dof, 4);
    });

    let added;
    await t.test('adds a module by clicking a ghost', async () => {
      const g = await clearGhost(page);
      assert.ok(g, 'no free site with a feasible rotor on screen');
      await page.mouse.click(g.x, g.y);
      await page.waitForFunction(() => window.dodecaDesigner.config().modules.length === 5, { timeout: STEP_MS });
      await settled(page);
      added = await config(page);
      assert.deepEqual(added.modules[4].lattice, g.lattice);
      await shot(page, '03-added');
      await panelMatchesServer(page, url);
    });

    await t.test('undo and redo with the keyboard', async () => {
      await page.keyboard.down('Control');
      await page.keyboard.press('z');
      await page.keyboard.up('Control');
      await page.waitForFunction(() => window.dodecaDesigner.config().modules.length === 4, { timeout: STEP_MS });
      await settled(page);
      const ev = await panelMatchesServer(page, url);
      assert.equal(ev.info.name, 'quadrotor');
      await page.keyboard.down('Control');
      await page.keyboard.press('y');
      await page.keyboard.up('Control');
      await page.waitForFunction(() => window.dodecaDesigner.config().modules.length === 5, { timeout: STEP_MS });
      await settled(page);
      assert.deepEqual(await config(page), added);
    });

    await t.test('selecting a module highlights it (pixels)', async () => {
      await page.keyboard.press('Escape'); // the added module was selected: start from none
      await page.waitForFunction(() => window.dodecaDesigner.selected() === null, { timeout: STEP_MS });
      const before = await canvasStats(page, SELECTED_RGB);
      const s = await page.evaluate(() => window.dodecaDesigner.screen());
      const m = s.modules[4];
      await page.mouse.click(m.x, m.y);
      await page.waitForFunction(() => window.dodecaDesigner.selected() !== null, { timeout: STEP_MS });
      const after = await canvasStats(page, SELECTED_RGB);
      await shot(page, '04-selected');
      assert.ok(after.near > before.near + 100, `selection colour pixels ${before.near} -> ${after.near}`);
      assert.match(await text(page, '#sel-title'), /^Module \d+$/);
    });

    await t.test('changes a rotor and a spin', async () => {
      const i = await page.evaluate(() => window.dodecaDesigner.selected());
      const before = await config(page);
      const buttons = await page.$$('#rotor-list button:not(.current)');
      assert.ok(buttons.length > 0);
      const k = Number(await buttons[0].evaluate((b) => b.dataset.rotor));
      await buttons[0].click();
      await page.waitForFunction((i, r) => JSON.stringify(window.dodecaDesigner.config().modules[i].rotor) !== r,
        { timeout: STEP_MS }, i, JSON.stringify(before.modules[i].rotor));
      await settled(page);
      const ev = await panelMatchesServer(page, url);
      assert.equal(ev.info.module_list[i].rotor_index, k);
      await page.click('#flip-spin');
      await page.waitForFunction((i, s) => window.dodecaDesigner.config().modules[i].spin !== s, { timeout: STEP_MS }, i, before.modules[i].spin);
      await settled(page);
      await panelMatchesServer(page, url);
      assert.equal(await text(page, '#sel-spin'), before.modules[i].spin === 'cw' ? 'ccw' : 'cw');
    });

    await t.test('saves the JSON, and dodeca info on it gives the same model', async () => {
      const dir = join(work, 'downloads');
      mkdirSync(dir);
      const cdp = await page.createCDPSession();
      await cdp.send('Browser.setDownloadBehavior', { behavior: 'allow', downloadPath: dir });
      await page.click('#save');
      for (let i = 0; i < 100 && !readdirSync(dir).some((f) => f.endsWith('.json')); i++) await new Promise((r) => setTimeout(r, 100));
      const file = readdirSync(dir).find((f) => f.endsWith('.json'));
      assert.ok(file, 'no file downloaded');
      const cli = JSON.parse(execFileSync(CLI, ['info', join(dir, file), '--json'], { encoding: 'utf8' }));
      const shown = await page.evaluate(() => window.dodecaDesigner.evaluation().info);
      for (const k of ['modules', 'layers', 'dof', 'hover_feasible', 'mass_kg']) assert.deepEqual(cli[k], shown[k], k);
      cli.actuation_matrix.flat().forEach((x, j) => assert.ok(Math.abs(x - shown.actuation_matrix.flat()[j]) <= 1e-12 * (1 + Math.abs(x))));
    });

    await t.test('starts and cancels an optimisation', async () => {
      // From the 12-module 6DOF built-in: its search takes seconds (200 000 annealing iterations),
      // the cancel below follows 'running' within a fraction of a second.
      await page.select('#builtin', 'omni-12');
      await page.waitForFunction(() => window.dodecaDesigner.config().name === 'omni-12', { timeout: STEP_MS });
      await settled(page);
      await page.$eval('#opt-time', (e) => { e.value = '300'; });
      await page.click('#opt-start');
      await page.waitForFunction(() => /^running/.test(document.getElementById('opt-status').textContent), { timeout: STEP_MS });
      await shot(page, '05-optimising');
      assert.equal(await page.$eval('#opt-cancel', (b) => b.disabled), false);
      await page.click('#opt-cancel');
      // The search stops at its next time check; 60 s is a generous bound.
      await page.waitForFunction(() => /cancelled|interrupted/.test(document.getElementById('opt-status').textContent), { timeout: 60000 });
      assert.equal(await page.$eval('#opt-start', (b) => b.disabled), false);
    });

    await t.test('an invalid file shows its error message', async () => {
      const cfg = JSON.parse(execFileSync(CLI, ['info', 'quadrotor', '--config'], { encoding: 'utf8' }));
      cfg.modules[1].lattice = [1, 0, 0];
      const path = join(work, 'odd-parity.json');
      writeFileSync(path, JSON.stringify(cfg));
      const input = await page.$('#open-file');
      await input.uploadFile(path);
      await page.waitForFunction(() => document.getElementById('validity').classList.contains('bad'), { timeout: STEP_MS });
      await settled(page);
      const ev = await evaluate(url, cfg);
      assert.equal(ev.valid, false);
      assert.equal(await text(page, '#validity'), ev.error.message);
      assert.match(ev.error.message, /^modules\[1\]\.lattice: /);
      await shot(page, '06-invalid');
    });

    assert.deepEqual(errors, [], `errors in the page: ${errors.join('; ')}`);
  } finally {
    await browser.close();
    if (proc.exitCode === null) {
      const exited = new Promise((r) => proc.once('exit', r));
      proc.kill('SIGINT');
      await exited;
    }
    rmSync(work, { recursive: true, force: true });
  }
  assert.ok(existsSync(join(SHOTS, 'designer-03-added.png')));
});
