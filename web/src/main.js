// The viewer page of `trussplan serve`: the plan growing strut by strut (play, pause, scrub) and
// the interactive menu (choose, undo, follow the optimum), both drawn in 3D and on the grid.
// window.viewer exposes what is shown, for the browser tests (tests/browser).
import { TrussScene } from './scene.js';
import { Grid } from './grid.js';

const $ = (id) => document.getElementById(id);
const fmt = (v) => (v === null || v === undefined ? '∞' : Number(v).toFixed(3));

async function api(path, body) {
  const init = body === undefined ? {} : {
    method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body),
  };
  const res = await fetch(path, init);
  const json = await res.json();
  if (!res.ok) throw new Error(json.error || `${res.status}`);
  return json;
}

const viewer = {
  ready: false,
  mode: 'plan',
  step: 0,          // plan mode: tasks fully shown; interactive: tasks done
  strutsDrawn: 0,   // installed struts in the 3D scene
  piecesFilled: 0,  // installed pieces on the grid
  playing: false,
  busy: false,      // a request to /api/options is in flight
  plan: null,
  structure: null,
  session: [],      // the interactive tasks, {piece, direction}
  answer: null,     // the last /api/options answer
  drawnStruts: () => (scene ? scene.drawnStruts() : []),
};
window.viewer = viewer;
let scene = null;
let grid = null;
let shown = 0;  // plan mode: struts shown, strut by strut while playing
let timer = null;

function showError(e) {
  const box = $('error');
  box.hidden = !e;
  box.textContent = e ? String(e.message || e) : '';
}

/// Draws `tasks` with the first `struts` of their struts installed.
function draw(tasks, struts) {
  const ids = [];
  let current = 0;
  const shownTasks = [];
  for (const t of tasks) {
    if (ids.length >= struts) break;
    const take = Math.min(t.struts.length, struts - ids.length);
    for (let k = 0; k < take; ++k) ids.push(t.struts[k].id);
    current = take;
    shownTasks.push(t);
  }
  viewer.strutsDrawn = scene.show(ids, current);
  viewer.piecesFilled = grid.show(shownTasks);
}

// ---- plan mode

function planStepOf(struts) {
  const after = viewer.plan.struts_after_step;
  let step = 0;
  while (step + 1 < after.length && after[step + 1] <= struts) ++step;
  return step;
}

function showPlan() {
  const plan = viewer.plan;
  viewer.step = planStepOf(shown);
  $('scrub').value = viewer.step;
  draw(plan.tasks, shown);
  const total = plan.tasks.length;
  const t = plan.tasks[viewer.step - 1];
  $('step-label').textContent = `step ${viewer.step} of ${total}` +
    (t ? `: ${t.label} from ${t.direction} o'clock (${t.struts.length} struts, cost ${fmt(t.cost)})` : '') +
    ` · ${shown} of ${plan.struts_after_step[total]} struts`;
  document.querySelectorAll('#plan-tasks li').forEach((li, k) => {
    li.classList.toggle('current', k === viewer.step - 1);
  });
}

function pause() {
  if (timer) clearInterval(timer);
  timer = null;
  viewer.playing = false;
}

function play() {
  const plan = viewer.plan;
  const end = plan.struts_after_step[plan.tasks.length];
  if (shown >= end) shown = 0;
  pause();
  viewer.playing = true;
  timer = setInterval(() => {
    shown = Math.min(shown + 1, end);
    showPlan();
    if (shown >= end) pause();
  }, 150);
}

function scrubTo(step) {
  pause();
  shown = viewer.plan.struts_after_step[step];
  showPlan();
}

// ---- interactive mode

async function ask() {
  viewer.busy = true;
  try {
    const answer = await api('/api/options', { tasks: viewer.session });
    viewer.answer = answer;
    showError(null);
    showSession();
  } catch (e) {
    showError(e);
  } finally {
    viewer.busy = false;
  }
}

// A cost to go a search did not prove in the server's --time-limit: the best found, and the
// proven least beside it.
function fmtToGo(a) {
  return a.proven === false ? `${fmt(a.cost_to_go)} (at least ${fmt(a.cost_to_go_bound)})` : fmt(a.cost_to_go);
}

