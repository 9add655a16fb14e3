// The training page in a real browser for the paper's hardware tasks (docs/hardware-tasks.md):
// Thing Two's kiwi body, its ball and its unplug buttons in fetch, its draggable line in
// line-following, and Thing Three's arm from above and from the side in draw-square and
// ping-pong. tests/browser/run.sh starts the servers. Env:
//   FIDO_URL         a `fido serve --task fetch --mode paused --actions-per-reward 1` (required)
//   FIDO_SQUARE_URL  a `fido serve --task draw-square --mode paused --actions-per-reward 1` (required)
//   FIDO_PONG_URL    a `fido serve --task ping-pong --mode paused` (required)
//   FIDO_LINE_URL    a `fido serve --task line-following --mode paused` (required)
//   FIDO_TOKEN       the servers' access token (required)
// and support.mjs's FIDO_ARTIFACTS, FIDO_CHROMIUM and FIDO_WEB_DIR.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import {
  artifacts, sleep, serverUrls, status, worldNow, waitFor, statusWhere, launchBrowser, pageErrors,
  openPage, drawnNow, rewardByHand,
} from './support.mjs';

const [base, squareBase, pongBase, lineBase] = serverUrls('FIDO_URL', 'FIDO_SQUARE_URL', 'FIDO_PONG_URL', 'FIDO_LINE_URL');

// The colour of the canvas at a world point and a few CSS px from it along `angle` (world
// radians, y up): the mean of a 3x3 device-pixel patch.
const canvasColour = (p, x, y, out = 0, angle = 0) => p.evaluate(([x, y, out, angle]) => {
  const c = document.getElementById('world');
  const r = c.getBoundingClientRect();
  const at = window.fidoToClient(x, y);
  const k = c.width / r.width;
  const px = Math.round((at.x - r.left + out * Math.cos(angle)) * k);
  const py = Math.round((at.y - r.top - out * Math.sin(angle)) * k);
  const d = c.getContext('2d').getImageData(px - 1, py - 1, 3, 3).data;
  const sum = [0, 0, 0];
  for (let i = 0; i < d.length; i += 4) for (let j = 0; j < 3; j++) sum[j] += d[i + j];
  return sum.map((v) => Math.round(v / 9));
}, [x, y, out, angle]);
const dark = ([r, g, b]) => Math.max(r, g, b) < 70;
const blue = ([r, g, b]) => b > 120 && r < 60 && g < 110;
const orange = ([r, g, b]) => r > 200 && g > 80 && g < 170 && b < 60;

// The on-screen radius of the robot's body, in CSS px, as the page draws it.
const bodyRadius = (p, w) => p.evaluate(([x, y, radius]) => {
  const a = window.fidoToClient(x, y), b = window.fidoToClient(x + 100, y);
  return Math.max(11, radius * (b.x - a.x) / 100);
}, [w.robot.x, w.robot.y, w.robot.radius]);

// Wheel i's colour just outside the rim (its middle), and the background between it and the next one.
async function wheelColours(p, w) {
  const rr = await bodyRadius(p, w);
  const out = [];
  for (const wh of w.wheels) {
    const a = w.robot.heading + wh.angle;
    out.push({
      wheel: await canvasColour(p, w.robot.x, w.robot.y, rr + 4, a),
      between: await canvasColour(p, w.robot.x, w.robot.y, rr + 4, a + Math.PI / 3),
    });
  }
  return out;
}

let browser, page;
before(async () => {
  browser = await launchBrowser();
  page = await openPage(browser, base);
});

after(async () => { await browser?.close(); });

