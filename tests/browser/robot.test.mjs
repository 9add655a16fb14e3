// The training page in a real browser for a real robot (docs/robot-protocol.md): no simulator
// scene, one live bar per sensor and per actuator, and the fault banner. tests/browser/run.sh
// starts the servers. Env:
//   FIDO_URL        a `fido serve --robot exec:"python3 examples/robots/line_robot.py --seed 1"`
//                   with --mode train --actions-per-reward 1 (required)
//   FIDO_FAULT_URL  a `fido serve --robot exec:"python3 tests/robots/bad_robot.py --mode silent --after 1"`
//                   with --mode paused and --robot-timeout 2000: it never answers an act (required)
//   FIDO_TOKEN      both servers' access token (required)
// and support.mjs's FIDO_ARTIFACTS, FIDO_CHROMIUM and FIDO_WEB_DIR.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import {
  artifacts, sleep, PHONE, serverUrls, api, status, waitFor, statusWhere, launchBrowser, pageErrors,
  openPage,
} from './support.mjs';

const [base, faultBase] = serverUrls('FIDO_URL', 'FIDO_FAULT_URL');

// What the page shows: one entry per bar, sensors then actuators. data-value is String(value) of
// the number the page received (or '' for null), so it compares exactly with /api/status.
const barsOnPage = (p) => p.evaluate(() => {
  const rows = (id) => [...document.querySelectorAll('#' + id + ' .io-row')].map((r) => ({
    name: r.querySelector('.io-name').textContent,
    dataName: r.dataset.name,
    value: r.dataset.value,
    valueText: r.querySelector('.io-value').textContent,
    min: r.querySelector('.io-min').textContent,
    max: r.querySelector('.io-max').textContent,
    stopText: r.querySelector('.io-stopval')?.textContent ?? null,
    hasStopMark: !!r.querySelector('.io-stop'),
    fillHidden: r.querySelector('.io-fill').hidden,
    fillLeft: r.querySelector('.io-fill').style.left,
    fillWidth: r.querySelector('.io-fill').style.width,
    visible: r.getBoundingClientRect().height > 0,
  }));
  return { sensors: rows('sensor-bars'), actuators: rows('actuator-bars') };
});
const valuesOf = (bars) => [...bars.sensors, ...bars.actuators].map((b) => b.value).join(' ');
const valuesIn = (st) => [...st.sensors, ...st.actuators].map((d) => (d.value == null ? '' : String(d.value))).join(' ');
const sensorValuesOf = (bars) => bars.sensors.map((b) => b.value).join(' ');
// Waiting for a reward and held: the session reports the wait from the batch's last action on,
// and stops the robot one step later, so the actuators' values change once more before the bars
// hold still.
const held = (st) => st.waiting_for_reward === true && st.actuators.every((d) => d.value === d.stop);
// The page writes a minus sign; the labels are the range's numbers, rounded to 4 digits.
const labelNumber = (t) => Number(t.replace('−', '-'));

let browser, page;
const noSideScroll = (p) => p.evaluate(() => document.documentElement.scrollWidth <= document.documentElement.clientWidth);

before(async () => {
  browser = await launchBrowser();
  page = await openPage(browser, base);
});

after(async () => { await browser?.close(); });