function showSession() {
  const a = viewer.answer;
  viewer.step = a.step;
  draw(a.tasks, Infinity);
  $('session-step').textContent = a.step;
  $('cost-so-far').textContent = fmt(a.cost_so_far);
  const togo = $('cost-to-go');
  togo.textContent = fmtToGo(a);
  togo.dataset.value = a.cost_to_go === null ? 'inf' : String(a.cost_to_go);
  const flag = $('session-flag');
  flag.className = a.complete ? 'complete' : a.dead_end ? 'dead-end' : '';
  flag.textContent = a.complete ? 'complete' : a.dead_end ? 'dead end: the truss can no longer be completed' : '';
  $('undo').disabled = a.step === 0;
  $('follow').disabled = a.complete || a.dead_end;
  $('download').disabled = !a.complete;
  $('session-tasks').replaceChildren(...a.tasks.map((t) => {
    const li = document.createElement('li');
    li.textContent = `${t.label} from ${t.direction} (cost ${fmt(t.cost)})`;
    return li;
  }));
  $('options').replaceChildren(...a.options.map((o, k) => {
    const tr = document.createElement('tr');
    tr.className = `option${k === 0 && !o.dead_end ? ' best' : ''}${o.dead_end ? ' dead-end' : ''}`;
    tr.dataset.index = k;
    tr.dataset.piece = o.piece;
    tr.dataset.direction = o.direction;
    tr.dataset.costToGo = o.cost_to_go === null ? 'inf' : String(o.cost_to_go);
    tr.dataset.deadEnd = o.dead_end;
    for (const text of [o.label, o.direction, fmt(o.immediate), fmtToGo(o), fmt(o.total),
      o.dead_end ? '✗ dead end' : '']) {
      const td = document.createElement('td');
      td.textContent = text;
      tr.appendChild(td);
    }
    tr.addEventListener('click', () => choose(o));
    return tr;
  }));
}

function choose(option) {
  if (viewer.busy) return;
  viewer.session.push({ piece: option.piece, direction: option.direction });
  ask();
}

function undo() {
  if (viewer.busy || viewer.session.length === 0) return;
  viewer.session.pop();
  ask();
}

function follow() {
  const a = viewer.answer;
  if (a && a.options.length && !a.options[0].dead_end) choose(a.options[0]);
}

async function download() {
  try {
    const file = await api('/api/plan-file', { tasks: viewer.session });
    const blob = new Blob([JSON.stringify(file, null, 2) + '\n'], { type: 'application/json' });
    const link = document.createElement('a');
    link.href = URL.createObjectURL(blob);
    link.download = 'session-plan.json';
    link.click();
  } catch (e) {
    showError(e);
  }
}

// ---- modes

async function setMode(mode) {
  pause();
  viewer.mode = mode;
  document.querySelectorAll('button.mode').forEach((b) => b.classList.toggle('active', b.dataset.mode === mode));
  $('plan-panel').hidden = mode !== 'plan';
  $('interactive-panel').hidden = mode !== 'interactive';
  if (mode === 'plan') showPlan();
  else if (viewer.answer) showSession();
  else await ask();
}

async function start() {
  try {
    const [structure, plan] = await Promise.all([api('/api/structure'), api('/api/plan')]);
    viewer.structure = structure;
    viewer.plan = plan;
    $('truss-name').textContent = structure.name;
    $('cost-expression').textContent = `cost: ${plan.cost}`;
    $('plan-status').textContent = plan.source === 'optimal'
      ? `(optimal, total ${fmt(plan.objective)})`
      : `(${plan.source}: ${plan.status}, total ${fmt(plan.objective)})`;
    scene = new TrussScene($('view3d'), structure);
    grid = new Grid($('grid-svg'), structure);
    const scrub = $('scrub');
    scrub.max = plan.tasks.length;
    scrub.addEventListener('input', () => scrubTo(Number(scrub.value)));
    $('plan-tasks').replaceChildren(...plan.tasks.map((t) => {
      const li = document.createElement('li');
      li.textContent = `${t.label} from ${t.direction} (${t.struts.length} struts, cost ${fmt(t.cost)})`;
      li.addEventListener('click', () => scrubTo(t.step));
      return li;
    }));
    $('play').addEventListener('click', play);
    $('pause').addEventListener('click', pause);
    $('undo').addEventListener('click', undo);
    $('follow').addEventListener('click', follow);
    $('download').addEventListener('click', download);
    document.querySelectorAll('button.mode').forEach((b) => b.addEventListener('click', () => setMode(b.dataset.mode)));
    await setMode('plan');
    viewer.ready = true;
  } catch (e) {
    showError(e);
  }
}

start();
