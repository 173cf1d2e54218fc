// Builds the static pages into dist/: esbuild bundles three.js and our modules, the HTML pages
// are copied. `prehend serve` serves dist/ (never anything outside it).
import * as esbuild from 'esbuild';
import { cpSync, mkdirSync, rmSync, readdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const out = join(here, 'dist');
rmSync(out, { recursive: true, force: true });
mkdirSync(join(out, 'assets'), { recursive: true });

await esbuild.build({
  entryPoints: ['annotate', 'regions', 'admin'].map((n) => join(here, 'src', `${n}.js`)),
  outdir: join(out, 'assets'),
  bundle: true,
  format: 'esm',
  minify: true,
  sourcemap: true,
  target: ['es2020'],
  logLevel: 'warning',
});
// Report views (web/views/<name>.js): one self-contained script each, which the C++ report
// writers inline into a single HTML file with the data (include/prehend/io/html_report.h).
const views = readdirSync(join(here, 'views')).filter((f) => f.endsWith('.js') && !f.startsWith('_'));
if (views.length > 0) {
  await esbuild.build({
    entryPoints: views.map((f) => join(here, 'views', f)),
    outdir: join(out, 'views'),
    bundle: true,
    format: 'iife',
    minify: true,
    target: ['es2020'],
    logLevel: 'warning',
  });
}
for (const f of readdirSync(join(here, 'pages'))) cpSync(join(here, 'pages', f), join(out, f));
cpSync(join(here, 'src', 'style.css'), join(out, 'assets', 'style.css'));
console.log(`built ${out}`);
