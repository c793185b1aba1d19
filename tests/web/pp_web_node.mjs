// pp_web_node.mjs: loads the WebAssembly runtime (build-web/site/pp_web.js) in node and
// wraps the page's C API (runtime/web/pp_web.h) in a small class. Node 20's fetch cannot
// read file:// URLs, so the module's bytes are read here and passed in as wasmBinary.
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';

export async function loadPpWeb(jsPath) {
  const require = createRequire(import.meta.url);
  const createPpWeb = require(path.resolve(jsPath));
  const wasmBinary = fs.readFileSync(jsPath.replace(/\.js$/, '.wasm'));
  return createPpWeb({ wasmBinary, print: () => {}, printErr: (s) => process.stderr.write(s + '\n') });
}

export class PpWeb {
  constructor(M) {
    this.M = M;
    this.w = M._pp_web_create();
    if (!this.w) throw new Error('pp_web_create: out of memory');
  }
  destroy() { this.M._pp_web_destroy(this.w); this.w = 0; }
  error() { return this.M.UTF8ToString(this.M._pp_web_error(this.w)); }
  warning() { return this.M.UTF8ToString(this.M._pp_web_warning(this.w)); }
  check(rc, what) { if (rc !== 0) throw new Error(`${what}: ${this.error()} (code ${rc})`); }
  withBytes(bytes, fn) {
    const M = this.M, p = M._malloc(Math.max(1, bytes.length));
    try { M.HEAPU8.set(bytes, p); return fn(p, bytes.length); } finally { M._free(p); }
  }
  withString(s, fn) {
    const M = this.M, n = M.lengthBytesUTF8(s) + 1, p = M._malloc(n);
    try { M.stringToUTF8(s, p, n); return fn(p); } finally { M._free(p); }
  }
  loadPack(bytes) { this.check(this.withBytes(bytes, (p, n) => this.M._pp_web_load_pack(this.w, p, n)), 'pack'); }
  loadSm(bytes, name) {
    this.check(this.withString(name, (np) => this.withBytes(bytes, (p, n) => this.M._pp_web_load_sm(this.w, p, n, np))), 'state machine');
  }
  loadTrace(bytes, name) {
    this.check(this.withString(name, (np) => this.withBytes(bytes, (p, n) => this.M._pp_web_load_trace(this.w, p, n, np))), 'trace');
  }
  createCharacter(x = 0, z = 0, yaw = 0) { this.check(this.M._pp_web_create_character(this.w, x, z, yaw), 'character'); }
  traceStart() { return this.M._pp_web_trace_start(this.w); }
  traceEnd() { return this.M._pp_web_trace_end(this.w); }
  stepTrace(t, dt) { return this.M._pp_web_step_trace(this.w, t, dt); }
  step(t, p, q, touch, dt) { return this.M._pp_web_step(this.w, t, p[0], p[1], p[2], q[0], q[1], q[2], q[3], touch ? 1 : 0, dt); }
  jointCount() { return this.M._pp_web_joint_count(this.w); }
  // views into the module's memory: valid until the next step (re-read HEAPF32 after memory growth)
  positions() { return new Float32Array(this.M.HEAPF32.buffer, this.M._pp_web_joint_positions(this.w), 3 * this.jointCount()); }
  skinning() { return new Float32Array(this.M.HEAPF32.buffer, this.M._pp_web_skinning_matrices(this.w), 16 * this.jointCount()); }
  stateName() { return this.M.UTF8ToString(this.M._pp_web_state_name(this.w)); }
  stateLogic() { return this.M.UTF8ToString(this.M._pp_web_state_logic(this.w)); }
  hud() {
    const M = this.M, n = M._pp_web_p_dim(this.w);
    const p = Array.from(new Float32Array(M.HEAPF32.buffer, M._pp_web_p(this.w), n));
    return { state: this.stateName(), p, requested_speed: M._pp_web_requested_speed(this.w),
             delivered_speed: M._pp_web_delivered_speed(this.w), speed_factor: M._pp_web_speed_factor(this.w) };
  }
}