test('fetch: the canvas draws the kiwi body with its three wheels, and the ball', async () => {
  await page.waitForFunction(() => window.fidoEvents >= 1 && window.fidoFrames >= 10, null, { timeout: 5000 });
  const st = await status(base);
  assert.equal(st.task, 'fetch');
  assert.equal(await page.isVisible('#world'), true, 'the scene is drawn');
  assert.equal(await page.isVisible('#robot-view'), false, 'not the bar view');
  const w = await worldNow(base);
  assert.equal(w.wheels.length, 3, 'a kiwi body');
  assert.deepEqual(w.plugged, [true, true, true]);
  assert.deepEqual(w.draggable, ['ball']);
  assert.ok(w.ball, 'fetch has a ball');
  await page.waitForFunction(() => document.getElementById('world').dataset.wheels === '3', null, { timeout: 3000 });
  const drawn = await drawnNow(page);
  assert.deepEqual(drawn, { body: 'kiwi', wheels: '3', wheelsUnplugged: '0', ball: '1', target: '0', sonars: '0', waypoints: '0' });

  await sleep(300);  // the view glides into place
  const cols = await wheelColours(page, w);
  cols.forEach((c, i) => {
    assert.ok(dark(c.wheel), `wheel ${i + 1} is drawn where it is mounted: ${c.wheel}`);
    assert.ok(!dark(c.between), `nothing is drawn between wheels ${i + 1} and ${(i + 1) % 3 + 1}: ${c.between}`);
  });
  const ball = await canvasColour(page, w.ball.x, w.ball.y, w.ball.radius * 0.3, -Math.PI / 4);
  assert.ok(orange(ball), 'the ball is orange: ' + ball);
  assert.equal(await page.isVisible('#drag-hint'), true);
  assert.match(await page.textContent('#drag-hint'), /ball/);
});

test('dragging the ball moves it in the world', async () => {
  const w0 = await worldNow(base);
  const { x: bx, y: by } = w0.ball;
  const geo = await page.evaluate(([x, y]) => {
    const a = window.fidoToClient(x, y), b = window.fidoToClient(x + 100, y);
    const r = document.getElementById('world').getBoundingClientRect();
    return { a, scale: (b.x - a.x) / 100, rect: { left: r.left, top: r.top, width: r.width, height: r.height } };
  }, [bx, by]);
  const cx = geo.rect.left + geo.rect.width / 2, cy = geo.rect.top + geo.rect.height * 0.3;
  const len = Math.hypot(cx - geo.a.x, cy - geo.a.y) || 1;
  const dx = Math.round(((cx - geo.a.x) / len) * 60) || 60, dy = Math.round(((cy - geo.a.y) / len) * 60) || 0;
  await page.mouse.move(geo.a.x, geo.a.y);
  await page.mouse.down();
  await page.mouse.move(geo.a.x + dx, geo.a.y + dy, { steps: 8 });
  await page.mouse.up();
  const want = { x: bx + dx / geo.scale, y: by - dy / geo.scale };  // screen y down, world y up
  const tol = 2 / geo.scale + 1;
  const w1 = await waitFor(`the ball to move from ${JSON.stringify(w0.ball)} to ${JSON.stringify(want)}`, async () => {
    const w = await worldNow(base);
    return Math.hypot(w.ball.x - want.x, w.ball.y - want.y) <= tol ? w : false;
  });
  assert.ok(Math.hypot(w1.ball.x - bx, w1.ball.y - by) > 30, 'the ball moved');
  assert.equal(w1.target, null, 'fetch has no target');
});

test('"Unplug motor 2" unplugs it: the world says so, the button is disabled and the wheel greys', async () => {
  await page.waitForSelector('#unplug-row', { state: 'visible', timeout: 3000 });
  const labels = await page.$$eval('#unplug-buttons button', (bs) => bs.map((b) => b.textContent));
  assert.deepEqual(labels, ['Unplug motor 1', 'Unplug motor 2', 'Unplug motor 3']);
  await page.getByRole('button', { name: 'Unplug motor 2' }).click();
  const w = await waitFor('motor 2 unplugged', async () => { const x = await worldNow(base); return x.plugged[1] === false ? x : false; });
  assert.deepEqual(w.plugged, [true, false, true]);
  assert.deepEqual(w.wheels.map((x) => x.plugged), [true, false, true]);
  // The click disables the button at once (pending); its label changes when the new world reaches
  // the page, which may be later.
  await page.waitForFunction(() => {
    const b = document.getElementById('unplug-2');
    return b.disabled && b.textContent === 'motor 2 unplugged';
  }, null, { timeout: 3000 });
  assert.equal(await page.isDisabled('#unplug-1'), false);
  assert.equal(await page.isDisabled('#unplug-3'), false);
  await page.waitForFunction(() => document.getElementById('world').dataset.wheelsUnplugged === '1', null, { timeout: 3000 });
  const cols = await wheelColours(page, w);
  assert.ok(dark(cols[0].wheel) && dark(cols[2].wheel), 'wheels 1 and 3 stay black');
  assert.ok(!dark(cols[1].wheel), 'wheel 2 is drawn unplugged: ' + cols[1].wheel);
  assert.match(await page.textContent('#feedback'), /motor 2 unplugged/);
});

