// The script of the page `holoplan view` writes (page.html holds the markup and style). It reads the
// page's data from the JSON element #holoplan-data: the map as a PNG data URL with its
// geometry, stations, the path, and the planned and executed trajectories as delta-coded columns (t, x,
// y, theta, speed, vx, vy, omega, phi_dot, psi_f_dot, psi_r_dot and, with a vehicle, slip), the vehicle's
// footprint and limits. It draws the map with everything on it, the vehicle's footprint at the slider's
// time, the profiles against the limits with the same time as a cursor, and read-outs on hover.
//
// window.holoplanView is the page's interface for tests and for the console:
//   ready            true once the map image is decoded and the first frame is drawn
//   loadMs           performance.now() at that moment, ms since navigation start
//   setTime(t)       moves the slider (and everything linked to it) to time t, s (clamped)
//   time()           the slider's time, s
//   timeRange()      [first, last] time over both trajectories, s
//   poseAt(t, which) {x, y, theta} of "planned" (default) or "executed" at time t (null without it)
//   worldToClient(x, y)  [u, v]: where a map-frame point (m) is drawn, CSS pixels in the viewport
//   colors           the colours the page draws with
"use strict";
(function () {
  const data = JSON.parse(document.getElementById("holoplan-data").textContent);

  // Shared with `holoplan render` (apps/holoplan/render/scene.hpp and profiles.hpp).
  const COLORS = {
    path: "rgb(31,119,180)", planned: "rgb(44,160,44)", executed: "rgb(214,39,40)",
    footprint: "rgb(148,103,189)", station: "rgb(255,127,14)", limit: "rgb(0,0,0)",
    rod: "rgb(31,119,180)", sprocketFront: "rgb(44,160,44)", sprocketRear: "rgb(214,39,40)",
    slip: "rgb(148,103,189)", vx: "rgb(31,119,180)", vy: "rgb(255,127,14)", omega: "rgb(44,160,44)",
  };
  const FOOTPRINT_ALPHA = 0.6;
  const HOVER_PX = 12;        // how near (CSS px) the pointer must be to a sample or station
  const MIN_STEP_PX = 0.75;  // the shortest polyline segment drawn on the map, CSS px
  const MIN_SCALE = 1e-3, MAX_SCALE = 1e5;  // px per metre

  // ---- trajectories -------------------------------------------------------------------------
  // A column as the tool writes it: {per_unit, delta}, whole steps of 1/per_unit, the first value
  // and then differences (cmd_view.cpp, delta_column).
  function decodeColumn(column) {
    const out = new Float64Array(column.delta.length);
    let steps = 0;
    for (let i = 0; i < out.length; ++i) {
      steps += column.delta[i];
      out[i] = steps / column.per_unit;
    }
    return out;
  }
  function decodeColumns(raw) {
    const cols = {};
    for (const k of Object.keys(raw)) cols[k] = decodeColumn(raw[k]);
    return cols;
  }

  // A trajectory as the columns the tool wrote; `at(t)` interpolates every column linearly.
  function Track(raw) {
    const cols = decodeColumns(raw);
    this.cols = cols;
    this.keys = Object.keys(cols);
    this.n = cols.t.length;
    this.t0 = cols.t[0];
    this.t1 = cols.t[this.n - 1];
  }
  Track.prototype.index = function (t) {  // largest i with t[i] <= t, in [0, n-1]
    const ts = this.cols.t;
    let lo = 0, hi = this.n - 1;
    if (t <= ts[0]) return 0;
    if (t >= ts[hi]) return hi;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (ts[mid] <= t) lo = mid; else hi = mid;
    }
    return lo;
  };
  Track.prototype.at = function (t) {
    const i = this.index(t), j = Math.min(i + 1, this.n - 1);
    const ti = this.cols.t[i], tj = this.cols.t[j];
    const f = tj > ti ? Math.min(1, Math.max(0, (t - ti) / (tj - ti))) : 0;
    const s = {};
    for (const k of this.keys) {
      const a = this.cols[k][i], b = this.cols[k][j];
      s[k] = a + (b - a) * f;
    }
    s.t = Math.min(Math.max(t, this.t0), this.t1);
    return s;
  };
  Track.prototype.sample = function (i) {
    const s = {};
    for (const k of this.keys) s[k] = this.cols[k][i];
    return s;
  };

  const path = data.path ? decodeColumns(data.path) : null;
  const planned = new Track(data.trajectory);
  const executed = data.executed ? new Track(data.executed) : null;
  const vehicle = data.vehicle;  // null without --vehicle
  const limits = vehicle ? vehicle.limits : null;
  const t0 = executed ? Math.min(planned.t0, executed.t0) : planned.t0;
  const t1 = executed ? Math.max(planned.t1, executed.t1) : planned.t1;
  let now = t0;

  // ---- elements -------------------------------------------------------------------------------
  const $ = (id) => document.getElementById(id);
  const mapCanvas = $("map"), profCanvas = $("profiles"), slider = $("slider"), clock = $("clock");
  const playButton = $("play"), rateSelect = $("rate"), tip = $("tip"), readout = $("readout");
  document.title = data.title;
  $("title").textContent = data.title;
  slider.min = String(t0);
  slider.max = String(t1);
  slider.value = String(t0);

  // ---- map view: world (m, y up) <-> canvas CSS px -------------------------------------------
  const view = { cx: 0, cy: 0, scale: 1, w: 1, h: 1, dpr: 1 };
  const toU = (x) => (x - view.cx) * view.scale + view.w / 2;
  const toV = (y) => view.h / 2 - (y - view.cy) * view.scale;
  const toX = (u) => view.cx + (u - view.w / 2) / view.scale;
  const toY = (v) => view.cy - (v - view.h / 2) / view.scale;

  // The box to frame: the map's known part and everything drawn on it.
  function contentBox() {
    const b = data.map.known_box.slice();  // [x_min, y_min, x_max, y_max]
    const grow = (x, y, r) => {
      b[0] = Math.min(b[0], x - r); b[1] = Math.min(b[1], y - r);
      b[2] = Math.max(b[2], x + r); b[3] = Math.max(b[3], y + r);
    };
    const reach = vehicle ? 0.5 * Math.hypot(vehicle.footprint_length, vehicle.footprint_width) : 0;
    for (const tr of [planned, executed]) {
      if (!tr) continue;
      for (let i = 0; i < tr.n; ++i) grow(tr.cols.x[i], tr.cols.y[i], reach);
    }
    if (path) for (let i = 0; i < path.x.length; ++i) grow(path.x[i], path.y[i], 0);
    for (const s of data.stations) grow(s.x, s.y, 0);
    return b;
  }

  function fitView() {
    const b = contentBox();
    const bw = Math.max(b[2] - b[0], 1e-3), bh = Math.max(b[3] - b[1], 1e-3);
    view.scale = Math.min(view.w / bw, view.h / bh) * 0.94;
    view.cx = 0.5 * (b[0] + b[2]);
    view.cy = 0.5 * (b[1] + b[3]);
  }

  // ---- drawing the map --------------------------------------------------------------------------
  const mapImage = new Image();
  const staticLayer = document.createElement("canvas");  // grid, path, trajectories, stations

  function sizeCanvas(canvas, w, h) {
    canvas.width = Math.max(1, Math.round(w * view.dpr));
    canvas.height = Math.max(1, Math.round(h * view.dpr));
  }

  function polyline(ctx, xs, ys, color, width, dash) {
    if (!xs || xs.length === 0) return;
    ctx.save();
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.lineJoin = "round";
    ctx.lineCap = "round";
    if (dash) ctx.setLineDash(dash);
    // Points closer than MIN_STEP_PX to the last one drawn add nothing visible, only drawing time.
    ctx.beginPath();
    let lu = toU(xs[0]), lv = toV(ys[0]);
    ctx.moveTo(lu, lv);
    for (let i = 1; i < xs.length; ++i) {
      const u = toU(xs[i]), v = toV(ys[i]);
      if (i < xs.length - 1 && Math.abs(u - lu) < MIN_STEP_PX && Math.abs(v - lv) < MIN_STEP_PX) continue;
      ctx.lineTo(u, v);
      lu = u; lv = v;
    }
    ctx.stroke();
    ctx.restore();
  }

  function drawGrid(ctx) {
    const m = data.map;
    ctx.save();
    // world -> CSS px, y flipped, then the grid frame, then image pixels (row 0 at the top).
    ctx.transform(view.scale, 0, 0, -view.scale, view.w / 2 - view.cx * view.scale, view.h / 2 + view.cy * view.scale);
    ctx.translate(m.origin[0], m.origin[1]);
    ctx.rotate(m.origin[2]);
    ctx.translate(0, m.height * m.resolution);
    ctx.scale(m.resolution, -m.resolution);
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(mapImage, 0, 0);
    ctx.restore();
  }

  function drawStation(ctx, s) {
    const u = toU(s.x), v = toV(s.y), r = 5, len = 16;
    ctx.save();
    ctx.strokeStyle = COLORS.station;
    ctx.fillStyle = COLORS.station;
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(u, v, r, 0, 2 * Math.PI);
    ctx.fill();
    ctx.beginPath();
    ctx.moveTo(u, v);
    ctx.lineTo(u + len * Math.cos(s.theta), v - len * Math.sin(s.theta));
    ctx.stroke();
    ctx.font = "11px system-ui, sans-serif";
    ctx.lineWidth = 3;
    ctx.strokeStyle = "rgba(255,255,255,0.85)";
    ctx.strokeText(s.name, u + 7, v - 7);
    ctx.fillStyle = "#333";
    ctx.fillText(s.name, u + 7, v - 7);
    ctx.restore();
  }

  function drawStatic() {
    sizeCanvas(staticLayer, view.w, view.h);
    const ctx = staticLayer.getContext("2d");
    ctx.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);
    ctx.fillStyle = "rgb(228,232,238)";
    ctx.fillRect(0, 0, view.w, view.h);
    drawGrid(ctx);
    if (path) polyline(ctx, path.x, path.y, COLORS.path, 2, [6, 4]);
    polyline(ctx, planned.cols.x, planned.cols.y, COLORS.planned, 2.5);
    if (executed) polyline(ctx, executed.cols.x, executed.cols.y, COLORS.executed, 1.5);
    for (const s of data.stations) drawStation(ctx, s);
  }

  // The footprint rectangle at `pose` (filled) with its heading; a heading arrow without a vehicle.
  function drawVehicle(ctx, pose, color, filled) {
    const c = Math.cos(pose.theta), s = Math.sin(pose.theta);
    const world = (bx, by) => [pose.x + c * bx - s * by, pose.y + s * bx + c * by];
    ctx.save();
    ctx.strokeStyle = color;
    ctx.lineWidth = 2;
    if (vehicle) {
      const hl = vehicle.footprint_length / 2, hw = vehicle.footprint_width / 2;
      ctx.beginPath();
      [[hl, hw], [-hl, hw], [-hl, -hw], [hl, -hw]].forEach(([bx, by], k) => {
        const [x, y] = world(bx, by);
        if (k === 0) ctx.moveTo(toU(x), toV(y)); else ctx.lineTo(toU(x), toV(y));
      });
      ctx.closePath();
      if (filled) {
        ctx.globalAlpha = FOOTPRINT_ALPHA;
        ctx.fillStyle = color;
        ctx.fill();
        ctx.globalAlpha = 1;
      }
      ctx.stroke();
      const [fx, fy] = world(hl, 0);
      ctx.beginPath();
      ctx.moveTo(toU(pose.x), toV(pose.y));
      ctx.lineTo(toU(fx), toV(fy));
      ctx.stroke();
    } else {
      const len = 18, u = toU(pose.x), v = toV(pose.y);
      const du = Math.cos(pose.theta), dv = -Math.sin(pose.theta);
      ctx.fillStyle = color;
      ctx.beginPath();
      ctx.moveTo(u + len * du, v + len * dv);
      ctx.lineTo(u - 0.5 * len * du + 0.5 * len * dv, v - 0.5 * len * dv - 0.5 * len * du);
      ctx.lineTo(u - 0.5 * len * du - 0.5 * len * dv, v - 0.5 * len * dv + 0.5 * len * du);
      ctx.closePath();
      if (filled) ctx.fill(); else ctx.stroke();
    }
    ctx.restore();
  }

  function drawMap() {
    const ctx = mapCanvas.getContext("2d");
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(staticLayer, 0, 0);
    ctx.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);
    if (executed) drawVehicle(ctx, executed.at(now), COLORS.executed, false);
    drawVehicle(ctx, planned.at(now), COLORS.footprint, true);
  }

  // ---- profiles ---------------------------------------------------------------------------------
  const profLayer = document.createElement("canvas");  // curves and axes; the cursor is drawn over it
  const prof = { w: 1, h: 1, left: 58, right: 10, top: 18, gap: 22, bottom: 26, panels: [] };

  function panelsSpec() {
    const p = [
      { title: "rod motors [rad/s]", limit: limits ? limits.rod_speed : 0, symmetric: true,
        curves: [{ key: "phi_dot", label: "rod (phi_dot)", color: COLORS.rod }] },
      { title: "sprocket motors [rad/s]", limit: limits ? limits.sprocket_speed : 0, symmetric: true,
        curves: [{ key: "psi_f_dot", label: "front (psi_f_dot)", color: COLORS.sprocketFront },
                 { key: "psi_r_dot", label: "rear (psi_r_dot)", color: COLORS.sprocketRear }] },
    ];
    if ("slip" in planned.cols) {
      p.push({ title: "slip speed |\u03c9| l_t/2 [m/s]", limit: limits.slip_speed, symmetric: false,
               curves: [{ key: "slip", label: "slip", color: COLORS.slip }] });
    }
    p.push({ title: "body twist [m/s, rad/s]", limit: 0, symmetric: true,
             curves: [{ key: "vx", label: "v_x", color: COLORS.vx }, { key: "vy", label: "v_y", color: COLORS.vy },
                      { key: "omega", label: "\u03c9", color: COLORS.omega }] });
    return p;
  }

  const tSpan = Math.max(t1 - t0, 1e-9);
  const profU = (t) => prof.left + (t - t0) / tSpan * (prof.w - prof.left - prof.right);
  const profT = (u) => t0 + (u - prof.left) / (prof.w - prof.left - prof.right) * tSpan;

  function layoutProfiles() {
    const spec = panelsSpec();
    const n = spec.length;
    const ph = Math.max(20, (prof.h - prof.top - prof.bottom - (n - 1) * prof.gap) / n);
    prof.panels = spec.map((p, i) => {
      let peak = p.limit;
      for (const tr of [planned, executed]) {
        if (!tr) continue;
        for (const c of p.curves) {
          const col = tr.cols[c.key];
          if (!col) continue;
          for (let k = 0; k < col.length; ++k) peak = Math.max(peak, Math.abs(col[k]));
        }
      }
      const reach = peak > 0 ? 1.15 * peak : 1;
      const top = prof.top + i * (ph + prof.gap);
      return Object.assign({}, p, { top: top, height: ph, peak: peak, yMin: p.symmetric ? -reach : 0, yMax: reach });
    });
  }
  const panelV = (p, y) => p.top + (p.yMax - y) / (p.yMax - p.yMin) * p.height;

  function drawProfilesStatic() {
    sizeCanvas(profLayer, prof.w, prof.h);
    const ctx = profLayer.getContext("2d");
    ctx.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);
    ctx.fillStyle = "#fff";
    ctx.fillRect(0, 0, prof.w, prof.h);
    ctx.font = "11px system-ui, sans-serif";
    const right = prof.w - prof.right;
    for (const p of prof.panels) {
      ctx.fillStyle = "#333";
      ctx.fillText(p.title, prof.left, p.top - 5);
      ctx.strokeStyle = "#bbb";
      ctx.lineWidth = 1;
      ctx.strokeRect(prof.left + 0.5, p.top + 0.5, right - prof.left - 1, p.height - 1);
      ctx.save();
      ctx.beginPath();
      ctx.rect(prof.left, p.top, right - prof.left, p.height);
      ctx.clip();
      const yTicks = [0];
      if (p.limit > 0) {
        ctx.strokeStyle = COLORS.limit;
        ctx.setLineDash([7, 4]);
        for (const y of p.symmetric ? [p.limit, -p.limit] : [p.limit]) {
          ctx.beginPath();
          ctx.moveTo(prof.left, Math.round(panelV(p, y)) + 0.5);
          ctx.lineTo(right, Math.round(panelV(p, y)) + 0.5);
          ctx.stroke();
          yTicks.push(y);
        }
        ctx.setLineDash([]);
      } else if (p.peak > 0) {  // no limit: the axis is labelled at the largest value
        yTicks.push(p.peak);
        if (p.symmetric) yTicks.push(-p.peak);
      }
      if (p.symmetric) {
        ctx.strokeStyle = "rgba(0,0,0,0.3)";
        ctx.beginPath();
        ctx.moveTo(prof.left, Math.round(panelV(p, 0)) + 0.5);
        ctx.lineTo(right, Math.round(panelV(p, 0)) + 0.5);
        ctx.stroke();
      }
      for (const [tr, dash, width] of [[planned, null, 2], [executed, [2, 3], 1.5]]) {
        if (!tr) continue;
        for (const c of p.curves) {
          const col = tr.cols[c.key];
          if (!col) continue;
          ctx.strokeStyle = c.color;
          ctx.lineWidth = width;
          ctx.setLineDash(dash || []);
          strokeEnvelope(ctx, tr.cols.t, col, p);
        }
      }
      ctx.restore();
      ctx.fillStyle = "#555";
      ctx.textAlign = "right";
      for (const y of yTicks) ctx.fillText(String(+y.toPrecision(3)), prof.left - 4, panelV(p, y) + 4);
      ctx.textAlign = "left";
    }
    // Time ticks under the last panel.
    const last = prof.panels[prof.panels.length - 1];
    const base = last.top + last.height;
    const step = niceStep(tSpan / 6);
    ctx.fillStyle = "#555";
    ctx.textAlign = "center";
    for (let t = Math.ceil(t0 / step) * step; t <= t1 + 1e-9; t += step) {
      ctx.fillText(String(+t.toPrecision(6)), profU(t), base + 14);
    }
    ctx.fillText("t [s]", right - 12, base + 24);
    ctx.textAlign = "left";
  }

  // A curve over time as a line through each pixel column's first, lowest, highest and last value:
  // the same picture as every sample, with a few points per column however long the trajectory.
  function strokeEnvelope(ctx, ts, ys, p) {
    ctx.beginPath();
    let column = null, first = 0, low = 0, high = 0, last = 0, started = false;
    const flush = () => {
      if (column === null) return;
      const u = column + 0.5;
      if (!started) { ctx.moveTo(u, panelV(p, first)); started = true; } else ctx.lineTo(u, panelV(p, first));
      if (panelV(p, low) - panelV(p, high) >= 1) {  // a column less than a pixel tall is its first point
        ctx.lineTo(u, panelV(p, low));
        ctx.lineTo(u, panelV(p, high));
        ctx.lineTo(u, panelV(p, last));
      }
    };
    for (let k = 0; k < ts.length; ++k) {
      const c = Math.floor(profU(ts[k])), y = ys[k];
      if (c !== column) {
        flush();
        column = c; first = low = high = last = y;
      } else {
        low = Math.min(low, y); high = Math.max(high, y); last = y;
      }
    }
    flush();
    ctx.stroke();
  }

  function niceStep(raw) {
    const p = Math.pow(10, Math.floor(Math.log10(raw)));
    for (const m of [1, 2, 5, 10]) if (m * p >= raw) return m * p;
    return 10 * p;
  }

  function drawProfiles() {
    const ctx = profCanvas.getContext("2d");
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(profLayer, 0, 0);
    ctx.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);
    const u = Math.round(profU(now)) + 0.5;
    const last = prof.panels[prof.panels.length - 1];
    ctx.strokeStyle = "rgba(0,0,0,0.75)";
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(u, prof.panels[0].top);
    ctx.lineTo(u, last.top + last.height);
    ctx.stroke();
    const s = planned.at(now);
    for (const p of prof.panels) {
      for (const c of p.curves) {
        if (!(c.key in s)) continue;
        ctx.fillStyle = c.color;
        ctx.beginPath();
        ctx.arc(profU(s.t), panelV(p, s[c.key]), 3.5, 0, 2 * Math.PI);
        ctx.fill();
      }
    }
  }

  // ---- read-outs ----------------------------------------------------------------------------------
  const ROWS = [
    { key: "x", label: "x [m]" }, { key: "y", label: "y [m]" },
    { key: "theta", label: "\u03b8 [rad]" }, { key: "speed", label: "speed [m/s]" },
    { key: "vx", label: "v_x [m/s]" }, { key: "vy", label: "v_y [m/s]" }, { key: "omega", label: "\u03c9 [rad/s]" },
    { key: "phi_dot", label: "rod \u03c6\u0307 [rad/s]", limit: "rod_speed" },
    { key: "psi_f_dot", label: "sprocket front [rad/s]", limit: "sprocket_speed" },
    { key: "psi_r_dot", label: "sprocket rear [rad/s]", limit: "sprocket_speed" },
    { key: "slip", label: "slip speed [m/s]", limit: "slip_speed" },
  ];
  const fmt = (v) => (v === undefined || v === null ? "" : v.toFixed(3));

  function isOver(row, v) {
    return limits && row.limit && Math.abs(v) > limits[row.limit] * (1 + 1e-6);
  }

  function updateReadout() {
    const p = planned.at(now), e = executed ? executed.at(now) : null;
    let html = "<tr><th></th><th>planned</th>" + (e ? "<th>executed</th>" : "") + (limits ? "<th>limit</th>" : "") + "</tr>";
    for (const row of ROWS) {
      if (!(row.key in p)) continue;
      const cell = (s) => {
        const v = s[row.key];
        return "<td" + (isOver(row, v) ? ' class="over"' : "") + ">" + fmt(v) + "</td>";
      };
      html += "<tr><th>" + row.label + "</th>" + cell(p) + (e ? cell(e) : "") +
              (limits ? "<td>" + (row.limit ? "\u00b1" + fmt(limits[row.limit]) : "") + "</td>" : "") + "</tr>";
    }
    if (e) html += "<tr><th>position error [m]</th><td></td><td>" + fmt(Math.hypot(e.x - p.x, e.y - p.y)) + "</td></tr>";
    readout.innerHTML = html;
    clock.textContent = "t = " + now.toFixed(3) + " s / " + t1.toFixed(3) + " s";
  }

  function tipText(title, s, e) {
    const lines = [title];
    const keys = ["speed", "vx", "vy", "omega", "phi_dot", "psi_f_dot", "psi_r_dot", "slip"];
    for (const k of keys) {
      if (!(k in s)) continue;
      const row = ROWS.find((r) => r.key === k);
      let line = row.label + ": " + fmt(s[k]);
      if (e) line += "  (executed " + fmt(e[k]) + ")";
      if (limits && row.limit) line += "  / " + fmt(limits[row.limit]);
      lines.push(line);
    }
    return lines.join("\n");
  }

  function showTip(text, clientX, clientY) {
    tip.textContent = text;
    tip.style.display = "block";
    const w = tip.offsetWidth, h = tip.offsetHeight;
    tip.style.left = Math.min(clientX + 14, window.innerWidth - w - 4) + "px";
    tip.style.top = Math.min(clientY + 14, window.innerHeight - h - 4) + "px";
  }
  const hideTip = () => { tip.style.display = "none"; };

  // ---- time -----------------------------------------------------------------------------------------
  function setTime(t) {
    now = Math.min(Math.max(Number(t), t0), t1);
    if (Number(slider.value) !== now) slider.value = String(now);
    drawMap();
    drawProfiles();
    updateReadout();
  }

  let playing = false, lastFrame = 0;
  function frame(ts) {
    if (!playing) return;
    const dt = lastFrame ? (ts - lastFrame) / 1000 : 0;
    lastFrame = ts;
    const next = now + dt * Number(rateSelect.value);
    setTime(next);
    if (next >= t1) { stop(); return; }
    requestAnimationFrame(frame);
  }
  function play() {
    if (now >= t1) setTime(t0);
    playing = true;
    lastFrame = 0;
    playButton.textContent = "Pause";
    requestAnimationFrame(frame);
  }
  function stop() {
    playing = false;
    playButton.textContent = "Play";
  }

  // ---- events -------------------------------------------------------------------------------------
  slider.addEventListener("input", () => setTime(slider.value));
  playButton.addEventListener("click", () => (playing ? stop() : play()));
  document.addEventListener("keydown", (ev) => {
    if (ev.target === rateSelect) return;
    if (ev.key === " ") { ev.preventDefault(); playing ? stop() : play(); }
    else if (ev.key === "ArrowRight" && ev.target !== slider) setTime(now + tSpan / 200);
    else if (ev.key === "ArrowLeft" && ev.target !== slider) setTime(now - tSpan / 200);
  });

  let drag = null;
  mapCanvas.addEventListener("mousedown", (ev) => { drag = { u: ev.offsetX, v: ev.offsetY }; hideTip(); });
  window.addEventListener("mouseup", () => { drag = null; });
  mapCanvas.addEventListener("mousemove", (ev) => {
    if (drag) {
      view.cx -= (ev.offsetX - drag.u) / view.scale;
      view.cy += (ev.offsetY - drag.v) / view.scale;
      drag = { u: ev.offsetX, v: ev.offsetY };
      drawStatic();
      drawMap();
      return;
    }
    hoverMap(ev);
  });
  mapCanvas.addEventListener("mouseleave", hideTip);
  mapCanvas.addEventListener("wheel", (ev) => {
    ev.preventDefault();
    const x = toX(ev.offsetX), y = toY(ev.offsetY);
    view.scale = Math.min(MAX_SCALE, Math.max(MIN_SCALE, view.scale * Math.exp(-ev.deltaY * 0.0015)));
    view.cx = x - (ev.offsetX - view.w / 2) / view.scale;
    view.cy = y + (ev.offsetY - view.h / 2) / view.scale;
    drawStatic();
    drawMap();
  }, { passive: false });
  mapCanvas.addEventListener("dblclick", () => { fitView(); drawStatic(); drawMap(); });

  // The nearest planned sample under the pointer, else the nearest station, else the position.
  function hoverMap(ev) {
    const u = ev.offsetX, v = ev.offsetY;
    let best = -1, bestD = HOVER_PX * HOVER_PX;
    for (let i = 0; i < planned.n; ++i) {
      const du = toU(planned.cols.x[i]) - u, dv = toV(planned.cols.y[i]) - v;
      const d = du * du + dv * dv;
      if (d < bestD) { bestD = d; best = i; }
    }
    if (best >= 0) {
      const s = planned.sample(best);
      showTip(tipText("planned at t = " + s.t.toFixed(3) + " s", s, executed ? executed.at(s.t) : null), ev.clientX, ev.clientY);
      return;
    }
    for (const st of data.stations) {
      const du = toU(st.x) - u, dv = toV(st.y) - v;
      if (du * du + dv * dv < HOVER_PX * HOVER_PX) {
        showTip("station " + st.name + "\n(" + fmt(st.x) + ", " + fmt(st.y) + ") m, " + fmt(st.theta) + " rad", ev.clientX, ev.clientY);
        return;
      }
    }
    showTip("(" + fmt(toX(u)) + ", " + fmt(toY(v)) + ") m", ev.clientX, ev.clientY);
  }

  let scrubbing = false;
  profCanvas.addEventListener("mousedown", (ev) => { scrubbing = true; setTime(profT(ev.offsetX)); });
  window.addEventListener("mouseup", () => { scrubbing = false; });
  profCanvas.addEventListener("mousemove", (ev) => {
    const t = Math.min(Math.max(profT(ev.offsetX), t0), t1);
    if (scrubbing) setTime(t);
    const s = planned.at(t);
    showTip(tipText("t = " + t.toFixed(3) + " s", s, executed ? executed.at(t) : null), ev.clientX, ev.clientY);
  });
  profCanvas.addEventListener("mouseleave", hideTip);

  function legend() {
    const items = [];
    if (path) items.push(["path", COLORS.path]);
    items.push(["planned", COLORS.planned]);
    if (executed) items.push(["executed (dotted in the plots)", COLORS.executed]);
    items.push([vehicle ? "footprint" : "vehicle (no --vehicle: no footprint, no limits)", COLORS.footprint]);
    if (data.stations.length) items.push(["stations", COLORS.station]);
    if (limits) items.push(["limits (dashed)", COLORS.limit]);
    $("legend").innerHTML = "";
    for (const [label, color] of items) {
      const span = document.createElement("span");
      const mark = document.createElement("i");
      mark.style.background = color;
      span.appendChild(mark);
      span.appendChild(document.createTextNode(label));
      $("legend").appendChild(span);
    }
  }

  let fitted = false;
  function resize() {
    view.dpr = window.devicePixelRatio || 1;
    view.w = mapCanvas.clientWidth;
    view.h = mapCanvas.clientHeight;
    prof.w = profCanvas.clientWidth;
    prof.h = profCanvas.clientHeight;
    sizeCanvas(mapCanvas, view.w, view.h);
    sizeCanvas(profCanvas, prof.w, prof.h);
    if (!fitted) { fitView(); fitted = true; }
    drawStatic();
    layoutProfiles();
    drawProfilesStatic();
    setTime(now);
  }

  window.holoplanView = {
    ready: false,
    loadMs: null,
    setTime: setTime,
    time: () => now,
    timeRange: () => [t0, t1],
    poseAt: (t, which) => {
      const tr = which === "executed" ? executed : planned;
      if (!tr) return null;
      const s = tr.at(t);
      return { x: s.x, y: s.y, theta: s.theta };
    },
    worldToClient: (x, y) => {
      const r = mapCanvas.getBoundingClientRect();
      return [r.left + toU(x), r.top + toV(y)];
    },
    colors: Object.assign({ footprintAlpha: FOOTPRINT_ALPHA }, COLORS),
  };

  legend();
  mapImage.onload = () => {
    window.addEventListener("resize", resize);
    resize();
    window.holoplanView.loadMs = performance.now();
    window.holoplanView.ready = true;
  };
  mapImage.src = data.map.png;
})();
