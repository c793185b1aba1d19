// api_test.mjs: the page's C API (runtime/web/pp_web.h) in the WebAssembly module: bad
// content gives a result code and a readable message (what the page shows instead of a
// blank canvas), never a crash; the readers (skinning matrices, HUD) say what the header
// promises.
//   node tests/web/api_test.mjs --module build-web/site/pp_web.js --pack PACK --sm SM --trace TRACE
// Exit 0 all pass, 1 a failure, 77 when the module or the pack is absent (make web).
import fs from 'node:fs';
import { loadPpWeb, PpWeb } from './pp_web_node.mjs';

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
for (const k of ['module', 'pack'])
  if (!args[k] || !fs.existsSync(args[k])) { console.log(`SKIP: ${args[k]} absent (make web / bake)`); process.exit(77); }

const M = await loadPpWeb(args.module);
const pack = fs.readFileSync(args.pack), sm = fs.readFileSync(args.sm), trace = fs.readFileSync(args.trace);
let pass = 0, fail = 0;
function check(cond, what, detail = '') {
  if (cond) { pass++; console.log(`ok   ${what}`); } else { fail++; console.log(`FAIL ${what} ${detail}`); }
}
// PP_ERR_* codes (runtime/pp_base.h)
const PP = { INVALID_ARGUMENT: 1, TRUNCATED: 4, BAD_MAGIC: 5, CHECKSUM: 8, PARSE: 10, SCHEMA: 11 };
const w = new PpWeb(M);
const call = (f) => { try { f(); return null; } catch (e) { return e.message; } };
const rc = (fn, bytes, ...rest) => w.withBytes(bytes, (p, n) => M[fn](w.w, p, n, ...rest));

// bad packs: truncated, wrong magic, a flipped byte in a section (checksum)
check(rc('_pp_web_load_pack', pack.subarray(0, 100)) === PP.TRUNCATED && /trunc|short|end/i.test(w.error()),
      'truncated pack: PP_ERR_TRUNCATED with a message', w.error());
const magic = Buffer.from(pack); magic[0] ^= 0xff;
check(rc('_pp_web_load_pack', magic) === PP.BAD_MAGIC && w.error().length > 10, 'wrong magic: PP_ERR_BAD_MAGIC', w.error());
const flipped = Buffer.from(pack); flipped[flipped.length - 5] ^= 0x40;
const fr = rc('_pp_web_load_pack', flipped);
check(fr !== 0 && w.error().length > 10, 'flipped byte near the end: refused with a message', `rc ${fr}: ${w.error()}`);
check(rc('_pp_web_load_pack', Buffer.alloc(0)) !== 0 && w.error() !== '', 'empty pack refused');
// a character needs both
check(M._pp_web_create_character(w.w, 0, 0, 0) === PP.INVALID_ARGUMENT && /load a pack/.test(w.error()),
      'character before content: PP_ERR_INVALID_ARGUMENT', w.error());
check(M._pp_web_step(w.w, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1 / 60) === PP.INVALID_ARGUMENT && /no character/.test(w.error()),
      'step before a character: refused', w.error());

// bad state machines: positioned messages
const bad = Buffer.from('version: 1\ndefault: rag\nstates:\n  rag: {logic: ragdoll, bogus: 1}\n');
const br = w.withString('bad.sm.yaml', (np) => rc('_pp_web_load_sm', bad, np));
check(br === PP.SCHEMA && /^bad\.sm\.yaml:4:\d+: error: .*bogus/.test(w.error()), 'unknown key: PP_ERR_SCHEMA at file:line:col',
      `rc ${br}: ${w.error()}`);
const syn = Buffer.from('version: 1\nstates: [\n');
const sr = w.withString('syntax.sm.yaml', (np) => rc('_pp_web_load_sm', syn, np));
check(sr === PP.PARSE && /^syntax\.sm\.yaml:\d+:\d+: error/.test(w.error()), 'YAML syntax error: PP_ERR_PARSE, positioned',
      `rc ${sr}: ${w.error()}`);

// good content, then a replay
check(call(() => w.loadPack(pack)) === null && w.error() === '', 'pack loads, error cleared');
check(call(() => w.loadSm(sm, 'puppet.sm.yaml')) === null, 'state machine loads');
check(call(() => w.createCharacter(0, 0, 0)) === null, 'character created', w.error());
check(w.stateName() === '' && w.jointCount() > 0, 'no state before the first step');
check(/no physics ragdoll/.test(w.warning()), 'the warning names the ragdoll fallback', w.warning());
check(M._pp_web_step(w.w, 0, 0, 1.2, -1, 0, 1, 0, 0, 0, 0) === PP.INVALID_ARGUMENT, 'dt 0 refused');
check(M._pp_web_step(w.w, 0, NaN, 1.2, -1, 0, 1, 0, 0, 0, 1 / 60) !== 0 && w.error() !== '', 'NaN sample refused', w.error());
w.loadTrace(trace, 'trace');
const t0 = w.traceStart(), steps = 120;
for (let k = 0; k < steps; ++k) w.check(w.stepTrace(t0 + k / 60, 1 / 60), 'step');
const hud = w.hud();
check(hud.state === 'locomotion' && hud.p.length > 0 && Number.isFinite(hud.requested_speed),
      'HUD after 2 s: locomotion with blend parameters', JSON.stringify(hud));
