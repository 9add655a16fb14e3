// The training page in a real browser (Debian chromium driven by playwright-core) against a
// running `fido serve` (tests/browser/run.sh starts one). Env:
//   FIDO_URL        the server's base URL, e.g. http://127.0.0.1:8123 (required)
//   FIDO_TOKEN      its access token (required)
//   FIDO_MODEL      its --model file (the last test makes saving it fail)
// and support.mjs's FIDO_ARTIFACTS, FIDO_CHROMIUM and FIDO_WEB_DIR.
// The server must run the simulator's drive task with --actions-per-reward 1.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import {
  token, artifacts, sleep, serverUrls, api, status, worldNow, waitFor, statusWhere, launchBrowser,
  pageErrors, newContext, openPage,
} from './support.mjs';

const [base] = serverUrls('FIDO_URL');
const PHONE = { width: 390, height: 844 };

let browser, page;
before(async () => {
  browser = await launchBrowser();
  page = await openPage(browser, base, { contextOptions: { viewport: PHONE, deviceScaleFactor: 2, hasTouch: true } });
});

after(async () => { await browser?.close(); });

test('the page connects and the canvas draws at least 15 frames a second', async () => {
  await page.waitForFunction(() => document.getElementById('conn').textContent === 'connected', null, { timeout: 5000 });
  await page.waitForFunction(() => window.fidoEvents >= 1, null, { timeout: 5000 });
  const f0 = await page.evaluate(() => window.fidoFrames);
  await sleep(1200);
  const f1 = await page.evaluate(() => window.fidoFrames);
  assert.ok(f1 - f0 >= 15, `only ${f1 - f0} frames in 1.2 s`);
  // The world is drawn, not just a blank rectangle: count the distinct colours on the canvas.
  const colours = await page.evaluate(() => {
    const c = document.getElementById('world');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    const seen = new Set();
    for (let i = 0; i < d.length; i += 4 * 7) seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
    return seen.size;
  });
  assert.ok(colours >= 8, `the canvas shows only ${colours} colours`);
});

test('mode buttons and keys switch train / run / paused, STOP pauses', async () => {
  const modeIs = (m) => statusWhere(base, 'mode ' + m, (s) => s.mode === m);
  const pressed = (m) => page.getAttribute('#mode-' + m, 'aria-pressed');
  await page.click('#mode-run');
  await modeIs('run');
  await page.waitForFunction(() => document.getElementById('mode-run').getAttribute('aria-pressed') === 'true');
  await page.click('#mode-train');
  await modeIs('train');
  await page.waitForFunction(() => document.getElementById('mode-train').getAttribute('aria-pressed') === 'true');
  assert.equal(await pressed('run'), 'false');
  await page.click('#mode-paused');
  await modeIs('paused');

  await page.keyboard.press('r');
  await modeIs('run');
  await page.keyboard.press('t');
  await modeIs('train');
  await page.keyboard.press('p');
  await modeIs('paused');
  await page.keyboard.press('r');
  await modeIs('run');
  await page.focus('#mode-run');
  await page.keyboard.press(' ');  // space = stop, even on a focused "Run" button
  await modeIs('paused');
  await sleep(400);
  assert.equal((await status(base)).mode, 'paused', 'space did not also press the focused button');

  await page.click('#mode-run');
  await modeIs('run');
  await page.click('#stop');
  await modeIs('paused');
  // the server can answer the poll above before the page has applied its own POST's answer
  await page.waitForFunction(() => document.getElementById('mode-badge').textContent === 'paused', null, { timeout: 3000 });
});

test('pressing "good" five times counts exactly five rewards', async () => {
  await page.click('#mode-train');
  await statusWhere(base, 'train mode', (s) => s.mode === 'train');
  await statusWhere(base, 'a first action', (s) => s.actions >= 1);
  const r0 = (await status(base)).rewards;
  for (let i = 1; i <= 5; i++) {
    // --actions-per-reward 1: after each action the robot waits for its reward
    await statusWhere(base, 'waiting for reward', (s) => s.waiting_for_reward === true);
    await page.waitForFunction(() => !document.getElementById('waiting').hidden, null, { timeout: 3000 });
    await page.click('#good');
    await statusWhere(base, `reward ${i} counted`, (s) => s.rewards >= r0 + i);
  }
  await sleep(300);
  const s = await status(base);
  assert.equal(s.rewards, r0 + 5, 'rewards counted');
  assert.equal(s.last_reward, 1);
  await page.waitForFunction((n) => document.getElementById('rewards').textContent === String(n), r0 + 5, { timeout: 3000 });
  assert.match(await page.textContent('#feedback'), /counted/);
});

