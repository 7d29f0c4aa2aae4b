// What the browser tests share: starting `trussplan serve` on a free port and stopping it, the
// command-line arguments, and a small assertion helper.
import { spawn } from 'node:child_process';
import { createRequire } from 'node:module';
import { mkdirSync } from 'node:fs';
import { join, resolve } from 'node:path';

/// --trussplan EXE --web DIR (web/, for its node_modules) --artifacts DIR
export function parseArgs(argv) {
  const args = {};
  for (let k = 2; k + 1 < argv.length; k += 2) args[argv[k].replace(/^--/, '')] = argv[k + 1];
  for (const name of ['trussplan', 'web', 'artifacts']) {
    if (!args[name]) throw new Error(`missing --${name}`);
  }
  args.artifacts = resolve(args.artifacts);
  mkdirSync(args.artifacts, { recursive: true });
  return args;
}

/// playwright-core from web/node_modules (the tests live outside web/).
export function playwright(webDir) {
  return createRequire(join(resolve(webDir), 'package.json'))('playwright-core');
}

export function check(condition, message) {
  if (!condition) throw new Error(`check failed: ${message}`);
}

/// Starts `trussplan serve ARGS --port 0 --quiet`; resolves to {url, process, stopped} once it
/// prints the address it listens on.
export function startServer(exe, args) {
  const child = spawn(exe, ['serve', ...args, '--port', '0', '--quiet'], {
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let output = '';
  const stopped = new Promise((done) => child.on('exit', (code, signal) => done({ code, signal, output })));
  return new Promise((ready, fail) => {
    const timer = setTimeout(() => fail(new Error(`no address from trussplan serve: ${output}`)), 60000);
    const read = (chunk) => {
      output += chunk;
      const m = output.match(/http:\/\/[^\s/]+\//);
      if (m) {
        clearTimeout(timer);
        ready({ url: m[0], process: child, stopped });
      }
    };
    child.stdout.on('data', read);
    child.stderr.on('data', (chunk) => { output += chunk; });
    child.on('exit', (code) => {
      clearTimeout(timer);
      fail(new Error(`trussplan serve exited with ${code} before serving: ${output}`));
    });
  });
}

/// SIGTERM, then its exit: a clean stop is exit code 0.
export async function stopServer(server) {
  server.process.kill('SIGTERM');
  const end = await server.stopped;
  check(end.code === 0, `trussplan serve stopped with exit code ${end.code} (${end.signal}): ${end.output}`);
}

export async function getJson(url, init) {
  const res = await fetch(url, init);
  const type = res.headers.get('content-type') || '';
  const body = type.includes('json') ? await res.json() : await res.text();
  return { status: res.status, type, body };
}

export function postJson(url, body) {
  return getJson(url, {
    method: 'POST',
    headers: { 'Content-Type': 'application/json' },
    body: typeof body === 'string' ? body : JSON.stringify(body),
  });
}