test('rewards from the buttons still count with a motor unplugged', async () => {
  const r0 = await rewardByHand(page, base, ['#good', '#bad', '#good']);
  await sleep(200);
  const s = await status(base);
  assert.equal(s.rewards, r0 + 3);
  assert.equal(s.last_reward, 1);
  await page.waitForFunction((n) => document.getElementById('rewards').textContent === String(n), r0 + 3, { timeout: 3000 });
  assert.deepEqual((await worldNow(base)).plugged, [true, false, true], 'still unplugged');
  await statusWhere(base, 'waiting for reward', (st) => st.waiting_for_reward === true);
  await sleep(300);
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: path.join(artifacts, 'fetch-page-phone.png') });
});

test('Reset plugs the motors back in', async () => {
  await page.click('#reset');
  await page.click('#reset');  // it takes a second tap
  await waitFor('all plugged in', async () => (await worldNow(base)).plugged.every((x) => x === true));
  await page.waitForFunction(() => [...document.querySelectorAll('#unplug-buttons button')].every((b) => !b.disabled), null, { timeout: 3000 });
  assert.equal(await page.textContent('#unplug-2'), 'Unplug motor 2');
  await page.waitForFunction(() => document.getElementById('world').dataset.wheelsUnplugged === '0', null, { timeout: 3000 });
});

// Drags from world point `from` (the page's view from above) by (dx, dy) CSS px; returns the
// page's px per world px.
async function drag(p, from, dx, dy) {
  const geo = await p.evaluate(([x, y]) => {
    const a = window.fidoToClient(x, y), b = window.fidoToClient(x + 100, y);
    return { a, scale: (b.x - a.x) / 100 };
  }, [from.x, from.y]);
  await p.mouse.move(geo.a.x, geo.a.y);
  await p.mouse.down();
  await p.mouse.move(geo.a.x + dx, geo.a.y + dy, { steps: 8 });
  await p.mouse.up();
  return geo.scale;
}

test('draw-square: the arm from above and from the side, the square, and training by hand', async () => {
  const p = await openPage(browser, squareBase);
  await p.waitForFunction(() => document.getElementById('world').dataset.body === 'arm', null, { timeout: 5000 });
  const st = await status(squareBase);
  assert.equal(st.task, 'draw-square');
  assert.equal(await p.isVisible('#world'), true, 'the arm is drawn');
  assert.equal(await p.isVisible('#robot-view'), false, 'not the bar view');
  assert.equal(await p.isVisible('.outputs-panel'), false, 'no LED, buzzer or wheels to show');
  assert.equal(await p.isVisible('#unplug-row'), false, 'the arm has no motor to unplug');
  assert.equal(await p.isVisible('#drag-hint'), false, 'nothing to drag');
  const w = await worldNow(squareBase);
  assert.equal(w.body, 'arm');
  const d = await drawnNow(p);
  assert.equal(d.sonars, '2');
  assert.equal(d.waypoints, '4');
  assert.equal(d.ball, '0');
  await sleep(300);  // the view glides into place
  // the pen sits on its waypoint, drawn blue from above; the base at the origin is outlined dark
  const pen = w.arm.tool;
  assert.ok(blue(await canvasColour(p, pen.x, pen.y)), 'the pen is drawn at its waypoint: ' + (await canvasColour(p, pen.x, pen.y)));
  // the side view is the other half of the canvas: something is drawn there, not just background
  const side = await p.evaluate(() => {
    const c = document.getElementById('world');
    const data = c.getContext('2d').getImageData(0, c.height / 2, c.width, c.height / 2).data;
    let dark = 0;
    for (let i = 0; i < data.length; i += 4) if (Math.max(data[i], data[i + 1], data[i + 2]) < 80) dark++;
    return dark;
  });
  assert.ok(side > 500, 'the side view draws the links: ' + side + ' dark pixels');
  // three rewards by hand count, and the pen moves between waypoints as the arm acts
  await rewardByHand(p, squareBase, ['#good', '#bad', '#good']);
  const w1 = await worldNow(squareBase);
  assert.ok(w1.arm.pen.length >= 2, 'the pen has drawn: ' + JSON.stringify(w1.arm.pen));
  await sleep(300);
  await p.evaluate(() => window.scrollTo(0, 0));
  await p.screenshot({ path: path.join(artifacts, 'draw-square-page-phone.png') });
  await p.setViewportSize({ width: 1200, height: 800 });
  await sleep(400);
  await p.screenshot({ path: path.join(artifacts, 'draw-square-page-wide.png') });
  await p.context().close();
});