test('the slider sends a graded reward, and "bad" and the keys send -1 and +1', async () => {
  const r0 = (await status(base)).rewards;
  await statusWhere(base, 'waiting for reward', (s) => s.waiting_for_reward === true);
  await page.evaluate(() => {
    const s = document.getElementById('reward-slider');
    s.value = '0.5';
    s.dispatchEvent(new Event('input', { bubbles: true }));
  });
  assert.equal(await page.textContent('#slider-value'), '+0.50');
  await page.click('#send-reward');
  let s = await statusWhere(base, 'slider reward', (st) => st.rewards === r0 + 1);
  assert.equal(s.last_reward, 0.5);

  await statusWhere(base, 'waiting for reward', (st) => st.waiting_for_reward === true);
  await page.click('#bad');
  s = await statusWhere(base, 'bad reward', (st) => st.rewards === r0 + 2);
  assert.equal(s.last_reward, -1);

  await statusWhere(base, 'waiting for reward', (st) => st.waiting_for_reward === true);
  await page.focus('#stop');  // keys act wherever the focus is, except in the slider
  await page.keyboard.press('b');
  s = await statusWhere(base, 'key B', (st) => st.rewards === r0 + 3);
  assert.equal(s.last_reward, -1);

  await statusWhere(base, 'waiting for reward', (st) => st.waiting_for_reward === true);
  await page.keyboard.press('ArrowRight');
  s = await statusWhere(base, 'key →', (st) => st.rewards === r0 + 4);
  assert.equal(s.last_reward, 1);
});

test('dragging the target with a mouse and a finger moves it in the world (y up)', async () => {
  await page.click('#stop');  // a still robot cannot reach the target and start a new trial
  await statusWhere(base, 'paused', (s) => s.mode === 'paused');
  await page.evaluate(() => window.scrollTo(0, 0));  // clicks scrolled the page; bring the canvas back
  await sleep(400);  // let the view settle
  const w0 = await worldNow(base);
  assert.ok(w0.target, 'drive has a target');
  const { x: tx, y: ty } = w0.target;
  const geo = await page.evaluate(([x, y]) => {
    const a = window.fidoToClient(x, y), b = window.fidoToClient(x + 100, y);
    const r = document.getElementById('world').getBoundingClientRect();
    return { a, scale: (b.x - a.x) / 100, rect: { left: r.left, top: r.top, width: r.width, height: r.height } };
  }, [tx, ty]);
  assert.ok(geo.scale > 0, 'the canvas has a scale');
  const inside = (p) => p.x > geo.rect.left && p.x < geo.rect.left + geo.rect.width && p.y > geo.rect.top && p.y < geo.rect.top + geo.rect.height;
  assert.ok(inside(geo.a), `the target is on the canvas: ${JSON.stringify(geo)}`);
  // drag towards the canvas centre by about 70 px so that the drop stays on the canvas
  const cx = geo.rect.left + geo.rect.width / 2, cy = geo.rect.top + geo.rect.height / 2;
  const len = Math.hypot(cx - geo.a.x, cy - geo.a.y) || 1;
  const dx = Math.round(((cx - geo.a.x) / len) * 70) || 70, dy = Math.round(((cy - geo.a.y) / len) * 70) || 0;
  await page.mouse.move(geo.a.x, geo.a.y);
  await page.mouse.down();
  await page.mouse.move(geo.a.x + dx, geo.a.y + dy, { steps: 12 });
  await page.mouse.up();
  const want = { x: tx + dx / geo.scale, y: ty - dy / geo.scale };  // screen y down, world y up
  const tol = 2 / geo.scale + 1;
  const w1 = await waitFor(`the target to move from ${JSON.stringify(w0.target)} to ${JSON.stringify(want)}`, async () => {
    const w = await worldNow(base);
    return Math.hypot(w.target.x - want.x, w.target.y - want.y) <= tol ? w : false;
  });
  assert.ok(Math.hypot(w1.target.x - tx, w1.target.y - ty) > 20, 'the target moved');

  // and with a finger: drag it back by touch (pointer events from a touch screen)
  const at = await page.evaluate(([x, y]) => window.fidoToClient(x, y), [w1.target.x, w1.target.y]);
  const cdp = await page.context().newCDPSession(page);
  const touch = (type, x, y) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: type === 'touchEnd' ? [] : [{ x, y, id: 1 }] });
  await touch('touchStart', at.x, at.y);
  for (let i = 1; i <= 10; i++) await touch('touchMove', at.x - (dx * i) / 10, at.y - (dy * i) / 10);
  await touch('touchEnd');
  await cdp.detach();
  await waitFor(`the target to move back by touch to ${JSON.stringify(w0.target)}`, async () => {
    const w = await worldNow(base);
    return Math.hypot(w.target.x - tx, w.target.y - ty) <= tol;
  });
});

test('the page names the learner and labels its uncertainty', async () => {
  const st = await status(base);
  assert.equal(st.learner, 'kernel', 'fido serve runs the kernel learner by default');
  assert.ok(st.uncertainty >= 0 && st.uncertainty <= 1, 'the kernel learner\'s uncertainty is a share');
  await page.waitForFunction(() => document.getElementById('task').textContent.includes('kernel learner'));
  assert.match(await page.textContent('#l-uncertainty'), /prior/);
  assert.equal(await page.textContent('#n-temperature'), 'exploration');
  assert.notEqual(await page.textContent('#v-uncertainty'), '—');
});

