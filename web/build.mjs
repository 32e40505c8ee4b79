// Bundles the page script (src/main.js with three.js from node_modules) into one classic
// script for the pages Adam writes. Run by CMake (src/viewer/CMakeLists.txt):
//   node web/build.mjs OUT.js
// Uses esbuild's JavaScript API, which finds its platform binary (@esbuild/linux-x64)
// whether or not npm ran esbuild's install script.
import { build } from 'esbuild';
import { fileURLToPath } from 'node:url';
import path from 'node:path';

const here = path.dirname(fileURLToPath(import.meta.url));
const out = process.argv[2];
if (!out) {
  console.error('usage: node web/build.mjs OUT.js');
  process.exit(2);
}
await build({
  entryPoints: [path.join(here, 'src', 'main.js')],
  bundle: true,
  format: 'iife',
  minify: true,
  target: 'es2020',
  legalComments: 'eof',
  outfile: out,
  logLevel: 'warning',
});
