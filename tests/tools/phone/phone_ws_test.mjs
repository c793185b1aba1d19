// phone_ws_test.mjs VIEW PACK SM RUN WORK: the phone bridge against the real server.
//
// Starts `puppet-view --phone` headless on loopback (any free port), talks to it with a real
// WebSocket client (node `ws`, pinned in tools/node) over TLS with the project's generated
// certificate as the only trusted CA, and checks: the page is served; handshakes without
// or with a wrong token are refused; the token is one-time; a second controller is refused;
// oversized, malformed, binary, NaN, out-of-range, stale and out-of-order messages and a
// flood beyond the rate limit are dropped and counted; a disconnect mid-grab and a silence
// release the grab; a reconnect with the session works and cannot re-grab before a lift;
// another protocol version is told bye. Then, on the character's frames: no bad pose ever
// reached the runtime, the grab and the releases happened, and the recorded session
// replays through puppet-run to the same frames. Exit 0 pass, 1 fail, 77 skip.
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import https from 'node:https';
import path from 'node:path';
import { createRequire } from 'node:module';

const [view, pack, sm, run, work] = process.argv.slice(2);
const require = createRequire(path.resolve(path.dirname(new URL(import.meta.url).pathname), '../../../tools/node/package.json'));
let WebSocket;
try { WebSocket = require('ws'); } catch { console.log('SKIP: node ws not installed (scripts/node-deps.sh)'); process.exit(77); }

fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const files = { frames: path.join(work, 'frames.jsonl'), stats: path.join(work, 'stats.json'),
                trace: path.join(work, 'session.trace'), replay: path.join(work, 'replay.jsonl') };
let failures = 0;
const check = (ok, what) => { console.log(`${ok ? 'ok' : 'FAIL'}: ${what}`); if (!ok) failures++; };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

const SECONDS = 9;
const child = spawn(view, [pack, '--sm', sm, '--phone', '--listen', '127.0.0.1:0', '--phone-seconds', String(SECONDS),
  '--phone-frames', files.frames, '--phone-stats', files.stats, '--record', files.trace, '--no-qr'],
  { env: { ...process.env, XDG_CONFIG_HOME: path.join(work, 'config') }, stdio: ['ignore', 'pipe', 'inherit'] });
const killer = setTimeout(() => { console.log('FAIL: server did not exit in time'); child.kill('SIGKILL'); }, (SECONDS + 20) * 1000);
let out = '';
const tokens = [];
let port = 0;
const waiters = [];
child.stdout.on('data', (d) => {
  out += d;
  for (const m of String(d).matchAll(/phone: open https:\/\/127\.0\.0\.1:(\d+)\/\?t=([0-9a-f]{32})/g)) {
    port = Number(m[1]);
    tokens.push(m[2]);
  }
  waiters.splice(0).forEach((w) => w());
});
const exited = new Promise((r) => child.on('exit', (code, sig) => r({ code, sig })));
async function waitFor(pred, ms, what) {
  const t0 = Date.now();
  while (!pred()) {
    if (Date.now() - t0 > ms) throw new Error(`timeout waiting for ${what}`);
    await Promise.race([new Promise((r) => waiters.push(r)), sleep(20)]);
  }
}

// A phone: answers pings with its own clock (offset from ours), streams poses.
const PHONE_OFFSET_MS = 123456.0;
const phoneNow = () => performance.now() + PHONE_OFFSET_MS;
function connect(query, ca) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(`wss://127.0.0.1:${port}/ws${query}`, 'puppetphone', { ca, handshakeTimeout: 3000 });
    const c = { ws, seq: 0, welcome: null, pongs: 0, bye: null, states: [] };
    ws.on('message', (data, binary) => {
      const text = String(data);
      const f = text.split(' ');
      if (f[0] === 'welcome') { c.welcome = { session: f[2], slot: Number(f[3]) }; resolve(c); }
      else if (f[0] === 'ping') { ws.send(`pong ${f[1]} ${f[2]} ${phoneNow().toFixed(3)}`); c.pongs++; }
      else if (f[0] === 'bye') c.bye = f[1];
      else if (f[0] === 'state') c.states.push(f);
    });
    ws.on('error', (e) => reject(e));
    ws.on('close', () => { c.closed = true; reject(new Error('closed before welcome')); });
  });
}
function pose(c, { x = 0, z = -1, touch = 0, t = phoneNow(), q = [0, 1, 0, 0] } = {}) {
  c.ws.send(`pose ${++c.seq} ${t.toFixed(3)} ${x.toFixed(5)} 1.20000 ${z.toFixed(5)} ${q.join(' ')} ${touch}`);
}
async function stream(c, ms, f) { // 60 Hz
  const t0 = Date.now();
  while (Date.now() - t0 < ms) { pose(c, f((Date.now() - t0) / 1000)); await sleep(16); }
}
const refused = async (query, ca) => { try { const c = await connect(query, ca); c.ws.close(); return false; } catch { return true; } };

