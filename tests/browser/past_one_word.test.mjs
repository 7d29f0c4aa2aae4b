// Past one state word (the 3-ring) every /api/options answer is new searches: each answer gets the
// server's --time-limit from its start, and an option whose search ran out of it comes with the
// best completion found and a proven lower bound (`proven` false), never a 503.
// node past_one_word.test.mjs --trussplan EXE --web DIR --artifacts DIR
import { check, getJson, parseArgs, postJson, startServer, stopServer } from './serve.mjs';

const args = parseArgs(process.argv);
const limit = 2;
const server = await startServer(args.trussplan, ['--hexagon', '3', '--cost', 'translation',
  '--time-limit', String(limit)]);
const url = server.url;
let failed = false;
try {
  const plan = await getJson(`${url}api/plan`);
  check(plan.status === 200 && plan.body.tasks.length === 91, `GET /api/plan: ${plan.status}`);
  let tasks = [];
  for (let step = 0; step < 2; ++step) {
    const started = Date.now();
    const answer = await postJson(`${url}api/options`, { tasks });
    const seconds = (Date.now() - started) / 1000;
    check(answer.status === 200, `options after ${step} tasks: ${answer.status} ${JSON.stringify(answer.body)}`);
    const a = answer.body;
    // The searches of one answer share the limit: not a limit per option (some 20 of them).
    check(seconds < 4 * limit + 5, `options after ${step} tasks took ${seconds} s`);
    check(typeof a.proven === 'boolean' && a.cost_to_go_bound <= a.cost_to_go + 1e-9,
      `after ${step} tasks: bound ${a.cost_to_go_bound}, best ${a.cost_to_go}`);
    const live = a.options.filter((o) => !o.dead_end);
    check(live.length > 0, `no option after ${step} tasks`);
    for (const o of live) {
      check(typeof o.proven === 'boolean' && o.cost_to_go_bound <= o.cost_to_go + 1e-9,
        `option ${o.label}: bound ${o.cost_to_go_bound}, best ${o.cost_to_go}`);
      check(o.proven === (o.cost_to_go_bound >= o.cost_to_go), `option ${o.label}: proven ${o.proven}`);
    }
    check(a.cost_to_go_bound <= Math.min(...live.map((o) => o.immediate + o.cost_to_go_bound)) + 1e-9,
      `after ${step} tasks: the bound is not the options' least`);
    console.log(`ok after ${step} tasks: ${seconds.toFixed(1)} s, cost to go ${a.cost_to_go} (at least ${a.cost_to_go_bound}), ` +
      `${live.filter((o) => !o.proven).length} of ${live.length} options not proven`);
    tasks = [...tasks, { piece: live[0].piece, direction: live[0].direction }];
  }
} catch (e) {
  failed = true;
  console.error(e);
}
await stopServer(server);
process.exit(failed ? 1 : 0);
