// replay_test.mjs: the WebAssembly runtime (build-web/site/pp_web.js) against the native
// build on every scenario trace (content/puppet/traces/*.trace), issue 13.
//
//   node tests/web/replay_test.mjs --module build-web/site/pp_web.js --run build/bin/puppet-run
//        --run-nophysics build/bin/puppet-run-nophysics --pack PACK --sm content/puppet/puppet.sm.yaml
//        --traces content/puppet/traces --tmp DIR [--tolerance 1e-4]
//
// For each trace, puppet-run writes its frames (--out) and the module replays the same
// trace through pp_web at the same fixed step (pp_web_step_trace: the trace sampled by
// the same C code). Two references:
//   - puppet-run-nophysics: the native build of the same character without ODE, i.e. the
//     web build's configuration (the ragdoll state uses the documented fallback). Every
//     frame must agree: same state, every joint within the tolerance.
//   - puppet-run (with the ODE ragdoll): every frame before the first ragdoll frame must
//     agree the same way; from there on the two builds run different ragdolls, and the
//     test reports the state sequences side by side (not a failure).
// Metrics: the module accumulates puppet-run's metrics (pp_web_metrics_enable) over the
// same frames; every figure of puppet-run-nophysics --metrics-json (its "lookup" mapping)
// must agree within 0.01 (cm/s, %, ratio).
// Prints the worst joint difference per trace. Exit 0 all agree, 1 a difference, 77 when
// the module, a native tool or the pack is absent (make web; the character_puppet fixture).
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { loadPpWeb, PpWeb } from './pp_web_node.mjs';

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
const tol = Number(args.tolerance ?? 1e-4);
for (const k of ['module', 'run', 'run-nophysics', 'pack', 'sm', 'traces', 'tmp'])
  if (!args[k]) { console.error(`replay_test: --${k} is required`); process.exit(2); }
for (const k of ['module', 'run', 'run-nophysics', 'pack'])
  if (!fs.existsSync(args[k])) {
    console.log(`SKIP: ${args[k]} absent (${k === 'module' ? 'make web' : 'native build / bake'})`);
    process.exit(77);
  }
fs.mkdirSync(args.tmp, { recursive: true });

const DT = 1 / 60;
const M = await loadPpWeb(args.module);
const web = new PpWeb(M);
web.loadPack(fs.readFileSync(args.pack));
web.loadSm(fs.readFileSync(args.sm), args.sm);

const nativeMetrics = {};
function nativeFrames(tool, trace, name) {
  const out = path.join(args.tmp, `${name}.jsonl`), mj = path.join(args.tmp, `${name}.metrics.json`);
  try {
    execFileSync(tool, [args.pack, '--sm', args.sm, '--trace', trace, '--out', out, '--metrics-json', mj, '--quiet'],
                 { stdio: ['ignore', 'ignore', 'pipe'] });
  } catch (e) {
    // exit 3: the run is complete but its metrics are n/a (e.g. a world trace whose phone
    // grabs only objects, never the character); frames and metrics json are written
    if (e.status !== 3) throw e;
  }
  nativeMetrics[name] = JSON.parse(fs.readFileSync(mj, 'utf8')).lookup;
  return fs.readFileSync(out, 'utf8').trim().split('\n').map((l) => JSON.parse(l));
}
// pp_web_metrics' order (runtime/web/pp_web.h)
const METRIC_KEYS = ['foot_skate_mean_cm_s', 'foot_skate_p95_cm_s', 'skating_ratio', 'stance_skate_mean_cm_s',
  'stance_skate_p95_cm_s', 'stance_skating_ratio', 'speed_error_mean_pct', 'speed_error_p95_pct',
  'speed_error_inside_pct', 'speed_error_outside_pct', 'final_skate_mean_cm_s', 'final_skate_p95_cm_s',
  'skate_samples', 'speed_samples'];
let wasmMetrics = null;

function wasmFrames(trace) {
  web.loadTrace(fs.readFileSync(trace), trace);
  M._pp_web_metrics_enable(web.w, 1);
  web.createCharacter(0, 0, 0);
  const t0 = web.traceStart(), t1 = web.traceEnd();
  const steps = Math.floor((t1 - t0) / DT) + 1;   // puppet-run's step count
  const frames = [];
  for (let k = 0; k < steps; ++k) {
    web.check(web.stepTrace(t0 + k * DT, DT), `step ${k}`);
    frames.push({ state: web.stateName(), logic: web.stateLogic(), joints: Float32Array.from(web.positions()) });
  }
  const mv = new Float64Array(M.HEAPF64.buffer, M._pp_web_metrics(web.w), METRIC_KEYS.length);
  wasmMetrics = Object.fromEntries(METRIC_KEYS.map((k, i) => [k, mv[i]]));
  return frames;
}

function sequence(states) {
  const s = [];
  for (const x of states) if (s[s.length - 1] !== x) s.push(x);
  return s.join('>');
}

