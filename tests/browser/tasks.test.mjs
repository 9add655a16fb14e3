// The training page in a real browser for the hardware tasks that hardware.test.mjs does not open
// (docs/hardware-tasks.md): Thing One's differential drive in stay-still and drive-to-point, and
// Thing Two's kiwi body in drive-straight and in both limping tasks (motor 2 unplugged from the
// start). For each: the scene and the body it draws, what may be dragged, and two rewards by
// hand. tests/browser/run.sh starts the servers. Env:
//   FIDO_TASK_URLS  a JSON object from each task's name to a `fido serve --robot sim --task NAME
//                   --mode paused` with a new model and the task's own actions per reward (required)
//   FIDO_TOKEN      the servers' access token (required)
// and support.mjs's FIDO_ARTIFACTS, FIDO_CHROMIUM and FIDO_WEB_DIR.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import {
  token, artifacts, sleep, status, worldNow, statusWhere, launchBrowser, pageErrors, openPage,
  drawnNow, rewardByHand,
} from './support.mjs';

const taskUrls = process.env.FIDO_TASK_URLS || '';
if (!taskUrls || !token) throw new Error('set FIDO_TASK_URLS and FIDO_TOKEN (tests/browser/run.sh does)');
// What each task's page must show: the body drawn (data-body, data-wheels, data-wheels-unplugged
// on the canvas), the world's motors plugged in, and what the world lets the pointer drag.
const ONE = { robot: 'Thing One', body: 'differential', wheels: '2' };
const TWO = { robot: 'Thing Two', body: 'kiwi', wheels: '3' };
const TASKS = [
  { task: 'stay-still', ...ONE, plugged: [true, true], draggable: [], light: true },
  { task: 'drive-to-point', ...ONE, plugged: [true, true], draggable: ['target'], actionsPerReward: 4 },
  { task: 'drive-straight', ...TWO, plugged: [true, true, true], draggable: [] },
  { task: 'limping-line-following', ...TWO, plugged: [true, false, true], draggable: ['line'] },
  { task: 'limping-line-following-fresh', ...TWO, plugged: [true, false, true], draggable: ['line'] },
];
let urls;
try { urls = JSON.parse(taskUrls); } catch (e) { throw new Error('FIDO_TASK_URLS is not JSON: ' + e.message); }
for (const t of TASKS) {
  if (typeof urls[t.task] !== 'string') throw new Error('FIDO_TASK_URLS has no URL for ' + t.task);
  t.url = urls[t.task].replace(/\/$/, '');
}

let browser;
before(async () => { browser = await launchBrowser(); });
after(async () => { await browser?.close(); });

for (const t of TASKS) {
  const unplugged = t.plugged.filter((on) => !on).length;
  const what = [
    `${t.robot}'s ${t.body} body with ${t.wheels} wheels` + (unplugged ? `, ${unplugged} unplugged` : ''),
    t.draggable.length ? 'a draggable ' + t.draggable.join(' and ') : 'nothing to drag',
    'and two rewards by hand',
  ].join(', ');
  test(`${t.task}: ${what}`, async () => {
    const p = await openPage(browser, t.url);
    await p.waitForFunction((body) => document.getElementById('world').dataset.body === body, t.body, { timeout: 5000 });
    const st = await status(t.url);
    assert.equal(st.task, t.task);
    assert.equal(st.rewards, 0, 'a new model');
    assert.equal(st.actions_per_reward, t.actionsPerReward || 1, 'the task\'s actions per reward');
    assert.equal(await p.isVisible('#world'), true, 'the scene is drawn');
    assert.equal(await p.isVisible('#robot-view'), false, 'not the bar view');

    const w = await worldNow(t.url);
    assert.equal(w.body, t.body);
    assert.deepEqual(w.plugged, t.plugged);
    assert.deepEqual(w.draggable, t.draggable);
    assert.equal(typeof w.light === 'number', !!t.light, 'the ambient light is shown where it is part of the state');
    assert.equal(await p.isVisible('#light-row'), !!t.light);
    const want = { body: t.body, wheels: t.wheels, wheelsUnplugged: String(unplugged) };
    await p.waitForFunction((u) => document.getElementById('world').dataset.wheelsUnplugged === u, want.wheelsUnplugged, { timeout: 3000 });
    const d = await drawnNow(p);
    assert.deepEqual({ body: d.body, wheels: d.wheels, wheelsUnplugged: d.wheelsUnplugged }, want);
    assert.equal(d.target, t.draggable.includes('target') ? '1' : '0', 'a target only where there is one');

    // the hint names what may be dragged, and is hidden where nothing may be
    if (t.draggable.length) {
      await p.waitForSelector('#drag-hint', { state: 'visible', timeout: 3000 });
      const hint = await p.textContent('#drag-hint');
      for (const name of t.draggable) assert.match(hint, new RegExp(name), `the hint names the ${name}: ${hint}`);
    } else {
      assert.equal(await p.isVisible('#drag-hint'), false, 'nothing to drag');
    }

    // one unplug button per motor, disabled where the motor is unplugged
    await p.waitForFunction((n) => document.querySelectorAll('#unplug-buttons button').length === n, t.plugged.length, { timeout: 3000 });
    const disabled = await p.$$eval('#unplug-buttons button', (bs) => bs.map((b) => b.disabled));
    assert.deepEqual(disabled, t.plugged.map((on) => !on));

    const r0 = await rewardByHand(p, t.url, ['#good', '#bad']);
    assert.equal(r0, 0);
    await sleep(200);
    const s = await status(t.url);
    assert.equal(s.rewards, 2, 'exactly two rewards counted');
    assert.equal(s.last_reward, -1);
    assert.ok(s.actions >= 2 * (t.actionsPerReward || 1), `a reward after every ${t.actionsPerReward || 1} actions: ${s.actions}`);
    await p.waitForFunction(() => document.getElementById('rewards').textContent === '2', null, { timeout: 3000 });
    assert.deepEqual((await worldNow(t.url)).plugged, t.plugged, 'training plugs nothing in or out');

    await statusWhere(t.url, 'waiting for reward', (x) => x.waiting_for_reward === true);
    await sleep(300);  // the view glides into place
    await p.evaluate(() => window.scrollTo(0, 0));
    await p.screenshot({ path: path.join(artifacts, `${t.task}-page-phone.png`) });
    await p.context().close();
  });
}

test('the task pages logged no errors and no failed requests', () => {
  assert.deepEqual(pageErrors, []);
});