try {
  await waitFor(() => tokens.length > 0, 15000, 'the URL on stdout');
  const certPath = path.join(work, 'config', 'puppetphone', 'puppetphone-cert.pem');
  const ca = fs.readFileSync(certPath);
  check(/generated a self-signed certificate/.test(out), 'certificate generated on first run');
  // the page, over HTTPS, trusted through the generated certificate
  const page = await new Promise((resolve, reject) => {
    https.get({ host: '127.0.0.1', port, path: `/?t=${tokens[0]}`, ca }, (res) => {
      let b = ''; res.on('data', (d) => (b += d)); res.on('end', () => resolve({ status: res.statusCode, body: b }));
    }).on('error', reject);
  });
  check(page.status === 200 && /PuppetPhone/.test(page.body), `GET / serves the page (status ${page.status})`);
  // handshakes
  check(await refused('', ca), 'no token: refused');
  check(await refused('?t=0123456789abcdef0123456789abcdef', ca), 'wrong token: refused');
  const first = tokens[0];
  const a = await connect(`?t=${first}`, ca);
  check(a.welcome && a.welcome.session.length === 32, `paired, session ${a.welcome && a.welcome.session.slice(0, 6)}...`);
  await waitFor(() => tokens.length > 1, 3000, 'a new token');
  check(await refused(`?t=${first}`, ca), 'the pairing token is one-time');
  check(await refused(`?t=${tokens[tokens.length - 1]}`, ca), 'a second controller is refused (--controllers 1)');
  a.ws.send('hello 1 6dof');
  await waitFor(() => a.pongs >= 2, 3000, 'pings');
  await sleep(100);
  // lift, then hold the touch: grab, walk forward
  await stream(a, 300, () => ({ x: 0, touch: 0 }));
  let z = -1;
  await stream(a, 900, (s) => ({ x: 0, z: (z = -1 + 0.6 * s), touch: 1 }));
  // bad messages in the middle of the grab: none may reach the runtime
  a.ws.send('x'.repeat(400));                                          // oversize
  a.ws.send('pose 1 2');                                               // malformed
  a.ws.send(Buffer.from('pose 1 2 3'), { binary: true });              // binary frame
  pose(a, { x: NaN, z, touch: 1 });                                    // NaN
  pose(a, { x: 5000, z, touch: 1 });                                   // out of range
  pose(a, { x: 55.5, z, touch: 1, t: phoneNow() - 2000 });             // stale (2 s old)
  a.ws.send(`pose 1 ${phoneNow().toFixed(3)} 44.4 1.2 ${z} 0 1 0 0 1`); // sequence going back
  a.ws.send(`pose ${a.seq + 1} ${phoneNow().toFixed(3)} 0 1.2 ${z} 0 1 0 0 7`); // touch 7: malformed
  await stream(a, 300, () => ({ x: 0, z, touch: 1 }));
  // flood: 3000 valid poses back to back (the rate limit is 250/s)
  for (let i = 0; i < 3000; ++i) pose(a, { x: 0, z, touch: 1, t: phoneNow() + i * 1e-3 });
  await sleep(150);
  // keep streaming until the viewer reports the character held (state messages), then
  // disconnect mid-grab (no close handshake)
  const tHeld = Date.now();
  do await stream(a, 100, () => ({ x: 0, z, touch: 1 }));
  while (!(a.states.length && a.states.at(-1)[2] === '1') && Date.now() - tHeld < 3000);
  check(a.states.at(-1)[2] === '1', 'held before the disconnect (state message)');
  a.ws.terminate();
  await sleep(400);
  // reconnect with the session: the finger is still down, it must lift before it grabs
  const b = await connect(`?s=${a.welcome.session}`, ca);
  check(b.welcome.slot === a.welcome.slot, 'reconnect with the session takes the same slot');
  b.ws.send('hello 1 3dof');
  await waitFor(() => b.pongs >= 2, 3000, 'pings after reconnect');
  await sleep(100);
  await stream(b, 500, () => ({ x: 0.05, z, touch: 1 }));   // latched: no grab
  await stream(b, 200, () => ({ x: 0.05, z, touch: 0 }));
  await stream(b, 700, () => ({ x: 0.1, z, touch: 1 }));   // grabs again
  await sleep(600);                                         // silence > 250 ms: let go
  await stream(b, 200, () => ({ x: 0.1, z, touch: 0 }));
  check(b.states.length > 5 && b.states.some((s) => s[1] !== '-'), `the page gets the character's state (${b.states.at(-1)})`);
  b.ws.close();
  await sleep(300);
  // another protocol version: bye
  const c = await connect(`?t=${tokens[tokens.length - 1]}`, ca);
  c.ws.send('hello 2 6dof');
  await sleep(300);
  check(c.bye === 'version', `hello 2: bye ${c.bye}`);
} catch (e) {
  console.log(`FAIL: ${e.message}`);
  failures++;
}
const ex = await exited;
clearTimeout(killer);
check(ex.code === 0, `server exit ${ex.code} ${ex.sig || ''}`);
if (!fs.existsSync(files.stats) || !fs.existsSync(files.frames)) {
  console.log('FAIL: no stats or frames'); process.exit(1);
}
const st = JSON.parse(fs.readFileSync(files.stats, 'utf8'));
console.log('counters:', JSON.stringify(st));
check(st.refused_token >= 3, `refused_token ${st.refused_token} >= 3 (none, wrong, reused)`);
check(st.refused_busy >= 1, `refused_busy ${st.refused_busy} >= 1`);
check(st.pairings === 2 && st.connects === 3, `pairings ${st.pairings} = 2, connects ${st.connects} = 3`);
check(st.drops.oversize >= 1, `oversize ${st.drops.oversize}`);
check(st.drops.malformed >= 3, `malformed ${st.drops.malformed} >= 3 (syntax, binary, touch 7)`);
check(st.drops.nonfinite >= 1, `nonfinite ${st.drops.nonfinite}`);
check(st.drops.range >= 1, `range ${st.drops.range}`);
check(st.drops.stale >= 1, `stale ${st.drops.stale}`);
check(st.drops.order >= 1, `order ${st.drops.order}`);
check(st.drops.rate >= 2000, `rate ${st.drops.rate} >= 2000 of a 3000 flood`);
check(st.releases_disconnect >= 1, `releases_disconnect ${st.releases_disconnect}`);
check(st.releases_silence >= 1, `releases_silence ${st.releases_silence}`);
check(st.refused_version === 1, `refused_version ${st.refused_version}`);

