// Fido training page: Thing Three, the arm (draw-square, ping-pong), from above and from the side.
// Drawing only: app.js owns the canvas, the view, the ball and dragging; this draws the "arm" of a
// snapshot (docs/protocol.md) into two panels. Units are the snapshot's: px = mm, z up from the
// table, the base axis through the origin.
'use strict';

window.FidoArmView = (() => {
  const finite = (x) => typeof x === 'number' && isFinite(x);
  const num = (x, fallback) => (finite(x) ? x : fallback);
  const BEAM = 'rgba(0, 128, 150, 0.10)';
  const BEAM_EDGE = 'rgba(0, 110, 130, 0.45)';
  const ECHO = '#00788c';
  const LINK = '#3a3a3a';

  // The panels: side by side on a wide canvas, one above the other on a tall one (a phone).
  function layout(w, h) {
    const gap = 8;
    if (w >= h * 1.2) {
      const pw = (w - gap) / 2;
      return { top: { x: 0, y: 0, w: pw, h }, side: { x: pw + gap, y: 0, w: pw, h } };
    }
    const ph = (h - gap) / 2;
    return { top: { x: 0, y: 0, w, h: ph }, side: { x: 0, y: ph + gap, w, h: ph } };
  }

  function caption(ctx, panel, text) {
    ctx.font = '600 12px system-ui, sans-serif';
    ctx.textAlign = 'right';  // top right: the page's mode badges sit top left
    ctx.fillStyle = '#5a5a55';
    ctx.fillText(text, panel.x + panel.w - 10, panel.y + 18);
  }

  function frame(ctx, panel) {
    ctx.strokeStyle = '#d8d8d0';
    ctx.lineWidth = 1;
    ctx.strokeRect(panel.x + 0.5, panel.y + 0.5, panel.w - 1, panel.h - 1);
  }

  function joint(ctx, x, y, r) {
    ctx.fillStyle = '#fff';
    ctx.strokeStyle = LINK;
    ctx.lineWidth = 2;
    ctx.beginPath(); ctx.arc(x, y, r, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
  }

  function polyline(ctx, pts, width, color) {
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.lineCap = 'round';
    ctx.lineJoin = 'round';
    ctx.beginPath();
    pts.forEach(([x, y], i) => (i ? ctx.lineTo(x, y) : ctx.moveTo(x, y)));
    ctx.stroke();
  }

  const sonarsOf = (arm) => (Array.isArray(arm.sonars) ? arm.sonars.filter((s) => finite(s.yaw)) : []);
  const pointsOf = (arm) => ['shoulder', 'elbow', 'wrist', 'tool'].map((k) => arm[k]).filter((p) => p && finite(p.x) && finite(p.y) && finite(p.z));

  // From above, in the page's world transform (toScreen maps x, y to canvas px; y up): the sonar
  // beams and their echoes, draw-square's square and the pen's path, the base and the links.
  // app.js draws the ball on top, where it can be dragged.
  function drawTop(ctx, arm, panel, toScreen, scale, label) {
    frame(ctx, panel);
    const [ox, oy] = toScreen(0, 0);
    for (const s of sonarsOf(arm)) {
      const half = num(s.half_width, 0.35), max = num(s.max_range, 500) * scale;
      // canvas angles run clockwise: y flips
      const a0 = -s.yaw - half, a1 = -s.yaw + half;
      ctx.fillStyle = BEAM;
      ctx.strokeStyle = BEAM_EDGE;
      ctx.lineWidth = 1;
      ctx.beginPath(); ctx.moveTo(ox, oy); ctx.arc(ox, oy, max, a0, a1); ctx.closePath(); ctx.fill(); ctx.stroke();
      if (finite(s.range) && s.range < num(s.max_range, 500)) {  // an echo: the range it reads
        ctx.strokeStyle = ECHO;
        ctx.lineWidth = 3;
        ctx.beginPath(); ctx.arc(ox, oy, Math.max(2, s.range * scale), a0, a1); ctx.stroke();
      }
    }
    const corners = Array.isArray(arm.waypoints) ? arm.waypoints.filter((p) => p && finite(p.x) && finite(p.y)) : [];
    if (corners.length) {
      const sq = corners.map((p) => toScreen(p.x, p.y));
      ctx.setLineDash([6, 5]);
      polyline(ctx, sq.concat([sq[0]]), 1.5, '#8a8a80');
      ctx.setLineDash([]);
      const pen = Array.isArray(arm.pen) ? arm.pen.filter((p) => Array.isArray(p) && finite(p[0]) && finite(p[1])) : [];
      if (pen.length > 1) polyline(ctx, pen.map((p) => toScreen(p[0], p[1])), 4, 'rgba(0, 71, 179, 0.75)');
      const next = finite(arm.waypoint) ? (arm.waypoint + 1) % corners.length : -1;
      sq.forEach(([x, y], i) => {
        const at = i === arm.waypoint, wanted = i === next;
        ctx.fillStyle = at ? '#0047b3' : wanted ? '#0a7d22' : '#fff';
        ctx.strokeStyle = wanted ? '#0a7d22' : '#0047b3';
        ctx.lineWidth = 2;
        ctx.beginPath(); ctx.arc(x, y, 7, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
        label(String(i + 1), x, y - 12, at ? '#0047b3' : wanted ? '#0a7d22' : '#5a5a55');
      });
    }
    // the turning base, then the links as seen from above
    const base = Math.max(10, 30 * scale);
    ctx.fillStyle = '#e9e9e2';
    ctx.strokeStyle = LINK;
    ctx.lineWidth = 2.5;
    ctx.beginPath(); ctx.arc(ox, oy, base, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    const pts = pointsOf(arm).map((p) => toScreen(p.x, p.y));
    if (pts.length === 4) {
      polyline(ctx, pts, Math.max(6, 18 * scale), LINK);
      pts.slice(1, 3).forEach(([x, y]) => joint(ctx, x, y, 4));
      tool(ctx, pts[3], Array.isArray(arm.joints) ? arm.joints[0] : 0, corners.length > 0, scale);
    }
    caption(ctx, panel, 'from above');
  }

  // The pen (draw-square) is a dot; ping-pong's paddle a disc across the arm.
  function tool(ctx, [x, y], yaw, pen, scale) {
    ctx.fillStyle = pen ? '#0047b3' : '#c40f0f';
    ctx.strokeStyle = '#111';
    ctx.lineWidth = 2;
    ctx.beginPath();
    if (pen) {
      ctx.arc(x, y, 5, 0, 2 * Math.PI);
    } else {
      ctx.ellipse(x, y, Math.max(3, 8 * scale), Math.max(8, 30 * scale), -num(yaw, 0), 0, 2 * Math.PI);
    }
    ctx.fill(); ctx.stroke();
  }

  // From the side, in the arm's vertical plane (r: the distance from the base axis along the
  // arm's yaw; z: the height): the table, the base, the links, the sonar beams as seen edge-on,
  // the ball and the square's corners projected onto that plane.
  function drawSide(ctx, arm, panel, label) {
    frame(ctx, panel);
    caption(ctx, panel, 'from the side');
    const reach = num(arm.reach, 300), baseH = num(arm.base_height, 80);
    const yaw = Array.isArray(arm.joints) ? num(arm.joints[0], 0) : 0;
    const ux = Math.cos(yaw), uy = Math.sin(yaw);
    const along = (p) => p.x * ux + p.y * uy;
    const rMin = -80, rMax = reach + 60, zMax = baseH + reach * 0.75;
    const m = 24;
    const k = Math.min((panel.w - 2 * m) / (rMax - rMin), (panel.h - 2 * m) / zMax);
    const x0 = panel.x + (panel.w - (rMax - rMin) * k) / 2 - rMin * k;
    const y0 = panel.y + panel.h - m;
    const at = (r, z) => [x0 + r * k, y0 - z * k];

    ctx.save();
    ctx.beginPath(); ctx.rect(panel.x, panel.y, panel.w, panel.h); ctx.clip();
    // the table
    ctx.fillStyle = '#efe6d6';
    ctx.fillRect(panel.x, y0, panel.w, panel.y + panel.h - y0);
    ctx.strokeStyle = '#9c8a6a';
    ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(panel.x, y0); ctx.lineTo(panel.x + panel.w, y0); ctx.stroke();
    // the sonar beams, edge-on: each looks along its own yaw, shown foreshortened in this plane
    for (const s of sonarsOf(arm)) {
      const h = num(s.height, 40), half = num(s.half_width, 0.35), max = num(s.max_range, 500);
      const c = Math.cos(s.yaw - yaw);
      const [sx, sy] = at(0, h);
      const far = max * c * k;
      ctx.fillStyle = BEAM;
      ctx.beginPath();
      ctx.moveTo(sx, sy);
      ctx.lineTo(sx + far, sy - far * Math.tan(half));
      ctx.lineTo(sx + far, sy + far * Math.tan(half));
      ctx.closePath(); ctx.fill();
      if (finite(s.range) && s.range < max) {
        const [ex, ey] = at(s.range * c, h);
        ctx.strokeStyle = ECHO;
        ctx.lineWidth = 3;
        const span = Math.max(6, s.range * c * k * Math.tan(half));
        ctx.beginPath(); ctx.moveTo(ex, ey - span); ctx.lineTo(ex, ey + span); ctx.stroke();
      }
    }
    // draw-square's corners where they meet this plane's table
    if (Array.isArray(arm.waypoints)) {
      ctx.fillStyle = '#0047b3';
      for (const p of arm.waypoints) {
        if (!p || !finite(p.x) || !finite(p.y)) continue;
        const [x, y] = at(along(p), 0);
        ctx.fillRect(x - 2, y - 5, 4, 5);
      }
    }
    // the base column, the links and the joints
    const [bx, by] = at(0, 0);
    ctx.fillStyle = '#e9e9e2';
    ctx.strokeStyle = LINK;
    ctx.lineWidth = 2;
    ctx.fillRect(bx - 22 * k, by - baseH * k, 44 * k, baseH * k);
    ctx.strokeRect(bx - 22 * k, by - baseH * k, 44 * k, baseH * k);
    const pts = pointsOf(arm).map((p) => at(along(p), p.z));
    if (pts.length === 4) {
      polyline(ctx, pts, Math.max(5, 16 * k), LINK);
      pts.slice(0, 3).forEach(([x, y]) => joint(ctx, x, y, 4.5));
      const pen = Array.isArray(arm.waypoints) && arm.waypoints.length > 0;
      ctx.fillStyle = pen ? '#0047b3' : '#c40f0f';
      ctx.strokeStyle = '#111';
      ctx.lineWidth = 2;
      ctx.beginPath(); ctx.arc(pts[3][0], pts[3][1], pen ? 5 : Math.max(5, 14 * k), 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    }
    // the ball, projected onto the arm's plane
    const b = arm.ball;
    if (b && finite(b.x) && finite(b.y) && finite(b.z)) {
      const [x, y] = at(along(b), b.z);
      const r = Math.max(6, num(b.radius, 20) * k);
      ctx.fillStyle = '#ff7a00';
      ctx.strokeStyle = '#111';
      ctx.lineWidth = 2;
      ctx.beginPath(); ctx.arc(x, y, r, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
      label('ball', x, y - r - 6, '#b35500');
    }
    ctx.restore();
  }

  return { layout, drawTop, drawSide, sonarsOf };
})();
