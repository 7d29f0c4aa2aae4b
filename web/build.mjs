// Bundles the viewer page: src/main.js with three.js into OUT/viewer.js, and copies index.html and
// viewer.css beside it. Run by CMake (web/CMakeLists.txt): node build.mjs OUT
import { build } from 'esbuild';
import { copyFileSync, mkdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const out = process.argv[2];
if (!out) {
  console.error('usage: node build.mjs OUTDIR');
  process.exit(2);
}
mkdirSync(out, { recursive: true });
await build({
  entryPoints: [join(here, 'src', 'main.js')],
  bundle: true,
  format: 'esm',
  minify: true,
  sourcemap: false,
  target: ['es2020'],
  outfile: join(out, 'viewer.js'),
  logLevel: 'warning',
});
for (const file of ['index.html', 'viewer.css']) copyFileSync(join(here, file), join(out, file));
