// The page of `freeway serve` in Debian's headless chromium, driven by playwright-core:
// open a bundled scenario, drag the goal and check the length shown against `freeway plan`
// on the edited scenario, add an obstacle across the route and see the route change, run
// Box2D and check the verdict against `freeway run`, open the sweep folder and sort its
// runs by clearance, open a run of it; open the bundled sliding door, check its plan's
// arrival time against `freeway plan` and see the replay draw the door closed at 1 s and
// open at 8 s. A screenshot of each step goes to ARTIFACTS_DIR.
//
// Usage: run test_page.mjs FREEWAY SWEEP_DIR ARTIFACTS_DIR SCENARIO_DIR
import { spawn, execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { createInterface } from 'node:readline';
import assert from 'node:assert/strict';
import { chromium } from 'playwright-core';

const [freeway, sweepDir, artifacts, scenarioDir] = process.argv.slice(2);
rmSync(artifacts, { recursive: true, force: true });
mkdirSync(artifacts, { recursive: true });
let step = 0;
const t0 = Date.now();
function log(text) { console.log(`[${((Date.now() - t0) / 1000).toFixed(1)} s] ${text}`); }

function startServer() {
  const proc = spawn(freeway, ['serve', '--port', '0', sweepDir], { stdio: ['ignore', 'pipe', 'inherit'] });
  return new Promise((resolve, reject) => {
    const lines = createInterface({ input: proc.stdout });
    lines.once('line', (line) => {
      const m = line.match(/^freeway serve: (http:\/\/\S+)$/);
      if (m) resolve({ proc, url: m[1] }); else reject(new Error('freeway serve said: ' + line));
    });
    proc.once('exit', (code) => reject(new Error('freeway serve exited ' + code)));
  });
}

/// `freeway ARGS...` -> stdout (exit 1, a negative outcome, is an answer too).
function cli(...args) {
  try {
    return execFileSync(freeway, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
  } catch (e) {
    if (e.status === 1) return e.stdout;
    throw e;
  }
}

const { proc, url } = await startServer();
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync'],
});
let failed = false;
try {
  const page = await browser.newPage({ viewport: { width: 1400, height: 860 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  const shot = async (name) => {
    const file = join(artifacts, `${String(++step).padStart(2, '0')}-${name}.png`);
    await page.screenshot({ path: file });
    log('screenshot ' + file);
  };
  const state = (expr) => page.evaluate(expr);
  // The plan drawn is the plan of the scenario as it is now.
  const settled = () => page.waitForFunction(() => {
    const s = window.freeway.state;
    return !s.planPending && s.plannedScenario === JSON.stringify(s.scenario) &&
      document.body.dataset.planState === 'ready';
  }, null, { timeout: 30000 });
  const toScreen = (p) => page.evaluate(([x, y]) => {
    const layers = document.getElementById('world-layers');
    const pt = document.getElementById('world').createSVGPoint();
    pt.x = x; pt.y = y;
    const q = pt.matrixTransform(layers.getScreenCTM());
    return [q.x, q.y];
  }, p);
  const dragWorld = async (from, to) => {
    const [a, b] = [await toScreen(from), await toScreen(to)];
    await page.mouse.move(a[0], a[1]);
    await page.mouse.down();
    for (let i = 1; i <= 8; i++) await page.mouse.move(a[0] + ((b[0] - a[0]) * i) / 8, a[1] + ((b[1] - a[1]) * i) / 8);
    await page.mouse.up();
  };
  const edited = async (name) => {
    const file = join(artifacts, name);
    writeFileSync(file, await state(() => JSON.stringify(window.freeway.state.scenario, null, 2)));
    return file;
  };

  // 1. The page, and a bundled scenario.
  await page.goto(url);
  await page.waitForSelector('body[data-ready="true"]');
  await page.selectOption('#scenario-select', 'bundled/open-space');
  await page.waitForFunction(() => window.freeway.state.scenario && window.freeway.state.scenario.name === 'open-space');
  await settled();
  // The options form comes from GET /api/methods: every declared parameter of cso.
  const methods = await (await fetch(url + 'api/methods')).json();
  const cso = methods.planners.find((p) => p.name === 'cso');
  for (const p of cso.params) assert.ok(await page.$('#opt-' + p.name), 'no form field for ' + p.name);
  await page.fill('#opt-margin', '0.05');
  await page.dispatchEvent('#opt-margin', 'change');
  await settled();
  assert.equal(await page.textContent('#plan-status'), 'found');
  await shot('open-space');

  // 2. Drag the goal; the length shown is freeway plan's on the edited scenario.
  const goal = await state(() => window.freeway.state.scenario.goal.slice());
  await dragWorld(goal, [8.5, 7.5]);
  await settled();
  const moved = await state(() => window.freeway.state.scenario.goal);
  assert.ok(Math.hypot(moved[0] - 8.5, moved[1] - 7.5) < 0.05, 'goal dragged to ' + moved);
  const afterDrag = await edited('goal-dragged.json');
  const cliPlan = JSON.parse(cli('plan', afterDrag, '--margin', '0.05', '--geometry'));
  const shown = await page.textContent('#plan-length');
  log(`length shown ${shown}, freeway plan ${cliPlan.length}`);
  assert.equal(shown, cliPlan.length.toFixed(6) + ' m');
  await shot('goal-dragged');

  // 3. An obstacle across the route: the route changes and goes round it.
  const routeBefore = await state(() => JSON.stringify(window.freeway.state.plan.waypoints));
  const lengthBefore = cliPlan.length;
  await page.click('#tool-add');
  await dragWorld([3.4, 4.6], [5.6, 5.2]);
  await settled();
  assert.equal(await state(() => window.freeway.state.scenario.obstacles.length), 1);
  assert.equal(await page.textContent('#plan-status'), 'found');
  const routeAfter = await state(() => JSON.stringify(window.freeway.state.plan.waypoints));
  assert.notEqual(routeAfter, routeBefore, 'the route did not change');
  assert.ok(JSON.parse(routeAfter).length > 2, 'the route goes round the obstacle');
  const withObstacle = await edited('obstacle-added.json');
  const cliPlan2 = JSON.parse(cli('plan', withObstacle, '--margin', '0.05', '--geometry'));
  assert.equal(await page.textContent('#plan-length'), cliPlan2.length.toFixed(6) + ' m');
  assert.ok(cliPlan2.length > lengthBefore);
  await shot('obstacle-added');

  // 4. Undo removes the obstacle, redo brings it back.
  await page.click('#undo');
  await settled();
  assert.equal(await state(() => window.freeway.state.scenario.obstacles.length), 0);
  await page.click('#redo');
  await settled();
  assert.equal(await state(() => window.freeway.state.scenario.obstacles.length), 1);

  // 5. Run in Box2D: the verdict is freeway run's; replay to the end.
  const runs = await state(() => window.freeway.state.runSeq);
  await page.click('#run-button');
  await page.waitForFunction((n) => window.freeway.state.runSeq > n && document.body.dataset.runState === 'ready',
    runs, { timeout: 60000 });
  const verdict = await page.textContent('#run-verdict');
  const cliRun = JSON.parse(cli('run', withObstacle, '--margin', '0.05', '--geometry'));
  log(`verdict shown ${verdict}, freeway run ${cliRun.verdict}`);
  assert.equal(verdict, cliRun.verdict);
  const end = await page.getAttribute('#replay-time', 'max');
  await page.fill('#replay-time', String(Number(end) / 2));
  await page.dispatchEvent('#replay-time', 'input');
  await shot('run-halfway');
  await page.fill('#replay-time', end);
  await page.dispatchEvent('#replay-time', 'input');
  assert.ok(await page.$('#replay-robot'));
  await shot('run-end');

  // 6. The sweep folder: its runs, sorted by clearance both ways, filtered.
  await page.click('#tab-sweeps');
  await page.waitForSelector('#sweep-table tbody tr');
  const records = readFileSync(join(sweepDir, 'results.jsonl'), 'utf8').split('\n').filter(Boolean).length;
  assert.equal((await page.$$('#sweep-table tbody tr')).length, records);
  const clearances = () => page.$$eval('#sweep-table tbody tr td:nth-child(6)',
    (cells) => cells.map((c) => (c.textContent === '-' ? null : Number(c.textContent))));
  await page.click('#sweep-table th[data-key="clearance"]');
  let values = await clearances();
  const known = values.filter((v) => v !== null);
  assert.deepEqual(known, known.slice().sort((a, b) => a - b), 'not sorted by clearance, ascending');
  assert.deepEqual(values.slice(known.length), values.filter((v) => v === null), 'runs without one come last');
  assert.ok(known.length >= 4);
  await shot('sweep-by-clearance');
  await page.click('#sweep-table th[data-key="clearance"]');
  values = (await clearances()).filter((v) => v !== null);
  assert.deepEqual(values, values.slice().sort((a, b) => b - a), 'not sorted by clearance, descending');
  await page.fill('#sweep-filter', 'grid');
  const planners = await page.$$eval('#sweep-table tbody tr td:nth-child(2)', (c) => c.map((x) => x.textContent));
  assert.ok(planners.length > 0 && planners.every((p) => p.includes('grid')), planners.join());
  await page.fill('#sweep-filter', '');

  // 7. A run of the sweep opens in the viewer with its scenario, plan and verdict.
  await page.click('#sweep-table tbody tr:first-child');
  await page.waitForFunction(() => !document.getElementById('view-editor').hidden &&
    window.freeway.state.run && window.freeway.state.run.verdict);
  const first = await state(() => window.freeway.state.scenario.name);
  assert.ok(first.length > 0);
  assert.ok(['pass', 'fail'].includes(await page.textContent('#run-verdict')));
  await shot('sweep-run-opened');

  // 8. A bundled scenario with its roadmap, run and replayed halfway (the README's picture).
  await page.selectOption('#scenario-select', 'bundled/bug-trap');
  await page.waitForFunction(() => window.freeway.state.scenario.name === 'bug-trap');
  await settled();
  await page.fill('#opt-margin', '0.05');
  await page.dispatchEvent('#opt-margin', 'change');
  await settled();
  const runs2 = await state(() => window.freeway.state.runSeq);
  await page.click('#run-button');
  await page.waitForFunction((n) => window.freeway.state.runSeq > n && document.body.dataset.runState === 'ready',
    runs2, { timeout: 60000 });
  const end2 = await page.getAttribute('#replay-time', 'max');
  await page.fill('#replay-time', String(Number(end2) * 0.6));
  await page.dispatchEvent('#replay-time', 'input');
  await shot('bug-trap-run');

  // 9. A bundled moving scenario: the plan is timed (its arrival and waiting are freeway
  // plan's), and the replay draws the door where it is at the replay's time.
  const door = JSON.parse(readFileSync(join(scenarioDir, 'moving', 'sliding-door.json'), 'utf8')).obstacles[0];
  assert.deepEqual(door.rect, [5, 0, 0.4, 4]);
  await page.selectOption('#scenario-select', 'bundled/sliding-door');
  await page.waitForFunction(() => window.freeway.state.scenario.name === 'sliding-door');
  await settled();
  const doorPlan = JSON.parse(cli('plan', join(scenarioDir, 'moving', 'sliding-door.json')));
  assert.equal(doorPlan.status, 'found');
  const arrival = doorPlan.times[doorPlan.times.length - 1];
  let waiting = 0;
  for (let i = 0; i + 1 < doorPlan.times.length; i++) {
    const [a, b] = [doorPlan.waypoints[i], doorPlan.waypoints[i + 1]];
    if (a.every((v, k) => v === b[k])) waiting += doorPlan.times[i + 1] - doorPlan.times[i];
  }
  log(`arrival shown ${await page.textContent('#plan-arrival')}, freeway plan ${arrival}`);
  assert.equal(await page.textContent('#plan-arrival'), arrival.toFixed(6) + ' s');
  assert.ok(waiting > 1, 'freeway plan waits for the door: ' + waiting);
  assert.equal(await page.textContent('#plan-waiting'), waiting.toFixed(6) + ' s');
  const runs3 = await state(() => window.freeway.state.runSeq);
  await page.click('#run-button');
  await page.waitForFunction((n) => window.freeway.state.runSeq > n && document.body.dataset.runState === 'ready',
    runs3, { timeout: 60000 });
  assert.ok(Number(await page.getAttribute('#replay-time', 'max')) > 8, 'the run lasts beyond 8 s');
  // The door's outline at t, from the scenario file: the rect, translated by (0, dy(t)) with
  // dy going linearly from 0 at 4 s to 3.5 m at 6 s, held after.
  const doorAt = (t) => {
    const [x, y, w, h] = door.rect;
    const dy = 3.5 * Math.min(1, Math.max(0, (t - 4) / 2));
    return [[x, y + dy], [x + w, y + dy], [x + w, y + h + dy], [x, y + h + dy]];
  };
  assert.deepEqual(doorAt(8), [[5, 3.5], [5.4, 3.5], [5.4, 7.5], [5, 7.5]]);
  for (const [t, name] of [[1, 'closed'], [8, 'open']]) {
    await page.fill('#replay-time', String(t));
    await page.dispatchEvent('#replay-time', 'input');
    assert.equal(await page.textContent('#replay-clock'), t.toFixed(2) + ' s');
    const drawn = (await page.getAttribute('#world polygon.obstacle[data-index="0"]', 'points'))
      .split(' ').map((p) => p.split(',').map(Number));
    log(`door at ${t} s: ${JSON.stringify(drawn)}`);
    assert.equal(drawn.length, 4);
    doorAt(t).forEach((v, k) => assert.ok(Math.hypot(drawn[k][0] - v[0], drawn[k][1] - v[1]) < 1e-9,
      `door at ${t} s: vertex ${k} drawn at ${drawn[k]}, expected ${v}`));
    await shot('sliding-door-' + name);
  }

  assert.deepEqual(errors, [], 'errors in the page');
  log('all steps passed');
} catch (e) {
  failed = true;
  console.error(e);
} finally {
  await browser.close();
  proc.kill('SIGTERM');
}
process.exit(failed ? 1 : 0);
