// phone_browser_test.mjs VIEW PACK SM RUN WORK [DOCS]: the real page in a real browser.
//
// Debian's chromium driven by playwright-core (pinned in tools/node) opens the page over
// HTTPS, trusting exactly the project's generated certificate (its SPKI hash), against
// `puppet-view --phone` headless on loopback:
//   6DoF: the WebXR device of `iwer` (pinned) is injected before the page loads; the page
//         starts an immersive-ar local-floor session and the test walks the emulated
//         phone 1 m forward while touching (a DevTools touch holds the screen).
//   3DoF: no WebXR AR in headless chromium; the page falls back to DeviceOrientation,
//         which the DevTools protocol emulates; the touch holds while the phone turns.
// Checks: the server got each stream (mode, poses, no drop but the expected), the
// character was held and moved the way the phone did, and the recorded session replays
// through puppet-run to the same frames (state sequence, delivered speed, joints).
// With DOCS, writes screenshots of the page in both modes there. Exit 0 / 1 / 77 skip.
import { spawn, spawnSync } from 'node:child_process';
import crypto from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

const [view, pack, sm, run, work, docs] = process.argv.slice(2);
const nodeDir = path.resolve(path.dirname(new URL(import.meta.url).pathname), '../../../tools/node');
const require = createRequire(path.join(nodeDir, 'package.json'));
let chromium;
try { ({ chromium } = require('playwright-core')); } catch { console.log('SKIP: playwright-core not installed'); process.exit(77); }
const browserPath = ['/usr/bin/chromium', '/usr/bin/chromium-browser'].find((p) => fs.existsSync(p));
if (!browserPath) { console.log('SKIP: no chromium (apt-get install chromium)'); process.exit(77); }
const iwerPath = path.join(nodeDir, 'node_modules/iwer/build/iwer.js');
if (!fs.existsSync(iwerPath)) { console.log('SKIP: iwer not installed'); process.exit(77); }

fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const files = { frames: path.join(work, 'frames.jsonl'), stats: path.join(work, 'stats.json'),
                trace: path.join(work, 'session.trace'), replay: path.join(work, 'replay.jsonl') };
let failures = 0;
const check = (ok, what) => { console.log(`${ok ? 'ok' : 'FAIL'}: ${what}`); if (!ok) failures++; };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

const SECONDS = 45; // a ceiling: the test stops the server once the browser is done (loaded machines start chromium slowly)
const child = spawn(view, [pack, '--sm', sm, '--phone', '--listen', '127.0.0.1:0', '--phone-seconds', String(SECONDS),
  '--phone-frames', files.frames, '--phone-stats', files.stats, '--record', files.trace, '--no-qr'],
  { env: { ...process.env, XDG_CONFIG_HOME: path.join(work, 'config') }, stdio: ['ignore', 'pipe', 'inherit'] });
const killer = setTimeout(() => { console.log('FAIL: server did not exit in time'); child.kill('SIGKILL'); }, (SECONDS + 25) * 1000);
const tokens = [];
let port = 0;
child.stdout.on('data', (d) => {
  for (const m of String(d).matchAll(/phone: open https:\/\/127\.0\.0\.1:(\d+)\/\?t=([0-9a-f]{32})/g)) {
    port = Number(m[1]);
    tokens.push(m[2]);
  }
});
const exited = new Promise((r) => child.on('exit', (code, sig) => r({ code, sig })));
const t0 = Date.now();
while (!tokens.length && Date.now() - t0 < 15000) await sleep(50);
if (!tokens.length) { console.log('FAIL: no URL'); child.kill(); process.exit(1); }

const pem = fs.readFileSync(path.join(work, 'config/puppetphone/puppetphone-cert.pem'), 'utf8');
const spki = crypto.createHash('sha256')
  .update(new crypto.X509Certificate(pem).publicKey.export({ type: 'spki', format: 'der' })).digest('base64');
