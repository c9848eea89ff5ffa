// The freeway page: a scenario editor with live planning, Box2D replay and a sweep browser,
// all through the JSON API of `freeway serve` (docs/serve.md). Nothing is fetched from
// anywhere else.
(function () {
  'use strict';
  const G = window.freewayGeometry;
  const $ = (id) => document.getElementById(id);
  const SVG = 'http://www.w3.org/2000/svg';

  const state = {
    scenario: null,      // the scenario document being edited (freeway/scenario@1)
    methods: [],         // GET /api/methods
    options: {},         // the form's values that differ from the declared defaults, and the method
    plan: null,          // the last plan answer
    planSeq: 0,          // plans drawn so far
    planPending: false,
    issues: [],          // the loader's issues of the current scenario: {pointer, reason}
    undo: [], redo: [],
    selected: null,      // {kind: 'obstacle', index} | {kind: 'robot'}
    tool: 'select',
    run: null,           // the last run answer
    runSeq: 0,
    replayT: 0,
    sweep: null,         // {name, records}
    sort: { key: null, dir: 1 },
  };
  window.freeway = { state };

  function message(text) { $('message').textContent = text || ''; }
  const fmt = (v, digits = 6) => (typeof v === 'number' && isFinite(v) ? v.toFixed(digits) : '-');

  async function api(method, path, body) {
    const init = { method, headers: {} };
    if (body !== undefined) {
      init.headers['Content-Type'] = 'application/json';
      init.body = JSON.stringify(body);
    }
    const res = await fetch(path, init);
    let data = null;
    try { data = await res.json(); } catch (e) { data = { error: 'not JSON: HTTP ' + res.status }; }
    return { status: res.status, data, timing: res.headers.get('Server-Timing') };
  }

  // ---------------------------------------------------------------------------------
  // The options form, from the planners' declared parameters (GET /api/methods)

  function method() {
    return state.options.method || (state.scenario && state.scenario.planner && state.scenario.planner.method) || 'cso';
  }

  function methodInfo() { return state.methods.find((m) => m.name === method()); }

  function buildForm() {
    const form = $('options-form');
    form.textContent = '';
    const pick = document.createElement('label');
    pick.textContent = 'method';
    const select = document.createElement('select');
    select.id = 'opt-method';
    for (const m of state.methods) {
      if (m.name === 'exec') continue;  // runs a program: not served
      const o = document.createElement('option');
      o.value = m.name; o.textContent = m.name; o.title = m.summary;
      select.appendChild(o);
    }
    select.value = method();
    select.onchange = () => { state.options = { method: select.value, geometry: true }; buildForm(); replan(); };
    pick.appendChild(select);
    form.appendChild(pick);
    const info = methodInfo();
    if (!info) return;
    for (const p of info.params) {
      if (p.name === 'command') continue;
      const label = document.createElement('label');
      label.title = p.doc + (p.unit ? ' (' + p.unit + ')' : '') + '; default ' + p.default_words;
      label.textContent = p.name;
      let input;
      const current = p.name in state.options ? state.options[p.name]
        : state.scenario && state.scenario.planner && p.name in state.scenario.planner ? state.scenario.planner[p.name]
          : p.default;
      if (p.kind === 'boolean') {
        input = document.createElement('input');
        input.type = 'checkbox';
        input.checked = !!current;
      } else if (p.kind === 'choice') {
        input = document.createElement('select');
        for (const c of p.choices) {
          const o = document.createElement('option');
          o.value = c; o.textContent = c;
          input.appendChild(o);
        }
        input.value = current === null || current === undefined ? p.choices[0] : current;
      } else {
        input = document.createElement('input');
        if (p.kind === 'number' || p.kind === 'integer') {
          input.type = 'number';
          input.step = p.kind === 'integer' ? '1' : 'any';
          if (p.min) input.min = p.min.value;
          if (p.max) input.max = p.max.value;
        }
        input.value = current === null || current === undefined ? '' : current;
        input.placeholder = p.default_words;
      }
      input.id = 'opt-' + p.name;
      input.dataset.name = p.name;
      input.onchange = () => {
        let v;
        if (p.kind === 'boolean') v = input.checked;
        else if (p.kind === 'number' || p.kind === 'integer') v = input.value === '' ? undefined : Number(input.value);
        else v = input.value === '' ? undefined : input.value;
        if (v === undefined) delete state.options[p.name]; else state.options[p.name] = v;
        replan();
      };
      label.appendChild(input);
      form.appendChild(label);
    }
  }

  /// The request's options: the method and what the form set.
  function requestOptions() {
    const info = methodInfo();
    const out = { method: method() };
    for (const [k, v] of Object.entries(state.options)) {
      if (k === 'method') continue;
      if (info && !info.params.some((p) => p.name === k)) continue;
      out[k] = v;
    }
    return out;
  }

  // ---------------------------------------------------------------------------------
  // Editing with undo and redo

  function commit(mutate) {
    state.undo.push(JSON.stringify(state.scenario));
    state.redo = [];
    mutate(state.scenario);
    changed();
  }

  function changed() {
    state.run = null;
    showRun();
    draw();
    boundsForm();
    replan();
  }

  function undo() {
    if (!state.undo.length) return;
    state.redo.push(JSON.stringify(state.scenario));
    state.scenario = JSON.parse(state.undo.pop());
    changed();
  }

  function redo() {
    if (!state.redo.length) return;
    state.undo.push(JSON.stringify(state.scenario));
    state.scenario = JSON.parse(state.redo.pop());
    changed();
  }

  function open(doc, keepHistory) {
    if (!keepHistory) { state.undo = []; state.redo = []; }
    state.scenario = doc;
    state.selected = null;
    state.options = { method: (doc.planner && doc.planner.method) || 'cso', geometry: true };
    buildForm();
    changed();
  }

  function emptyWorld() {
    return { format: 'freeway/scenario@1', name: 'new-world', bounds: [0, 0, 10, 6],
      robot: { polygon: [[-0.25, -0.2], [0.25, -0.2], [0.25, 0.2], [-0.25, 0.2]] },
      obstacles: [], start: [1, 3, 0], goal: [9, 3, 0] };
  }

  function boundsForm() {
    const b = state.scenario ? state.scenario.bounds : [0, 0, 0, 0];
    for (let i = 0; i < 4; i++) {
      const input = $('bound-' + i);
      input.value = b[i];
      input.onchange = () => commit((s) => { s.bounds[i] = Number(input.value); });
    }
  }

  // ---------------------------------------------------------------------------------
  // Planning after every edit: one request at a time, the latest state wins

  let planAgain = false;
  async function replan() {
    if (!state.scenario) return;
    if (state.planPending) { planAgain = true; return; }
    state.planPending = true;
    document.body.dataset.planState = 'planning';
    const sent = JSON.stringify(state.scenario);
    const r = await api('POST', '/api/plan', { scenario: state.scenario, options: requestOptions() });
    state.planPending = false;
    if (planAgain) { planAgain = false; replan(); return; }
    if (r.status === 200) {
      state.plan = r.data;
      state.issues = [];
      message(r.timing ? 'planned in ' + r.timing.replace(/^plan;dur=/, '').replace(/(\.\d).*/, '$1') + ' ms' : '');
    } else {
      state.plan = null;
      state.issues = r.data.issues ? r.data.issues.map((i) => ({ pointer: i.pointer.replace(/^\/scenario/, ''),
        reason: i.reason })) : [{ pointer: (r.data.pointer || ''), reason: r.data.error || 'HTTP ' + r.status }];
      message(r.data.error || '');
    }
    state.planSeq++;
    state.plannedScenario = sent;
    document.body.dataset.planState = 'ready';
    showPlan();
    draw();
  }

  function showPlan() {
    const p = state.plan;
    $('plan-status').textContent = p ? p.status + (p.message ? ': ' + p.message : '') : 'not planned';
    $('plan-length').textContent = p && typeof p.length === 'number' ? fmt(p.length) + ' m' : '-';
    $('plan-clearance').textContent = p && typeof p.min_clearance === 'number' ? fmt(p.min_clearance) + ' m' : '-';
    $('plan-routes').textContent = p && p.waypoints ? String(1 + (p.alternatives || []).length) : '-';
    const timed = p && Array.isArray(p.times) && p.times.length > 0;
    const untimed = p && p.waypoints ? 'untimed' : '-';
    $('plan-arrival').textContent = timed ? fmt(p.times[p.times.length - 1]) + ' s' : untimed;
    $('plan-waiting').textContent = timed ? fmt(waitingTime(p)) + ' s' : '-';
    $('plan-times').textContent = p && p.stats
      ? 'preprocess ' + fmt(p.stats.preprocess_ms, 1) + ' ms, query ' + fmt(p.stats.query_ms, 1) + ' ms' : '-';
    const list = $('issues');
    list.textContent = '';
    for (const i of state.issues) {
      const li = document.createElement('li');
      li.textContent = (i.pointer || '/') + ': ' + i.reason;
      list.appendChild(li);
    }
    clearancePlot();
  }

  /// A timed plan's time spent waiting: the time between repeated poses (plan.hpp's times).
  function waitingTime(p) {
    let w = 0;
    for (let i = 0; i + 1 < p.times.length && i + 1 < p.waypoints.length; i++) {
      const a = p.waypoints[i], b = p.waypoints[i + 1];
      if (a[0] === b[0] && a[1] === b[1] && (a[2] || 0) === (b[2] || 0)) w += p.times[i + 1] - p.times[i];
    }
    return w;
  }

  /// The clearance along the route: the planner's profile when it gives one (EP), else the
  /// robot's distance to the obstacles sampled along the route, for a timed plan with the
  /// moving obstacles where they are when the robot gets there.
  function clearanceProfile() {
    const p = state.plan;
    if (!p || !p.waypoints || p.waypoints.length < 2) return [];
    const s = state.scenario, robot = robotPolygon(s);
    const timed = Array.isArray(p.times) && p.times.length === p.waypoints.length;
    const moving = (s.obstacles || []).filter((o) => o.motion);
    if (p.clearance_profile && !(timed && moving.length)) return p.clearance_profile;
    const obstacles = (s.obstacles || []).filter((o) => !o.motion).map((o) => G.obstaclePolygon(o));
    const [x0, y0, x1, y1] = s.bounds;
    const out = [];
    let along = 0;
    const samples = 120;
    const lengths = [];
    for (let i = 0; i + 1 < p.waypoints.length; i++) {
      const a = p.waypoints[i], b = p.waypoints[i + 1];
      lengths.push(Math.hypot(b[0] - a[0], b[1] - a[1]));
    }
    const total = lengths.reduce((x, y) => x + y, 0) || 1;
    for (let k = 0; k <= samples; k++) {
      const target = (total * k) / samples;
      let i = 0; along = 0;
      while (i < lengths.length - 1 && along + lengths[i] < target) { along += lengths[i]; i++; }
      const f = lengths[i] > 0 ? Math.min(1, (target - along) / lengths[i]) : 0;
      const a = p.waypoints[i], b = p.waypoints[i + 1];
      const pose = [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), (a[2] || 0) + f * ((b[2] || 0) - (a[2] || 0))];
      const placed = G.placeRobot(robot, pose);
      let d = Infinity;
      for (const v of placed) d = Math.min(d, v[0] - x0, x1 - v[0], v[1] - y0, y1 - v[1]);
      for (const o of obstacles) d = Math.min(d, G.polygonDistance(placed, o));
      const t = timed ? p.times[i] + f * (p.times[i + 1] - p.times[i]) : 0;
      for (const o of moving) d = Math.min(d, G.polygonDistance(placed, G.obstaclePolygonAt(o, t)));
      out.push([target, Math.max(0, d)]);
    }
    return out;
  }

  function plot(svg, points, opts) {
    svg.textContent = '';
    const W = 300, H = 110, L = 34, B = 18, T = 8, R = 6;
    const add = (tag, attrs, text) => {
      const e = document.createElementNS(SVG, tag);
      for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
      if (text !== undefined) e.textContent = text;
      svg.appendChild(e);
      return e;
    };
    add('line', { x1: L, y1: H - B, x2: W - R, y2: H - B, class: 'plot-axis' });
    add('line', { x1: L, y1: T, x2: L, y2: H - B, class: 'plot-axis' });
    if (!points.length) { add('text', { x: L + 6, y: H / 2, class: 'plot-text' }, opts.empty); return; }
    const xs = points.map((p) => p[0]), ys = points.map((p) => p[1]);
    const xmax = Math.max(...xs) || 1, ymax = Math.max(...ys, 1e-9) * 1.1;
    const X = (x) => L + ((W - L - R) * x) / xmax, Y = (y) => H - B - ((H - B - T) * y) / ymax;
    add('polyline', { points: points.map((p) => X(p[0]) + ',' + Y(p[1])).join(' '), class: 'plot-line' });
    add('text', { x: 2, y: T + 8, class: 'plot-text' }, ymax.toFixed(2));
    add('text', { x: 2, y: H - B, class: 'plot-text' }, '0');
    add('text', { x: W - R, y: H - 4, class: 'plot-text', 'text-anchor': 'end' }, xmax.toFixed(1) + ' ' + opts.x);
    add('text', { x: L + 4, y: H - 4, class: 'plot-text' }, opts.y);
    for (const c of opts.marks || []) add('line', { x1: X(c), y1: T, x2: X(c), y2: H - B, class: 'plot-contact' });
    if (opts.cursor !== undefined) {
      add('line', { x1: X(opts.cursor), y1: T, x2: X(opts.cursor), y2: H - B, class: 'plot-cursor' });
    }
  }

  function clearancePlot() {
    plot($('clearance-plot'), clearanceProfile(), { x: 'm along the route', y: 'clearance (m)', empty: 'no route' });
  }

  // ---------------------------------------------------------------------------------
  // Drawing the world

  function robotPolygon(s) {
    return s.robot && s.robot.polygon ? s.robot.polygon : [[-0.05, -0.05], [0.05, -0.05], [0.05, 0.05], [-0.05, 0.05]];
  }

  const pts = (poly) => poly.map((p) => p[0] + ',' + p[1]).join(' ');

  function el(parent, tag, attrs) {
    const e = document.createElementNS(SVG, tag);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
    parent.appendChild(e);
    return e;
  }

  function problemAt(prefix) {
    return state.issues.some((i) => i.pointer === prefix || i.pointer.startsWith(prefix + '/'));
  }

  function draw() {
    const svg = $('world');
    svg.textContent = '';
    const s = state.scenario;
    if (!s || !Array.isArray(s.bounds) || s.bounds.length < 4) return;
    const [x0, y0, x1, y1] = s.bounds;
    const w = Math.max(x1 - x0, 1e-9), h = Math.max(y1 - y0, 1e-9), m = 0.04 * Math.max(w, h);
    svg.setAttribute('viewBox', [x0 - m, -(y1 + m), w + 2 * m, h + 2 * m].join(' '));
    const g = el(svg, 'g', { transform: 'scale(1,-1)', id: 'world-layers' });
    state.unit = Math.max(w, h) / 100;  // handle size, m
    el(g, 'rect', { x: x0, y: y0, width: w, height: h, class: 'bounds' + (problemAt('/bounds') ? ' problem' : '') });
    const t = state.run ? state.replayT : 0;
    const p = state.plan;
    if (p && p.geometry) {
      for (const poly of p.geometry.cso || []) el(g, 'polygon', { points: pts(poly), class: 'cso' });
      const roadmap = el(g, 'g', { id: 'roadmap' });
      for (const [a, b] of p.geometry.roadmap || []) {
        el(roadmap, 'line', { x1: a[0], y1: a[1], x2: b[0], y2: b[1], class: 'roadmap' });
      }
      for (const e of p.geometry.ep_graph || []) el(g, 'polyline', { points: pts(e.points), class: 'ep-edge' });
    }
    (s.obstacles || []).forEach((o, i) => {
      let poly;
      try { poly = G.obstaclePolygonAt(o, t); } catch (e) { return; }
      const sel = state.selected && state.selected.kind === 'obstacle' && state.selected.index === i;
      const shape = el(g, 'polygon', { points: pts(poly), 'data-index': i,
        class: 'obstacle' + (sel ? ' selected' : '') + (problemAt('/obstacles/' + i) ? ' problem' : '') });
      shape.addEventListener('pointerdown', (ev) => startDrag(ev, { kind: 'obstacle', index: i }));
      shape.addEventListener('dblclick', (ev) => insertVertex(ev, i));
    });
    if (p && p.waypoints && p.waypoints.length) {
      for (const alt of p.alternatives || []) el(g, 'polyline', { points: pts(alt), class: 'alternative' });
      el(g, 'polyline', { points: pts(p.waypoints), class: 'route', id: 'route' });
    }
    const robot = robotPolygon(s);
    for (const which of ['start', 'goal']) {
      const pose = s[which];
      if (!Array.isArray(pose)) continue;
      const body = el(g, 'polygon', { points: pts(G.placeRobot(robot, pose)), id: which + '-robot',
        class: 'robot ' + which + (problemAt('/' + which) ? ' problem' : '') });
      body.addEventListener('pointerdown', (ev) => startDrag(ev, { kind: which }));
      const r = state.unit;
      const reach = Math.max(robotRadius(robot) * 1.5, 4 * r), th = pose[2] || 0;
      el(g, 'line', { x1: pose[0], y1: pose[1], x2: pose[0] + reach * Math.cos(th), y2: pose[1] + reach * Math.sin(th),
        class: 'heading-line ' + which });
      const c = el(g, 'circle', { cx: pose[0], cy: pose[1], r: 1.2 * r, class: 'handle ' + which, id: which + '-handle' });
      c.addEventListener('pointerdown', (ev) => startDrag(ev, { kind: which }));
      const hd = el(g, 'circle', { cx: pose[0] + reach * Math.cos(th), cy: pose[1] + reach * Math.sin(th), r: r,
        class: 'handle heading', id: which + '-heading' });
      hd.addEventListener('pointerdown', (ev) => startDrag(ev, { kind: which + '-heading' }));
    }
    drawSelection(g, robot);
    drawRun(g, robot);
  }

  function robotRadius(robot) { return Math.max(...robot.map((v) => Math.hypot(v[0], v[1]))); }

  function drawSelection(g, robot) {
    const sel = state.selected, s = state.scenario;
    if (!sel) return;
    let verts = [];
    if (sel.kind === 'obstacle' && s.obstacles[sel.index]) verts = G.obstaclePolygon(s.obstacles[sel.index]);
    if (sel.kind === 'robot') {
      verts = G.placeRobot(robot, s.start);
      el(g, 'polygon', { points: pts(verts), class: 'robot' + (problemAt('/robot') ? ' problem' : '') });
    }
    verts.forEach((v, k) => {
      const h = el(g, 'circle', { cx: v[0], cy: v[1], r: state.unit, class: 'handle vertex', 'data-vertex': k });
      h.addEventListener('pointerdown', (ev) => startDrag(ev, { kind: sel.kind + '-vertex', index: sel.index, vertex: k }));
      h.addEventListener('dblclick', (ev) => { ev.stopPropagation(); deleteVertex(sel, k); });
    });
  }

  function drawRun(g, robot) {
    const run = state.run;
    if (!run || !run.trajectory) return;
    const rows = run.trajectory.rows, t = state.replayT;
    const upto = rows.filter((r) => r[0] <= t);
    if (upto.length) el(g, 'polyline', { points: upto.map((r) => r[1] + ',' + r[2]).join(' '), class: 'trail' });
    const now = upto.length ? upto[upto.length - 1] : rows[0];
    el(g, 'polygon', { points: pts(G.placeRobot(robot, [now[1], now[2], now[3]])), class: 'robot', id: 'replay-robot' });
    for (const c of contactTimes(rows).filter((c) => c.t <= t)) {
      el(g, 'circle', { cx: c.x, cy: c.y, r: state.unit * 1.2, class: 'contact' });
    }
  }

  /// The steps at which the robot starts touching something.
  function contactTimes(rows) {
    const out = [];
    for (let i = 0; i < rows.length; i++) {
      if (rows[i][5] > 0 && (i === 0 || rows[i - 1][5] === 0)) out.push({ t: rows[i][0], x: rows[i][1], y: rows[i][2] });
    }
    return out;
  }

  // ---------------------------------------------------------------------------------
  // Dragging

  function worldPoint(ev) {
    const svg = $('world');
    const layers = $('world-layers');
    const pt = svg.createSVGPoint();
    pt.x = ev.clientX; pt.y = ev.clientY;
    const q = pt.matrixTransform(layers.getScreenCTM().inverse());
    return [q.x, q.y];
  }

  let drag = null;
  function startDrag(ev, target) {
    if (state.tool !== 'select') return;
    ev.preventDefault();
    ev.stopPropagation();
    if (target.kind === 'obstacle') state.selected = { kind: 'obstacle', index: target.index };
    drag = { target, from: worldPoint(ev), before: JSON.stringify(state.scenario), moved: false };
    draw();
  }

  function asPolygon(o) {
    if (o.rect) { o.polygon = G.obstaclePolygon(o); delete o.rect; }
    return o.polygon;
  }

  const round = (v) => Math.round(v * 1e4) / 1e4;

  function dragTo(ev) {
    if (!drag) return;
    const p = worldPoint(ev), s = state.scenario, t = drag.target;
    const dx = p[0] - drag.from[0], dy = p[1] - drag.from[1];
    drag.from = p;
    drag.moved = true;
    if (t.kind === 'start' || t.kind === 'goal') {
      s[t.kind][0] = round(s[t.kind][0] + dx); s[t.kind][1] = round(s[t.kind][1] + dy);
    } else if (t.kind === 'start-heading' || t.kind === 'goal-heading') {
      const pose = s[t.kind.replace('-heading', '')];
      while (pose.length < 3) pose.push(0);
      pose[2] = round(Math.atan2(p[1] - pose[1], p[0] - pose[0]));
    } else if (t.kind === 'obstacle') {
      const o = s.obstacles[t.index];
      if (o.rect) { o.rect[0] = round(o.rect[0] + dx); o.rect[1] = round(o.rect[1] + dy); }
      else o.polygon = o.polygon.map((v) => [round(v[0] + dx), round(v[1] + dy)]);
    } else if (t.kind === 'obstacle-vertex') {
      const poly = asPolygon(s.obstacles[t.index]);
      poly[t.vertex] = [round(p[0]), round(p[1])];
    } else if (t.kind === 'robot-vertex') {
      const [sx, sy, th] = [s.start[0], s.start[1], s.start[2] || 0];
      const rx = p[0] - sx, ry = p[1] - sy, c = Math.cos(-th), sn = Math.sin(-th);
      s.robot.polygon[t.vertex] = [round(c * rx - sn * ry), round(sn * rx + c * ry)];
    }
    draw();
    if (!state.planPending) replan();
  }

  function endDrag() {
    if (!drag) return;
    const d = drag;
    drag = null;
    if (!d.moved) return;
    state.undo.push(d.before);
    state.redo = [];
    changed();
  }

  function deleteVertex(sel, k) {
    if (sel.kind === 'obstacle') {
      const o = state.scenario.obstacles[sel.index];
      if (G.obstaclePolygon(o).length <= 3) { message('a polygon keeps at least 3 vertices'); return; }
      commit(() => { asPolygon(o).splice(k, 1); });
    } else if (sel.kind === 'robot' && state.scenario.robot.polygon.length > 3) {
      commit((s) => { s.robot.polygon.splice(k, 1); });
    }
  }

  function insertVertex(ev, i) {
    ev.stopPropagation();
    const p = worldPoint(ev), o = state.scenario.obstacles[i], poly = G.obstaclePolygon(o);
    let best = 0, bestD = Infinity;
    for (let k = 0; k < poly.length; k++) {
      const d = G.segmentPointDistance(poly[k], poly[(k + 1) % poly.length], p);
      if (d < bestD) { bestD = d; best = k; }
    }
    state.selected = { kind: 'obstacle', index: i };
    commit(() => { asPolygon(o).splice(best + 1, 0, [round(p[0]), round(p[1])]); });
  }

  // Add obstacle: drag a rectangle on the world.
  let drawing = null;
  function worldDown(ev) {
    if (state.tool === 'add') {
      ev.preventDefault();
      drawing = { from: worldPoint(ev) };
      return;
    }
    if (state.selected) { state.selected = null; draw(); }
  }

  function worldMove(ev) {
    if (drawing) {
      const p = worldPoint(ev);
      drawing.to = p;
      draw();
      const [a, b] = [drawing.from, p];
      el($('world-layers'), 'rect', { x: Math.min(a[0], b[0]), y: Math.min(a[1], b[1]), width: Math.abs(a[0] - b[0]),
        height: Math.abs(a[1] - b[1]), class: 'drawing' });
      return;
    }
    dragTo(ev);
  }

  function worldUp() {
    if (drawing) {
      const d = drawing;
      drawing = null;
      if (!d.to) { draw(); return; }
      const x0 = round(Math.min(d.from[0], d.to[0])), x1 = round(Math.max(d.from[0], d.to[0]));
      const y0 = round(Math.min(d.from[1], d.to[1])), y1 = round(Math.max(d.from[1], d.to[1]));
      if (x1 - x0 < 1e-3 || y1 - y0 < 1e-3) { draw(); return; }
      const names = new Set((state.scenario.obstacles || []).map((o) => o.name));
      let n = (state.scenario.obstacles || []).length;
      while (names.has('obstacle-' + n)) n++;
      commit((s) => {
        s.obstacles = s.obstacles || [];
        s.obstacles.push({ name: 'obstacle-' + n, polygon: [[x0, y0], [x1, y0], [x1, y1], [x0, y1]] });
        state.selected = { kind: 'obstacle', index: s.obstacles.length - 1 };
      });
      setTool('select');
      return;
    }
    endDrag();
  }

  function deleteSelected() {
    const sel = state.selected;
    if (!sel || sel.kind !== 'obstacle') return;
    state.selected = null;
    commit((s) => { s.obstacles.splice(sel.index, 1); });
  }

  function setTool(tool) {
    state.tool = tool;
    for (const b of document.querySelectorAll('.tool')) b.classList.toggle('active', b.dataset.tool === tool);
  }

  // ---------------------------------------------------------------------------------
  // Running in Box2D and replaying

  async function runBox2d() {
    if (!state.scenario) return;
    $('run-verdict').textContent = 'running...';
    document.body.dataset.runState = 'running';
    const r = await api('POST', '/api/run', { scenario: state.scenario, options: requestOptions() });
    state.runSeq++;
    if (r.status !== 200) {
      state.run = null;
      $('run-verdict').textContent = 'error';
      $('run-reasons').textContent = r.data.error || 'HTTP ' + r.status;
      document.body.dataset.runState = 'ready';
      return;
    }
    state.run = r.data;
    state.replayT = 0;
    showRun();
    document.body.dataset.runState = 'ready';
    draw();
  }

  function duration() {
    const rows = state.run && state.run.trajectory ? state.run.trajectory.rows : [];
    return rows.length ? rows[rows.length - 1][0] : 0;
  }

  function showRun() {
    const run = state.run;
    $('replay').hidden = !(run && run.trajectory);
    const v = $('run-verdict');
    v.textContent = run ? run.verdict : '-';
    v.className = run ? 'verdict-' + run.verdict : '';
    $('run-reasons').textContent = run ? (run.reasons.join('; ') || 'none') : '-';
    $('run-contacts').textContent = run && run.sim ? String(run.sim.contacts) : '-';
    const links = $('run-links');
    links.textContent = '';
    if (run) {
      const json = { ...run };
      delete json.trajectory; delete json.pictures;
      const a = document.createElement('a');
      a.href = URL.createObjectURL(new Blob([JSON.stringify(json, null, 2) + '\n'], { type: 'application/json' }));
      a.download = (state.scenario.name || 'run') + '.run.json';
      a.textContent = 'run JSON';
      a.id = 'run-json-link';
      links.appendChild(a);
      if (run.pictures) {
        for (const [what, href] of [['still', run.pictures.still], ['mp4', run.pictures.video]]) {
          links.appendChild(document.createTextNode(' · '));
          const l = document.createElement('a');
          l.href = href; l.textContent = what; l.target = '_blank';
          links.appendChild(l);
        }
      }
    }
    $('replay-time').max = String(duration());
    $('replay-time').value = String(state.replayT);
    timeline();
  }

  function timeline() {
    const rows = state.run && state.run.trajectory ? state.run.trajectory.rows : [];
    plot($('timeline'), rows.filter((r, i) => i % Math.max(1, Math.floor(rows.length / 400)) === 0).map((r) => [r[0], r[4]]),
      { x: 's', y: 'clearance (m)' + (state.run ? ' - ' + state.run.verdict : ''), empty: 'not run',
        marks: contactTimes(rows).map((c) => c.t), cursor: rows.length ? state.replayT : undefined });
  }

  function seek(t) {
    state.replayT = Math.max(0, Math.min(duration(), t));
    $('replay-time').value = String(state.replayT);
    $('replay-clock').textContent = state.replayT.toFixed(2) + ' s';
    timeline();
    draw();
  }

  let playing = null;
  function play() {
    if (playing) { cancelAnimationFrame(playing); playing = null; $('play').textContent = 'Play'; return; }
    if (state.replayT >= duration()) seek(0);
    $('play').textContent = 'Pause';
    let last = performance.now();
    const step = (now) => {
      seek(state.replayT + (now - last) / 1000);
      last = now;
      if (state.replayT >= duration()) { playing = null; $('play').textContent = 'Play'; return; }
      playing = requestAnimationFrame(step);
    };
    playing = requestAnimationFrame(step);
  }

  // ---------------------------------------------------------------------------------
  // The sweep browser

  function sweepRow(r) {
    const plan = r.plan || {}, sim = r.sim || {}, t = r.timings || {};
    return { id: r.id, scenario: r.scenario, planner: r.planner, family: r.family, verdict: r.verdict,
      length: typeof plan.length === 'number' ? plan.length : null,
      clearance: typeof sim.min_clearance === 'number' ? sim.min_clearance : null,
      plan_ms: t.plan_ms, sim_ms: t.sim_ms };
  }

  async function openSweep(name) {
    if (!name) return;
    const r = await api('GET', '/api/sweeps/' + encodeURIComponent(name) + '/results');
    if (r.status !== 200) { message(r.data.error); return; }
    state.sweep = { name, rows: r.data.records.map(sweepRow) };
    $('sweep-report').src = '/sweeps/' + encodeURIComponent(name) + '/report.html';
    sweepTable();
  }

  function sweepTable() {
    const body = document.querySelector('#sweep-table tbody');
    body.textContent = '';
    if (!state.sweep) return;
    const words = $('sweep-filter').value.toLowerCase().split(/\s+/).filter(Boolean);
    let rows = state.sweep.rows.filter((r) => words.every((w) =>
      [r.scenario, r.planner, r.family, r.verdict].some((f) => String(f).toLowerCase().includes(w))));
    const { key, dir } = state.sort;
    if (key) {
      rows = rows.slice().sort((a, b) => {
        const x = a[key], y = b[key];
        if (x === y) return 0;
        if (x === null || x === undefined) return 1;
        if (y === null || y === undefined) return -1;
        return (x < y ? -1 : 1) * dir;
      });
    }
    for (const h of document.querySelectorAll('#sweep-table th')) {
      h.classList.toggle('sorted-asc', h.dataset.key === key && dir > 0);
      h.classList.toggle('sorted-desc', h.dataset.key === key && dir < 0);
    }
    for (const r of rows) {
      const tr = document.createElement('tr');
      tr.dataset.id = r.id;
      for (const k of ['scenario', 'planner', 'family', 'verdict', 'length', 'clearance', 'plan_ms', 'sim_ms']) {
        const td = document.createElement('td');
        const v = r[k];
        td.textContent = typeof v === 'number' ? (k.endsWith('_ms') ? v.toFixed(1) : v.toFixed(4)) : v === null || v === undefined ? '-' : v;
        if (k === 'verdict') td.className = 'verdict-' + v;
        tr.appendChild(td);
      }
      tr.onclick = () => openSweepRun(r.id);
      body.appendChild(tr);
    }
    $('sweep-count').textContent = rows.length + ' of ' + state.sweep.rows.length + ' runs';
  }

  async function openSweepRun(id) {
    const r = await api('GET', '/api/sweeps/' + encodeURIComponent(state.sweep.name) + '/runs/' + id);
    if (r.status !== 200 || !r.data.scenario) { message(r.data.error || r.data.scenario_error); return; }
    showTab('editor');
    open(r.data.scenario);
    const rec = r.data.record;
    state.options = Object.assign({ method: rec.method, geometry: true }, rec.options || {});
    buildForm();
    // The recorded plan and run, until the next edit re-plans.
    await new Promise((resolve) => { const wait = () => (state.planPending ? setTimeout(wait, 20) : resolve()); wait(); });
    if (rec.plan) { state.plan = rec.plan; showPlan(); }
    state.run = { verdict: rec.verdict, reasons: rec.reasons || [], sim: rec.sim, plan: rec.plan };
    showRun();
    draw();
    message('sweep ' + state.sweep.name + ', run ' + id + ' (recorded)');
  }

  function showTab(tab) {
    $('view-editor').hidden = tab !== 'editor';
    $('view-sweeps').hidden = tab !== 'sweeps';
    for (const b of document.querySelectorAll('.tab')) b.classList.toggle('active', b.dataset.tab === tab);
  }

  // ---------------------------------------------------------------------------------
  // Start

  async function loadScenario(id) {
    const r = await api('GET', '/api/scenarios/' + id);
    if (r.status !== 200 || !r.data.scenario) { message(r.data.error || 'cannot open ' + id); return; }
    open(r.data.scenario);
    if (r.data.issues.length) message(r.data.issues.length + ' problems in ' + r.data.source);
  }

  async function start() {
    const [methods, list] = await Promise.all([api('GET', '/api/methods'), api('GET', '/api/scenarios')]);
    state.methods = methods.data.planners;
    const select = $('scenario-select');
    for (const s of list.data.scenarios) {
      const o = document.createElement('option');
      o.value = s.id; o.textContent = s.source === 'bundled' ? s.name : s.name + ' (' + s.source + ')';
      o.title = s.description;
      select.appendChild(o);
    }
    select.onchange = () => loadScenario(select.value);
    const sweeps = $('sweep-select');
    for (const s of list.data.sweeps) {
      const o = document.createElement('option');
      o.value = s.name; o.textContent = s.name;
      sweeps.appendChild(o);
    }
    sweeps.onchange = () => openSweep(sweeps.value);
    $('sweep-filter').oninput = sweepTable;
    for (const th of document.querySelectorAll('#sweep-table th')) {
      th.onclick = () => {
        state.sort = { key: th.dataset.key, dir: state.sort.key === th.dataset.key ? -state.sort.dir : 1 };
        sweepTable();
      };
    }
    for (const b of document.querySelectorAll('.tab')) {
      b.onclick = () => { showTab(b.dataset.tab); if (b.dataset.tab === 'sweeps' && !state.sweep) openSweep(sweeps.value); };
    }
    for (const b of document.querySelectorAll('.tool')) b.onclick = () => setTool(b.dataset.tool);
    $('new-world').onclick = () => open(emptyWorld());
    $('open-file').onchange = async (ev) => {
      const f = ev.target.files[0];
      if (!f) return;
      try { open(JSON.parse(await f.text())); } catch (e) { message(f.name + ': ' + e.message); }
    };
    $('download-scenario').onclick = (ev) => {
      ev.currentTarget.href = URL.createObjectURL(new Blob([JSON.stringify(state.scenario, null, 2) + '\n'],
        { type: 'application/json' }));
      ev.currentTarget.download = (state.scenario.name || 'scenario') + '.json';
    };
    $('undo').onclick = undo;
    $('redo').onclick = redo;
    $('delete-selected').onclick = deleteSelected;
    $('edit-robot').onclick = () => {
      if (!state.scenario.robot) state.scenario.robot = { polygon: robotPolygon(state.scenario) };
      state.selected = { kind: 'robot' };
      draw();
    };
    $('run-button').onclick = runBox2d;
    $('play').onclick = play;
    $('replay-time').oninput = (ev) => seek(Number(ev.target.value));
    const world = $('world');
    world.addEventListener('pointerdown', worldDown);
    window.addEventListener('pointermove', worldMove);
    window.addEventListener('pointerup', worldUp);
    window.addEventListener('keydown', (ev) => {
      if (ev.target.tagName === 'INPUT' || ev.target.tagName === 'SELECT') return;
      if ((ev.ctrlKey || ev.metaKey) && ev.key === 'z') { ev.preventDefault(); undo(); }
      if ((ev.ctrlKey || ev.metaKey) && ev.key === 'y') { ev.preventDefault(); redo(); }
      if (ev.key === 'Delete' || ev.key === 'Backspace') deleteSelected();
    });
    window.addEventListener('resize', draw);
    if (list.data.scenarios.length) {
      const first = list.data.scenarios.find((s) => s.source !== 'bundled') || list.data.scenarios[0];
      select.value = first.id;
      await loadScenario(first.id);
    } else {
      open(emptyWorld());
    }
    document.body.dataset.ready = 'true';
  }

  start().catch((e) => message('cannot start: ' + e.message));
})();
