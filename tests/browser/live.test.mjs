// The training page at the live pace (docs/live-training.md): the robot keeps moving, the page
// says so, a reward marks on the timeline the actions it was credited to, and STOP stops it at
// once. tests/browser/run.sh starts the server. Env:
//   FIDO_URL    a `fido serve --robot exec:"python3 examples/robots/line_robot.py --seed 1"
//               --pace live --rate 10 --mode paused` (required)
//   FIDO_TOKEN  its access token (required)
// and support.mjs's FIDO_ARTIFACTS, FIDO_CHROMIUM and FIDO_WEB_DIR.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { artifacts, sleep, serverUrls, status, statusWhere, launchBrowser, pageErrors, openPage } from './support.mjs';

const [base] = serverUrls('FIDO_URL');

let browser, page;

before(async () => {
  browser = await launchBrowser();
  page = await openPage(browser, base);
});

after(async () => { await browser?.close(); });

const timelineNow = (p) => p.evaluate(() => {
  const cells = [...document.querySelectorAll('#timeline-cells .timeline-cell')];
  return {
    visible: !document.getElementById('timeline').hidden,
    ids: cells.map((c) => c.dataset.action),
    credited: cells.filter((c) => c.classList.contains('credited')).map((c) => Number(c.dataset.action)),
  };
});

test('the live pace: the page says so, and the robot keeps acting without waiting for rewards', async () => {
  const st0 = await status(base);
  assert.equal(st0.pace, 'live');
  assert.deepEqual(st0.credit_window, [0.2, 1]);
  await page.waitForSelector('#live', { state: 'visible', timeout: 5000 });
  assert.equal(st0.credit_rule, 'scaled', "the kernel learner's rule");
  assert.match(await page.textContent('#live'), /live · credit 0\.2–1 s, scaled/);
  await page.click('#mode-train');
  const a0 = (await statusWhere(base, 'train mode', (s) => s.mode === 'train')).actions;
  await sleep(1000);
  const st = await status(base);
  assert.ok(st.actions - a0 >= 5, `about 10 actions a second without a reward (got ${st.actions - a0})`);
  assert.equal(st.waiting_for_reward, false);
  assert.equal(await page.isVisible('#waiting'), false, 'no "waiting for reward" at the live pace');
  const tl = await timelineNow(page);
  assert.equal(tl.visible, true, 'the timeline of recent actions is shown');
  assert.equal(tl.ids.length, 24);
});

test('a reward marks, on the timeline, the actions it was credited to', async () => {
  await page.click('#good');
  const st = await statusWhere(base, 'a credited reward', (s) => s.last_credited > 0);
  assert.equal(st.credited_actions.length, st.last_credited);
  for (const d of st.credited_delays) assert.ok(d >= 0 && d <= 1.0 + 0.2, `delay ${d} within the window`);
  await page.waitForFunction(() => Number(document.getElementById('timeline-cells').dataset.marked) > 0, null, { timeout: 3000 });
  const tl = await timelineNow(page);
  assert.ok(tl.credited.length >= 1);
  for (const id of tl.credited) assert.ok(st.credited_actions.includes(id), `marked action ${id} was credited`);
  assert.match(await page.textContent('#feedback'), /credited to \d+ action/);
  await page.screenshot({ path: path.join(artifacts, 'live-credit.png') });
  // The marks fade: a few seconds later none are left.
  await page.waitForFunction(() => document.getElementById('timeline-cells').dataset.marked === '0', null, { timeout: 6000 });
});

test('STOP at the live pace pauses at once and the robot stops acting', async () => {
  await statusWhere(base, 'still training', (s) => s.mode === 'train');
  const t0 = Date.now();
  await page.click('#stop');
  const st = await statusWhere(base, 'paused', (s) => s.mode === 'paused', 2000);
  const took = Date.now() - t0;
  assert.ok(took < 1000, `paused ${took} ms after the click (polled)`);
  await sleep(400);
  const later = await status(base);
  assert.equal(later.actions, st.actions, 'no action after the STOP');
  assert.deepEqual(later.actuators.map((a) => a.value), later.actuators.map((a) => a.stop), 'the stop values');
  await page.waitForFunction(() => document.getElementById('mode-badge').dataset.mode === 'paused', null, { timeout: 2000 });
});

test('no page errors', () => {
  assert.deepEqual(pageErrors, []);
});
