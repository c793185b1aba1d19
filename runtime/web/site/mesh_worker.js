// mesh_worker.js: the page's meshes decoded off the main thread (issue 13, first frame).
//
// ar.js posts { module, pack } (the WebAssembly.Module it compiled, shared, and a copy of
// the pack's bytes); this worker instantiates the same runtime (pp_web.js), loads the pack
// and decodes its meshes with pp_web_load_meshes (the runtime's Draco decoder and its
// checks, as on the main thread), and posts back { meshes, sizeScale } with each mesh's
// arrays copied out of its heap (transferred, not copied again), { error } with the
// runtime's message, or { failed } when the worker itself could not run (the page then
// decodes on its own thread). Meanwhile the main thread loads the state machine, creates the
// character and builds the renderer: the decode (and the browser's lazy compile of the
// decoder) no longer comes before them. One message, then the page terminates it.
'use strict';
importScripts('pp_web.js');
onmessage = async (e) => {
  const { module, pack } = e.data;
  try {
    const M = await new Promise((resolve, reject) => {
      createPpWeb({ print: () => {}, printErr: () => {}, instantiateWasm(imports, receive) {
        WebAssembly.instantiate(module, imports).then((inst) => receive(inst, module)).catch(reject);
        return {};
      } }).then(resolve, reject);
    });
    const W = M._pp_web_create();
    if (!W) throw new Error('out of memory');
    const p = M._malloc(Math.max(1, pack.length));
    if (!p) throw new Error('out of memory');
    M.HEAPU8.set(pack, p);
    const rc = M._pp_web_load_pack(W, p, pack.length);
    M._free(p);
    // the runtime's refusal is the page's error; anything else (below) lets the page decode
    if (rc !== 0 || M._pp_web_load_meshes(W) !== 0) { postMessage({ error: M.UTF8ToString(M._pp_web_error(W)) }); return; }
    const meshes = [], transfer = [];
    const copy = (Type, ptr, n) => {
      if (!ptr) return null;
      const a = new Type(M.HEAPU8.buffer, ptr, n).slice();
      transfer.push(a.buffer);
      return a;
    };
    for (let i = 0, nm = M._pp_web_mesh_count(W); i < nm; ++i) {
      const nv = M._pp_web_mesh_vertex_count(W, i), ni = M._pp_web_mesh_index_count(W, i);
      meshes.push({ nv, ni, rigid: M._pp_web_mesh_rigid_joint(W, i), texture: M._pp_web_mesh_texture(W, i),
        positions: copy(Float32Array, M._pp_web_mesh_positions(W, i), 3 * nv),
        normals: copy(Float32Array, M._pp_web_mesh_normals(W, i), 3 * nv),
        colors: copy(Uint8Array, M._pp_web_mesh_colors(W, i), 4 * nv),
        uvs: copy(Float32Array, M._pp_web_mesh_uvs(W, i), 2 * nv),
        joints: copy(Uint16Array, M._pp_web_mesh_joints(W, i), 4 * nv),
        weights: copy(Float32Array, M._pp_web_mesh_weights(W, i), 4 * nv),
        indices: copy(Uint32Array, M._pp_web_mesh_indices(W, i), ni) });
    }
    postMessage({ meshes, sizeScale: M._pp_web_size_scale(W) }, transfer);
  } catch (err) {
    postMessage({ failed: `mesh worker: ${err && err.message ? err.message : err}` });
  }
};
