// bench_web.mjs: cost per character update of the WebAssembly runtime (node) against the
// native build, same machine, same run (make bench-web).
//
//   node tests/web/bench_web.mjs --module build-web/site/pp_web.js --run build/bin/puppet-run-nophysics
//        --pack PACK --sm content/puppet/puppet.sm.yaml --traces content/puppet/traces [--names speed_sweep,demo]
//
// Native: `puppet-run PACK --sm SM --trace T --bench 1`, its "unprofiled" figure (wall
// time of the update loop, trace sampling included, at least ~200k updates). WASM: the
// same loop through pp_web_step_trace (one JS -> WASM call per update, included), the same
// number of updates, fresh characters between replays (not timed), like puppet-run.
// Native and WASM alternate per trace so that both see the same machine load.
// Prints a table: trace, native us/update, wasm us/update, ratio. Measures, never fails on
// a figure (exit 1 only when something cannot run).
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { loadPpWeb, PpWeb } from './pp_web_node.mjs';

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
for (const k of ['module', 'run', 'pack', 'sm', 'traces'])
  if (!args[k]) { console.error(`bench_web: --${k} is required`); process.exit(2); }
const names = (args.names ?? 'speed_sweep,demo').split(',');
const DT = 1 / 60, MIN_UPDATES = 200000;

const M = await loadPpWeb(args.module);
const web = new PpWeb(M);
web.loadPack(fs.readFileSync(args.pack));
web.loadSm(fs.readFileSync(args.sm), args.sm);

function native(trace) {
  const out = execFileSync(args.run, [args.pack, '--sm', args.sm, '--trace', trace, '--bench', '1', '--quiet'], { encoding: 'utf8' });
  const m = out.match(/^\s*unprofiled\s+([0-9.]+)/m);
  if (!m) throw new Error(`no 'unprofiled' line in puppet-run --bench output:\n${out}`);
  return Number(m[1]);
}

function wasm(trace) {
  web.loadTrace(fs.readFileSync(trace), trace);
  const t0 = web.traceStart(), t1 = web.traceEnd();
  const steps = Math.floor((t1 - t0) / DT) + 1;
  const reps = Math.ceil(MIN_UPDATES / steps);
  let seconds = 0;
  for (let r = 0; r < reps; ++r) {
    web.createCharacter(0, 0, 0);
    const w0 = process.hrtime.bigint();
    for (let k = 0; k < steps; ++k) if (web.stepTrace(t0 + k * DT, DT) !== 0) throw new Error(web.error());
    seconds += Number(process.hrtime.bigint() - w0) * 1e-9;
  }
  return { us: seconds / (steps * reps) * 1e6, updates: steps * reps };
}

web.createCharacter(0, 0, 0);
console.log(`bench_web: ${web.jointCount()} joints, node ${process.version}, module ${path.basename(args.module)}`);
console.log(`  ${'trace'.padEnd(14)} ${'native us'.padStart(10)} ${'wasm us'.padStart(10)} ${'ratio'.padStart(7)}  updates`);
for (const n of names) {
  const trace = path.join(args.traces, `${n}.trace`);
  wasm(trace);                       // warm-up (JIT tiers up)
  const a = native(trace), b = wasm(trace);
  console.log(`  ${n.padEnd(14)} ${a.toFixed(3).padStart(10)} ${b.us.toFixed(3).padStart(10)} ${(b.us / a).toFixed(2).padStart(7)}  ${b.updates}`);
}
web.destroy();
