// first_frame.mjs: where the page's first frame goes (issue 13's "first frame within 1 s of
// load"), measured over several cold loads of the magic-window page in headless chromium,
// the browser test's setup (puppet-view --phone --site over HTTPS, SwiftShader WebGL2, a
// phone-sized context, a fresh context per load: nothing cached).
//
//   node tests/web/first_frame.mjs --view build/bin/puppet-view --site build-web/site
//        --sm content/puppet/puppet.sm.yaml --work DIR [--loads 7] [--trace-file FILE.json] [--json FILE]
//
// Prints, per phase of ar.js (window.ppPage.state().timing, milliseconds after navigation
// start), the median over the loads and the first frame's median, min and max; with
// --trace-file, a chromium trace of the last load (chrome://tracing, Perfetto).
// A figure, not a test: no time is asserted. Exit 0, 1 when a load failed, 77 (skip).
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

const args = { loads: '7' };
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
for (const k of ['view', 'site', 'sm', 'work'])
  if (!args[k]) { console.error(`first_frame: --${k} is required`); process.exit(2); }
const nodeDir = path.resolve(path.dirname(new URL(import.meta.url).pathname), '../../tools/node');
const require = createRequire(path.join(nodeDir, 'package.json'));
let chromium;
try { ({ chromium } = require('playwright-core')); } catch { console.log('SKIP: playwright-core not installed (scripts/node-deps.sh)'); process.exit(77); }
const browserPath = ['/usr/bin/chromium', '/usr/bin/chromium-browser'].find((p) => fs.existsSync(p));
if (!browserPath) { console.log('SKIP: no chromium'); process.exit(77); }
if (!fs.existsSync(path.join(args.site, 'pp_web.wasm'))) { console.log(`SKIP: no web build in ${args.site}`); process.exit(77); }
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
fs.mkdirSync(args.work, { recursive: true });

const SECONDS = 300;
const child = spawn(args.view, [path.join(args.site, 'puppet.pack'), '--sm', args.sm, '--phone', '--listen', '127.0.0.1:0',
  '--site', args.site, '--phone-seconds', String(SECONDS), '--no-qr'],
  { env: { ...process.env, XDG_CONFIG_HOME: path.join(args.work, 'config') }, stdio: ['ignore', 'pipe', 'inherit'] });
let base = '';
child.stdout.on('data', (d) => {
  const m = String(d).match(/the AR page[^:]*: (https:\/\/[^\s]+\/ar\/)/);
  if (m) base = m[1].replace(/\/\/[^:/]+:/, '//127.0.0.1:');
});
const exited = new Promise((r) => child.on('exit', r));
const t0 = Date.now();
while (!base && Date.now() - t0 < 20000) await sleep(50);
if (!base) { console.log('FAIL: puppet-view printed no /ar/ URL'); child.kill(); process.exit(1); }