// Compares frames [0, end); returns {worst, worstFrame, firstBad} (firstBad -1 when all agree).
function compare(nat, wasm, end) {
  let worst = 0, worstFrame = -1, firstBad = -1, values = 0, printedSame = 0;
  for (let k = 0; k < end; ++k) {
    const a = nat[k], b = wasm[k];
    let bad = a.state !== b.state || a.joints.length * 3 !== b.joints.length;
    for (let j = 0; j < a.joints.length && !bad; ++j)
      for (let c = 0; c < 3; ++c) {
        const d = Math.abs(a.joints[j][c] - b.joints[3 * j + c]);
        if (!(d <= tol)) bad = true;          // NaN counts as a difference
        if (d > worst) { worst = d; worstFrame = k; }
        // puppet-run prints %.6g: the WASM value rounded the same way
        values++;
        if (Number(b.joints[3 * j + c].toPrecision(6)) === a.joints[j][c]) printedSame++;
      }
    if (bad && firstBad < 0) firstBad = k;
  }
  return { worst, worstFrame, firstBad, values, printedSame };
}

const traces = fs.readdirSync(args.traces).filter((f) => f.endsWith('.trace')).sort();
if (!traces.length) { console.error(`replay_test: no .trace in ${args.traces}`); process.exit(1); }
let pass = 0, fail = 0;
const warning = web.warning();
if (warning) console.log(`note: ${warning}`);
for (const f of traces) {
  const name = path.basename(f, '.trace'), trace = path.join(args.traces, f);
  const wasm = wasmFrames(trace);
  // 1. the same configuration (no physics): every frame
  const np = nativeFrames(args['run-nophysics'], trace, `${name}.nophysics`);
  const a = np.length === wasm.length ? compare(np, wasm, np.length) : { worst: NaN, worstFrame: -1, firstBad: 0 };
  const seqN = sequence(np.map((x) => x.state)), seqW = sequence(wasm.map((x) => x.state));
  if (a.firstBad < 0 && seqN === seqW) {
    console.log(`ok   ${name}: ${wasm.length} frames, worst joint difference ${a.worst.toExponential(2)} m` +
                ` (frame ${a.worstFrame}), ${a.printedSame} of ${a.values} coordinates print the same` +
                ` at puppet-run's 6 digits, states ${seqW}`);
    pass++;
  } else {
    const k = a.firstBad;
    console.log(`FAIL ${name}: ${np.length} native frames, ${wasm.length} wasm frames; first difference at frame ${k}` +
                (k >= 0 && k < np.length && k < wasm.length ? ` (native ${np[k].state}, wasm ${wasm[k].state})` : '') +
                `, worst ${a.worst} m; states native ${seqN}, wasm ${seqW}`);
    fail++;
  }
  // 1b. the metrics of those frames (rounded to puppet-run's 4 decimals)
  {
    const nm = nativeMetrics[`${name}.nophysics`];
    let worstKey = '', worstD = 0;
    const na = [];
    for (const k of METRIC_KEYS) {
      // n/a natively (null in the json: puppet-run withholds a figure it has no samples
      // for, or all of them when the character is never held): not compared, listed
      if (nm[k] === null || nm[k] === undefined) { na.push(k); continue; }
      const d = Math.abs(Number(wasmMetrics[k].toFixed(4)) - nm[k]);
      if (!(d <= worstD)) { worstD = d; worstKey = k; }
    }
    if (worstD <= 0.01) {
      console.log(`ok   ${name} metrics: ${METRIC_KEYS.length - na.length} figures agree within 0.01 (worst ${worstD.toFixed(4)}` +
                  (na.length ? `; n/a natively, not compared: ${na.join(', ')}` : '') +
                  `${worstKey ? ' ' + worstKey : ''}; foot skate ${wasmMetrics.foot_skate_mean_cm_s.toFixed(2)} cm/s, ` +
                  `speed error ${wasmMetrics.speed_error_mean_pct.toFixed(2)}%)`);
      pass++;
    } else {
      console.log(`FAIL ${name} metrics: ${worstKey} wasm ${wasmMetrics[worstKey]} native ${nm[worstKey]}`);
      fail++;
    }
  }
  // 2. the native build with the ODE ragdoll: identical until the first ragdoll frame
  const ode = nativeFrames(args.run, trace, name);
  let rag = wasm.findIndex((x) => x.logic === 'ragdoll');
  const end = Math.min(rag < 0 ? wasm.length : rag, ode.length);
  const b = compare(ode, wasm, end);
  const seqO = sequence(ode.map((x) => x.state));
  if (b.firstBad < 0 && (rag >= 0 || ode.length === wasm.length)) {
    console.log(`ok   ${name} vs ODE build: ${end} frames before the ragdoll agree, worst ${b.worst.toExponential(2)} m` +
                (rag >= 0 ? `; from frame ${rag} the builds' ragdolls differ: states ODE ${seqO}, wasm ${seqW}` : ''));
    pass++;
  } else {
    console.log(`FAIL ${name} vs ODE build: first difference at frame ${b.firstBad} of ${end}, worst ${b.worst} m`);
    fail++;
  }
}
web.destroy();
console.log(`${pass} passed, ${fail} failed`);
process.exit(fail ? 1 : 0);
