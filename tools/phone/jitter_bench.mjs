// jitter_bench.mjs VIEW PACK SM TRACE [SECONDS]: latency and smoothness of the phone bridge
// under Wi-Fi-like jitter, measured through the real loopback server.
//
// Streams the first SECONDS (default 8) of a recorded phone path (a puppet trace, e.g.
// content/puppet/traces/speed_sweep.trace) to `puppet-view --phone` headless, as a phone
// would (ping/pong, hello, poses at the trace's rate, timestamped at capture), twice:
// without jitter and with each packet held back by 20 +- 20 ms (uniform; TCP keeps the
// order, so a late packet delays the ones behind it: bursts). From the viewer's frames
// (the pose each runtime step used) it reports, per run:
//   latency  median and p95 of phone capture -> runtime step (the HUD's figure)
//   added    the part of it the bridge adds on top of the network (latency - mean transit)
//   jerk     rms third difference of the stick position per step, m/s^3
// and, as the baseline measured in the same run, the same figures for "use the newest
// packet that has arrived" (no timeline), computed from the packets' arrival times.
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';

const [view, pack, sm, tracePath, secondsArg] = process.argv.slice(2);
if (!tracePath) { console.error('usage: jitter_bench.mjs VIEW PACK SM TRACE [SECONDS]'); process.exit(2); }
const SECONDS = Number(secondsArg || 8);
const require = createRequire(path.resolve(path.dirname(new URL(import.meta.url).pathname), '../node/package.json'));
const WebSocket = require('ws');
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