const frames = fs.readFileSync(files.frames, 'utf8').trim().split('\n').map((l) => JSON.parse(l));
check(frames.length > 64 * (SECONDS - 2), `${frames.length} frames`);
const bad = frames.filter((f) => !f.phone.every(Number.isFinite) || Math.abs(f.phone[0]) > 1.0 || Math.abs(f.phone[1] - 1.2) > 1e-3 ||
                                 f.phone[2] < -1.01 || f.phone[2] > 1.0);
check(bad.length === 0, `no frame saw a bad pose (${bad.length} did${bad.length ? ': ' + JSON.stringify(bad[0].phone) : ''})`);
check(frames.every((f) => f.joints.every((j) => j.every(Number.isFinite))), 'every joint finite');
const heldIdx = frames.map((f, i) => (f.held ? i : -1)).filter((i) => i >= 0);
check(heldIdx.length > 30, `the character was held (${heldIdx.length} frames)`);
const latched = frames.filter((f) => Math.abs(f.phone[0] - 0.05) < 1e-6 && f.touch);
check(latched.length === 0, `no re-grab before the lift after the reconnect (${latched.length} frames)`);
const regrab = frames.filter((f) => Math.abs(f.phone[0] - 0.1) < 1e-6 && f.held);
check(regrab.length > 10, `grabbed again after the lift (${regrab.length} frames)`);
// held -> released transitions: the disconnect and the silence
let releases = 0;
for (let i = 1; i < frames.length; ++i) if (frames[i - 1].held && !frames[i].held) releases++;
check(releases >= 2, `${releases} releases in the frames (disconnect, silence)`);
const states = [...new Set(frames.map((f) => f.state))];
check(!states.includes('ragdoll'), `no ragdoll pop on a release (states: ${states.join(', ')})`);
const lat = frames.filter((f) => f.touch).map((f) => f.latency_ms).sort((x, y) => x - y);
if (lat.length) console.log(`latency phone -> frame: median ${lat[lat.length >> 1].toFixed(1)} ms (loopback)`);

// the recorded session replays through puppet-run to the same frames
const r = spawnSync(run, [pack, '--sm', sm, '--trace', files.trace, '--dt', '0.015625', '--out', files.replay, '--quiet'],
                    { encoding: 'utf8', timeout: 60000 });
