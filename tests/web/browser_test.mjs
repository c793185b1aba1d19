// browser_test.mjs: the AR page (runtime/web/site, built by `make web`) in a real browser.
//
//   node tests/web/browser_test.mjs --view puppet-view --pack PACK --sm SM --site build-web/site
//        --run puppet-run-nophysics --trace content/puppet/traces/jump_valid.trace --work DIR
//        [--docs docs] [--figures FILE.json]
//
// `puppet-view --phone --site SITE` serves the page over HTTPS (its self-signed certificate:
// the context ignores HTTPS errors) at /ar/. Debian's chromium, headless, software WebGL2
// (SwiftShader through ANGLE), driven by playwright-core (pinned in tools/node):
//   AR      iwer's WebXR device (pinned; a phone: one view, screen-space input) is injected
//           before the page loads, with a synthetic environment of our own behind iwer's
//           SEM interface (a floor at y = 0 for the hit test, a plain "camera image"): the
//           page enters immersive-ar, the hit test places the floor and the puppet; the test
//           then replays the trace's phone path (converted into the XR space through the
//           page's placement) frame by frame with the trace's touch as pointer events, and
//           checks the state sequence and the delivered speed against puppet-run on the
//           same trace, and that the puppet is drawn (pixel statistics in its screen box).
//   magic   no WebXR: the DevTools device-orientation override turns the camera (3DoF);
//           a touch grabs the puppet and a turn walks it; the puppet is drawn.
//   bad     a truncated and a corrupt pack URL: the loader's message is on screen.
// Screenshots of both modes go to --docs. --figures writes the first-frame time, the frame
// time and the download size (tests/web/figures.mjs reads them). Exit 0 / 1 / 77 (skip).
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { createRequire } from 'node:module';

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
for (const k of ['view', 'pack', 'sm', 'site', 'run', 'trace', 'work'])
  if (!args[k]) { console.error(`browser_test: --${k} is required`); process.exit(2); }
const nodeDir = path.resolve(path.dirname(new URL(import.meta.url).pathname), '../../tools/node');
const require = createRequire(path.join(nodeDir, 'package.json'));
let chromium;
try { ({ chromium } = require('playwright-core')); } catch { console.log('SKIP: playwright-core not installed (scripts/node-deps.sh)'); process.exit(77); }
const browserPath = ['/usr/bin/chromium', '/usr/bin/chromium-browser'].find((p) => fs.existsSync(p));
if (!browserPath) { console.log('SKIP: no chromium (apt-get install chromium)'); process.exit(77); }
const iwerPath = path.join(nodeDir, 'node_modules/iwer/build/iwer.js');
if (!fs.existsSync(iwerPath)) { console.log('SKIP: iwer not installed (scripts/node-deps.sh)'); process.exit(77); }
if (!fs.existsSync(path.join(args.site, 'pp_web.wasm')) || !fs.existsSync(path.join(args.site, 'ar.js'))) {
  console.log(`SKIP: no web build in ${args.site} (make web)`); process.exit(77);
}
if (!fs.existsSync(args.view)) { console.log('SKIP: no puppet-view'); process.exit(77); }

const work = args.work;
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
let failures = 0;
const check = (ok, what) => { console.log(`${ok ? 'ok' : 'FAIL'}: ${what}`); if (!ok) failures++; };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const figures = {};

// ---- the native replay of the trace (the web build's configuration: no ODE) ----
const traceText = fs.readFileSync(args.trace, 'utf8');
const samples = traceText.split('\n').filter((l) => l && !l.startsWith('#') && !l.startsWith('puppet-trace'))
  .map((l) => l.trim().split(/\s+/).map(Number));
const DT = 1 / 60;
const nativeOut = path.join(work, 'native.jsonl');
const nr = spawnSync(args.run, [args.pack, '--sm', args.sm, '--trace', args.trace, '--dt', String(DT), '--out', nativeOut, '--quiet'],
                     { encoding: 'utf8', timeout: 120000 });
