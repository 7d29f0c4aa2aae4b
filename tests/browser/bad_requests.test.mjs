// Bad requests to `trussplan serve` get a 4xx JSON error, and the server keeps serving.
// node bad_requests.test.mjs --trussplan EXE --web DIR --artifacts DIR
import { check, getJson, parseArgs, postJson, startServer, stopServer } from './serve.mjs';

const args = parseArgs(process.argv);
const server = await startServer(args.trussplan, ['--hexagon', '1']);
const url = server.url;
let failed = false;
try {
  const structure = await getJson(`${url}api/structure`);
  check(structure.status === 200 && structure.body.pieces.length > 0, 'GET /api/structure');
  const first = (await postJson(`${url}api/options`, { tasks: [] })).body.options[0];
  const cases = [
    ['unknown route', 404, () => getJson(`${url}api/nothing-here`)],
    ['unknown page', 404, () => getJson(`${url}no-such-file.html`)],
    ['wrong method', 405, () => getJson(`${url}api/options`)],
    ['wrong method', 405, () => postJson(`${url}api/structure`, {})],
    ['malformed JSON', 400, () => postJson(`${url}api/options`, '{"tasks": [')],
    ['not an object', 400, () => postJson(`${url}api/options`, '[1, 2]')],
    ['task of the wrong shape', 400, () => postJson(`${url}api/options`, { tasks: [{ piece: 'x' }] })],
    ['oversized body', 413, () => postJson(`${url}api/options`, `{"tasks": [], "pad": "${'x'.repeat(100 * 1024)}"}`)],
    ['unknown piece', 422, () => postJson(`${url}api/options`, { tasks: [{ piece: 99999, direction: 2 }] })],
    ['no clock hour', 422, () => postJson(`${url}api/options`, { tasks: [{ piece: first.piece, direction: 3 }] })],
    ['unknown state (a piece twice)', 422, () => postJson(`${url}api/options`, {
      tasks: [{ piece: first.piece, direction: first.direction }, { piece: first.piece, direction: first.direction }],
    })],
    ['unknown state as a plan file', 422, () => postJson(`${url}api/plan-file`, {
      tasks: [{ piece: first.piece, direction: first.direction }, { piece: first.piece, direction: first.direction }],
    })],
  ];
  for (const [name, status, send] of cases) {
    const answer = await send();
    check(answer.status === status, `${name}: status ${answer.status}, expected ${status}: ${JSON.stringify(answer.body)}`);
    check(answer.type.includes('application/json'), `${name}: content type ${answer.type}`);
    check(typeof answer.body.error === 'string' && answer.body.error.length > 0, `${name}: no error message`);
    const after = await getJson(`${url}api/structure`);
    check(after.status === 200, `${name}: the server stopped answering`);
    console.log(`ok ${status} ${name}: ${answer.body.error.slice(0, 100)}`);
  }
  const good = await postJson(`${url}api/options`, { tasks: [{ piece: first.piece, direction: first.direction }] });
  check(good.status === 200 && good.body.step === 1, 'a good request after the bad ones');
} catch (e) {
  failed = true;
  console.error(e);
}
await stopServer(server);
process.exit(failed ? 1 : 0);