const samples = fs.readFileSync(tracePath, 'utf8').split('\n').map((l) => l.replace(/#.*/, '').trim())
  .filter((l) => l && !l.startsWith('puppet-trace')).map((l) => l.split(/\s+/).map(Number));
const t0 = samples[0][0];
const path0 = samples.filter((s) => s[0] - t0 <= SECONDS).map((s) => ({ t: s[0] - t0, p: [s[1], s[2], s[3]], q: s.slice(4, 8), touch: s[8] }));
const at = (t) => { // the recorded path at time t (linear)
  if (t <= path0[0].t) return path0[0].p;
  for (let i = 1; i < path0.length; ++i) if (path0[i].t >= t) {
    const a = path0[i - 1], b = path0[i], w = (t - a.t) / (b.t - a.t);
    return a.p.map((v, k) => v + (b.p[k] - v) * w);
  }
  return path0.at(-1).p;
};

function rng(seed) { let s = seed >>> 0; return () => ((s = (s * 1664525 + 1013904223) >>> 0) / 4294967296); }

async function runOnce(jitterMs) {
  const work = fs.mkdtempSync(path.join(os.tmpdir(), 'pp-jitter-'));
  const frames = path.join(work, 'frames.jsonl');
  const child = spawn(view, [pack, '--sm', sm, '--phone', '--listen', '127.0.0.1:0', '--phone-seconds', String(SECONDS + 6),
    '--phone-frames', frames, '--no-qr'],
    { env: { ...process.env, XDG_CONFIG_HOME: path.join(work, 'config') }, stdio: ['ignore', 'pipe', 'inherit'] });
  let url = null;
  child.stdout.on('data', (d) => { const m = /phone: open (https:\/\/\S+)/.exec(String(d)); if (m && !url) url = m[1]; });
  while (!url) await sleep(20);
  const u = new URL(url);
  const ca = fs.readFileSync(path.join(work, 'config/puppetphone/puppetphone-cert.pem'));
  const ws = new WebSocket(`wss://127.0.0.1:${u.port}/ws?t=${u.searchParams.get('t')}`, 'puppetphone', { ca });
  let pongs = 0;
  ws.on('message', (m) => { const f = String(m).split(' '); if (f[0] === 'ping') { ws.send(`pong ${f[1]} ${f[2]} ${performance.now().toFixed(3)}`); pongs++; } });
  await new Promise((r) => ws.on('open', r));
  ws.send('hello 1 6dof');
  while (pongs < 3) await sleep(10);
  const rand = rng(42);
  const start = performance.now() + 200;
  const arrivals = [];
  let lastSend = 0, seq = 0;
  for (const s of path0) {
    const capture = start + s.t * 1000;
    const send = Math.max(lastSend, capture + (jitterMs ? jitterMs + (rand() * 2 - 1) * jitterMs : 0));
    lastSend = send;
    while (performance.now() < send - 1) await sleep(Math.min(4, send - performance.now() - 1));
    while (performance.now() < send) { /* spin the last ms */ }
    ws.send(`pose ${++seq} ${capture.toFixed(3)} ${s.p.map((v) => v.toFixed(5)).join(' ')} ${s.q.join(' ')} ${s.touch}`);
    arrivals.push({ at: performance.now(), capture, p: s.p, t: s.t });
  }
  await sleep(300);
  ws.close();
  child.kill('SIGTERM');
  await new Promise((r) => child.on('exit', r));
  const fr = fs.readFileSync(frames, 'utf8').trim().split('\n').map((l) => JSON.parse(l)).filter((f) => f.mode !== '-');
  fs.rmSync(work, { recursive: true, force: true });
  // the frames while the path streamed (skip the first 0.5 s: estimates settle)
  const live = fr.filter((f) => f.latency_ms > 0).slice(32, -24);
  const transit = arrivals.map((a) => a.at - a.capture);
  const meanTransit = transit.reduce((a, b) => a + b, 0) / transit.length;
  return { live, arrivals, meanTransit };
}

function stats(positions, latenciesMs) {
  const dt = 1 / 64;
  let j2 = 0, n = 0;
  for (let i = 3; i < positions.length; ++i) {
    const d = [0, 1, 2].map((k) => positions[i][k] - 3 * positions[i - 1][k] + 3 * positions[i - 2][k] - positions[i - 3][k]);
    j2 += d.reduce((a, b) => a + b * b, 0) / dt ** 6; n++;
  }
  const sorted = [...latenciesMs].sort((a, b) => a - b);
  return { jerk: Math.sqrt(j2 / n), median: sorted[sorted.length >> 1], p95: sorted[Math.floor(sorted.length * 0.95)] };
}

// the baseline: at each step the newest packet that has arrived (steps at the same 1/64 s)
function newest(arrivals) {
  const pos = [], lat = [];
  const first = arrivals[0].at;
  for (let t = first + 500; t < arrivals.at(-1).at - 375; t += 1000 / 64) {
    let k = -1;
    for (let i = 0; i < arrivals.length && arrivals[i].at <= t; ++i) k = i;
    if (k < 0) continue;
    pos.push(arrivals[k].p);
    lat.push(t - arrivals[k].capture);
  }
  return stats(pos, lat);
}

// the path itself sampled every 1/64 s: the jerk of the motion, without any network
const ideal = [];
for (let t = 0.5; t < SECONDS - 0.4; t += 1 / 64) ideal.push(at(t));
const idealJerk = stats(ideal, [0]).jerk;

console.log(`jitter bench: ${path.basename(tracePath)}, ${SECONDS} s at ${(path0.length / SECONDS).toFixed(0)} Hz, runtime steps 1/64 s`);
console.log('run                   bridge: latency med/p95  added    jerk m/s^3 | newest packet: latency med/p95  jerk m/s^3');
console.log(`path sampled at 64 Hz (no network): jerk ${idealJerk.toFixed(0)} m/s^3`);
for (const j of [0, 20]) {
  const r = await runOnce(j);
  const b = stats(r.live.map((f) => f.phone), r.live.map((f) => f.latency_ms));
  const n = newest(r.arrivals);
  const added = b.median - r.meanTransit;
  console.log(`${j ? '+-20 ms jitter' : 'no jitter     '}        ${b.median.toFixed(1).padStart(5)} / ${b.p95.toFixed(1).padStart(5)} ms  ${added.toFixed(1).padStart(5)} ms  ${b.jerk.toFixed(0).padStart(9)} |        ${n.median.toFixed(1).padStart(5)} / ${n.p95.toFixed(1).padStart(5)} ms  ${n.jerk.toFixed(0).padStart(9)}`);
}
