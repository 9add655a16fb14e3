// What the browser suites (page, robot, hardware and tasks .test.mjs) share: the FIDO_* environment
// that tests/browser/run.sh sets, the API from node with the token, polling, Debian's chromium, a
// page opened on a phone and the errors it logs, and the checks of training by hand. Env:
//   FIDO_TOKEN      the servers' access token (required; serverUrls() checks it)
//   FIDO_ARTIFACTS  where screenshots go (default tests/browser/artifacts/)
//   FIDO_CHROMIUM   the browser (default /usr/bin/chromium)
//   FIDO_WEB_DIR    for working on the page without rebuilding fido: the pages openPage() opens
//                   get web/'s files from this folder instead of the ones embedded in the binary
//                   (the API still goes to the server)
// Each suite names its servers' variables with serverUrls().
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const here = path.dirname(fileURLToPath(import.meta.url));
export const token = process.env.FIDO_TOKEN || '';
export const artifacts = process.env.FIDO_ARTIFACTS || path.join(here, 'artifacts');
const webDir = process.env.FIDO_WEB_DIR || '';
fs.mkdirSync(artifacts, { recursive: true });

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
export const PHONE = { width: 360, height: 740 };

// The base URLs in the named variables, without a trailing slash; throws when one of them or
// FIDO_TOKEN is unset.
export function serverUrls(...names) {
  const urls = names.map((n) => (process.env[n] || '').replace(/\/$/, ''));
  if (urls.some((u) => !u) || !token) {
    const all = [...names, 'FIDO_TOKEN'];
    throw new Error('set ' + all.slice(0, -1).join(', ') + ' and ' + all.at(-1) + ' (tests/browser/run.sh does)');
  }
  return urls;
}

// ---- the API, from node: with the token, another one, or none (`tok` null)
export async function api(server, method, p, body, tok = token) {
  const headers = tok == null ? {} : { Authorization: 'Bearer ' + tok };
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  const res = await fetch(server + p, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  const text = await res.text();
  let json = null;
  try { json = JSON.parse(text); } catch { /* not JSON */ }
  return { code: res.status, json, text };
}
export async function status(server) {
  const r = await api(server, 'GET', '/api/status');
  assert.equal(r.code, 200, 'GET /api/status: ' + r.text);
  return r.json;
}
export async function worldNow(server) {
  const r = await api(server, 'GET', '/api/world');
  assert.equal(r.code, 200, 'GET /api/world: ' + r.text);
  return r.json;
}
// Polls `probe` until it returns a truthy value; fails with `what` and the last value seen.
export async function waitFor(what, probe, timeoutMs = 5000, everyMs = 50) {
  const end = Date.now() + timeoutMs;
  let last;
  for (;;) {
    last = await probe();
    if (last) return last;
    if (Date.now() > end) assert.fail('timed out waiting for ' + what + (last === undefined ? '' : ' (last: ' + JSON.stringify(last) + ')'));
    await sleep(everyMs);
  }
}
// Polls the server's /api/status until `pred` holds; returns that status.
export const statusWhere = (server, what, pred, timeoutMs) =>
  waitFor(what, async () => { const s = await status(server); return pred(s) ? s : false; }, timeoutMs);

// ---- the browser
export const launchBrowser = () => chromium.launch({
  executablePath: process.env.FIDO_CHROMIUM || '/usr/bin/chromium',
  args: ['--headless=new', '--no-sandbox', '--disable-gpu'],
});

// What the pages watched logged: uncaught errors, console errors and responses of 400 or more.
// Each suite runs in a process of its own, and ends with a test that this is empty.
export const pageErrors = [];
// Watches page `p`; `expected`: regular expressions for lines it may log (e.g. the 404 of GET
// /api/world where a task has no world), which are not kept.
export function watch(p, expected = []) {
  const report = (line) => { if (!expected.some((re) => re.test(line))) pageErrors.push(line); };
  p.on('pageerror', (e) => report('pageerror: ' + e.message));
  p.on('console', (m) => { if (m.type() === 'error') report('console: ' + m.text()); });
  p.on('response', (r) => { if (r.status() >= 400) report(r.status() + ' ' + r.request().method() + ' ' + r.url()); });
}

// A new browser context (playwright's options; by default a phone, touch screen included) whose
// pages get web/'s files from FIDO_WEB_DIR where that is set.
export async function newContext(browser, options = { viewport: PHONE, deviceScaleFactor: 2, hasTouch: true }) {
  const ctx = await browser.newContext(options);
  if (webDir) {
    await ctx.route((url) => !url.pathname.startsWith('/api/'), async (route) => {
      const name = new URL(route.request().url()).pathname.replace(/^\/$/, '/index.html');
      const file = path.join(webDir, path.basename(name));
      const type = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.svg': 'image/svg+xml' }[path.extname(file)];
      if (!fs.existsSync(file)) return route.fulfill({ status: 404, body: '' });
      await route.fulfill({ status: 200, headers: { 'content-type': type || 'application/octet-stream' }, body: fs.readFileSync(file) });
    });
  }
  return ctx;
}

// The page of `server` with the token, watched (see watch()), in a new context (see
// newContext(); `contextOptions` for other than a phone); waits until it says "connected".
export async function openPage(browser, server, { expected = [], contextOptions } = {}) {
  const ctx = await newContext(browser, contextOptions);
  const p = await ctx.newPage();
  watch(p, expected);
  const res = await p.goto(server + '/?token=' + encodeURIComponent(token));
  assert.equal(res.status(), 200);
  await p.waitForFunction(() => document.getElementById('conn').textContent === 'connected', null, { timeout: 5000 });
  return p;
}

// What the page's last frame of the scene drew: the canvas's data attributes (body, wheels,
// wheelsUnplugged, ball, target, sonars, waypoints; web/app.js's markDrawn()).
export const drawnNow = (p) => p.evaluate(() => ({ ...document.getElementById('world').dataset }));

// Training by hand: switches page `p` to train, then presses each of `buttons` ('#good', '#bad')
// in turn, each once the robot waits for its reward and the page shows it, and waits until the
// server has counted it. Returns the count of rewards before the first.
export async function rewardByHand(p, server, buttons) {
  await p.click('#mode-train');
  await statusWhere(server, 'train mode', (s) => s.mode === 'train');
  const r0 = (await status(server)).rewards;
  for (const [i, button] of buttons.entries()) {
    await statusWhere(server, 'waiting for reward', (s) => s.waiting_for_reward === true);
    await p.waitForFunction(() => !document.getElementById('waiting').hidden, null, { timeout: 3000 });
    await p.click(button);
    await statusWhere(server, `reward ${i + 1} counted`, (s) => s.rewards >= r0 + i + 1);
  }
  return r0;
}