test('ping-pong: the ball and the sonar beams are drawn, and the ball can be dragged where the paddle reaches', async () => {
  const p = await openPage(browser, pongBase);
  await p.waitForFunction(() => document.getElementById('world').dataset.ball === '1', null, { timeout: 5000 });
  const d = await drawnNow(p);
  assert.equal(d.body, 'arm');
  assert.equal(d.sonars, '2');
  assert.equal(d.waypoints, '0');
  assert.match(await p.textContent('#drag-hint'), /ball/);
  const w0 = await worldNow(pongBase);
  assert.deepEqual(w0.draggable, ['ball']);
  await sleep(300);
  const b = w0.ball;
  assert.ok(orange(await canvasColour(p, b.x, b.y, 3, -Math.PI / 4)), 'the ball is orange from above');
  // drag it 60 px across the arm's front (screen down is world y down): the server hangs it at
  // the reachable place nearest the drop, so it moves that way, though not exactly to the drop
  const down = b.y > 0 ? 60 : -60;
  const scale = await drag(p, b, 0, down);
  const w1 = await waitFor('the ball to move', async () => {
    const w = await worldNow(pongBase);
    return Math.abs(w.ball.y - b.y) > 20 / scale ? w : false;
  });
  assert.equal(Math.sign(w1.ball.y - b.y), -Math.sign(down), 'it moved the way it was dragged');
  assert.deepEqual(w1.arm.ball, w1.ball, 'the arm sees the same ball');
  await sleep(300);
  await p.evaluate(() => window.scrollTo(0, 0));
  await p.screenshot({ path: path.join(artifacts, 'ping-pong-page-phone.png') });
  await p.context().close();
});

test('line-following: the line can be dragged, and the world moves it', async () => {
  const p = await openPage(browser, lineBase);
  await p.waitForFunction(() => document.getElementById('world').dataset.body === 'kiwi', null, { timeout: 5000 });
  assert.match(await p.textContent('#drag-hint'), /line/);
  const w0 = await worldNow(lineBase);
  assert.deepEqual(w0.draggable, ['line']);
  await sleep(300);
  // grab the line away from the robot, where only the line is, and drag it 40 px up the screen
  const grab = { x: w0.robot.x + 150, y: w0.line.y };
  const scale = await drag(p, grab, 0, -40);
  const want = w0.line.y + 40 / scale;
  const w1 = await waitFor('the line to move to y ' + want, async () => {
    const w = await worldNow(lineBase);
    return Math.abs(w.line.y - want) <= 2 / scale + 1 ? w : false;
  });
  assert.equal(w1.line.direction, w0.line.direction, 'its direction is kept');
  await sleep(300);
  await p.screenshot({ path: path.join(artifacts, 'line-following-page-phone.png') });
  await p.context().close();
});

test('the hardware pages logged no errors and no failed requests', () => {
  assert.deepEqual(pageErrors, []);
});