test('a real robot: a bar per sensor and actuator instead of the scene; name and transport in the header', async () => {
  await page.waitForFunction(() => document.getElementById('conn').textContent === 'connected', null, { timeout: 5000 });
  await page.waitForFunction(() => window.fidoEvents >= 1, null, { timeout: 5000 });
  const st = await status(base);
  assert.equal(st.transport, 'exec');
  assert.equal(typeof st.robot, 'string');
  assert.notEqual(st.robot, 'sim');
  assert.equal((await api(base, 'GET', '/api/world')).code, 404, 'a real robot has no world snapshot');

  await page.waitForSelector('#robot-view', { state: 'visible', timeout: 5000 });
  assert.equal(await page.isVisible('#world'), false, 'the scene canvas is hidden');
  assert.equal(await page.locator('.world-panel svg:visible, .world-panel canvas:visible').count(), 0, 'no scene is shown');
  assert.equal(await page.isVisible('.outputs-panel'), false, 'the simulator\'s LED, buzzer and motors are hidden');
  assert.equal(await page.isVisible('#drag-hint'), false);
  assert.equal(await page.isVisible('#fault'), false, 'no fault yet');

  assert.equal(await page.isVisible('#robot-id'), true);
  assert.equal(await page.textContent('#robot-name'), st.robot);
  assert.equal(await page.textContent('#robot-transport'), 'exec');
  assert.match(await page.textContent('#task'), /kernel learner/);

  const bars = await barsOnPage(page);
  assert.deepEqual(bars.sensors.map((b) => b.name), ['offset', 'heading']);
  assert.deepEqual(bars.actuators.map((b) => b.name), ['left', 'right']);
  assert.deepEqual(bars.sensors.map((b) => b.name), st.sensors.map((d) => d.name));
  assert.deepEqual(bars.actuators.map((b) => b.name), st.actuators.map((d) => d.name));
  const defs = [...st.sensors, ...st.actuators];
  [...bars.sensors, ...bars.actuators].forEach((b, i) => {
    const d = defs[i];
    assert.ok(b.visible, b.name + ' is shown');
    assert.equal(b.dataName, d.name);
    assert.ok(Math.abs(labelNumber(b.min) - d.min) <= 1e-3 * (d.max - d.min), `${b.name}: min label ${b.min} for ${d.min}`);
    assert.ok(Math.abs(labelNumber(b.max) - d.max) <= 1e-3 * (d.max - d.min), `${b.name}: max label ${b.max} for ${d.max}`);
  });
  for (const [i, b] of bars.actuators.entries()) {
    assert.ok(b.hasStopMark, b.name + ' has a stop mark');
    assert.equal(labelNumber(b.stopText.replace('stop ', '')), st.actuators[i].stop, b.name + ': ' + b.stopText);
  }
  for (const b of bars.sensors) assert.equal(b.hasStopMark, false, b.name + ' is a sensor: no stop mark');
  assert.ok(await noSideScroll(page), 'nothing is wider than a 360-px phone');
});

test('rewards from the page\'s buttons count, and the bars show each new reading', async () => {
  await statusWhere(base, 'train mode', (s) => s.mode === 'train');
  const r0 = (await status(base)).rewards;
  const seen = [];
  for (let i = 1; i <= 4; i++) {
    // --actions-per-reward 1: after each action the robot stops and waits; then the bars hold still
    const s = await statusWhere(base, 'waiting for reward, stopped', (st) => held(st) && st.rewards === r0 + i - 1);
    const want = valuesIn(s);
    await waitFor(`the bars to show ${want}`, async () => valuesOf(await barsOnPage(page)) === want, 3000);
    seen.push(sensorValuesOf(await barsOnPage(page)));
    await page.waitForFunction(() => !document.getElementById('waiting').hidden, null, { timeout: 3000 });
    await page.click(i === 3 ? '#bad' : '#good');
    await statusWhere(base, `reward ${i} counted`, (st) => st.rewards >= r0 + i);
  }
  await sleep(300);
  const s = await status(base);
  assert.equal(s.rewards, r0 + 4, 'rewards counted');
  assert.equal(s.last_reward, 1);
  await page.waitForFunction((n) => document.getElementById('rewards').textContent === String(n), r0 + 4, { timeout: 3000 });
  assert.ok(new Set(seen).size >= 2, 'the sensor bars changed between the actions: ' + JSON.stringify(seen));

  // the bar is drawn where the value is: a fill from 0 (or the range's end nearest it) to the value
  const st = await statusWhere(base, 'waiting for reward, stopped', held);
  await waitFor('the bars to settle', async () => valuesOf(await barsOnPage(page)) === valuesIn(st), 3000);
  const bars = await barsOnPage(page);
  st.sensors.forEach((d, i) => {
    const b = bars.sensors[i];
    assert.equal(b.fillHidden, false, d.name + ' has a reading');
    const clamp = (v) => Math.max(d.min, Math.min(d.max, v));
    const want = (Math.abs(clamp(d.value) - clamp(0)) / (d.max - d.min)) * 100;
    assert.ok(Math.abs(parseFloat(b.fillWidth) - want) < 0.01, `${d.name}: fill ${b.fillWidth} for ${d.value} in [${d.min}, ${d.max}]`);
    assert.match(b.valueText, /^−?\d+(\.\d+)?$/, d.name + ': the value as a number');
    assert.ok(Math.abs(labelNumber(b.valueText) - d.value) <= 0.01 * (d.max - d.min), `${d.name}: shows ${b.valueText} for ${d.value}`);
  });
});