if (nr.status !== 0) { console.log(`FAIL: puppet-run exit ${nr.status}: ${nr.stderr}`); process.exit(1); }
const native = fs.readFileSync(nativeOut, 'utf8').trim().split('\n').map((l) => JSON.parse(l));
const seq = (states) => states.filter((s, i, a) => i === 0 || s !== a[i - 1]).join('>');

// ---- the server ----
const SECONDS = 240;
const child = spawn(args.view, [args.pack, '--sm', args.sm, '--phone', '--listen', '127.0.0.1:0', '--site', args.site,
  '--phone-seconds', String(SECONDS), '--no-qr'],
  { env: { ...process.env, XDG_CONFIG_HOME: path.join(work, 'config') }, stdio: ['ignore', 'pipe', 'inherit'] });
const killer = setTimeout(() => { console.log('FAIL: server did not exit in time'); child.kill('SIGKILL'); }, (SECONDS + 30) * 1000);
let base = '';
child.stdout.on('data', (d) => {
  const m = String(d).match(/the AR page[^:]*: (https:\/\/[^\s]+\/ar\/)/);
  if (m) base = m[1].replace(/\/\/[^:/]+:/, '//127.0.0.1:');
});
const exited = new Promise((r) => child.on('exit', (code, sig) => r({ code, sig })));
const t0 = Date.now();
while (!base && Date.now() - t0 < 20000) await sleep(50);
if (!base) { console.log('FAIL: puppet-view printed no /ar/ URL'); child.kill(); process.exit(1); }
console.log(`serving ${base}`);

// The puppet in a screenshot: saturated pixels (the puppet's colours; the backgrounds are
// grey floors and a pale sky) inside the page's projected box of the joints, widened by
// 50% (the mesh reaches past the joints), against outside it.
async function puppetPixels(page, file) {
  // the pose held while the screenshot and the box are taken (the puppet may be walking:
  // under a sanitizer build's load a screenshot takes long enough for it to leave its box);
  // two frames drawn after the freeze so that the screen shows the held pose
  await page.evaluate(() => window.ppPage.freeze(true));
  const f0 = await page.evaluate(() => window.ppPage.state().frames);
  await page.waitForFunction((f) => window.ppPage.state().frames >= f + 2, f0, { timeout: 30000 });
  // the statistics without the overlay (its buttons are saturated too), the file with it
  await page.evaluate(() => { document.getElementById('overlay').style.visibility = 'hidden'; });
  const png = await page.screenshot();
  const { box, rect } = await page.evaluate(() => ({ box: window.ppPage.state().box,
    rect: (() => { const r = document.getElementById('view').getBoundingClientRect(); return { x: r.x, y: r.y, w: r.width, h: r.height }; })() }));
  await page.evaluate(() => { document.getElementById('overlay').style.visibility = ''; });
  await page.screenshot({ path: file });
  await page.evaluate(() => window.ppPage.freeze(false));
  const img = decodePng(png);
  if (!box) return { inside: 0, outside: 0, area: 0, img };
  const sx = img.width / (await page.evaluate(() => innerWidth));
  const pad = 0.5;
  const bw = box.x1 - box.x0, bh = box.y1 - box.y0;
  const X0 = Math.floor((rect.x + (box.x0 - pad * bw) * rect.w) * sx), X1 = Math.ceil((rect.x + (box.x1 + pad * bw) * rect.w) * sx);
  const Y0 = Math.floor((rect.y + (box.y0 - pad * bh - 0.15 * bh) * rect.h) * sx), Y1 = Math.ceil((rect.y + (box.y1 + pad * bh) * rect.h) * sx);
  let inside = 0, outside = 0, area = 0;
  for (let y = 0; y < img.height; ++y)
    for (let x = 0; x < img.width; ++x) {
      const i = (y * img.width + x) * 4, r = img.data[i], g = img.data[i + 1], b = img.data[i + 2];
      const beige = Math.max(r, g, b) - Math.min(r, g, b) > 70;
      const inBox = x >= X0 && x <= X1 && y >= Y0 && y <= Y1;
      if (inBox) area++;
      if (beige) { if (inBox) inside++; else outside++; }
    }
  return { inside, outside, area, box: [X0, Y0, X1, Y1] };
}
// A small PNG decoder (8-bit RGB/RGBA, non-interlaced: what chromium writes).
function decodePng(buf) {
  let o = 8, width = 0, height = 0, ctype = 0;
  const idat = [];
  while (o < buf.length) {
    const len = buf.readUInt32BE(o), type = buf.toString('ascii', o + 4, o + 8), data = buf.subarray(o + 8, o + 8 + len);
    if (type === 'IHDR') { width = data.readUInt32BE(0); height = data.readUInt32BE(4); ctype = data[9]; }
    else if (type === 'IDAT') idat.push(data);
    o += 12 + len;
  }
  const bpp = ctype === 6 ? 4 : 3, raw = zlib.inflateSync(Buffer.concat(idat)), stride = width * bpp;
  const out = new Uint8Array(width * height * 4), prev = new Uint8Array(stride), cur = new Uint8Array(stride);
  for (let y = 0; y < height; ++y) {
    const f = raw[y * (stride + 1)], line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; ++x) {
      const a = x >= bpp ? cur[x - bpp] : 0, b = prev[x], c = x >= bpp ? prev[x - bpp] : 0;
      let v = line[x];
      if (f === 1) v += a; else if (f === 2) v += b; else if (f === 3) v += (a + b) >> 1;
      else if (f === 4) { const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c); v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c; }
      cur[x] = v & 255;
    }
    for (let x = 0; x < width; ++x) {
      out[(y * width + x) * 4] = cur[x * bpp]; out[(y * width + x) * 4 + 1] = cur[x * bpp + 1];
      out[(y * width + x) * 4 + 2] = cur[x * bpp + 2]; out[(y * width + x) * 4 + 3] = bpp === 4 ? cur[x * bpp + 3] : 255;
    }
    prev.set(cur);
  }
  return { width, height, data: out };
}