let browser;
const marks = {};
try {
  browser = await chromium.launch({ executablePath: browserPath, headless: true, timeout: 30000,
    args: ['--no-sandbox', `--ignore-certificate-errors-spki-list=${spki}`, '--use-fake-ui-for-media-stream'] });
  const phoneContext = async () => {
    const ctx = await browser.newContext({ viewport: { width: 390, height: 760 }, deviceScaleFactor: 2,
                                           isMobile: true, hasTouch: true });
    // record the page's vibrations (headless chromium has no vibrator)
    await ctx.addInitScript(() => { window.__buzz = []; navigator.vibrate = (p) => { window.__buzz.push(p); return true; }; });
    return ctx;
  };
  const touch = (cdp, type) => cdp.send('Input.dispatchTouchEvent',
    { type, touchPoints: type === 'touchEnd' ? [] : [{ x: 195, y: 420 }] });

  // ---- 6DoF (iwer) ----
  {
    const ctx = await phoneContext();
    await ctx.addInitScript({ path: iwerPath });
    await ctx.addInitScript(() => {
      const d = new IWER.XRDevice(IWER.metaQuest3);
      d.installRuntime({ forceInstall: true }); // over chromium's own navigator.xr (no AR device)
      d.position.set(0, 1.2, 0);
      window.__xrdevice = d;
    });
    const page = await ctx.newPage();
    const cdp = await ctx.newCDPSession(page);
    await page.goto(`https://127.0.0.1:${port}/?t=${tokens[tokens.length - 1]}`);
    await page.waitForSelector('#start.show', { timeout: 10000 });
    await page.click('#start');
    await page.waitForFunction(() => /6DoF/.test(document.getElementById('mode').textContent), null, { timeout: 10000 });
    await page.waitForFunction(() => /connected/.test(document.getElementById('status').textContent), null, { timeout: 10000 });
    await sleep(500);
    await touch(cdp, 'touchStart');
    // walk the phone 1 m forward (the device looks along -Z) in 2 s
    for (let i = 0; i <= 80; ++i) {
      await page.evaluate((z) => window.__xrdevice.position.set(0, 1.2, z), -i / 80);
      await sleep(25);
    }
    await sleep(300);
    if (docs) await page.screenshot({ path: path.join(docs, 'phone-6dof.png') });
    await touch(cdp, 'touchEnd');
    await sleep(400);
    const buzz = await page.evaluate(() => window.__buzz);
    check(buzz.includes(30) && buzz.includes(12), `6DoF: the phone buzzed on grab and release (${JSON.stringify(buzz)})`);
    await ctx.close();
    await sleep(600);
  }
  // ---- 3DoF ----
  {
    const ctx = await phoneContext();
    const page = await ctx.newPage();
    const cdp = await ctx.newCDPSession(page);
    // the phone upright (beta 90), looking along its heading (alpha)
    const orient = (alpha) => cdp.send('DeviceOrientation.setDeviceOrientationOverride', { alpha, beta: 90, gamma: 0 });
    await orient(0);
    await ctx.grantPermissions(['accelerometer', 'gyroscope', 'magnetometer']);
    await page.goto(`https://127.0.0.1:${port}/?t=${tokens[tokens.length - 1]}`);
    await page.waitForFunction(() => /connected/.test(document.getElementById('status').textContent), null, { timeout: 10000 });
    // browsers that ask permission for the sensors (iOS, recent Chrome) show a button first
    await sleep(300);
    if (await page.isVisible('#start.show')) await page.tap('#start');
    await page.waitForFunction(() => /3DoF/.test(document.getElementById('mode').textContent), null, { timeout: 5000 });
    const why = await page.textContent('#why');
    check(/WebXR|immersive-ar/.test(why), `3DoF page says why: "${why}"`);
    await sleep(500);
    marks.grab3 = true;
    await touch(cdp, 'touchStart');
    for (let i = 0; i <= 60; ++i) { await orient((360 - i * 0.75) % 360); await sleep(25); } // turn 45 degrees to the right
    await sleep(300);
    if (docs) await page.screenshot({ path: path.join(docs, 'phone-3dof.png') });
    await touch(cdp, 'touchEnd');
    await sleep(400);
    const status = await page.textContent('#status');
    check(/character: \w+/.test(status), `3DoF page shows the character: "${status.replace(/\n/g, ' | ')}"`);
    await ctx.close();
    await sleep(600);
  }

} catch (e) {
  console.log(`FAIL: ${e.message.split('\n')[0]}`);
  failures++;
}
if (browser) await browser.close();
child.kill('SIGTERM'); // no need to wait for --phone-seconds
const ex = await exited;
clearTimeout(killer);
check(ex.code === 0, `server exit ${ex.code} ${ex.sig || ''}`);
if (!fs.existsSync(files.stats)) { console.log('FAIL: no stats'); process.exit(1); }
const st = JSON.parse(fs.readFileSync(files.stats, 'utf8'));
console.log('counters:', JSON.stringify(st));
check(st.pairings === 2 && st.hellos >= 2, `two pages paired (${st.pairings}), hellos ${st.hellos}`);
check(st.poses > 150, `${st.poses} poses received`);
const badDrops = ['malformed', 'oversize', 'nonfinite', 'range', 'order', 'rate'].filter((k) => st.drops[k] > 0);
check(badDrops.length === 0, `the page sends nothing the server drops (${badDrops.map((k) => k + ' ' + st.drops[k]).join(', ') || 'none'})`);