const loads = [];
let failed = 0;
const browser = await chromium.launch({ executablePath: browserPath, headless: true, timeout: 60000,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'] });
try {
  const n = Math.max(1, Number(args.loads));
  for (let i = 0; i <= n; ++i) { // load 0 warms the browser's processes up, it is not counted
    const ctx = await browser.newContext({ viewport: { width: 360, height: 640 }, deviceScaleFactor: 1, isMobile: true,
                                           hasTouch: true, ignoreHTTPSErrors: true });
    await ctx.grantPermissions(['accelerometer', 'gyroscope', 'magnetometer']);
    const page = await ctx.newPage();
    page.on('pageerror', (e) => console.log(`page error: ${e.message}`));
    const cdp = await ctx.newCDPSession(page);
    await cdp.send('DeviceOrientation.setDeviceOrientationOverride', { alpha: 0, beta: 60, gamma: 0 });
    const tracing = args['trace-file'] && i === n;
    if (tracing)
      await browser.startTracing(page, { path: args['trace-file'], screenshots: false,
        categories: ['blink.user_timing', 'devtools.timeline', 'disabled-by-default-devtools.timeline', 'v8', 'v8.wasm', 'blink', 'gpu',
                     'disabled-by-default-v8.compile', 'toplevel', 'loading', 'netlog', 'cc', 'viz'] });
    try {
      await page.goto(`${base}index.html`);
      await page.waitForFunction(() => window.ppPage && (window.ppPage.state().frames > 0 || window.ppPage.state().error), null, { timeout: 30000 });
      const r = await page.evaluate(() => {
        const s = window.ppPage.state();
        const res = performance.getEntriesByType('resource').map((e) => ({ name: e.name.replace(/^.*\//, ''),
          start: e.startTime, end: e.responseEnd, bytes: e.encodedBodySize }));
        const nav = performance.getEntriesByType('navigation')[0];
        return { first: s.firstFrameMs, timing: s.timing, res, domInteractive: nav.domInteractive, error: s.error };
      });
      if (r.error) { console.log(`load ${i}: ${r.error}`); failed++; }
      if (i > 0) loads.push(r);
    } catch (e) { console.log(`load ${i}: ${e.message.split('\n')[0]}`); failed++; }
    if (tracing) await browser.stopTracing();
    await ctx.close();
  }
} finally {
  await browser.close();
  child.kill('SIGTERM');
  await exited;
}
// The traced load: the main thread's lazy WebAssembly compiles (V8 compiles a function on
// its first call) and its waits for the GPU process, per phase of the page.
if (args['trace-file'] && fs.existsSync(args['trace-file'])) {
  const t = JSON.parse(fs.readFileSync(args['trace-file'], 'utf8')), ev = t.traceEvents || t;
  const marks = ev.filter((e) => typeof e.name === 'string' && e.name.startsWith('pp:')).sort((a, b) => a.ts - b.ts);
  const main = marks.length ? ev.filter((e) => e.pid === marks[0].pid && e.tid === marks[0].tid && e.ph === 'X') : [];
  const phase = (ts) => { let k = 'before pp:script'; for (const m of marks) if (m.ts <= ts) k = `after ${m.name}`; return k; };
  const rows = new Map();
  for (const e of main) {
    const kind = e.name === 'wasm.CompileLazy' ? 'lazy wasm compiles' : /^(CommandBufferProxyImpl::WaitForGetOffset|GpuChannelHost::CreateViewCommandBuffer)$/.test(e.name) ? 'GPU waits' : '';
    if (!kind) continue;
    const k = `${phase(e.ts)}: ${kind}`, r = rows.get(k) || [0, 0];
    r[0]++; r[1] += e.dur / 1000; rows.set(k, r);
  }
  const first = marks.find((m) => m.name === 'pp:frame_drawn'), until = first ? first.ts : Infinity;
  const sum = (name, pred) => ev.filter((e) => e.name === name && e.ph === 'X' && e.ts < until && pred(e)).reduce((a, e) => a + e.dur / 1000, 0);
  const pid = marks.length ? marks[0].pid : -1;
  console.log(`traced load: until the first frame, the renderer's background optimising compiles (TurboFan tier-up) took ` +
              `${sum('wasm.TopTierCompilation', (e) => e.pid === pid).toFixed(0)} ms of CPU, the worker's lazy compiles ` +
              `${sum('wasm.CompileLazy', (e) => e.pid === pid && e.tid !== marks[0].tid).toFixed(0)} ms`);
  console.log(`traced load (${args['trace-file']}): main thread`);
  for (const [k, r] of rows) console.log(`  ${k.padEnd(44)} ${String(r[0]).padStart(4)} x, ${r[1].toFixed(0)} ms`);
}
const median = (v) => { const s = v.filter(Number.isFinite).sort((a, b) => a - b); return s.length ? s[s.length >> 1] : NaN; };
if (loads.length) {
  const keys = [];
  for (const l of loads) for (const k of Object.keys(l.timing)) if (!keys.includes(k)) keys.push(k);
  keys.sort((a, b) => median(loads.map((l) => l.timing[a])) - median(loads.map((l) => l.timing[b])));
  console.log(`${loads.length} cold loads, medians in ms after navigation start:`);
  console.log(`  html parsed (domInteractive)  ${median(loads.map((l) => l.domInteractive)).toFixed(0)}`);
  for (const name of [...new Set(loads.flatMap((l) => l.res.map((e) => e.name)))]) {
    const e = loads.map((l) => l.res.find((x) => x.name === name)).filter(Boolean);
    console.log(`  ${name.padEnd(28)} fetched ${median(e.map((x) => x.start)).toFixed(0)} -> ${median(e.map((x) => x.end)).toFixed(0)}` +
                ` (${(median(e.map((x) => x.bytes)) / 1024).toFixed(0)} kB)`);
  }
  for (const k of keys) console.log(`  ${k.padEnd(28)} ${median(loads.map((l) => l.timing[k])).toFixed(0)}`);
  const f = loads.map((l) => l.first);
  console.log(`  first frame                  ${median(f).toFixed(0)} (min ${Math.min(...f).toFixed(0)}, max ${Math.max(...f).toFixed(0)})`);
  console.log(`load average: ${fs.readFileSync('/proc/loadavg', 'utf8').split(' ').slice(0, 3).join(' ')}`);
  if (args.json) fs.writeFileSync(args.json, JSON.stringify({ first_frame_ms: median(f), min: Math.min(...f), max: Math.max(...f),
    loads: loads.length, timing: Object.fromEntries(keys.map((k) => [k, median(loads.map((l) => l.timing[k]))])) }, null, 1) + '\n');
}
process.exit(failed || !loads.length ? 1 : 0);
