// Fido training page: talks to `fido serve` through the HTTP API of docs/protocol.md.
// Plain JS, no build step. State arrives on the event stream (/api/events); commands are POSTs
// whose answer (the status object) is applied at once, so the page never waits for the stream.
'use strict';

(() => {
  const $ = (id) => document.getElementById(id);

  // ---- Auth: the token from ?token=, sent as a header (API) and a query parameter (stream).
  // The server's fido_token cookie covers the case of a page loaded without ?token=.
  const token = new URLSearchParams(location.search).get('token') || '';
  const authHeaders = token ? { Authorization: 'Bearer ' + token } : {};
  const eventsUrl = '/api/events' + (token ? '?token=' + encodeURIComponent(token) : '');

  // ---- Page state
  let status = null;            // last status object
  let world = null;             // last world snapshot (or null: not a simulator)
  let unauthorized = false;
  window.fidoFrames = 0;        // canvas frames drawn (the browser test watches it)
  window.fidoEvents = 0;        // stream messages received

  // ---------------------------------------------------------------- API
  class ApiError extends Error {
    constructor(code, message) { super(message); this.code = code; }
  }

  async function api(method, path, body) {
    const init = { method, headers: { ...authHeaders }, cache: 'no-store' };
    if (body !== undefined) {
      init.headers['Content-Type'] = 'application/json';
      init.body = JSON.stringify(body);
    }
    let res;
    try {
      res = await fetch(path, init);
    } catch (e) {
      throw new ApiError(0, 'no connection to the robot');
    }
    let data = null;
    try { data = await res.json(); } catch (e) { /* not JSON */ }
    if (res.status === 401) setUnauthorized();
    if (!res.ok) throw new ApiError(res.status, (data && data.error) || res.status + ' ' + res.statusText);
    return data;
  }

  // A command: POST, then apply the returned status object at once.
  async function command(path, body) {
    const st = await api('POST', path, body);
    if (st && typeof st === 'object' && 'mode' in st) applyStatus(st);
    return st;
  }

  // ---------------------------------------------------------------- connection (SSE)
  let source = null;
  let retryTimer = 0;
  let retryDelay = 500;

  function setConn(state) {
    const el = $('conn');
    el.dataset.state = state;
    el.textContent = state;
  }

  function setUnauthorized() {
    unauthorized = true;
    setConn('unauthorized');
    $('unauthorized').hidden = false;
    document.body.classList.add('unauthorized');
    for (const b of document.querySelectorAll('main button, main input, #stop')) b.disabled = true;
    if (source) { source.close(); source = null; }
    clearTimeout(retryTimer);
  }

  function connect() {
    if (unauthorized) return;
    if (source) source.close();
    source = new EventSource(eventsUrl);
    source.addEventListener('open', () => { retryDelay = 500; setConn('connected'); });
    source.addEventListener('state', (ev) => {
      let msg;
      try { msg = JSON.parse(ev.data); } catch (e) { return; }
      window.fidoEvents++;
      setConn('connected');
      if (msg.world !== undefined) applyWorld(msg.world);
      if (msg.status) applyStatus(msg.status);
    });
    source.addEventListener('error', () => {
      if (unauthorized) return;
      setConn('reconnecting');
      // The browser retries by itself unless the stream failed outright (e.g. 401 or a refused
      // connection): then ask /api/status why and reopen with backoff.
      if (source && source.readyState === EventSource.CLOSED) {
        source = null;
        clearTimeout(retryTimer);
        retryTimer = setTimeout(probeAndReconnect, retryDelay);
        retryDelay = Math.min(retryDelay * 2, 8000);
      }
    });
  }

  async function probeAndReconnect() {
    try {
      applyStatus(await api('GET', '/api/status'));
    } catch (e) {
      if (e.code === 401) return;  // setUnauthorized already ran
    }
    connect();
  }

  // ---------------------------------------------------------------- status → DOM
  const fmt = (x, digits = 2) => (typeof x === 'number' && isFinite(x) ? x.toFixed(digits) : '—');
  // Small positive values (uncertainty late in training) keep three significant digits.
  const fmtSig = (x) => (typeof x !== 'number' || !isFinite(x) ? '—' : x !== 0 && Math.abs(x) < 0.01 ? x.toExponential(2) : x.toFixed(3));
  const signed = (x) => (x > 0 ? '+' : x < 0 ? '−' : '') + Math.abs(x).toFixed(2);

  // Per learner kind: the short labels of the uncertainty and temperature charts, and the
  // uncertainty chart's fixed range (the kernel learner's is a share, in [0, 1]).
  const LEARNERS = {
    kernel: { uncertainty: 'σ ÷ prior σ: 1 knows nothing', max: 1,
              temperatureName: 'exploration', temperature: 'weight of σ in the choice' },
    fido: { uncertainty: 'wire change at last reward', max: null,
            temperatureName: 'temperature', temperature: 'Eq. 7, from uncertainty' },
    unknown: { uncertainty: '', max: null, temperatureName: 'temperature', temperature: '' },
  };

  function applyStatus(st) {
    const prev = status;
    status = st;
    if (unauthorized) return;

    // Live: the person's rewards (one per click); each reached several learning steps (`rewards`).
    $('rewards').textContent = st.pace === 'live' ? st.given_rewards : st.rewards;
    $('rewards').title = st.pace === 'live' ? st.rewards + ' learning steps in the model' : '';
    $('actions').textContent = st.actions;
    $('last-reward').textContent = st.last_reward == null ? '—' : signed(st.last_reward);
    $('last-reward').style.color = st.last_reward == null ? '' : rewardColor(st.last_reward);

    const badge = $('mode-badge');
    badge.dataset.mode = st.mode;
    badge.textContent = st.mode + (st.autoreward ? ' · autoreward' : '');
    for (const m of ['train', 'run', 'paused']) {
      $('mode-' + m).setAttribute('aria-pressed', String(st.mode === m));
    }
    $('waiting').hidden = !(st.mode === 'train' && st.waiting_for_reward);
    applyLive(st, prev);
    $('waiting').textContent = st.autoreward ? 'waiting for the taskmaster' : 'waiting for reward';

    const canReward = st.mode === 'train';
    for (const id of ['good', 'bad', 'send-reward']) $(id).disabled = !canReward;

    const sim = isSim(st);
    $('fault').hidden = st.fault == null;
    $('fault-text').textContent = st.fault == null ? '' : String(st.fault);
    $('fault-hint').textContent = sim ? 'Switch to Train or Run to clear it.'
      : 'Switch to Train or Run to reconnect to the robot.';

    const rest = (st.rate_hz ? ' · ' + st.rate_hz + ' Hz' : '') + (st.learner ? ' · ' + st.learner + ' learner' : '');
    if (sim) {
      $('task').textContent = st.robot + (st.task ? ' · ' + st.task : '') + rest;
    } else {
      // a real robot: its name (from its hello: untrusted, textContent only) and the transport
      $('robot-name').textContent = String(st.robot);
      $('robot-name').title = String(st.robot);
      $('robot-transport').textContent = st.transport == null ? '' : String(st.transport);
      $('task').textContent = rest.replace(/^ · /, '');
    }
    $('robot-id').hidden = sim;
    document.body.classList.toggle('robot', !sim);
    updateView();
    if (robotView) applyRobotIo(st);
    // What the uncertainty means depends on the learner (docs/protocol.md, the status object).
    const learner = LEARNERS[st.learner] || LEARNERS.unknown;
    $('l-uncertainty').textContent = learner.uncertainty;
    $('n-temperature').textContent = learner.temperatureName;
    $('l-temperature').textContent = learner.temperature;

    let info;
    if (st.model == null) info = 'No --model file: save and load are off.';
    else if (st.saved_rewards == null) info = 'Model ' + st.model + ': not saved yet.';
    else if (st.saved_rewards === st.rewards) info = 'Model ' + st.model + ': saved at ' + st.saved_rewards + ' rewards.';
    else info = 'Model ' + st.model + ': saved at ' + st.saved_rewards + ' rewards, ' + (st.rewards - st.saved_rewards) + ' since.';
    // save_error: not in docs/protocol.md yet; shown when a server sends it
    if (st.save_error) info += ' Last save failed: ' + st.save_error;
    $('model-info').textContent = info;
    $('model-info').classList.toggle('error-text', !!st.save_error);
    $('save').disabled = st.model == null;
    $('load').disabled = st.model == null;

    charts.sample(st, prev);
  }

  // ---------------------------------------------------------------- the live pace → DOM
  // At --pace live the robot keeps acting; a reward is credited to the actions taken
  // credit_window[0]..[1] s before it (docs/live-training.md). A short timeline of the recent
  // actions marks, for a few seconds after each reward, the ones it reached.
  const TIMELINE_ACTIONS = 24;
  const CREDIT_MARK_MS = 3000;
  let credited = { key: '', ids: new Set(), until: 0 };

  function creditKey(st) {
    return st.last_credited == null ? '' : st.rewards + ':' + (st.credited_actions || []).join(',');
  }

  function applyLive(st, prev) {
    const live = st.pace === 'live';
    const win = Array.isArray(st.credit_window) ? st.credit_window : [];
    $('live').hidden = !live;
    if (live) {
      // The rule that shares a reward among those actions (docs/live-training.md, "The credit rule").
      const rule = typeof st.credit_rule === 'string' ? ', ' + st.credit_rule : '';
      $('live').textContent = 'live · credit ' + num(win[0]) + '–' + num(win[1]) + ' s' + rule;
    }
    $('timeline').hidden = !live;
    if (!live) return;
    const key = creditKey(st);
    if (key !== '' && key !== credited.key && (!prev || creditKey(prev) !== key)) {
      credited = { key, ids: new Set((st.credited_actions || []).map(Number)), until: performance.now() + CREDIT_MARK_MS };
    }
    drawTimeline(st);
  }

  function drawTimeline(st) {
    const cells = $('timeline-cells');
    if (cells.children.length !== TIMELINE_ACTIONS) {
      cells.textContent = '';
      for (let i = 0; i < TIMELINE_ACTIONS; i++) cells.append(el('span', 'timeline-cell'));
    }
    const marking = performance.now() < credited.until;
    const newest = Number(st.actions) || 0;
    let marked = 0;
    for (let i = 0; i < TIMELINE_ACTIONS; i++) {
      const id = newest - (TIMELINE_ACTIONS - 1) + i;
      const cell = cells.children[i];
      cell.dataset.action = id > 0 ? String(id) : '';
      const on = marking && id > 0 && credited.ids.has(id);
      cell.classList.toggle('credited', on);
      if (on) marked++;
      cell.title = id > 0 ? 'action ' + id + (on ? ' · credited' : '') : '';
    }
    cells.dataset.marked = String(marked);
    if (marking) {
      clearTimeout(drawTimeline.timer);
      drawTimeline.timer = setTimeout(() => { if (status) drawTimeline(status); }, credited.until - performance.now() + 20);
    }
  }

  // ---------------------------------------------------------------- a real robot → DOM (bars)
  // The simulator says so in `transport` (older servers only in `robot`).
  function isSim(st) { return st.transport != null ? st.transport === 'sim' : st.robot === 'sim'; }

  // A robot without a world snapshot (a real robot, or a simulated task with no scene to draw):
  // one bar per sensor and per actuator instead of the scene.
  let robotView = false;
  let worldChecked = false;  // the server said whether there is a world
  function updateView() {
    const on = !!status && !world && (worldChecked || !isSim(status)) &&
      (Array.isArray(status.sensors) || Array.isArray(status.actuators));
    // the simulator's LED, buzzer and motors: Thing Three has none of them
    document.querySelector('.outputs-panel').hidden = on || (!!world && world.body === 'arm');
    if (on === robotView) return;
    robotView = on;
    document.body.classList.toggle('robot-view', on);
    $('robot-view').hidden = !on;
    $('world').hidden = on;
  }

  const finite = (x) => typeof x === 'number' && isFinite(x);
  const minus = (t) => t.replace(/^-/, '−');
  // A range label: short, exact for round numbers.
  const num = (x) => (finite(x) ? minus(String(Number(x.toPrecision(4)))) : '?');
  // A value: two decimals for a range of about 2, fewer for wide ranges, more for narrow ones.
  function valueText(x, span) {
    if (!finite(x)) return '—';
    const digits = Math.max(0, Math.min(6, 2 - Math.floor(Math.log10(Math.max(1e-9, span) / 2))));
    return minus(x.toFixed(digits));
  }

  function el(tag, cls, text) {
    const e = document.createElement(tag);
    if (cls) e.className = cls;
    if (text != null) e.textContent = text;
    return e;
  }

  let ioShape = '';     // the sensors' and actuators' names and ranges the bars were built for
  let ioRows = [];      // what ioRow returns, in order: the sensors, then the actuators

  function ioRow(kind, d) {
    const name = String(d.name);
    const lo = finite(d.min) ? d.min : 0, hi = finite(d.max) && d.max > lo ? d.max : lo + 1;
    const span = hi - lo;
    const pos = (v) => (Math.max(lo, Math.min(hi, v)) - lo) / span * 100 + '%';
    const row = el('div', 'io-row io-' + kind);
    row.dataset.name = name;
    const head = el('div', 'io-head');
    head.append(el('span', 'io-name', name));
    const value = el('output', 'io-value mono', '—');
    const bar = el('div', 'io-bar');
    bar.setAttribute('role', 'meter');
    bar.setAttribute('aria-label', name);
    bar.setAttribute('aria-valuemin', String(lo));
    bar.setAttribute('aria-valuemax', String(hi));
    if (lo < 0 && hi > 0) {
      const zero = el('span', 'io-zero');
      zero.style.left = pos(0);
      bar.append(zero);
    }
    const fill = el('span', 'io-fill');
    fill.hidden = true;
    bar.append(fill);
    if (kind === 'actuator') {
      head.append(el('span', 'io-stopval small', 'stop ' + num(d.stop)));
      if (finite(d.stop)) {
        const stop = el('span', 'io-stop');
        stop.style.left = pos(d.stop);
        stop.title = 'stop ' + num(d.stop);
        if (d.stop < lo || d.stop > hi) stop.classList.add('outside');
        bar.append(stop);
      }
    }
    head.append(value);
    row.append(head, el('span', 'io-min mono', num(d.min)), bar, el('span', 'io-max mono', num(d.max)));
    return { row, value, fill, bar, lo, hi, span, pos, base: Math.max(lo, Math.min(hi, 0)) };
  }

  function applyRobotIo(st) {
    const sensors = Array.isArray(st.sensors) ? st.sensors : [];
    const actuators = Array.isArray(st.actuators) ? st.actuators : [];
    const shape = JSON.stringify([sensors.map((d) => [d.name, d.min, d.max]), actuators.map((d) => [d.name, d.min, d.max, d.stop])]);
    if (shape !== ioShape) {
      ioShape = shape;
      ioRows = [];
      const build = (box, kind, defs) => {
        box.replaceChildren();
        for (const d of defs) {
          const r = ioRow(kind, d);
          ioRows.push(r);
          box.append(r.row);
        }
      };
      build($('sensor-bars'), 'sensor', sensors);
      build($('actuator-bars'), 'actuator', actuators);
    }
    const defs = sensors.concat(actuators);
    ioRows.forEach((r, i) => {
      const v = defs[i] && defs[i].value;
      const text = valueText(v, r.span);
      if (r.value.textContent !== text) r.value.textContent = text;
      r.row.dataset.value = finite(v) ? String(v) : '';
      r.row.classList.toggle('out-of-range', finite(v) && (v < r.lo || v > r.hi));
      r.fill.hidden = !finite(v);
      if (finite(v)) {
        const a = Math.max(r.lo, Math.min(r.hi, v));
        r.fill.style.left = r.pos(Math.min(a, r.base));
        r.fill.style.width = Math.abs(a - r.base) / r.span * 100 + '%';
        r.bar.setAttribute('aria-valuenow', String(v));
      } else {
        r.bar.removeAttribute('aria-valuenow');
      }
    });
    $('robot-watchdog').textContent = finite(st.watchdog_ms) ? 'Watchdog: the robot stops by itself after ' +
      st.watchdog_ms + ' ms without a message.' : '';
  }

  // ---------------------------------------------------------------- world → DOM (outputs)
  let worldAt = 0;           // performance.now() of the last snapshot
  let worldInterval = 100;   // smoothed time between snapshots, ms
  let shown = null;          // robot pose drawn now (interpolated)
  let from = null;           // pose at the start of the current interpolation

  function applyWorld(w) {
    worldChecked = true;
    const now = performance.now();
    if (w && world && w.robot && world.robot) {
      const dt = now - worldAt;
      if (dt > 5 && dt < 1000) worldInterval = 0.8 * worldInterval + 0.2 * dt;
    }
    world = w;
    worldAt = now;
    from = shown ? { ...shown } : null;
    settleDrops();
    updateDragHint(w);
    applyPlugged(w);
    updateView();
    if (robotView && status) applyRobotIo(status);
    if (!w) return;
    const led = w.led;
    if (led) {
      const css = rgbCss(led);
      $('led').style.background = css;
      const glow = Math.max(led.r, led.g, led.b);  // a dark LED does not glow
      $('led').style.boxShadow = glow > 0.05 ? '0 0 ' + Math.round(4 + 12 * glow) + 'px ' + Math.round(4 * glow) + 'px ' + css : 'none';
      $('led-text').textContent = fmt(led.r) + ' ' + fmt(led.g) + ' ' + fmt(led.b);
    }
    const bz = w.buzzer;
    if (bz) {
      $('buzzer-tone').textContent = Math.round(bz.tone_hz) + ' Hz';
      $('buzzer-volume').textContent = 'vol ' + fmt(bz.volume);
      $('buzzer-volume-bar').style.width = Math.max(0, Math.min(1, bz.volume)) * 100 + '%';
      sound.update(bz);
    }
    $('motors').textContent = w.motors && w.motors.length ? w.motors.map((m) => fmt(m)).join('  ') : '—';
    $('light-row').hidden = w.light == null;
    if (w.light != null) $('light').textContent = fmt(w.light);
  }

  // What the pointer may move: the snapshot's `draggable` (older servers: the target and the
  // beacon, wherever they are), each only while the world has it.
  const DRAG_ICONS = { target: '◎', beacon: '◆', ball: '●', line: '━' };
  function draggables(w) {
    if (!w) return [];
    const names = Array.isArray(w.draggable) ? w.draggable.filter((n) => typeof n === 'string') : ['target', 'beacon'];
    return names.filter((n) => w[n] && finite(w[n].x) && finite(w[n].y));
  }
  let dragHintText = null;
  function updateDragHint(w) {
    const names = draggables(w);
    // in drive and float the beacon sits on the target and moves with it
    const shown = names.filter((n) => !(n === 'beacon' && names.includes('target') && w.target &&
      Math.hypot(w.target.x - w.beacon.x, w.target.y - w.beacon.y) < 1));
    const text = shown.length ? 'drag the ' + shown.map((n) => n + ' ' + (DRAG_ICONS[n] || '')).join(' or the ').trim() : '';
    if (text === dragHintText) return;
    dragHintText = text;
    $('drag-hint').textContent = text;
    $('drag-hint').hidden = !text;
    canvas.setAttribute('aria-label', 'the simulated world' + (text ? '; ' + text.replace(/ [◎◆●━]/g, '') : ''));
  }

  // ---- Unplugging motors (Thing One and Two): one button per motor while the world has them
  let pluggedShape = '';
  function applyPlugged(w) {
    const plugged = w && Array.isArray(w.plugged) ? w.plugged : [];
    const row = $('unplug-row');
    const box = $('unplug-buttons');
    if (String(plugged.length) !== pluggedShape) {
      pluggedShape = String(plugged.length);
      box.replaceChildren();
      plugged.forEach((_, i) => {
        const b = el('button', 'btn btn-plain btn-unplug');
        b.type = 'button';
        b.id = 'unplug-' + (i + 1);
        b.dataset.motor = String(i + 1);
        b.addEventListener('click', () => unplug(i + 1, b));
        box.append(b);
      });
    }
    row.hidden = plugged.length === 0;
    plugged.forEach((on, i) => {
      const b = box.children[i];
      // two lines on a phone: "Unplug" over "motor N", or "motor N" over "unplugged"
      const words = on ? ['Unplug', 'motor ' + (i + 1)] : ['motor ' + (i + 1), 'unplugged'];
      if (b.textContent !== words.join(' ')) b.replaceChildren(el('span', null, words[0]), ' ', el('span', null, words[1]));
      b.dataset.plugged = String(!!on);
      b.disabled = unauthorized || !on || b.dataset.pending === '1';
    });
  }

  async function unplug(n, b) {
    b.dataset.pending = '1';
    b.disabled = true;
    try {
      await command('/api/unplug', { motor: n });
      showFeedback('motor ' + n + ' unplugged until a reset', 'ok-neutral');
      // the stream brings the new world too; this shows it at once
      try { applyWorld(await api('GET', '/api/world')); } catch (e) { /* the stream will */ }
    } catch (e) {
      showFeedback('Unplug failed: ' + e.message, 'error');
    } finally {
      delete b.dataset.pending;
      applyPlugged(world);
    }
  }

  function rgbCss(c) {
    const b = (v) => Math.round(255 * Math.max(0, Math.min(1, v)));
    return 'rgb(' + b(c.r) + ',' + b(c.g) + ',' + b(c.b) + ')';
  }

  // Red (-1) through amber (0) to green (+1), matching the slider's track.
  function rewardColor(x) {
    const t = (Math.max(-1, Math.min(1, x)) + 1) / 2;
    const lerp = (a, b, u) => Math.round(a + (b - a) * u);
    const stops = [[196, 15, 15], [232, 163, 23], [10, 125, 34]];
    const [a, b, u] = t < 0.5 ? [stops[0], stops[1], t * 2] : [stops[1], stops[2], (t - 0.5) * 2];
    return 'rgb(' + lerp(a[0], b[0], u) + ',' + lerp(a[1], b[1], u) + ',' + lerp(a[2], b[2], u) + ')';
  }

  // ---------------------------------------------------------------- buzzer sound (opt-in)
  const sound = {
    ctx: null, osc: null, gain: null,
    enable(on) {
      if (on && !this.ctx) {
        const AC = window.AudioContext || window.webkitAudioContext;
        if (!AC) return;
        this.ctx = new AC();
        this.osc = this.ctx.createOscillator();
        this.gain = this.ctx.createGain();
        this.gain.gain.value = 0;
        this.osc.connect(this.gain).connect(this.ctx.destination);
        this.osc.start();
      }
      if (this.ctx) (on ? this.ctx.resume() : this.ctx.suspend()).catch(() => {});
      if (on && world && world.buzzer) this.update(world.buzzer);
    },
    update(bz) {
      if (!this.ctx || !$('hear').checked) return;
      const t = this.ctx.currentTime;
      this.osc.frequency.setTargetAtTime(Math.max(20, Math.min(20000, bz.tone_hz || 440)), t, 0.02);
      this.gain.gain.setTargetAtTime(0.2 * Math.max(0, Math.min(1, bz.volume || 0)), t, 0.02);
    },
  };

  // ---------------------------------------------------------------- the world canvas
  const canvas = $('world');
  const ctx2d = canvas.getContext('2d');
  let view = null;             // smoothed {x, y, radius}
  let screen = null;           // {cx, cy, scale, w, h} in CSS px, for picking
  const drags = {};            // object name → {x, y, until}: what the page shows while dragging

  function resizeCanvas(c) {
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(c.clientWidth * dpr));
    const h = Math.max(1, Math.round(c.clientHeight * dpr));
    if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
    return dpr;
  }

  const toScreen = (x, y) => [screen.cx + (x - view.x) * screen.scale, screen.cy - (y - view.y) * screen.scale];
  const toWorld = (sx, sy) => [view.x + (sx - screen.cx) / screen.scale, view.y - (sy - screen.cy) / screen.scale];

  // For tests and the console: world px <-> the page's client px (null before the first frame).
  window.fidoToClient = (x, y) => {
    if (!screen) return null;
    const r = canvas.getBoundingClientRect();
    const [sx, sy] = toScreen(x, y);
    return { x: r.left + sx, y: r.top + sy };
  };

  function angleLerp(a, b, t) {
    let d = b - a;
    while (d > Math.PI) d -= 2 * Math.PI;
    while (d < -Math.PI) d += 2 * Math.PI;
    return a + d * t;
  }

  function robotPose(now) {
    const r = world.robot;
    if (!from) return { x: r.x, y: r.y, heading: r.heading };
    // Ease from where the robot was drawn to the new snapshot over about one interval.
    const t = Math.min(1, (now - worldAt) / Math.max(16, Math.min(300, worldInterval)));
    const jump = Math.hypot(r.x - from.x, r.y - from.y) > 4 * (r.radius || 40) + 200;  // a new trial
    if (jump) return { x: r.x, y: r.y, heading: r.heading };
    return { x: from.x + (r.x - from.x) * t, y: from.y + (r.y - from.y) * t, heading: angleLerp(from.heading, r.heading, t) };
  }

  function objectAt(name) {
    const d = drags[name];
    const o = world && world[name];
    if (!o) return null;
    return d ? { ...o, x: d.x, y: d.y } : o;
  }

  function draw(now) {
    if (robotView) return;  // the canvas is hidden: the bars show the robot
    const dpr = resizeCanvas(canvas);
    const w = canvas.width / dpr, h = canvas.height / dpr;
    ctx2d.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx2d.clearRect(0, 0, w, h);
    ctx2d.fillStyle = '#fbfbf8';
    ctx2d.fillRect(0, 0, w, h);

    if (!world) {
      ctx2d.fillStyle = '#4a4a4a';
      ctx2d.font = '600 16px system-ui, sans-serif';
      ctx2d.textAlign = 'center';
      const msg = unauthorized ? 'unauthorized' : status && status.robot !== 'sim' ? 'no simulator view for this robot' : 'waiting for the robot…';
      ctx2d.fillText(msg, w / 2, h / 2);
      window.fidoFrames++;
      return;
    }

    const target = world.view || { x: 0, y: 0, radius: 800 };
    const arm = world.body === 'arm' && world.arm && window.FidoArmView ? world.arm : null;
    if (!view) view = { ...target };
    if (!dragging) {  // the view glides rather than jumps, and holds still under a finger
      const k = 0.3;  // about 50 ms behind at 60 fps: keeps up with a view that follows the robot
      view.x += (target.x - view.x) * k;
      view.y += (target.y - view.y) * k;
      view.radius += (target.radius - view.radius) * k;
    }
    // Thing Three: the view from above gets one panel, the page's world transform and the
    // dragging; arm_view.js draws the other, from the side
    const panels = arm ? FidoArmView.layout(w, h) : null;
    const area = panels ? panels.top : { x: 0, y: 0, w, h };
    screen = { cx: area.x + area.w / 2, cy: area.y + area.h / 2, scale: Math.min(area.w, area.h) / (2 * Math.max(1, view.radius)), w, h };
    if (arm) {
      ctx2d.save();
      ctx2d.beginPath(); ctx2d.rect(area.x, area.y, area.w, area.h); ctx2d.clip();
      drawGrid(w, h);
      FidoArmView.drawTop(ctx2d, arm, area, toScreen, screen.scale, label);
      drawBall();
      ctx2d.restore();
      FidoArmView.drawSide(ctx2d, arm, panels.side, label);
      Object.assign(drawn, { body: 'arm', wheels: 0, unplugged: 0, target: false,
        sonars: FidoArmView.sonarsOf(arm).length, waypoints: Array.isArray(arm.waypoints) ? arm.waypoints.length : 0 });
      markDrawn();
      window.fidoFrames++;
      return;
    }
    drawn.sonars = 0;
    drawn.waypoints = 0;

    drawGrid(w, h);
    drawLine(w, h);
    drawTrail();
    drawTarget();
    drawBeacon();
    shown = robotPose(now);
    drawRobot(shown);
    drawBall();
    drawLight(w);
    markDrawn();
    window.fidoFrames++;
  }

  // What the last frame drew, as data attributes on the canvas (the browser test reads them):
  // data-body (kiwi | differential | arm), data-wheels, data-wheels-unplugged, data-ball,
  // data-target, data-sonars and data-waypoints (the arm's).
  const drawn = { body: '', wheels: 0, unplugged: 0, ball: false, target: false, sonars: 0, waypoints: 0 };
  let drawnKey = '';
  function markDrawn() {
    const key = JSON.stringify(drawn);
    if (key === drawnKey) return;
    drawnKey = key;
    canvas.dataset.body = drawn.body;
    canvas.dataset.wheels = String(drawn.wheels);
    canvas.dataset.wheelsUnplugged = String(drawn.unplugged);
    canvas.dataset.ball = drawn.ball ? '1' : '0';
    canvas.dataset.target = drawn.target ? '1' : '0';
    canvas.dataset.sonars = String(drawn.sonars);
    canvas.dataset.waypoints = String(drawn.waypoints);
  }

  function drawGrid(w, h) {
    const s = screen.scale;
    let step = 100;
    while (step * s < 40) step *= 2;
    while (step * s > 160) step /= 2;
    const [x0, y1] = toWorld(0, 0), [x1, y0] = toWorld(w, h);
    ctx2d.lineWidth = 1;
    ctx2d.strokeStyle = '#e4e4de';
    ctx2d.beginPath();
    for (let x = Math.ceil(x0 / step) * step; x <= x1; x += step) {
      const [sx] = toScreen(x, 0); ctx2d.moveTo(Math.round(sx) + 0.5, 0); ctx2d.lineTo(Math.round(sx) + 0.5, h);
    }
    for (let y = Math.ceil(y0 / step) * step; y <= y1; y += step) {
      const [, sy] = toScreen(0, y); ctx2d.moveTo(0, Math.round(sy) + 0.5); ctx2d.lineTo(w, Math.round(sy) + 0.5);
    }
    ctx2d.stroke();
    // the axes through the origin, where the robot starts
    ctx2d.strokeStyle = '#c9c9c0';
    ctx2d.beginPath();
    const [ox, oy] = toScreen(0, 0);
    ctx2d.moveTo(ox, 0); ctx2d.lineTo(ox, h); ctx2d.moveTo(0, oy); ctx2d.lineTo(w, oy);
    ctx2d.stroke();
  }

  function drawLine(w, h) {
    const l = objectAt('line');
    if (!l) return;
    const far = 4 * Math.max(view.radius, 1) + Math.hypot(l.x - view.x, l.y - view.y);
    const dx = Math.cos(l.direction), dy = Math.sin(l.direction);
    const [ax, ay] = toScreen(l.x - dx * far, l.y - dy * far);
    const [bx, by] = toScreen(l.x + dx * far, l.y + dy * far);
    ctx2d.strokeStyle = '#111';
    ctx2d.lineWidth = Math.max(6, 24 * screen.scale);
    ctx2d.lineCap = 'butt';
    ctx2d.beginPath(); ctx2d.moveTo(ax, ay); ctx2d.lineTo(bx, by); ctx2d.stroke();
    // an arrow shows the line's direction
    const [mx, my] = toScreen(l.x, l.y);
    const a = -l.direction;
    ctx2d.fillStyle = '#ffd21f';
    ctx2d.beginPath();
    ctx2d.moveTo(mx + 12 * Math.cos(a), my + 12 * Math.sin(a));
    ctx2d.lineTo(mx + 7 * Math.cos(a + 2.4), my + 7 * Math.sin(a + 2.4));
    ctx2d.lineTo(mx + 7 * Math.cos(a - 2.4), my + 7 * Math.sin(a - 2.4));
    ctx2d.fill();
  }

  function drawTrail() {
    const t = world.trail;
    if (!t || t.length < 2) return;
    ctx2d.lineWidth = 3;
    ctx2d.lineJoin = 'round';
    ctx2d.lineCap = 'round';
    // older segments fade out
    const n = t.length;
    const chunk = Math.max(1, Math.ceil(n / 12));
    for (let i = 0; i < n - 1; i += chunk) {
      ctx2d.strokeStyle = 'rgba(0, 71, 179, ' + (0.15 + 0.7 * (i / n)).toFixed(3) + ')';
      ctx2d.beginPath();
      const [sx, sy] = toScreen(t[i][0], t[i][1]);
      ctx2d.moveTo(sx, sy);
      for (let j = i + 1; j <= Math.min(n - 1, i + chunk); j++) {
        const [qx, qy] = toScreen(t[j][0], t[j][1]);
        ctx2d.lineTo(qx, qy);
      }
      ctx2d.stroke();
    }
  }

  function drawTarget() {
    const o = objectAt('target');
    drawn.target = !!o;
    if (!o) return;
    const [sx, sy] = toScreen(o.x, o.y);
    const r = Math.max(10, (o.radius || 60) * screen.scale);
    ctx2d.fillStyle = 'rgba(10, 125, 34, 0.14)';
    ctx2d.strokeStyle = '#0a7d22';
    ctx2d.lineWidth = 3;
    ctx2d.setLineDash([8, 6]);
    ctx2d.beginPath(); ctx2d.arc(sx, sy, r, 0, 2 * Math.PI); ctx2d.fill(); ctx2d.stroke();
    ctx2d.setLineDash([]);
    ctx2d.fillStyle = '#0a7d22';
    ctx2d.beginPath(); ctx2d.arc(sx, sy, 6, 0, 2 * Math.PI); ctx2d.fill();
    label('target', sx, sy - Math.max(r, 28) - 6, '#0a7d22');  // clear of the beacon's waves
  }

  function drawBeacon() {
    const o = objectAt('beacon');
    if (!o) return;
    const [sx, sy] = toScreen(o.x, o.y);
    ctx2d.strokeStyle = '#b3007a';
    ctx2d.lineWidth = 2.5;
    for (const rr of [16, 24]) {  // radio waves
      ctx2d.beginPath(); ctx2d.arc(sx, sy, rr, -Math.PI * 0.75, -Math.PI * 0.25); ctx2d.stroke();
    }
    ctx2d.fillStyle = '#b3007a';
    ctx2d.strokeStyle = '#fff';
    ctx2d.lineWidth = 2;
    ctx2d.beginPath();
    ctx2d.moveTo(sx, sy - 11); ctx2d.lineTo(sx + 11, sy); ctx2d.lineTo(sx, sy + 11); ctx2d.lineTo(sx - 11, sy);
    ctx2d.closePath(); ctx2d.fill(); ctx2d.stroke();
    const t = world.target;
    const same = t && Math.hypot(t.x - o.x, t.y - o.y) < 1 && !drags.target && !drags.beacon;
    if (!same) label('beacon', sx, sy + 30, '#b3007a');
  }

  function drawBall() {
    const o = objectAt('ball');
    drawn.ball = !!o;
    if (!o) return;
    const [sx, sy] = toScreen(o.x, o.y);
    const r = Math.max(7, (o.radius || 20) * screen.scale);
    ctx2d.fillStyle = '#ff7a00';
    ctx2d.strokeStyle = '#111';
    ctx2d.lineWidth = 2.5;
    ctx2d.beginPath(); ctx2d.arc(sx, sy, r, 0, 2 * Math.PI); ctx2d.fill(); ctx2d.stroke();
    // a highlight, so that it reads as a ball
    ctx2d.fillStyle = 'rgba(255,255,255,0.7)';
    ctx2d.beginPath(); ctx2d.arc(sx - r * 0.35, sy - r * 0.35, r * 0.28, 0, 2 * Math.PI); ctx2d.fill();
    label('ball', sx, sy - r - 8, '#b35500');
  }

  // One wheel: a rectangle centred at (cx, cy) in the robot's canvas frame, its long side along
  // the x axis after rotating by `rot`, black (with a white `outline`), or grey, dashed and
  // crossed out in red when unplugged.
  function drawWheel(cx, cy, rot, len, thick, plugged, outline) {
    ctx2d.save();
    ctx2d.translate(cx, cy);
    ctx2d.rotate(rot);
    if (plugged) {
      ctx2d.fillStyle = '#111';
      ctx2d.fillRect(-len / 2, -thick / 2, len, thick);
      if (outline) {  // keeps it apart from a dark body
        ctx2d.strokeStyle = '#fff';
        ctx2d.lineWidth = 1.5;
        ctx2d.strokeRect(-len / 2, -thick / 2, len, thick);
      }
    } else {
      ctx2d.fillStyle = '#d2d2cc';
      ctx2d.fillRect(-len / 2, -thick / 2, len, thick);
      ctx2d.strokeStyle = '#6a6a6a';
      ctx2d.lineWidth = 1.5;
      ctx2d.setLineDash([3, 2]);
      ctx2d.strokeRect(-len / 2, -thick / 2, len, thick);
      ctx2d.setLineDash([]);
      ctx2d.strokeStyle = '#c40f0f';
      ctx2d.lineWidth = 2;
      const h = Math.max(thick, len * 0.35) / 2;
      ctx2d.beginPath();
      ctx2d.moveTo(-h, -h); ctx2d.lineTo(h, h); ctx2d.moveTo(-h, h); ctx2d.lineTo(h, -h);
      ctx2d.stroke();
    }
    ctx2d.restore();
  }

  function drawRobot(p) {
    const [sx, sy] = toScreen(p.x, p.y);
    const r = Math.max(11, (world.robot.radius || 40) * screen.scale);  // legible on a phone
    const led = world.led ? rgbCss(world.led) : '#888';
    const a = -p.heading;  // y flips on screen
    const plugged = Array.isArray(world.plugged) ? world.plugged : [];
    const kiwi = Array.isArray(world.wheels) && world.wheels.length > 0;
    ctx2d.save();
    ctx2d.translate(sx, sy);
    ctx2d.rotate(a);
    // wheels, tangent to the body
    let unplugged = 0;
    if (kiwi) {
      // a kiwi body: each wheel at its mounting angle in the robot frame (y up there, down here),
      // just outside the rim and rolling along the tangent
      const len = Math.max(12, r * 0.8), thick = Math.max(6, r * 0.28);
      const at = r + 1 + thick / 2;  // its inner side on the body's outline
      for (const wh of world.wheels) {
        const t = finite(wh.angle) ? wh.angle : 0;
        const on = wh.plugged !== false;
        if (!on) unplugged++;
        drawWheel(at * Math.cos(t), -at * Math.sin(t), -t + Math.PI / 2, len, thick, on, true);
      }
    } else {
      // a differential drive: motor 1 is the left wheel (y up: above the heading), motor 2 the right
      for (const [i, y] of [[0, -r], [1, r]]) {
        const on = plugged[i] !== false;
        if (!on) unplugged++;
        drawWheel(0, y, 0, r * 0.9, 6, on);
      }
    }
    drawn.body = kiwi ? 'kiwi' : 'differential';
    drawn.wheels = kiwi ? world.wheels.length : 2;
    drawn.unplugged = unplugged;
    // body in the LED's colour
    ctx2d.fillStyle = led;
    ctx2d.strokeStyle = '#111';
    ctx2d.lineWidth = 3;
    ctx2d.beginPath(); ctx2d.arc(0, 0, r, 0, 2 * Math.PI); ctx2d.fill(); ctx2d.stroke();
    // an inner ring keeps a dark body visible against the dark outline
    ctx2d.strokeStyle = '#fff';
    ctx2d.lineWidth = 1.5;
    ctx2d.beginPath(); ctx2d.arc(0, 0, Math.max(1, r - 3), 0, 2 * Math.PI); ctx2d.stroke();
    // heading: an orange nose out in front (a kiwi's, inside the body: its first wheel is in
    // front), and a line from the centre
    ctx2d.fillStyle = '#ff8c00';
    ctx2d.strokeStyle = '#111';
    ctx2d.lineWidth = 2;
    ctx2d.beginPath();
    if (kiwi) {
      ctx2d.moveTo(r * 0.78, 0); ctx2d.lineTo(r * 0.2, -r * 0.42); ctx2d.lineTo(r * 0.2, r * 0.42);
    } else {
      ctx2d.moveTo(r + 12, 0); ctx2d.lineTo(r * 0.55, -r * 0.55); ctx2d.lineTo(r * 0.55, r * 0.55);
    }
    ctx2d.closePath();
    ctx2d.fill(); ctx2d.stroke();
    const lum = world.led ? 0.3 * world.led.r + 0.59 * world.led.g + 0.11 * world.led.b : 0.5;
    ctx2d.strokeStyle = lum < 0.5 ? '#fff' : '#111';
    ctx2d.lineWidth = 2.5;
    if (!kiwi) { ctx2d.beginPath(); ctx2d.moveTo(0, 0); ctx2d.lineTo(r * 0.7, 0); ctx2d.stroke(); }
    ctx2d.restore();
    // buzzing: rings when the volume is up
    const bz = world.buzzer;
    if (bz && bz.volume > 0.02) {
      const phase = (performance.now() / 600) % 1;
      ctx2d.strokeStyle = 'rgba(17,17,17,' + (0.6 * (1 - phase) * Math.min(1, bz.volume * 2)).toFixed(3) + ')';
      ctx2d.lineWidth = 2;
      ctx2d.beginPath(); ctx2d.arc(sx, sy, r + 6 + 18 * phase, 0, 2 * Math.PI); ctx2d.stroke();
    }
  }

  function drawLight(w) {
    if (world.light == null) return;
    const v = Math.max(0, Math.min(1, world.light));
    const g = Math.round(255 * v);
    ctx2d.fillStyle = 'rgb(' + g + ',' + g + ',' + Math.round(g * 0.8) + ')';
    ctx2d.strokeStyle = '#111';
    ctx2d.lineWidth = 2;
    ctx2d.beginPath(); ctx2d.arc(w - 26, 60, 16, 0, 2 * Math.PI); ctx2d.fill(); ctx2d.stroke();
    label('light', w - 26, 92, '#111');
  }

  function label(text, x, y, color) {
    ctx2d.font = '700 13px system-ui, sans-serif';
    ctx2d.textAlign = 'center';
    ctx2d.lineWidth = 4;
    ctx2d.strokeStyle = 'rgba(255,255,255,0.9)';
    ctx2d.strokeText(text, x, y);
    ctx2d.fillStyle = color;
    ctx2d.fillText(text, x, y);
  }

  // ---- Dragging what the world lets move: the target, the beacon, the ball (pointer events:
  // mouse, finger, pen)
  let dragging = null;  // {name, pointerId, lastSent, pending}

  function pick(ev) {
    if (!world || !screen) return null;
    const rect = canvas.getBoundingClientRect();
    const sx = ev.clientX - rect.left, sy = ev.clientY - rect.top;
    let best = null;
    // in the snapshot's order: the target first, since in drive and float the beacon sits on it
    // and follows it; the nearest wins by more than 4 px
    for (const name of draggables(world)) {
      const o = objectAt(name);
      if (!o) continue;
      const [ox, oy] = toScreen(o.x, o.y);
      // a line is picked anywhere along it (y flips on screen)
      const d = name === 'line' && finite(o.direction)
        ? Math.abs(Math.cos(o.direction) * (oy - sy) - Math.sin(o.direction) * (sx - ox))
        : Math.hypot(sx - ox, sy - oy);
      const size = name === 'target' ? (o.radius || 60) : name === 'ball' ? (o.radius || 20) + 8 : 0;
      const reach = Math.max(28, size * screen.scale);
      if (d <= reach && (!best || d < best.d - 4)) best = { name, d };
    }
    return best && best.name;
  }

  function pointerWorld(ev) {
    const rect = canvas.getBoundingClientRect();
    return toWorld(ev.clientX - rect.left, ev.clientY - rect.top);
  }

  function sendMove(name, x, y) {
    const clamp = (v) => Math.max(-10000, Math.min(10000, v));
    const body = { object: name, x: Math.round(clamp(x) * 10) / 10, y: Math.round(clamp(y) * 10) / 10 };
    return command('/api/world', body).catch((e) => showFeedback('Move failed: ' + e.message, 'error'));
  }

  canvas.addEventListener('pointerdown', (ev) => {
    const name = pick(ev);
    if (!name) return;
    ev.preventDefault();
    canvas.setPointerCapture(ev.pointerId);
    const [x, y] = pointerWorld(ev);
    const o = objectAt(name);
    dragging = { name, pointerId: ev.pointerId, dx: o.x - x, dy: o.y - y, lastSent: 0, timer: 0 };
    drags[name] = { x: o.x, y: o.y, until: Infinity };
    canvas.classList.add('dragging');
  });

  canvas.addEventListener('pointermove', (ev) => {
    if (!dragging) {
      canvas.classList.toggle('can-drag', !!pick(ev));
      return;
    }
    if (ev.pointerId !== dragging.pointerId) return;
    const [x, y] = pointerWorld(ev);
    const d = drags[dragging.name];
    d.x = x + dragging.dx; d.y = y + dragging.dy;
    // at most ~8 moves a second while dragging; the drop always sends
    const now = performance.now();
    if (now - dragging.lastSent > 120) {
      dragging.lastSent = now;
      sendMove(dragging.name, d.x, d.y);
    }
  });

  function endDrag(ev) {
    if (!dragging || ev.pointerId !== dragging.pointerId) return;
    const name = dragging.name;
    const d = drags[name];
    dragging = null;
    canvas.classList.remove('dragging');
    d.until = performance.now() + 1500;  // keep showing the drop until the world agrees
    // ...or shortly after the server answered: it may put the object elsewhere (ping-pong hangs
    // the ball where the paddle can reach it)
    sendMove(name, d.x, d.y).then(() => { d.until = Math.min(d.until, performance.now() + 300); });
  }
  canvas.addEventListener('pointerup', endDrag);
  canvas.addEventListener('pointercancel', endDrag);

  function settleDrops() {
    const now = performance.now();
    for (const name of Object.keys(drags)) {
      const d = drags[name];
      if (dragging && dragging.name === name) continue;
      const o = world && world[name];
      if (!o || now > d.until || Math.hypot(o.x - d.x, o.y - d.y) < 1) delete drags[name];
    }
  }

  // ---------------------------------------------------------------- charts
  const WINDOW_MS = 120000;
  const charts = {
    reward: [],        // [t, value] per reward counted
    uncertainty: [],   // [t, value] sampled
    temperature: [],
    lastSample: 0,
    sample(st, prev) {
      const now = Date.now();
      if (prev && st.rewards > prev.rewards && st.last_reward != null) this.reward.push([now, st.last_reward]);
      if (prev && st.rewards < prev.rewards) this.reward.length = 0;  // reset
      if (now - this.lastSample >= 200) {
        this.lastSample = now;
        if (typeof st.uncertainty === 'number') this.uncertainty.push([now, st.uncertainty]);
        if (typeof st.temperature === 'number') this.temperature.push([now, st.temperature]);
      }
      for (const s of [this.reward, this.uncertainty, this.temperature]) {
        while (s.length && s[0][0] < now - WINDOW_MS) s.shift();
      }
      $('v-reward').textContent = st.last_reward == null ? '—' : signed(st.last_reward);
      $('v-uncertainty').textContent = fmtSig(st.uncertainty);
      $('v-temperature').textContent = fmtSig(st.temperature);
    },
  };

  // The x-axis spans the charts' history: at least 20 s, at most WINDOW_MS.
  function chartSpan(now) {
    let oldest = now;
    for (const s of [charts.reward, charts.uncertainty, charts.temperature]) if (s.length) oldest = Math.min(oldest, s[0][0]);
    return Math.max(20000, Math.min(WINDOW_MS, now - oldest));
  }

  function drawChart(id, series, opts) {
    const c = $(id);
    const dpr = resizeCanvas(c);
    const g = c.getContext('2d');
    const w = c.width / dpr, h = c.height / dpr;
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, w, h);
    const now = Date.now();
    const span = chartSpan(now);
    const pad = 6;
    let lo = opts.min, hi = opts.max;
    if (lo == null || hi == null) {
      let mn = Infinity, mx = -Infinity;
      for (const [, v] of series) { mn = Math.min(mn, v); mx = Math.max(mx, v); }
      if (!isFinite(mn)) { mn = 0; mx = 1; }
      lo = Math.min(0, mn); hi = mx > lo ? mx * 1.1 : lo + 1;
    }
    const X = (t) => pad + (w - 2 * pad) * (1 - (now - t) / span);
    const Y = (v) => h - pad - (h - 2 * pad) * (v - lo) / (hi - lo);
    g.strokeStyle = '#d0d0ca'; g.lineWidth = 1;
    g.beginPath(); g.moveTo(0, Math.round(Y(0)) + 0.5); g.lineTo(w, Math.round(Y(0)) + 0.5); g.stroke();
    const labels = () => {  // drawn over the data, on a white halo
      g.font = '11px system-ui, sans-serif';
      g.lineWidth = 3; g.strokeStyle = '#fff'; g.fillStyle = '#4a4a4a';
      g.textAlign = 'left';
      g.strokeText(hi.toPrecision(2), 3, 11); g.fillText(hi.toPrecision(2), 3, 11);
      const span_s = 'last ' + Math.round(span / 1000) + ' s';
      g.textAlign = 'right';
      g.strokeText(span_s, w - 4, 11); g.fillText(span_s, w - 4, 11);
    };
    if (opts.dots) {
      for (const [t, v] of series) {
        const x = X(t), y = Y(v);
        g.strokeStyle = rewardColor(v); g.lineWidth = 3;
        g.beginPath(); g.moveTo(x, Y(0)); g.lineTo(x, y); g.stroke();
        g.fillStyle = rewardColor(v);
        g.beginPath(); g.arc(x, y, 3.5, 0, 2 * Math.PI); g.fill();
      }
      labels();
      return;
    }
    if (series.length === 0) { labels(); return; }
    g.strokeStyle = opts.color; g.lineWidth = 2.5; g.lineJoin = 'round';
    g.beginPath();
    series.forEach(([t, v], i) => (i ? g.lineTo(X(t), Y(v)) : g.moveTo(X(t), Y(v))));
    g.lineTo(X(now), Y(series[series.length - 1][1]));  // the value holds until it changes
    g.stroke();
    labels();
  }

  let lastCharts = 0;
  function drawCharts(now) {
    if (now - lastCharts < 250) return;  // 4 Hz is plenty for a 2-minute window
    lastCharts = now;
    drawChart('chart-reward', charts.reward, { min: -1, max: 1, dots: true });
    const kind = LEARNERS[status && status.learner] || LEARNERS.unknown;
    drawChart('chart-uncertainty', charts.uncertainty,
              kind.max == null ? { color: '#b3007a' } : { color: '#b3007a', min: 0, max: kind.max });
    drawChart('chart-temperature', charts.temperature, { color: '#0047b3' });
  }

  function frame(now) {
    try {
      draw(now);
      drawCharts(now);
    } finally {
      requestAnimationFrame(frame);
    }
  }

  // ---------------------------------------------------------------- rewards and commands
  let feedbackTimer = 0;
  function showFeedback(text, kind) {
    const el = $('feedback');
    el.textContent = text;
    el.className = 'feedback ' + kind;
    clearTimeout(feedbackTimer);
    feedbackTimer = setTimeout(() => { el.textContent = ''; el.className = 'feedback'; }, kind === 'error' ? 5000 : 2500);
  }

  function flash(id) {
    const el = $(id);
    el.classList.remove('flash');
    void el.offsetWidth;  // restart the animation
    el.classList.add('flash');
  }

  async function sendReward(x, buttonId) {
    x = Math.max(-1, Math.min(1, Math.round(x * 100) / 100));
    if (buttonId) flash(buttonId);
    try {
      const st = await command('/api/reward', { reward: x });
      const kind = x > 0 ? 'ok-good' : x < 0 ? 'ok-bad' : 'ok-neutral';
      if (st.pace === 'live') {
        showFeedback(st.last_credited > 0
          ? '✓ reward ' + signed(x) + ' credited to ' + st.last_credited + ' action' + (st.last_credited === 1 ? '' : 's')
          : 'Reward ' + signed(x) + ' reached no action: none in the last ' + num((st.credit_window || [])[1]) + ' s',
        st.last_credited > 0 ? kind : 'error');
      } else {
        showFeedback('✓ reward ' + signed(x) + ' counted (#' + st.rewards + ')', kind);
      }
    } catch (e) {
      showFeedback('Reward not counted: ' + e.message, 'error');
    }
  }

  async function setMode(mode) {
    try {
      await command('/api/mode', { mode });
      showFeedback('mode: ' + mode, 'ok-neutral');
    } catch (e) {
      showFeedback('Mode not changed: ' + e.message, 'error');
    }
  }

  async function stop() {
    flash('stop');
    try {
      await command('/api/stop', {});
      showFeedback('■ stopped (paused)', 'ok-neutral');
    } catch (e) {
      showFeedback('STOP failed: ' + e.message, 'error');
    }
  }

  async function simple(path, done) {
    try {
      await command(path, {});
      showFeedback(done, 'ok-neutral');
    } catch (e) {
      showFeedback(path.replace('/api/', '') + ' failed: ' + e.message, 'error');
    }
  }

  const slider = $('reward-slider');
  function updateSlider() {
    const v = Number(slider.value);
    const col = rewardColor(v);
    slider.style.setProperty('--thumb', col);
    $('slider-value').textContent = signed(v);
    $('send-reward').style.background = col;
  }
  slider.addEventListener('input', updateSlider);
  updateSlider();

  $('good').addEventListener('click', () => sendReward(1, 'good'));
  $('bad').addEventListener('click', () => sendReward(-1, 'bad'));
  $('send-reward').addEventListener('click', () => sendReward(Number(slider.value), 'send-reward'));
  $('stop').addEventListener('click', stop);
  for (const m of ['train', 'run', 'paused']) $('mode-' + m).addEventListener('click', () => setMode(m));
  $('save').addEventListener('click', () => simple('/api/save', 'model saved'));
  $('load').addEventListener('click', () => simple('/api/load', 'model loaded'));
  $('hear').addEventListener('change', (ev) => sound.enable(ev.target.checked));

  // Reset forgets everything: it takes a second tap within 3 s.
  let resetArmed = 0;
  $('reset').addEventListener('click', () => {
    const btn = $('reset');
    if (!resetArmed) {
      btn.classList.add('armed');
      btn.textContent = 'Sure? Tap again';
      resetArmed = setTimeout(disarm, 3000);
      return;
    }
    disarm();
    simple('/api/reset', 'reset: everything learned is forgotten');
  });
  function disarm() {
    clearTimeout(resetArmed);
    resetArmed = 0;
    $('reset').classList.remove('armed');
    $('reset').textContent = 'Reset';
  }

  // Keyboard: G/→ good, B/← bad, Space stop, T/R/P modes.
  document.addEventListener('keydown', (ev) => {
    if (ev.ctrlKey || ev.metaKey || ev.altKey || ev.repeat) return;
    const inText = ev.target instanceof HTMLInputElement && ev.target.type !== 'checkbox';
    const onSlider = ev.target === slider;
    const key = ev.key.length === 1 ? ev.key.toLowerCase() : ev.key;
    if (key === ' ' || key === 'Spacebar') { ev.preventDefault(); stop(); return; }
    if (inText && !onSlider) return;
    if (onSlider && (key === 'ArrowLeft' || key === 'ArrowRight')) return;  // the slider's own keys
    const actions = {
      g: () => sendReward(1, 'good'), ArrowRight: () => sendReward(1, 'good'),
      b: () => sendReward(-1, 'bad'), ArrowLeft: () => sendReward(-1, 'bad'),
      t: () => setMode('train'), r: () => setMode('run'), p: () => setMode('paused'),
    };
    const act = actions[key];
    if (act) { ev.preventDefault(); act(); }
  });

  // Space is STOP everywhere: it must not also press the focused button when the key comes up.
  document.addEventListener('keyup', (ev) => { if (ev.key === ' ') ev.preventDefault(); });

  // ---------------------------------------------------------------- start
  async function start() {
    setConn('connecting');
    try {
      const st = await api('GET', '/api/status');
      applyStatus(st);
      // only the simulator has a world (a real robot's /api/world is a 404)
      if (isSim(st)) {
        try { applyWorld(await api('GET', '/api/world')); } catch (e) { if (e.code === 404) applyWorld(null); }
      } else {
        applyWorld(null);
      }
    } catch (e) {
      if (e.code === 401) return;
    }
    connect();
  }

  requestAnimationFrame(frame);
  start();
})();