check(M._pp_web_step(w.w, t0, 0, 1.2, -1, 0, 1, 0, 0, 0, 1 / 60) !== 0 && /time/i.test(w.error()),
      'time going back refused', w.error());
// skinning = world * inverse bind (column-major); with the joint's position in world[12..14]
const n = w.jointCount();
const world = new Float32Array(M.HEAPF32.buffer, M._pp_web_world_matrices(w.w), 16 * n);
const pos = w.positions(), skin = w.skinning();
let posErr = 0, skinIsWorld = true;
for (let j = 0; j < n; ++j) {
  for (let c = 0; c < 3; ++c) posErr = Math.max(posErr, Math.abs(pos[3 * j + c] - world[16 * j + 12 + c]));
  for (let e = 0; e < 16; ++e) if (Math.abs(skin[16 * j + e] - world[16 * j + e]) > 1e-6) skinIsWorld = false;
}
check(posErr === 0, 'joint positions are the world matrices\' translations');
check(!skinIsWorld, 'skinning matrices carry the inverse bind (differ from world)');
let parentsOk = true;
for (let j = 0; j < n; ++j) if (M._pp_web_joint_parent(w.w, j) >= j) parentsOk = false;
check(parentsOk && M.UTF8ToString(M._pp_web_joint_name(w.w, 0)).length > 0 && M._pp_web_joint_name(w.w, n) === 0,
      'joint names and parents (parents before children, NULL past the end)');
// meshes: decoded by the runtime's Draco shim inside the module, with its checks
{
  const m2 = new PpWeb(M);
  check(M._pp_web_load_meshes(m2.w) === PP.INVALID_ARGUMENT && /load a pack/.test(m2.error()), 'meshes before a pack: refused', m2.error());
  m2.loadPack(pack);
  const mr = M._pp_web_load_meshes(m2.w);
  const nm = M._pp_web_mesh_count(m2.w);
  check(mr === 0 && nm > 0, `the pack's meshes decode (${nm})`, m2.error());
  let joints = 0;
  while (M._pp_web_joint_name(m2.w, joints)) ++joints; // the skeleton's (no character yet)
  let ok = nm > 0, verts = 0, tris = 0;
  for (let i = 0; i < nm && ok; ++i) {
    const nv = M._pp_web_mesh_vertex_count(m2.w, i), ni = M._pp_web_mesh_index_count(m2.w, i);
    verts += nv; tris += ni / 3;
    const idx = new Uint32Array(M.HEAPU32.buffer, M._pp_web_mesh_indices(m2.w, i), ni);
    const pos = new Float32Array(M.HEAPF32.buffer, M._pp_web_mesh_positions(m2.w, i), 3 * nv);
    if (ni % 3 || idx.some((k) => k >= nv) || pos.some((v) => !Number.isFinite(v))) ok = false;
    const jp = M._pp_web_mesh_joints(m2.w, i), wp = M._pp_web_mesh_weights(m2.w, i);
    if (jp && wp) {
      const jj = new Uint16Array(M.HEAPU16.buffer, jp, 4 * nv), ww = new Float32Array(M.HEAPF32.buffer, wp, 4 * nv);
      const nj = joints;
      for (let v = 0; v < nv && ok; ++v) {
        const sum = ww[4 * v] + ww[4 * v + 1] + ww[4 * v + 2] + ww[4 * v + 3];
        if (Math.abs(sum - 1) > 1e-5 || jj.subarray(4 * v, 4 * v + 4).some((k) => k >= nj)) ok = false;
      }
    } else if (M._pp_web_mesh_rigid_joint(m2.w, i) < 0) ok = false;
  }
  check(ok, `mesh arrays as promised: ${verts} vertices, ${tris} triangles, indices in range, weights sum to 1, joints below ${joints}`);
  check(M._pp_web_mesh_vertex_count(m2.w, nm) === 0 && M._pp_web_mesh_positions(m2.w, nm) === 0 &&
        M._pp_web_mesh_rigid_joint(m2.w, nm) === -1, 'mesh readers past the end: 0 / NULL / -1');
  const scale = M._pp_web_size_scale(m2.w);
  check(Math.abs(scale - 1) < 0.05, `the puppet's size scale is 1 (its 1.015 m bind pose): ${scale.toFixed(3)}`);
  m2.loadPack(pack);
  check(M._pp_web_mesh_count(m2.w) === 0, 'loading a pack again drops the decoded meshes');
  // the page's worker decodes the meshes in its own context and hands the scale over
  check(M._pp_web_set_size_scale(m2.w, NaN) === PP.INVALID_ARGUMENT && M._pp_web_set_size_scale(m2.w, 0) === PP.INVALID_ARGUMENT &&
        M._pp_web_set_size_scale(m2.w, 51) === PP.INVALID_ARGUMENT && /size scale/.test(m2.error()),
        'size scale: NaN, 0 and 51 refused', m2.error());
  check(M._pp_web_set_size_scale(m2.w, 2.5) === 0 && Math.abs(M._pp_web_size_scale(m2.w) - 2.5) < 1e-6, 'size scale handed over (2.5)');
  m2.destroy();
  const m3 = new PpWeb(M);
  check(M._pp_web_set_size_scale(m3.w, 1) === PP.INVALID_ARGUMENT && /load a pack/.test(m3.error()), 'size scale before a pack: refused');
  m3.destroy();
}
w.destroy();
console.log(`${pass} passed, ${fail} failed`);
process.exit(fail ? 1 : 0);
