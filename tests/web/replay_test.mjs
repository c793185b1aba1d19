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

function nativeFrames(tool, trace, name) {
  const out = path.join(args.tmp, `${name}.jsonl`);
  execFileSync(tool, [args.pack, '--sm', args.sm, '--trace', trace, '--out', out, '--quiet'], { stdio: ['ignore', 'ignore', 'pipe'] });
  return fs.readFileSync(out, 'utf8').trim().split('\n').map((l) => JSON.parse(l));
}

function wasmFrames(trace) {
  web.loadTrace(fs.readFileSync(trace), trace);
  web.createCharacter(0, 0, 0);
  const t0 = web.traceStart(), t1 = web.traceEnd();
  const steps = Math.floor((t1 - t0) / DT) + 1;   // puppet-run's step count
  const frames = [];
  for (let k = 0; k < steps; ++k) {
    web.check(web.stepTrace(t0 + k * DT, DT), `step ${k}`);
    frames.push({ state: web.stateName(), logic: web.stateLogic(), joints: Float32Array.from(web.positions()) });
  }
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