test('screenshots: phone and desktop', async () => {
  await page.click('#mode-run');  // the greedy policy drives on: a trail to show
  await statusWhere(base, 'run', (s) => s.mode === 'run');
  await sleep(2000);
  await page.click('#mode-train');
  await statusWhere(base, 'waiting for reward', (s) => s.mode === 'train' && s.waiting_for_reward);
  await sleep(300);
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: path.join(artifacts, 'training-page-phone.png') });
  await page.screenshot({ path: path.join(artifacts, 'training-page-phone-full.png'), fullPage: true });
  const desk = await newContext(browser, { viewport: { width: 1280, height: 800 } });
  const dp = await desk.newPage();
  await dp.goto(base + '/?token=' + encodeURIComponent(token));
  await dp.waitForFunction(() => document.getElementById('conn').textContent === 'connected' && window.fidoFrames > 30);
  await sleep(800);
  await dp.screenshot({ path: path.join(artifacts, 'training-page-desktop.png') });
  await desk.close();
});

test('a wrong or missing token gets 401 and the page says unauthorized', async () => {
  for (const tok of ['wrong' + token, null]) {
    for (const [m, p, b] of [['GET', '/api/status'], ['POST', '/api/mode', { mode: 'run' }], ['GET', '/api/events'], ['GET', '/']]) {
      const r = await api(base, m, p, b, tok);
      assert.equal(r.code, 401, `${m} ${p} with token ${tok}`);
      assert.equal(typeof r.json?.error, 'string', `${m} ${p}: JSON error`);
    }
  }
  assert.notEqual((await status(base)).mode, 'run', 'the refused command changed nothing');

  // no cookie; and not newContext(): the page itself must come from the server, FIDO_WEB_DIR or not
  const ctx = await browser.newContext({ viewport: PHONE });
  const p = await ctx.newPage();
  const res = await p.goto(base + '/?token=wrong');
  assert.equal(res.status(), 401, 'the page itself needs the token');

  // A page that loaded but whose token is no longer valid (e.g. the server restarted with a new
  // one): serve the page's files from node, and let its API calls reach the real server.
  await ctx.route((url) => !url.pathname.startsWith('/api/'), async (route) => {
    const u = new URL(route.request().url());
    const r = await fetch(base + u.pathname, { headers: { Authorization: 'Bearer ' + token } });
    await route.fulfill({ status: r.status, headers: { 'content-type': r.headers.get('content-type') || '' }, body: Buffer.from(await r.arrayBuffer()) });
  });
  const seen401 = p.waitForResponse((r) => r.url().includes('/api/status') && r.status() === 401);
  await p.goto(base + '/?token=wrong');
  await seen401;
  await p.waitForFunction(() => document.getElementById('conn').textContent === 'unauthorized', null, { timeout: 5000 });
  assert.equal(await p.isVisible('#unauthorized'), true);
  assert.equal(await p.isDisabled('#good'), true, 'no controls without a valid token');
  await p.screenshot({ path: path.join(artifacts, 'unauthorized-phone.png') });
  await ctx.close();
});

test('the page logged no errors and no failed requests', () => {
  assert.deepEqual(pageErrors, []);
});

// Last, because it makes saving fail (issue 14): a full disk or any other failed save shows on the
// page, and the robot learns on.
test('a failed save is shown on the page, and training goes on', async () => {
  const model = process.env.FIDO_MODEL;
  assert.ok(model, 'set FIDO_MODEL to the server\'s --model (tests/browser/run.sh does)');
  assert.equal((await api(base, 'POST', '/api/mode', { mode: 'paused' })).code, 200);
  // The pause saves in the background; a save waits for the file, and for every save before it,
  // so that none lands after the file is taken away below.
  assert.equal((await api(base, 'POST', '/api/save')).code, 200);
  // A folder where the model file was: the next save cannot be renamed over it.
  fs.rmSync(model, { force: true });
  fs.mkdirSync(path.join(model, 'in-the-way'), { recursive: true });
  try {
    await page.click('#mode-run');  // a mode change saves
    const s = await statusWhere(base, 'a save error', (st) => typeof st.save_error === 'string');
    assert.match(s.save_error, /drive\.fido/);
    await page.waitForFunction(() => document.getElementById('model-info').textContent.includes('Last save failed'),
      null, { timeout: 5000 });
    const info = await page.textContent('#model-info');
    assert.ok(info.includes(s.save_error), info);
    assert.match(await page.getAttribute('#model-info', 'class'), /error-text/);
    await page.click('#mode-train');
    const before = (await status(base)).rewards;
    await waitFor('a reward applied', async () => (await api(base, 'POST', '/api/reward', { reward: 1 })).code === 200);
    assert.equal((await status(base)).rewards, before + 1);
    await page.screenshot({ path: path.join(artifacts, 'save-failed-phone.png') });
  } finally {
    fs.rmSync(model, { recursive: true, force: true });
  }
});
