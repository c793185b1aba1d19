// web_figures.mjs: the browser figures of the README's web section, measured in one run
// (`make bench-web` runs it after bench_web.mjs):
//   - download: the page, its scripts, the WASM module, the pack and the machine, gzipped;
//   - first frame after navigation start in headless chromium (the magic-window page): the
//     median of 7 cold loads with the page's phases (tests/web/first_frame.mjs), the load
//     average at the time (the machine's two cores are shared);
//   - frame time of the page in headless chromium (SwiftShader WebGL2, 800x450, the demo
//     trace replayed, each frame waited for by a pixel read back) against puppet-view's
//     headless frame (EGL + llvmpipe, same size, same trace, --bench: update + render +
//     read back), measured right after it on the same machine.
//   node tests/web/web_figures.mjs --view build/bin/puppet-view --site build-web/site
//        --run build/bin/puppet-run-nophysics --sm content/puppet/puppet.sm.yaml --work DIR [--docs docs]
// Exit 0, 1 when a measurement failed, 77 when the browser test skips.
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
for (const k of ['view', 'site', 'run', 'sm', 'work'])
  if (!args[k]) { console.error(`web_figures: --${k} is required`); process.exit(2); }
const here = path.dirname(new URL(import.meta.url).pathname), root = path.resolve(here, '../..');
fs.mkdirSync(args.work, { recursive: true });
const figFile = path.join(args.work, 'figures.json'), pack = path.join(args.site, 'puppet.pack');
const bt = spawnSync(process.execPath, [path.join(here, 'browser_test.mjs'), '--view', args.view, '--pack', pack,
  '--sm', args.sm, '--site', args.site, '--run', args.run, '--trace', path.join(root, 'content/puppet/traces/jump_valid.trace'),
  '--work', path.join(args.work, 'browser'), '--figures', figFile, ...(args.docs ? ['--docs', args.docs] : [])],
  { encoding: 'utf8', timeout: 600000 });
if (bt.status === 77) { console.log(bt.stdout.trim()); process.exit(77); }
if (!fs.existsSync(figFile)) { console.log(bt.stdout, bt.stderr); process.exit(1); }
const f = JSON.parse(fs.readFileSync(figFile, 'utf8'));
const loadavg = () => fs.readFileSync('/proc/loadavg', 'utf8').split(' ').slice(0, 3).join(' ');
const ffJson = path.join(args.work, 'first_frame.json'), ffLoad0 = loadavg();
const ff = spawnSync(process.execPath, [path.join(here, 'first_frame.mjs'), '--view', args.view, '--site', args.site, '--sm', args.sm,
  '--work', path.join(args.work, 'first-frame'), '--loads', '7', '--json', ffJson], { encoding: 'utf8', timeout: 600000 });
const ffLoad1 = loadavg();
if (ff.status !== 0 || !fs.existsSync(ffJson)) { console.log(ff.stdout, ff.stderr); process.exit(1); }
const ffr = JSON.parse(fs.readFileSync(ffJson, 'utf8'));
const pv = spawnSync(args.view, [pack, '--sm', args.sm, '--trace', path.join(root, 'content/puppet/traces/demo.trace'),
  '--size', '800x450', '--frame-count', '240', '--bench'], { encoding: 'utf8', timeout: 600000,
  env: { ...process.env, LIBGL_ALWAYS_SOFTWARE: '1' } });
const fps = /frames per second: ([\d.]+) \(update \+ render \+ readback\)/.exec(pv.stdout || '');
const viewMs = fps ? 1000 / Number(fps[1]) : NaN;
const row = (a, b) => console.log(`| ${a} | ${b} |`);
console.log('| what | figure |\n| --- | --- |');
row('download (index.html, ar.js, mesh_worker.js, pp_shaders.js, pp_web.js, pp_web.wasm, puppet.pack, puppet.sm.yaml)',
    `${(f.download_bytes / 1024).toFixed(0)} kB, ${(f.download_gzip_bytes / 1024).toFixed(0)} kB gzipped (target < 1536 kB)`);
const ft = ffr.timing || {};
row('first frame after navigation start, headless chromium (median of 7 cold loads)',
    `${ffr.first_frame_ms.toFixed(0)} ms (min ${ffr.min.toFixed(0)}, max ${ffr.max.toFixed(0)}; target < 1000 ms) at load average ` +
    `${ffLoad0} -> ${ffLoad1}: module compiled + content fetched at ${(ft.fetched || 0).toFixed(0)} ms, pack + machine + ` +
    `character at ${(ft.character || 0).toFixed(0)} ms, shaders linked at ${(ft.renderer || 0).toFixed(0)} ms, meshes from the ` +
    `worker at ${(ft.meshes || 0).toFixed(0)} ms; the browser test's one load: ${f.first_frame_ms.toFixed(0)} ms`);
row('frame at 800x450, headless chromium (SwiftShader) / puppet-view (llvmpipe)',
    `${f.frame_ms_median_800x450.toFixed(1)} ms / ${viewMs.toFixed(1)} ms = ${(f.frame_ms_median_800x450 / viewMs).toFixed(2)}x`);
if (f.ar_delivered)
  row('AR replay of jump_valid vs puppet-run (0.5 s bins of delivered speed)',
      `mean ${f.ar_delivered.web.toFixed(3)} vs ${f.ar_delivered.native.toFixed(3)} m/s, worst bin ${f.ar_delivered.worst_bin.toFixed(3)} m/s`);
const load = fs.readFileSync('/proc/loadavg', 'utf8').split(' ').slice(0, 3).join(' ');
console.log(`load average at the end: ${load} (on ${(await import('node:os')).cpus().length} cores)`);
console.log(bt.status === 0 ? 'browser test: all passed' : `browser test: exit ${bt.status}`);
process.exit(fps && bt.status === 0 ? 0 : 1);