const frames = fs.readFileSync(files.frames, 'utf8').trim().split('\n').map((l) => JSON.parse(l));
// 3DoF: the phone stays at the rest point and its touch held the character
const still = frames.filter((f) => f.mode === '3dof' && f.touch && Math.abs(f.phone[2] + 1) < 1e-6 && Math.abs(f.phone[0]) < 1e-6);
const heldStill = still.filter((f) => f.held);
check(heldStill.length > 20, `3DoF: held for ${heldStill.length} frames with the phone at the pivot`);
// 6DoF: the phone walked forward ~1 m while holding, the character came along
const moving = frames.filter((f) => f.mode === '6dof' && f.touch && f.phone[2] > -0.9);
const heldMoving = moving.filter((f) => f.held);
check(heldMoving.length > 20, `6DoF: held for ${heldMoving.length} frames while the phone moved`);
if (heldMoving.length) {
  const zMax = Math.max(...heldMoving.map((f) => f.phone[2]));
  check(zMax > -0.2, `6DoF: the phone reached z = ${zMax.toFixed(2)} (1 m forward from -1)`);
  const root0 = frames.find((f) => f.mode === '6dof' && f.touch).joints[0][2], rootEnd = heldMoving.at(-1).joints[0][2];
  check(rootEnd - root0 > 0.5, `6DoF: the character came ${(rootEnd - root0).toFixed(2)} m along`);
}
const r = spawnSync(run, [pack, '--sm', sm, '--trace', files.trace, '--dt', '0.015625', '--out', files.replay, '--quiet'],
                    { encoding: 'utf8', timeout: 60000 });
check(r.status === 0, `puppet-run replay exit ${r.status} ${r.stderr || ''}`);
if (r.status === 0) {
  const rep = fs.readFileSync(files.replay, 'utf8').trim().split('\n').map((l) => JSON.parse(l));
  const keys = ['t', 'state', 'held', 'p', 'u', 'u_proj', 'speed_factor', 'joints'];
  let differ = -1;
  for (let i = 0; i < frames.length && differ < 0; ++i)
    if (!rep[i] || keys.some((k) => JSON.stringify(rep[i][k]) !== JSON.stringify(frames[i][k]))) differ = i;
  check(differ < 0, differ < 0 ? `replay of the browser session: ${frames.length} frames identical` : `replay differs at frame ${differ}`);
  const seq = (fs_) => fs_.map((f) => f.state).filter((s, i, a) => i === 0 || s !== a[i - 1]).join('>');
  check(seq(rep.slice(0, frames.length)) === seq(frames), `state sequence ${seq(frames)}`);
  const speed = (fs_) => fs_.map((f) => f.delivered_speed).filter(Number.isFinite);
  const sp = speed(rep.slice(0, frames.length));
  if (sp.length) console.log(`delivered speed in the replay: max ${Math.max(...sp).toFixed(2)} m/s`);
}
console.log(failures ? `${failures} failed` : 'all passed');
process.exit(failures ? 1 : 0);
