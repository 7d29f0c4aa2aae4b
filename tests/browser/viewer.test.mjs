// The viewer page in headless Chromium (Debian's, driven by playwright-core): steps through the
// plan (scrub, play, pause) and an interactive session (choose, follow, undo, to completion),
// checks what is shown against the API, saves screenshots and the session's plan file.
// node viewer.test.mjs --trussplan EXE --web DIR --artifacts DIR [--chromium /usr/bin/chromium]
import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { check, getJson, parseArgs, playwright, postJson, startServer, stopServer } from './serve.mjs';

const args = parseArgs(process.argv);
const { chromium } = playwright(args.web);
const server = await startServer(args.trussplan, ['--hexagon', '1']);
const url = server.url;
const profile = mkdtempSync(join(tmpdir(), 'trussplan-chromium-'));
let context = null;
let failed = false;

const shot = (page, name) => page.screenshot({ path: join(args.artifacts, `viewer-${name}.png`) });
const options = async (tasks) => (await postJson(`${url}api/options`, { tasks })).body;
const sameNumber = (shown, expected) =>
  (expected === null ? shown === 'inf' : Math.abs(Number(shown) - expected) <= 1e-9 * Math.max(1, Math.abs(expected)));

try {
  context = await chromium.launchPersistentContext(profile, {
    executablePath: args.chromium || '/usr/bin/chromium',
    headless: true,
    acceptDownloads: true,
    viewport: { width: 1600, height: 900 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--enable-unsafe-swiftshader', '--use-angle=swiftshader'],
  });
  const page = context.pages()[0] || (await context.newPage());
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page.goto(url);
  await page.waitForFunction(() => window.viewer && window.viewer.ready, null, { timeout: 30000 });
  const structureUnits = (await getJson(`${url}api/structure`)).body.units;
  const webgl = await page.evaluate(() => !document.querySelector('canvas') ? 'none' : 'ok');
  console.log(`page loaded (WebGL canvas: ${webgl})`);

  // ---- the clock rose: where the model's hours lie on the grid
  const rose = await page.evaluate(() => {
    const ring = document.querySelector('#grid-svg #clock-rose circle.ring');
    if (!ring) return null;
    const hours = {};
    for (const t of document.querySelectorAll('#grid-svg #clock-rose text.hour')) {
      hours[t.dataset.hour] = [Number(t.getAttribute('x')), Number(t.getAttribute('y'))];
    }
    // The page position of each unit's outline, by cell, to see which way line i runs.
    const units = {};
    for (const p of document.querySelectorAll('#grid-svg .unit')) {
      const pts = p.getAttribute('points').split(' ').map((q) => q.split(',').map(Number));
      units[p.dataset.unit] = [pts.reduce((a, q) => a + q[0], 0) / pts.length, pts.reduce((a, q) => a + q[1], 0) / pts.length];
    }
    return { centre: [Number(ring.getAttribute('cx')), Number(ring.getAttribute('cy'))], hours, units };
  });
  check(rose !== null, 'the grid has a clock rose');
  const [cx, cy] = rose.centre;
  const hourAt = (h) => rose.hours[h] || [cx, cy];
  check(hourAt(12)[1] > cy && hourAt(6)[1] < cy && hourAt(3)[0] > cx && hourAt(9)[0] < cx,
    `the rose puts 12 down, 3 right, 6 up, 9 left: ${JSON.stringify(rose.hours)}`);
  // CLOCK[12] is the cell offset (+2, 0): hour 12 points where line i grows on the grid.
  let compared = 0;
  for (const a of structureUnits) {
    for (const b of structureUnits) {
      if (b.cell[0] < a.cell[0] + 3) continue;
      check(rose.units[b.id][1] > rose.units[a.id][1], `line i grows down the grid: units ${a.id}, ${b.id}`);
      ++compared;
    }
  }
  check(compared > 0, 'units on two lines compared');
  console.log(`ok the clock rose: ${JSON.stringify(rose.hours)}`);
  await page.locator('#grid').screenshot({ path: join(args.artifacts, 'viewer-grid-rose.png') });

  // ---- the plan, strut by strut
  const plan = (await getJson(`${url}api/plan`)).body;
  const structure = (await getJson(`${url}api/structure`)).body;
  const steps = plan.tasks.length;
  check(steps === structure.task_count, `the plan has ${steps} tasks, the truss ${structure.task_count}`);
  const planStruts = plan.tasks.flatMap((t) => t.struts.map((s) => s.id));
  check(new Set(planStruts).size === structure.struts.length, 'the plan installs every strut once');
  const scrub = (k) => page.$eval('#scrub', (el, v) => {
    el.value = v;
    el.dispatchEvent(new Event('input'));
  }, k);
  for (const k of [0, 1, Math.floor(steps / 2), steps]) {
    await scrub(k);
    const v = await page.evaluate(() => ({
      step: window.viewer.step, drawn: window.viewer.strutsDrawn, ids: window.viewer.drawnStruts(),
      filled: window.viewer.piecesFilled,
      grid: document.querySelectorAll('#grid-svg .piece').length,
    }));
    check(v.step === k, `scrubbed to ${k}, the page shows step ${v.step}`);
    check(v.drawn === plan.struts_after_step[k], `step ${k}: ${v.drawn} struts drawn, the plan has ${plan.struts_after_step[k]}`);
    check(JSON.stringify(v.ids) === JSON.stringify(planStruts.slice(0, v.drawn)), `step ${k}: the struts drawn are the plan's, in order`);
    check(v.grid === v.filled && v.filled <= k, `step ${k}: ${v.grid} pieces filled on the grid`);
    if (k === Math.floor(steps / 2)) await shot(page, 'plan-middle');
    console.log(`ok plan step ${k}: ${v.drawn} struts drawn, ${v.grid} pieces filled`);
  }
  // Play from the start, pause, and the growth stops between two steps' strut counts.
  await scrub(0);
  await page.click('#play');
  await page.waitForFunction(() => window.viewer.strutsDrawn >= 3, null, { timeout: 10000 });
  await page.click('#pause');
  const paused = await page.evaluate(() => ({ step: window.viewer.step, drawn: window.viewer.strutsDrawn, playing: window.viewer.playing }));
  await page.waitForTimeout(400);
  const later = await page.evaluate(() => window.viewer.strutsDrawn);
  check(!paused.playing && later === paused.drawn, `paused at ${paused.drawn} struts, then ${later}`);
  check(plan.struts_after_step[paused.step] <= paused.drawn &&
    (paused.step === steps || paused.drawn < plan.struts_after_step[paused.step + 1]),
  `paused at ${paused.drawn} struts in step ${paused.step}`);
  console.log(`ok play and pause: ${paused.drawn} struts, step ${paused.step}`);
  await shot(page, 'plan-paused');

  // ---- the interactive menu
  await page.click('#mode-interactive');
  const waitIdle = () => page.waitForFunction(() => !window.viewer.busy && window.viewer.answer, null, { timeout: 30000 });
  const shownState = () => page.evaluate(() => ({
    step: window.viewer.step,
    rows: [...document.querySelectorAll('#options tr.option')].map((tr) => ({
      piece: Number(tr.dataset.piece), direction: Number(tr.dataset.direction),
      costToGo: tr.dataset.costToGo, deadEnd: tr.dataset.deadEnd === 'true',
    })),
    costToGo: document.getElementById('cost-to-go').dataset.value,
    flag: document.getElementById('session-flag').className,
    drawn: window.viewer.strutsDrawn,
    session: window.viewer.session,
  }));
  const agree = async (tasks, what) => {
    await waitIdle();
    const shown = await shownState();
    const api = await options(tasks);
    check(shown.step === tasks.length, `${what}: step ${shown.step}, expected ${tasks.length}`);
    check(JSON.stringify(shown.session) === JSON.stringify(tasks), `${what}: the session is ${JSON.stringify(shown.session)}`);
    check(shown.rows.length === api.options.length, `${what}: ${shown.rows.length} options shown, the API has ${api.options.length}`);
    api.options.forEach((o, k) => {
      const row = shown.rows[k];
      check(row.piece === o.piece && row.direction === o.direction && row.deadEnd === o.dead_end &&
        sameNumber(row.costToGo, o.cost_to_go), `${what}: option ${k} differs from the API's`);
    });
    check(sameNumber(shown.costToGo, api.cost_to_go), `${what}: cost-to-go ${shown.costToGo}, the API says ${api.cost_to_go}`);
    const struts = api.tasks.reduce((n, t) => n + t.struts.length, 0);
    check(shown.drawn === struts, `${what}: ${shown.drawn} struts drawn, the session installed ${struts}`);
    console.log(`ok ${what}: ${shown.rows.length} options, cost-to-go ${api.cost_to_go}, ${struts} struts`);
    return api;
  };
  let api = await agree([], 'empty state');
  check(api.options.length > 0 && !api.complete, 'the empty state has options');
  const pick = api.options.length > 1 ? 1 : 0;
  const tasks = [{ piece: api.options[pick].piece, direction: api.options[pick].direction }];
  await page.click(`#options tr.option[data-index="${pick}"]`);
  api = await agree(tasks, `chose option ${pick}`);
  await shot(page, 'interactive-first');
  if (!api.dead_end && api.options.length) {
    await page.click('#follow');
    api = await agree([...tasks, { piece: api.options[0].piece, direction: api.options[0].direction }], 'followed the optimum');
    await page.click('#undo');
    api = await agree(tasks, 'undid it');
  }
  await page.click('#undo');
  api = await agree([], 'undid the first choice');
  // Follow the optimum to the end: the whole truss, at the plan's cost.
  const session = [];
  while (!api.complete) {
    check(!api.dead_end && api.options.length, 'the optimum never walks into a dead end');
    session.push({ piece: api.options[0].piece, direction: api.options[0].direction });
    await page.click('#follow');
    await waitIdle();
    await page.waitForFunction((n) => window.viewer.step === n, session.length, { timeout: 30000 });
    api = await options(session);
  }
  api = await agree(session, 'followed the optimum to completion');
  const end = await shownState();
  check(end.flag === 'complete' && end.drawn === structure.struts.length, 'complete: every strut drawn');
  check(Math.abs(api.cost_so_far - plan.objective) <= 1e-6 * Math.max(1, plan.objective),
    `the followed optimum costs ${api.cost_so_far}, the plan ${plan.objective}`);
  await shot(page, 'interactive-complete');
  // The session as a plan file, which `trussplan check` accepts.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download')]);
  const planFile = join(args.artifacts, 'viewer-session-plan.json');
  await download.saveAs(planFile);
  execFileSync(args.trussplan, ['check', planFile], { stdio: 'pipe' });
  console.log(`ok the session's plan file passes trussplan check (${planFile})`);
  check(errors.length === 0, `errors on the page: ${errors.join('; ')}`);
} catch (e) {
  failed = true;
  console.error(e);
} finally {
  if (context) await context.close();
  rmSync(profile, { recursive: true, force: true });
  await stopServer(server);
}
process.exit(failed ? 1 : 0);