check(r.status === 0, `puppet-run replay exit ${r.status} ${r.stderr || ''}`);
if (r.status === 0) {
  const rep = fs.readFileSync(files.replay, 'utf8').trim().split('\n').map((l) => JSON.parse(l));
  const keys = ['t', 'state', 'held', 'p', 'u', 'u_proj', 'speed_factor', 'joints'];
  let differ = -1;
  for (let i = 0; i < frames.length && differ < 0; ++i)
    if (!rep[i] || keys.some((k) => JSON.stringify(rep[i][k]) !== JSON.stringify(frames[i][k]))) differ = i;
  check(rep.length === frames.length + 1, `replay ${rep.length} frames = live ${frames.length} + the closing hold`);
  check(differ < 0, differ < 0 ? 'replay frames identical to the live ones' : `replay differs at frame ${differ}`);
}
// --controllers 2: two phones connect; the one holding the touch drives, the other takes
// over once it lets go
{
  const work2 = path.join(work, 'two');
  fs.mkdirSync(work2, { recursive: true });
  const frames2 = path.join(work2, 'frames.jsonl'), stats2 = path.join(work2, 'stats.json');
  const srv = spawn(view, [pack, '--sm', sm, '--phone', '--listen', '127.0.0.1:0', '--controllers', '2', '--phone-seconds', '5',
    '--phone-frames', frames2, '--phone-stats', stats2, '--no-qr'],
    { env: { ...process.env, XDG_CONFIG_HOME: path.join(work, 'config') }, stdio: ['ignore', 'pipe', 'inherit'] });
  const ex2 = new Promise((r) => srv.on('exit', (code) => r(code)));
  tokens.length = 0;
  srv.stdout.on('data', (d) => {
    for (const m of String(d).matchAll(/phone: open https:\/\/127\.0\.0\.1:(\d+)\/\?t=([0-9a-f]{32})/g)) {
      port = Number(m[1]);
      tokens.push(m[2]);
    }
    waiters.splice(0).forEach((w) => w());
  });
  try {
    await waitFor(() => tokens.length > 0, 15000, 'the URL (two controllers)');
    const ca = fs.readFileSync(path.join(work, 'config', 'puppetphone', 'puppetphone-cert.pem'));
    const a = await connect(`?t=${tokens[0]}`, ca);
    await waitFor(() => tokens.length > 1, 3000, 'a second token');
    const b = await connect(`?t=${tokens[1]}`, ca);
    check(a.welcome.slot === 0 && b.welcome.slot === 1, 'two controllers paired in slots 0 and 1');
    a.ws.send('hello 1 6dof');
    b.ws.send('hello 1 3dof');
    await waitFor(() => a.pongs >= 2 && b.pongs >= 2, 3000, 'pings (two controllers)');
    await sleep(100);
    const both = async (ms, fa, fb) => { const t0 = Date.now(); while (Date.now() - t0 < ms) { pose(a, fa); pose(b, fb); await sleep(16); } };
    await both(300, { x: 0, touch: 0 }, { x: 0.05, touch: 0 });
    await both(800, { x: 0, touch: 1 }, { x: 0.05, touch: 0 });   // a holds: a drives
    await both(300, { x: 0, touch: 0 }, { x: 0.05, touch: 0 });
    await both(300, { x: -0.02, touch: 0 }, { x: 0.05, touch: 0 });
    a.ws.close();                                                  // a leaves: b drives
    const t0 = Date.now();
    while (Date.now() - t0 < 800) { pose(b, { x: 0.05, touch: 1 }); await sleep(16); }
    b.ws.close();
  } catch (e) {
    console.log(`FAIL: two controllers: ${e.message}`);
    failures++;
  }
  check((await ex2) === 0, 'two-controller server exit 0');
  const fr = fs.readFileSync(frames2, 'utf8').trim().split('\n').map((l) => JSON.parse(l));
  const st2 = JSON.parse(fs.readFileSync(stats2, 'utf8'));
  check(st2.refused_busy === 0 && st2.pairings === 2, `two controllers: refused_busy ${st2.refused_busy}, pairings ${st2.pairings}`);
  const aDrives = fr.filter((f) => f.touch && Math.abs(f.phone[0]) < 1e-6 && f.held).length;
  const bDrives = fr.filter((f) => f.touch && Math.abs(f.phone[0] - 0.05) < 1e-6).length;
  const mixed = fr.filter((f) => f.touch && Math.abs(f.phone[0]) > 1e-6 && Math.abs(f.phone[0] - 0.05) > 1e-6).length;
  check(aDrives > 20, `the phone holding the touch drives (${aDrives} frames held by a)`);
  check(bDrives > 20, `the other phone takes over when it leaves (${bDrives} frames touched by b)`);
  check(mixed === 0, `no touching frame mixes the two phones (${mixed})`);
}
console.log(failures ? `${failures} failed` : 'all passed');
process.exit(failures ? 1 : 0);