let browser;
try {
  browser = await chromium.launch({ executablePath: browserPath, headless: true, timeout: 60000,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'] });
  const phone = () => browser.newContext({ viewport: { width: 360, height: 640 }, deviceScaleFactor: 1, isMobile: true,
                                           hasTouch: true, ignoreHTTPSErrors: true });
  const waitMode = (page, mode, ms = 20000) => page.waitForFunction((m) => window.ppPage && window.ppPage.state().mode === m &&
    window.ppPage.state().frames > 3, mode, { timeout: ms });

  // ---- AR: iwer's device + our floor behind iwer's SEM interface ----
  {
    const ctx = await phone();
    // a virtual clock: every animation frame is 1/60 s of page time, however long the
    // software renderer takes, so that the XR frames step the character as puppet-run --dt
    // 1/60 does (installed before iwer, whose frame loop reads performance.now)
    await ctx.addInitScript(() => {
      const realRaf = window.requestAnimationFrame.bind(window);
      let virt = 0, pending = false, next = 1;
      let queue = new Map();
      performance.now = () => virt;
      window.requestAnimationFrame = (cb) => {
        const id = next++;
        queue.set(id, cb);
        if (!pending) { pending = true; realRaf(run); }
        return id;
      };
      window.cancelAnimationFrame = (id) => { queue.delete(id); };
      function run() {
        pending = false;
        virt += 1000 / 60;
        const q = queue;
        queue = new Map();
        for (const cb of q.values()) { try { cb(virt); } catch (e) { setTimeout(() => { throw e; }); } }
      }
    });
    await ctx.addInitScript({ path: iwerPath });
    await ctx.addInitScript(() => {
      // the synthetic environment: a floor at y = 0 (hit test), a plain camera image
      class FloorEnvironment {
        constructor() {
          this.trackedPlanes = new Set(); this.trackedMeshes = new Set();
          const c = this.environmentCanvas = document.createElement('canvas');
          c.width = 360; c.height = 640;
          c.style.position = 'absolute'; c.style.width = '100%'; c.style.height = '100%';
          const g = c.getContext('2d'), grad = g.createLinearGradient(0, 0, 0, 640);
          grad.addColorStop(0, '#5a5f66'); grad.addColorStop(0.45, '#6e6a63'); grad.addColorStop(1, '#4a453f');
          g.fillStyle = grad; g.fillRect(0, 0, 360, 640);
        }
        render() {}
        computeHitTestResults(m) { // the ray: origin = column 3, direction = -column 2
          const o = [m[12], m[13], m[14]], d = [-m[8], -m[9], -m[10]];
          if (!(d[1] < -1e-6)) return [];
          const t = -o[1] / d[1], hit = new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, o[0] + t * d[0], 0, o[2] + t * d[2], 1]);
          return [hit];
        }
      }
      const config = { ...IWER.metaQuest3, name: 'emulated phone', interactionMode: 'screen-space',
        supportedFeatures: [...IWER.metaQuest3.supportedFeatures, 'dom-overlay', 'hit-test'] };
      const d = new IWER.XRDevice(config);
      d.stereoEnabled = false;
      d.installRuntime({ forceInstall: true });
      d.installSEM(FloorEnvironment);
      // the phone 1.2 m up, looking 40 degrees down: the floor hit is 1.43 m ahead
      d.position.set(0, 1.2, 0);
      const a = -40 * Math.PI / 180;
      d.quaternion.set(Math.sin(a / 2), 0, 0, Math.cos(a / 2));
      window.__xrdevice = d;
    });
    const page = await ctx.newPage();
    page.on('pageerror', (e) => console.log(`page error: ${e.message}`));
    const tLoad = Date.now();
    await page.goto(`${base}index.html`);
    await page.waitForFunction(() => window.ppPage && window.ppPage.state().frames > 0, null, { timeout: 30000 });
    console.log(`AR page: first frame ${Date.now() - tLoad} ms wall after goto`);
    await page.waitForSelector('#start.show', { timeout: 10000 });
    const why = await page.textContent('#why');
    check(/WebXR AR is available/.test(why), `the page offers AR: "${why}"`);
    await page.click('#start');
    await waitMode(page, 'xr');
    await page.waitForFunction(() => window.ppPage.state().placed, null, { timeout: 10000 });
    const st0 = await page.evaluate(() => window.ppPage.state());
    check(/hit-test places/.test(st0.why), `AR mode says why: "${st0.why}"`);
    check(st0.meshes > 0, `the pack's meshes were decoded in WebAssembly (${st0.meshes})`);
    const P = st0.place;
    check(Math.abs(P.y) < 1e-4 && Math.abs(P.z + 1.2 / Math.tan(40 * Math.PI / 180)) < 0.02,
          `hit test placed the puppet on the floor at (${P.x.toFixed(2)}, ${P.y.toFixed(2)}, ${P.z.toFixed(2)})`);
    // the trace's phone path in the XR space: T(place) * Ry(yaw) * (trace pose)
    const path6 = samples.map((s) => {
      const c = Math.cos(P.yaw), sn = Math.sin(P.yaw);
      const x = c * s[1] + sn * s[3] + P.x, y = s[2] + P.y, z = -sn * s[1] + c * s[3] + P.z;
      const h = [0, Math.sin(P.yaw / 2), 0, Math.cos(P.yaw / 2)], q = [s[4], s[5], s[6], s[7]];
      const qm = [h[3] * q[0] + h[0] * q[3] + h[1] * q[2] - h[2] * q[1], h[3] * q[1] - h[0] * q[2] + h[1] * q[3] + h[2] * q[0],
                  h[3] * q[2] + h[0] * q[1] - h[1] * q[0] + h[2] * q[3], h[3] * q[3] - h[0] * q[0] - h[1] * q[1] - h[2] * q[2]];
      return [s[0], x, y, z, ...qm, s[8]];
    });
    // replay in the page, in real time: each animation frame sets the device's pose to the
    // trace at the elapsed time (before iwer's XR frame of the same tick) and the trace's
    // touch becomes pointer events on the screen
    const result = await page.evaluate(async (pathXR) => {
      const d = window.__xrdevice;
      const at = (t) => {
        let i = 0;
        while (i + 1 < pathXR.length && pathXR[i + 1][0] <= t) ++i;
        const a = pathXR[i], b = pathXR[Math.min(i + 1, pathXR.length - 1)];
        const u = b[0] > a[0] ? Math.min(1, Math.max(0, (t - a[0]) / (b[0] - a[0]))) : 0;
        const p = [1, 2, 3].map((k) => a[k] + (b[k] - a[k]) * u);
        let qa = a.slice(4, 8), qb = b.slice(4, 8);
        if (qa[0] * qb[0] + qa[1] * qb[1] + qa[2] * qb[2] + qa[3] * qb[3] < 0) qb = qb.map((v) => -v);
        let q = qa.map((v, k) => v + (qb[k] - v) * u);
        const n = Math.hypot(...q); q = q.map((v) => v / n);
        return { p, q, touch: a[8] };
      };
      const s0 = at(0);
      d.position.set(...s0.p); d.quaternion.set(...s0.q);
      await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
      window.ppPage.reset();
      const end = pathXR[pathXR.length - 1][0];
      const start = performance.now() + 1000 / 60; // the first tick below: trace time 0
      let touching = false;
      await new Promise((resolve) => {
        const tick = () => {
          const t = (performance.now() - start) / 1000;
          const s = at(Math.min(t, end));
          d.position.set(...s.p); d.quaternion.set(...s.q);
          if (!!s.touch !== touching) {
            touching = !!s.touch;
            document.getElementById('view').dispatchEvent(new PointerEvent(touching ? 'pointerdown' : 'pointerup',
              { bubbles: true, pointerType: 'touch', clientX: 180, clientY: 320 }));
          }
          if (t < end) requestAnimationFrame(tick); else resolve();
        };
        requestAnimationFrame(tick);
      });
      return { log: window.ppPage.log(), state: window.ppPage.state() };
    }, path6);
    fs.writeFileSync(path.join(work, 'ar-log.json'), JSON.stringify(result.log));
    const webSeq = seq(result.log.map((e) => e.state)), natSeq = seq(native.map((f) => f.state));
    check(webSeq === natSeq, `AR replay state sequence ${webSeq} (native ${natSeq}) over ${result.log.length} steps`);
    // delivered speed per 0.5 s bin, where both have one
    const bins = (rows, tk, vk) => {
      const b = new Map();
      for (const r of rows) { const v = r[vk]; if (!Number.isFinite(v)) continue; const k = Math.floor(r[tk] / 0.5); const e = b.get(k) || [0, 0]; e[0] += v; e[1]++; b.set(k, e); }
      return b;
    };
    const bw = bins(result.log, 't', 'delivered'), bn = bins(native, 't', 'delivered_speed');
    let worst = 0, n = 0, sw = 0, sn = 0;
    for (const [k, e] of bw) {
      const f = bn.get(k);
      if (!f || e[1] < 5 || f[1] < 5) continue;
      const a = e[0] / e[1], b = f[0] / f[1];
      worst = Math.max(worst, Math.abs(a - b)); sw += a; sn += b; n++;
    }
    check(n >= 6 && worst < 0.15, `AR delivered speed vs native over ${n} bins of 0.5 s: mean ${(sw / n).toFixed(3)} vs ${(sn / n).toFixed(3)} m/s, worst bin ${worst.toFixed(3)} m/s`);
    figures.ar_delivered = { web: sw / n, native: sn / n, worst_bin: worst, bins: n };
    const held = result.log.some((e) => e.held);
    check(held, 'the scripted touch grabbed the puppet (held frames in the log)');
    // a look from the side-front, 1.8 m away (the trace ends with the phone right behind it)
    await page.evaluate((P) => {
      // the puppet's root in the XR space: T(place) * Ry(yaw) * root
      const r = window.ppPage.state().root, c = Math.cos(P.yaw), sn = Math.sin(P.yaw);
      const cx = c * r[0] + sn * r[2] + P.x, cz = -sn * r[0] + c * r[2] + P.z;
      const d = window.__xrdevice, yaw = P.yaw + 2.3, dist = 1.8;
      const pos = [cx + Math.sin(yaw) * dist, 1.25, cz + Math.cos(yaw) * dist];
      const pitch = -Math.atan2(1.25 - 0.45, dist);
      const q = (ax, ay, az, a) => [ax * Math.sin(a / 2), ay * Math.sin(a / 2), az * Math.sin(a / 2), Math.cos(a / 2)];
      const a = q(0, 1, 0, yaw), b = q(1, 0, 0, pitch);
      const m = [a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1], a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
                 a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3], a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2]];
      d.position.set(...pos); d.quaternion.set(...m);
    }, P);
    await sleep(1500);
    const px = await puppetPixels(page, path.join(work, 'ar.png'));
    check(px.inside > 400 && px.inside > 5 * px.outside, `AR: the puppet is drawn (${px.inside} puppet pixels in its box, ${px.outside} outside)`);
    if (args.docs) fs.copyFileSync(path.join(work, 'ar.png'), path.join(args.docs, 'web-ar.png'));
    const ms = result.state.frameMs.filter(Number.isFinite);
    figures.ar_frame_ms_median = ms.sort((a, b) => a - b)[ms.length >> 1];
    await ctx.close();
  }

  // ---- magic window: device orientation (3DoF) ----
  {
    const ctx = await phone();
    await ctx.grantPermissions(['accelerometer', 'gyroscope', 'magnetometer']);
    const page = await ctx.newPage();
    page.on('pageerror', (e) => console.log(`page error: ${e.message}`));
    const cdp = await ctx.newCDPSession(page);
    // upright phone turned 30 degrees down (beta 60): from the rest point the ray meets the puppet
    const orient = (alpha) => cdp.send('DeviceOrientation.setDeviceOrientationOverride', { alpha, beta: 60, gamma: 0 });
    await orient(0);
    await page.goto(`${base}index.html`);
    await page.waitForFunction(() => window.ppPage && window.ppPage.state().frames > 0, null, { timeout: 30000 });
    figures.first_frame_ms = await page.evaluate(() => window.ppPage.state().firstFrameMs);
    figures.first_frame_timing = await page.evaluate(() => window.ppPage.state().timing);
    console.log(`first frame ${figures.first_frame_ms.toFixed(0)} ms after navigation start (magic-window page)`);
    // browsers that ask permission for the sensors (iOS, recent Chrome) show a button first
    await page.waitForFunction(() => window.ppPage && window.ppPage.state().frames > 0, null, { timeout: 30000 });
    if (await page.isVisible('#sensors.show')) await page.tap('#sensors');
    await waitMode(page, 'magic');
    const st = await page.evaluate(() => window.ppPage.state());
    check(/no WebXR AR.*3DoF/.test(st.why), `magic window says why: "${st.why}"`);
    const before = await page.evaluate(() => window.ppPage.state().pointing);
    check(before, 'the stick points at the puppet (grab outline)');
    await page.evaluate(() => window.ppPage.reset());
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x: 180, y: 420 }] });
    for (let i = 0; i <= 60; ++i) { await orient((360 - i * 0.75) % 360); await sleep(25); } // 45 degrees to the right
    await sleep(400);
    const px = await puppetPixels(page, path.join(work, 'magic.png'));
    const mid = await page.evaluate(() => window.ppPage.state());
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
    const log = await page.evaluate(() => window.ppPage.log());
    check(log.some((e) => e.held), `3DoF: the touch held the puppet (${log.filter((e) => e.held).length} steps)`);
    const moving = log.filter((e) => e.held && Number.isFinite(e.delivered) && e.delivered > 0.1).length;
    check(moving > 10, `3DoF: the turn walked it (${moving} steps delivering > 0.1 m/s; state ${mid.state})`);
    check(px.inside > 400 && px.inside > 5 * px.outside, `3DoF: the puppet is drawn (${px.inside} puppet pixels in its box, ${px.outside} outside)`);
    if (args.docs) fs.copyFileSync(path.join(work, 'magic.png'), path.join(args.docs, 'web-magic.png'));
    await ctx.close();
  }

  // ---- bad packs: a readable message on screen ----
  {
    const good = fs.readFileSync(path.join(args.site, 'puppet.pack'));
    const bad = Buffer.from(good); bad.fill(0x5a, 64, 256);
    fs.writeFileSync(path.join(args.site, 'test-truncated.pack'), good.subarray(0, 1000));
    fs.writeFileSync(path.join(args.site, 'test-corrupt.pack'), bad);
    const ctx = await phone();
    const page = await ctx.newPage();
    for (const [name, re] of [['test-truncated.pack', /truncated/], ['test-corrupt.pack', /corrupt|crc|checksum|CRC|bad/i],
                              ['missing.pack', /HTTP 404/]]) {
      await page.goto(`${base}index.html?pack=${name}`);
      await page.waitForSelector('#error.show', { timeout: 20000 });
      const msg = await page.textContent('#error');
      const visible = await page.isVisible('#error');
      check(visible && re.test(msg) && msg.includes(name), `${name}: on screen "${msg.replace(/\n/g, ' ')}"`);
      if (name === 'test-truncated.pack' && args.docs) await page.screenshot({ path: path.join(work, 'bad.png') });
    }
    fs.rmSync(path.join(args.site, 'test-truncated.pack'));
    fs.rmSync(path.join(args.site, 'test-corrupt.pack'));
    await ctx.close();
  }

  // ---- frame time (desktop mode, bench=1: glFinish per frame) ----
  {
    const ctx = await browser.newContext({ viewport: { width: 800, height: 450 }, ignoreHTTPSErrors: true });
    const page = await ctx.newPage();
    await page.goto(`${base}index.html?mode=desktop&bench=1&trace=demo.trace`);
    await page.waitForFunction(() => window.ppPage && window.ppPage.state().frames > 200, null, { timeout: 90000 });
    const ms = (await page.evaluate(() => window.ppPage.state().frameMs)).slice(20).sort((a, b) => a - b);
    figures.frame_ms_median_800x450 = ms[ms.length >> 1];
    console.log(`frame time at 800x450 (update + draw + a pixel read back): median ${figures.frame_ms_median_800x450.toFixed(2)} ms`);
    await ctx.close();
  }
} catch (e) {
  console.log(`FAIL: ${e.message.split('\n')[0]}`);
  failures++;
}
if (browser) await browser.close();
child.kill('SIGTERM');
await exited;
clearTimeout(killer);

// download size: what the page fetches, gzip-compressed
{
  const files = ['index.html', 'ar.js', 'mesh_worker.js', 'pp_shaders.js', 'pp_web.js', 'pp_web.wasm', 'puppet.pack', 'puppet.sm.yaml'];
  let raw = 0, gz = 0;
  for (const f of files) { const b = fs.readFileSync(path.join(args.site, f)); raw += b.length; gz += zlib.gzipSync(b, { level: 9 }).length; }
  figures.download_bytes = raw; figures.download_gzip_bytes = gz;
  console.log(`download: ${files.join(' + ')} = ${(raw / 1024).toFixed(0)} kB, ${(gz / 1024).toFixed(0)} kB gzipped`);
  check(gz < 1.5 * 1024 * 1024, `download under 1.5 MB gzipped (${(gz / 1048576).toFixed(2)} MB)`);
}
if (args.figures) fs.writeFileSync(args.figures, JSON.stringify(figures, null, 1) + '\n');
console.log(failures ? `${failures} failed` : 'all passed');
process.exit(failures ? 1 : 0);