test('screenshot: a real robot on a phone', async () => {
  await page.evaluate(() => window.scrollTo(0, 0));
  await sleep(200);
  await page.screenshot({ path: path.join(artifacts, 'robot-page-phone.png') });
  await page.screenshot({ path: path.join(artifacts, 'robot-page-phone-full.png'), fullPage: true });
});

test('in run mode the bars follow the robot as it moves; STOP pauses and shows the stop values', async () => {
  await page.click('#mode-run');
  await statusWhere(base, 'run', (s) => s.mode === 'run');
  await page.waitForFunction(() => document.getElementById('mode-run').getAttribute('aria-pressed') === 'true');
  // --rate 10: a few dozen steps; the robot drives on under the greedy policy
  const seen = new Set(), seenText = new Set();
  const end = Date.now() + 6000;
  while (Date.now() < end && (seen.size < 3 || seenText.size < 2)) {
    const bars = await barsOnPage(page);
    seen.add(sensorValuesOf(bars));
    seenText.add([...bars.sensors, ...bars.actuators].map((b) => b.valueText).join(' '));
    await sleep(100);
  }
  assert.ok(seen.size >= 3, 'the sensor bars moved: ' + JSON.stringify([...seen]));
  assert.ok(seenText.size >= 2, 'the numbers on the bars changed: ' + JSON.stringify([...seenText]));
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: path.join(artifacts, 'robot-page-phone-run.png') });

  await page.click('#stop');
  const s = await statusWhere(base, 'paused', (st) => st.mode === 'paused');
  await page.waitForFunction(() => document.getElementById('mode-badge').textContent === 'paused', null, { timeout: 3000 });
  for (const a of s.actuators) assert.equal(a.value, a.stop, a.name + ' outputs its stop value');
  await waitFor('the actuator bars to show the stop values', async () => {
    const bars = await barsOnPage(page);
    return bars.actuators.every((b, i) => b.value === String(s.actuators[i].stop));
  }, 3000);
  await sleep(500);
  assert.equal((await status(base)).mode, 'paused', 'it stays paused');

  // the keys work as on the simulator's page
  await page.keyboard.press('r');
  await statusWhere(base, 'run by key', (st) => st.mode === 'run');
  await page.keyboard.press(' ');
  await statusWhere(base, 'paused by Space', (st) => st.mode === 'paused');
});

test('a robot that stops answering: a fault banner that wraps on a phone, and a hint', async () => {
  const p = await openPage(browser, faultBase);
  await p.waitForSelector('#robot-view', { state: 'visible', timeout: 5000 });
  assert.equal(await p.isVisible('#fault'), false, 'no fault before the first act');
  assert.equal((await status(faultBase)).fault, null);

  await p.click('#mode-train');
  // --robot-timeout 2000: the act goes unanswered for 2 s, then the session pauses with a fault
  await p.waitForFunction(() => !document.getElementById('fault').hidden &&
    document.getElementById('fault-text').textContent.includes('no answer'), null, { timeout: 8000 });
  const s = await status(faultBase);
  assert.match(String(s.fault), /no answer/);
  assert.equal(s.mode, 'paused');
  assert.equal(await p.textContent('#fault-text'), s.fault);
  assert.match(await p.textContent('#fault-hint'), /Train or Run.*reconnect/);
  await p.waitForFunction(() => document.getElementById('mode-badge').textContent === 'paused', null, { timeout: 3000 });

  // a long message wraps inside the banner: nothing sticks out of a 360-px screen
  assert.ok(await noSideScroll(p), 'the page does not scroll sideways');
  const box = await p.locator('#fault').boundingBox();
  assert.ok(box.x >= 0 && box.x + box.width <= PHONE.width, 'the banner fits: ' + JSON.stringify(box));
  const textBox = await p.locator('#fault-text').evaluate((e) => {
    const r = e.getBoundingClientRect();
    const b = e.parentElement.getBoundingClientRect();
    return { left: r.left, right: r.right, bl: b.left, br: b.right };
  });
  assert.ok(textBox.left >= textBox.bl && textBox.right <= textBox.br, 'the text stays in the banner: ' + JSON.stringify(textBox));
  assert.equal(await p.isVisible('#stop'), true);
  await p.evaluate(() => window.scrollTo(0, 0));
  await p.screenshot({ path: path.join(artifacts, 'robot-fault-phone.png') });
  await p.context().close();
});

test('the robot pages logged no errors and no failed requests', () => {
  assert.deepEqual(pageErrors, []);
});
