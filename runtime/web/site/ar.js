// ar.js: the PuppetPhone page (issue 13). Plain JS, no build step.
//
// The runtime (pp_web.js, runtime/web/pp_web.h) steps the character with one phone sample
// per frame; this file only turns the browser's sensors into those samples and draws the
// result with WebGL2 using puppet-view's shaders (pp_shaders.js, generated from
// tools/view/shaders/*.glsl): GPU skinning from pp_web_skinning_matrices, the blob
// shadows, the grab outline (paper Fig. 6: the character outlined while the stick points
// at it) and the stick while held.
//
// Modes, the best one the browser has (the panel says which and why):
//   xr      WebXR immersive-ar: the viewer pose of each XR frame is the phone (6DoF); a
//           hit test against the real floor places the floor and the puppet, facing the
//           phone; touch anywhere on the screen is the touch; the DOM overlay shows the
//           state and a recentre button (the puppet is placed again at the hit point).
//   magic   "magic window": device orientation turns the camera, which stays 1.2 m up,
//           1 m behind the puppet (3DoF: the stick pivots there); touch grabs.
//   desktop puppet-view's controls: drag to look, WASD/QE to move, left button = touch,
//           wheel = stick length while touching.
//   replay  ?trace=URL: the trace's phone drives the character and the camera.
// Test hook: window.ppPage.state() (mode, state, speeds, frame count, error, placement)
// and window.ppPage.log() (one entry per step).
'use strict';
(() => {
  const $ = (id) => document.getElementById(id);
  const q = new URLSearchParams(location.search);
  const packUrl = q.get('pack') || 'puppet.pack', smUrl = q.get('sm') || 'puppet.sm.yaml';
  const traceUrl = q.get('trace'), forceMode = q.get('mode'), bench = q.get('bench') === '1';
  const ui = { mode: $('mode'), why: $('why'), hud: $('hud'), error: $('error'), start: $('start'),
               sensors: $('sensors'), recentre: $('recentre'), canvas: $('view'), overlay: $('overlay') };
  const REST = [0, 1.2, -1];          // the 3DoF phone (schemas/phone.md, web/phone/phone.js)
  const SKY = [0.70, 0.80, 0.90];
  const page = { mode: 'loading', why: '', frames: 0, steps: 0, error: '', firstFrameMs: -1, placed: false, frozen: false,
                 place: null, states: [], frameMs: [], log: [], timing: {}, meshesFrom: '', textures: 0, warnings: [] };
  // the loading phases, milliseconds after navigation start (tests/web/first_frame.mjs)
  const mark = (k) => { if (!(k in page.timing)) { page.timing[k] = performance.now(); performance.mark(`pp:${k}`); } };
  mark('script');
  window.ppPage = {
    state: () => ({ mode: page.mode, why: page.why, frames: page.frames, steps: page.steps, error: page.error,
                    state: W ? str(M._pp_web_state_name(W)) : '', held: W ? !!M._pp_web_held(W) : false,
                    pointing: W ? !!M._pp_web_pointing(W) : false,
                    requested: W ? M._pp_web_requested_speed(W) : 0, delivered: W ? M._pp_web_delivered_speed(W) : NaN,
                    time: W ? M._pp_web_time(W) : 0, states: page.states.slice(), placed: page.placed,
                    place: page.place, firstFrameMs: page.firstFrameMs, meshes: meshes.length, meshesFrom: page.meshesFrom,
                    frameMs: page.frameMs.slice(-240), box: page.box, timing: page.timing,
                    textures: page.textures, warnings: page.warnings.slice(),
                    root: W ? Array.from(new Float32Array(M.HEAPF32.buffer, M._pp_web_root(W), 3)) : null }),
    log: () => page.log,
    // tests: stop stepping (the frame keeps being drawn), so that a screenshot and the
    // projected box of the joints show the same pose
    freeze: (on) => { page.frozen = !!on; },
    // tests: a fresh character at the puppet's origin, an empty log (the placement stays)
    reset: () => {
      if (M._pp_web_create_character(W, 0, 0, 0) !== 0) throw new Error(str(M._pp_web_error(W)));
      page.log = []; page.states = []; if (xr) xr.t = 0; // a new character: its clock starts again
    },
  };

  // ---- small math: quaternions (x, y, z, w), column-major 4x4 ----
  const qmul = (a, b) => [
    a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
    a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
    a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
    a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2]];
  const qaxis = (x, y, z, a) => { const s = Math.sin(a / 2); return [x * s, y * s, z * s, Math.cos(a / 2)]; };
  const rotate = (r, v) => { const p = qmul(qmul(r, [v[0], v[1], v[2], 0]), [-r[0], -r[1], -r[2], r[3]]); return [p[0], p[1], p[2]]; };
  const heading = (r) => { const f = rotate(r, [0, 0, -1]); return Math.atan2(f[0], f[2]); };
  function mat4(r, t) { // rotation r, translation t
    const [x, y, z, w] = r;
    return new Float32Array([
      1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w), 0,
      2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w), 0,
      2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y), 0,
      t[0], t[1], t[2], 1]);
  }
  function mmul(a, b) {
    const o = new Float32Array(16);
    for (let c = 0; c < 4; ++c)
      for (let r = 0; r < 4; ++r)
        o[c * 4 + r] = a[r] * b[c * 4] + a[4 + r] * b[c * 4 + 1] + a[8 + r] * b[c * 4 + 2] + a[12 + r] * b[c * 4 + 3];
    return o;
  }
  const invRigid = (r, t) => { const ri = [-r[0], -r[1], -r[2], r[3]], ti = rotate(ri, t); return mat4(ri, [-ti[0], -ti[1], -ti[2]]); };
  function perspective(fovY, aspect, n, f) {
    const t = 1 / Math.tan(fovY / 2), m = new Float32Array(16);
    m[0] = t / aspect; m[5] = t; m[10] = (f + n) / (n - f); m[11] = -1; m[14] = 2 * f * n / (n - f);
    return m;
  }

  // ---- messages ----
  function setMode(mode, why) {
    page.mode = mode; page.why = why;
    ui.mode.textContent = { xr: '6DoF: WebXR AR (the phone is the camera and the stick)',
      magic: '3DoF: magic window (device orientation turns the camera)',
      desktop: 'desktop: drag to look, WASD/QE move, left button grabs, wheel = stick length',
      replay: `trace replay (${traceUrl})` }[mode] || mode;
    ui.why.textContent = why;
  }
  function showError(msg) {
    page.error = msg;
    ui.error.textContent = msg;
    ui.error.classList.add('show');
  }
  const str = (p) => M.UTF8ToString(p);

  // ---- loading ----
  // The module is compiled once, as its bytes arrive, and instantiated here and in the
  // mesh worker (mesh_worker.js): V8 compiles a module's functions lazily, on their first
  // call, so that the worker's mesh decode also compiles the decoder off this thread.
  let M = null, W = 0, gl = null, R = null, meshes = [], textures = [];
  function compileModule() {
    if (window.ppModule) return window.ppModule.then((m) => m || compileHere()); // index.html started it
    return compileHere();
  }
  function compileHere() {
    const url = 'pp_web.wasm', get = () => fetch(url, { credentials: 'same-origin' });
    const viaBytes = () => get().then((r) => {
      if (!r.ok) throw new Error(`${url}: HTTP ${r.status} ${r.statusText}`);
      return r.arrayBuffer();
    }).then((b) => WebAssembly.compile(b));
    // compileStreaming needs the server's application/wasm; without it, the bytes
    return typeof WebAssembly.compileStreaming === 'function' ? WebAssembly.compileStreaming(get()).catch(viaBytes) : viaBytes();
  }
  const instantiate = (module) => new Promise((resolve, reject) => {
    createPpWeb({ instantiateWasm(imports, receive) {
      module.then((m) => WebAssembly.instantiate(m, imports).then((inst) => receive(inst, m))).catch(reject);
      return {};
    } }).then(resolve, reject);
  });
  // The worker decoding the meshes: resolves { meshes, sizeScale }, { error }, { failed }
  // or null when there is no worker (then the meshes are decoded here, as before).
  function startMeshWorker() {
    let worker = window.ppMeshWorker; // index.html starts it
    if (worker === undefined) {
      try { worker = typeof Worker === 'function' ? new Worker('mesh_worker.js') : null; } catch (e) { worker = null; }
    }
    if (!worker || worker.ppFailed) return { post: () => false, result: Promise.resolve(null) };
    const result = new Promise((resolve) => {
      worker.onmessage = (e) => { resolve(e.data); worker.terminate(); };
      worker.onerror = (e) => { e.preventDefault(); resolve(null); worker.terminate(); };
    });
    return { post: (module, pack) => { try { worker.postMessage({ module, pack }); } catch (e) { worker.terminate(); return false; } return true; },
             result };
  }
  async function bytes(url) {
    let r;
    try { r = await fetch(url); } catch (e) { throw new Error(`${url}: cannot fetch (${e.message})`); }
    if (!r.ok) throw new Error(`${url}: HTTP ${r.status} ${r.statusText}`);
    return new Uint8Array(await r.arrayBuffer());
  }
  function load(kind, data, name) {
    const p = M._malloc(Math.max(1, data.length)), n = M.lengthBytesUTF8(name) + 1, np = M._malloc(n);
    M.HEAPU8.set(data, p);
    M.stringToUTF8(name, np, n);
    const rc = kind === 'pack' ? M._pp_web_load_pack(W, p, data.length)
             : kind === 'sm' ? M._pp_web_load_sm(W, p, data.length, np) : M._pp_web_load_trace(W, p, data.length, np);
    M._free(p); M._free(np);
    if (rc !== 0) throw new Error(`${name}: ${str(M._pp_web_error(W))}`);
  }

  // ---- WebGL2 renderer (the viewer's: tools/view/pp_view_render.c) ----
  // Started at once (startGL), while the module compiles and the content downloads: the
  // context (index.html creates it even earlier, right after the canvas), its drawing
  // buffer at the canvas's size (no reallocation at the first frame), the viewer's shaders
  // compiled and linked in the GPU process. Their status is read only when the renderer is
  // built, after the character (program): the compiles run meanwhile
  // (KHR_parallel_shader_compile says so; Chrome's GPU process does it anyway).
  let glEarly = null;
  function startGL() {
    const c = ui.canvas, dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(c.clientWidth * dpr)), h = Math.max(1, Math.round(c.clientHeight * dpr));
    if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
    gl = c.getContext('webgl2', { alpha: true, antialias: true, xrCompatible: true, preserveDrawingBuffer: true });
    if (!gl) return;
    gl.getExtension('KHR_parallel_shader_compile');
    const compile = (vs, fs) => {
      const sh = (type, src) => { const o = gl.createShader(type); gl.shaderSource(o, src); gl.compileShader(o); return o; };
      const p = gl.createProgram(), v = sh(gl.VERTEX_SHADER, vs), f = sh(gl.FRAGMENT_SHADER, fs);
      gl.attachShader(p, v);
      gl.attachShader(p, f);
      gl.linkProgram(p);
      return { p, v, f };
    };
    glEarly = { skin: compile(PP_SHADERS.skin_vs, PP_SHADERS.skin_fs), ground: compile(PP_SHADERS.ground_vs, PP_SHADERS.ground_fs),
                flat: compile(PP_SHADERS.flat_vs, PP_SHADERS.flat_fs) };
  }
  function program(c, what) {
    const p = c.p;
    if (!gl.getProgramParameter(p, gl.LINK_STATUS)) {
      for (const s of [c.v, c.f])
        if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(`WebGL2: ${what} shader does not compile: ${gl.getShaderInfoLog(s)}`);
      throw new Error(`WebGL2: ${what} program does not link: ${gl.getProgramInfoLog(p)}`);
    }
    const u = {};
    for (let i = 0, n = gl.getProgramParameter(p, gl.ACTIVE_UNIFORMS); i < n; ++i) {
      const name = gl.getActiveUniform(p, i).name.replace(/\[0\]$/, '');
      u[name] = gl.getUniformLocation(p, name);
    }
    return { p, u };
  }
  function createRenderer() {
    if (!gl) throw new Error('this browser has no WebGL2: the puppet cannot be drawn');
    R = { skin: program(glEarly.skin, 'skinning'), ground: program(glEarly.ground, 'ground'), flat: program(glEarly.flat, 'overlay') };
    mark('programs');
    const n = M._pp_web_joint_count(W);
    if (4 * n > gl.getParameter(gl.MAX_TEXTURE_SIZE)) throw new Error(`${n} joints: more than this GPU's skinning texture holds`);
    R.joints = n;
    R.skinTex = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, R.skinTex);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, 4 * n, 1, 0, gl.RGBA, gl.FLOAT, null);
    for (const k of [gl.TEXTURE_MIN_FILTER, gl.TEXTURE_MAG_FILTER]) gl.texParameteri(gl.TEXTURE_2D, k, gl.NEAREST);
    gl.bindTexture(gl.TEXTURE_2D, null);
    R.groundVao = gl.createVertexArray();
    R.groundVbo = gl.createBuffer();
    gl.bindVertexArray(R.groundVao);
    gl.bindBuffer(gl.ARRAY_BUFFER, R.groundVbo);
    gl.bufferData(gl.ARRAY_BUFFER, 18 * 4, gl.DYNAMIC_DRAW);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
    R.flatVao = gl.createVertexArray();
    R.flatVbo = gl.createBuffer();
    gl.bindVertexArray(R.flatVao);
    gl.bindBuffer(gl.ARRAY_BUFFER, R.flatVbo);
    gl.enableVertexAttribArray(0);
    gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 16, 0);
    gl.enableVertexAttribArray(1);
    gl.vertexAttribPointer(1, 4, gl.UNSIGNED_BYTE, true, 16, 12);
    R.flatData = new ArrayBuffer(16 * 2 * 64);
    gl.bindVertexArray(null);
    R.parents = [];
    for (let j = 0; j < n; ++j) R.parents.push(M._pp_web_joint_parent(W, j));
  }
  // The pack's base-colour textures (TEXR), PNG-decoded by the browser off the first frame's
  // path: until one arrives its meshes are drawn in their flat colour. A texture that does
  // not fit in its section, does not decode or decodes to other dimensions than its record
  // says is left out with a warning (page.warnings), as puppet-view does.
  function loadTextures() {
    const n = M._pp_web_texture_count(W);
    for (let t = 0; t < n; ++t) {
      const ptr = M._pp_web_texture_png(W, t), size = M._pp_web_texture_png_size(W, t);
      const w = M._pp_web_texture_width(W, t), h = M._pp_web_texture_height(W, t);
      if (!ptr || !size) { page.warnings.push(`texture ${t}: its record does not fit in the TEXR section: flat colour`); continue; }
      const png = new Blob([M.HEAPU8.slice(ptr, ptr + size)], { type: 'image/png' });
      createImageBitmap(png, { imageOrientation: 'none', premultiplyAlpha: 'none', colorSpaceConversion: 'none' })
        .then((img) => {
          if (img.width !== w || img.height !== h)
            throw new Error(`decodes to ${img.width} x ${img.height}, its record says ${w} x ${h}`);
          const tex = gl.createTexture();
          gl.activeTexture(gl.TEXTURE1);
          gl.bindTexture(gl.TEXTURE_2D, tex);
          gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
          gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, img);
          gl.generateMipmap(gl.TEXTURE_2D);
          gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_LINEAR);
          gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
          gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.REPEAT);
          gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.REPEAT);
          gl.bindTexture(gl.TEXTURE_2D, null);
          gl.activeTexture(gl.TEXTURE0);
          textures[t] = tex;
          page.textures++;
        })
        .catch((e) => page.warnings.push(`texture ${t}: ${e.message}: flat colour`));
    }
  }
  // One decoded mesh, { nv, ni, rigid, positions, normals, colors, uvs, joints, weights,
  // indices } (typed arrays or null): from the worker, or views of this module's heap.
  function heapMesh(i) {
    const nv = M._pp_web_mesh_vertex_count(W, i), view = (Type, ptr, n) => (ptr ? new Type(M.HEAPU8.buffer, ptr, n) : null);
    return { nv, ni: M._pp_web_mesh_index_count(W, i), rigid: M._pp_web_mesh_rigid_joint(W, i), texture: M._pp_web_mesh_texture(W, i),
      positions: view(Float32Array, M._pp_web_mesh_positions(W, i), 3 * nv), normals: view(Float32Array, M._pp_web_mesh_normals(W, i), 3 * nv),
      colors: view(Uint8Array, M._pp_web_mesh_colors(W, i), 4 * nv), uvs: view(Float32Array, M._pp_web_mesh_uvs(W, i), 2 * nv),
      joints: view(Uint16Array, M._pp_web_mesh_joints(W, i), 4 * nv), weights: view(Float32Array, M._pp_web_mesh_weights(W, i), 4 * nv),
      indices: view(Uint32Array, M._pp_web_mesh_indices(W, i), M._pp_web_mesh_index_count(W, i)) };
  }
  function uploadMesh(m) {
    const g = { vao: gl.createVertexArray(), count: m.ni, ibo: gl.createBuffer(), rigid: m.rigid, texture: m.texture };
    gl.bindVertexArray(g.vao);
    const attr = (loc, data, comps, type, norm, integer) => {
      if (!data) { gl.disableVertexAttribArray(loc); return false; }
      const b = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, b);
      gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
      gl.enableVertexAttribArray(loc);
      if (integer) gl.vertexAttribIPointer(loc, comps, type, 0, 0);
      else gl.vertexAttribPointer(loc, comps, type, norm, 0, 0);
      return true;
    };
    attr(0, m.positions, 3, gl.FLOAT, false, false);
    g.normals = attr(1, m.normals, 3, gl.FLOAT, false, false);
    g.colors = attr(2, m.colors, 4, gl.UNSIGNED_BYTE, true, false);
    g.uvs = attr(5, m.uvs, 2, gl.FLOAT, false, false);
    g.skinned = !!(m.joints && m.weights);
    if (g.skinned) {
      attr(3, m.joints, 4, gl.UNSIGNED_SHORT, false, true);
      attr(4, m.weights, 4, gl.FLOAT, false, false);
    } else { gl.disableVertexAttribArray(3); gl.disableVertexAttribArray(4); }
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, g.ibo);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, m.indices, gl.STATIC_DRAW);
    gl.bindVertexArray(null);
    return g;
  }
  function drawMeshes(vp, extrude, flat) {
    const s = R.skin;
    gl.useProgram(s.p);
    gl.uniformMatrix4fv(s.u.u_vp, false, vp);
    gl.uniform1f(s.u.u_extrude, extrude);
    gl.uniform4fv(s.u.u_flat, flat);
    gl.uniform1i(s.u.u_skin, 0);
    gl.uniform1i(s.u.u_tex, 1);
    gl.activeTexture(gl.TEXTURE0);
    gl.bindTexture(gl.TEXTURE_2D, R.skinTex);
    for (const g of meshes) {
      gl.bindVertexArray(g.vao);
      // glTF base colour = texture * vertex colour: white under a texture, the material
      // beige on an untextured mesh without colours (puppet-view's rule)
      const tex = g.uvs && g.texture >= 0 ? textures[g.texture] : null;
      gl.uniform1i(s.u.u_has_tex, tex ? 1 : 0);
      gl.activeTexture(gl.TEXTURE1);
      gl.bindTexture(gl.TEXTURE_2D, tex);
      gl.activeTexture(gl.TEXTURE0);
      if (!g.colors) { if (tex) gl.vertexAttrib4f(2, 1, 1, 1, 1); else gl.vertexAttrib4f(2, 0.85, 0.72, 0.55, 1.0); }
      if (!g.normals) gl.vertexAttrib3f(1, 0, 1, 0);
      if (!g.uvs) gl.vertexAttrib2f(5, 0, 0);
      if (!g.skinned) { gl.vertexAttribI4ui(3, g.rigid >= 0 ? g.rigid : 0, 0, 0, 0); gl.vertexAttrib4f(4, 1, 0, 0, 0); }
      gl.drawElements(gl.TRIANGLES, g.count, gl.UNSIGNED_INT, 0);
    }
    gl.bindVertexArray(null);
  }
  function drawLines(mvp, pts, rgba) { // pts: [x, y, z, ...] pairs
    const n = pts.length / 3;
    if (R.flatData.byteLength < n * 16) R.flatData = new ArrayBuffer(n * 16 * 2);
    const f = new Float32Array(R.flatData), b = new Uint8Array(R.flatData);
    for (let i = 0; i < n; ++i) {
      f[i * 4] = pts[i * 3]; f[i * 4 + 1] = pts[i * 3 + 1]; f[i * 4 + 2] = pts[i * 3 + 2];
      b.set(rgba, i * 16 + 12);
    }
    gl.useProgram(R.flat.p);
    gl.uniformMatrix4fv(R.flat.u.u_mvp, false, mvp);
    gl.bindVertexArray(R.flatVao);
    gl.bindBuffer(gl.ARRAY_BUFFER, R.flatVbo);
    gl.bufferData(gl.ARRAY_BUFFER, new Uint8Array(R.flatData, 0, n * 16), gl.STREAM_DRAW);
    gl.drawArrays(gl.LINES, 0, n);
    gl.bindVertexArray(null);
  }
  // One view of the frame: vp = projection * view (* placement in AR), eye in runtime world.
  function drawView(vp, eye, ar) {
    const n = R.joints, scale = M._pp_web_size_scale(W);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LEQUAL);
    // ground: the viewer's floor, or in AR the blob shadows alone over the camera image
    {
      const root = new Float32Array(M.HEAPF32.buffer, M._pp_web_root(W), 3);
      const ext = ar ? 3 * scale : 100, cx = ar ? root[0] : Math.floor(eye[0]), cz = ar ? root[2] : Math.floor(eye[2]);
      const quad = new Float32Array([cx - ext, 0, cz - ext, cx + ext, 0, cz - ext, cx + ext, 0, cz + ext,
                                     cx - ext, 0, cz - ext, cx + ext, 0, cz + ext, cx - ext, 0, cz + ext]);
      const g = R.ground, sc = M._pp_web_shadow_count(W);
      gl.useProgram(g.p);
      gl.uniformMatrix4fv(g.u.u_vp, false, vp);
      const sh = new Float32Array(32);
      sh.set(new Float32Array(M.HEAPF32.buffer, M._pp_web_shadows(W), 4 * Math.min(sc, 8)));
      gl.uniform4fv(g.u.u_shadows, sh);
      gl.uniform1i(g.u.u_shadow_count, Math.min(sc, 8));
      gl.uniform3f(g.u.u_eye, eye[0], eye[1], eye[2]);
      gl.uniform3f(g.u.u_sky, SKY[0], SKY[1], SKY[2]);
      gl.uniform1f(g.u.u_size, scale);
      gl.uniform1i(g.u.u_shadow_only, ar ? 1 : 0);
      gl.bindVertexArray(R.groundVao);
      gl.bindBuffer(gl.ARRAY_BUFFER, R.groundVbo);
      gl.bufferSubData(gl.ARRAY_BUFFER, 0, quad);
      if (ar) { gl.enable(gl.BLEND); gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA); gl.depthMask(false); }
      gl.enable(gl.POLYGON_OFFSET_FILL);
      gl.polygonOffset(1, 1);
      gl.drawArrays(gl.TRIANGLES, 0, 6);
      gl.disable(gl.POLYGON_OFFSET_FILL);
      gl.disable(gl.BLEND);
      gl.depthMask(true);
      gl.bindVertexArray(null);
    }
    const held = M._pp_web_held(W), pointing = M._pp_web_pointing(W);
    if (meshes.length) {
      if (pointing && !held) { // the grab outline (Fig. 6)
        gl.enable(gl.CULL_FACE);
        gl.cullFace(gl.FRONT);
        drawMeshes(vp, 0.012 * scale, [1.0, 0.85, 0.2, 1.0]);
        gl.disable(gl.CULL_FACE);
      }
      drawMeshes(vp, 0, [0, 0, 0, 0]);
    } else { // a pack without meshes: its bones
      const pos = new Float32Array(M.HEAPF32.buffer, M._pp_web_joint_positions(W), 3 * n), pts = [];
      for (let j = 0; j < n; ++j) {
        const p = R.parents[j];
        if (p >= 0) pts.push(pos[3 * p], pos[3 * p + 1], pos[3 * p + 2], pos[3 * j], pos[3 * j + 1], pos[3 * j + 2]);
      }
      drawLines(vp, pts, pointing && !held ? [255, 216, 51, 255] : [240, 192, 64, 255]);
    }
    if (held) { // the stick, from just below the phone to the grab point
      const s = new Float32Array(M.HEAPF32.buffer, M._pp_web_stick(W), 6);
      drawLines(vp, [s[0], s[1] - 0.04, s[2], s[3], s[4], s[5]], [250, 250, 255, 255]);
    }
  }
  function projectBox(vp) {
    const n = R.joints, pos = new Float32Array(M.HEAPF32.buffer, M._pp_web_joint_positions(W), 3 * n);
    let x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (let j = 0; j < n; ++j) {
      const x = pos[3 * j], y = pos[3 * j + 1], z = pos[3 * j + 2];
      const cx = vp[0] * x + vp[4] * y + vp[8] * z + vp[12], cy = vp[1] * x + vp[5] * y + vp[9] * z + vp[13];
      const cw = vp[3] * x + vp[7] * y + vp[11] * z + vp[15];
      if (!(cw > 1e-6)) continue;
      const sx = 0.5 + 0.5 * cx / cw, sy = 0.5 - 0.5 * cy / cw;
      x0 = Math.min(x0, sx); x1 = Math.max(x1, sx); y0 = Math.min(y0, sy); y1 = Math.max(y1, sy);
    }
    page.box = x1 >= x0 ? { x0, y0, x1, y1 } : null;
  }
  function uploadSkin() {
    gl.bindTexture(gl.TEXTURE_2D, R.skinTex);
    gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, 4 * R.joints, 1, gl.RGBA, gl.FLOAT,
                     new Float32Array(M.HEAPF32.buffer, M._pp_web_skinning_matrices(W), 16 * R.joints));
    gl.bindTexture(gl.TEXTURE_2D, null);
  }
  // The viewer's phone camera (pp_view_phone_camera): at the phone, pulled back for a big character.
  function phoneCamera(pos, rot) {
    const scale = M._pp_web_size_scale(W), back = scale > 1 ? 2 * (scale - 1) * 1.015 : 0;
    const b = rotate(rot, [0, 0, back]), eye = [pos[0] + b[0], pos[1] + b[1], pos[2] + b[2]];
    return { eye, view: invRigid(rot, eye) };
  }
  function drawScreen(cam) {
    const c = ui.canvas, dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(c.clientWidth * dpr)), h = Math.max(1, Math.round(c.clientHeight * dpr));
    if (c.width !== w || c.height !== h) { c.width = w; c.height = h; }
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.viewport(0, 0, w, h);
    gl.clearColor(SKY[0], SKY[1], SKY[2], 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    const vp = mmul(perspective(Math.PI / 3, w / h, 0.05, 200), cam.view);
    drawView(vp, cam.eye, false);
    projectBox(vp);
  }

  // ---- stepping ----
  let simTime = 0, touch = false;
  function step(t, pos, rot, dt) {
    const rc = M._pp_web_step(W, t, pos[0], pos[1], pos[2], rot[0], rot[1], rot[2], rot[3], touch ? 1 : 0, dt);
    if (rc !== 0) throw new Error(`step: ${str(M._pp_web_error(W))}`);
    afterStep();
  }
  function afterStep() {
    page.steps++;
    const s = str(M._pp_web_state_name(W)), d = M._pp_web_delivered_speed(W);
    if (page.states[page.states.length - 1] !== s) page.states.push(s);
    if (page.log.length < 200000)
      page.log.push({ t: M._pp_web_time(W), state: s, held: M._pp_web_held(W), touch, delivered: d,
                      requested: M._pp_web_requested_speed(W) });
  }
  const px1 = new Uint8Array(4);
  function frameDone(t0) {
    // bench: wait for the frame to be drawn (glFinish does not wait for the GPU process;
    // reading a pixel back does)
    if (bench) gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px1);
    page.frameMs.push(performance.now() - t0);
    if (page.frameMs.length > 2000) page.frameMs.splice(0, 1000);
    if (page.frames++ === 0) page.firstFrameMs = performance.now();
    if (page.frames % 6 === 0) hud();
  }
  function hud() {
    const pd = M._pp_web_p_dim(W), p = Array.from(new Float32Array(M.HEAPF32.buffer, M._pp_web_p(W), pd));
    const d = M._pp_web_delivered_speed(W), warn = str(M._pp_web_warning(W));
    ui.hud.textContent = `state ${str(M._pp_web_state_name(W))}${M._pp_web_held(W) ? ' (held)' : ''}   t ${M._pp_web_time(W).toFixed(2)} s\n` +
      `p [${p.map((x) => x.toFixed(2)).join(', ')}]  requested ${M._pp_web_requested_speed(W).toFixed(2)} m/s  ` +
      `delivered ${Number.isNaN(d) ? 'n/a' : d.toFixed(2) + ' m/s'}` +
      (meshes.length ? '' : '\nthis pack has no meshes: its bones are drawn') +
      (warn ? `\n${/no physics ragdoll/.test(warn) ? 'web build: no physics ragdoll (the fallback: README)' : warn}` : '');
  }
  // The screen loop of the desktop, magic-window and replay modes: fixed 1/60 s steps.
  const DT = 1 / 60;
  let acc = 0, last = -1, replayK = 0, screenLoop = true;
  function screenFrame(now) {
    if (!screenLoop || page.error) return;
    mark('frame_start');
    try {
      const t0 = performance.now();
      acc += last < 0 ? DT : Math.min(0.25, (now - last) / 1000);
      last = now;
      let cam = null;
      if (page.frozen) acc = 0;
      while (acc >= DT - 1e-9) {
        acc -= DT;
        if (page.mode === 'replay') {
          const ts = M._pp_web_trace_start(W), te = M._pp_web_trace_end(W);
          if (ts + replayK * DT > te) { replayK = 0; M._pp_web_create_character(W, 0, 0, 0); }
          if (M._pp_web_step_trace(W, ts + replayK * DT, DT) !== 0) throw new Error(`trace: ${str(M._pp_web_error(W))}`);
          replayK++;
          afterStep();
        } else {
          const ph = page.mode === 'magic' ? magicPhone() : desktopPhone(DT);
          simTime += DT;
          step(simTime, ph.pos, ph.rot, DT);
        }
      }
      if (page.mode === 'replay') {
        const s = new Float32Array(M.HEAPF32.buffer, M._pp_web_stick(W), 3);
        cam = phoneCamera([s[0], s[1], s[2]], replayRot());
      } else {
        const ph = page.mode === 'magic' ? magicPhone() : desktopCamera();
        cam = phoneCamera(ph.pos, ph.rot);
      }
      mark('frame_stepped');
      uploadSkin();
      drawScreen(cam);
      mark('frame_drawn');
      frameDone(t0);
    } catch (e) { showError(e.message); return; }
    requestAnimationFrame(screenFrame);
  }
  function replayRot() { // the camera looks at the character from the trace's phone
    const s = new Float32Array(M.HEAPF32.buffer, M._pp_web_stick(W), 3), r = new Float32Array(M.HEAPF32.buffer, M._pp_web_root(W), 3);
    const dx = r[0] - s[0], dy = 0.5 - s[1], dz = r[2] - s[2];
    const yaw = Math.atan2(-dx, -dz), pitch = Math.atan2(dy, Math.hypot(dx, dz));
    return qmul(qaxis(0, 1, 0, yaw), qaxis(1, 0, 0, pitch));
  }

  // ---- desktop: puppet-view's controls (tools/view/pp_view_logic.h) ----
  const desk = { pos: REST.slice(), yaw: Math.PI, pitch: 0, ext: 0, keys: new Set(), buttons: 0 };
  const deskRot = () => qmul(qaxis(0, 1, 0, desk.yaw), qaxis(1, 0, 0, desk.pitch));
  function desktopPhone(dt) {
    const speed = 1.5 * (desk.keys.has('shift') ? 3 : 1) * dt, f = [-Math.sin(desk.yaw), 0, -Math.cos(desk.yaw)];
    const r = [Math.cos(desk.yaw), 0, -Math.sin(desk.yaw)], k = desk.keys;
    const mv = (v, s) => { desk.pos[0] += v[0] * s; desk.pos[2] += v[2] * s; };
    if (k.has('w')) mv(f, speed);
    if (k.has('s')) mv(f, -speed);
    if (k.has('d')) mv(r, speed);
    if (k.has('a')) mv(r, -speed);
    if (k.has('e')) desk.pos[1] += speed;
    if (k.has('q')) desk.pos[1] = Math.max(0.05, desk.pos[1] - speed);
    if (!touch) desk.ext = 0;
    const rot = deskRot(), fw = rotate(rot, [0, 0, -1]);
    return { pos: [desk.pos[0] + fw[0] * desk.ext, desk.pos[1] + fw[1] * desk.ext, desk.pos[2] + fw[2] * desk.ext], rot };
  }
  const desktopCamera = () => ({ pos: desk.pos, rot: deskRot() });
  addEventListener('keydown', (e) => { desk.keys.add(e.key.toLowerCase()); if (e.shiftKey) desk.keys.add('shift'); });
  addEventListener('keyup', (e) => { desk.keys.delete(e.key.toLowerCase()); if (!e.shiftKey) desk.keys.delete('shift'); });
  addEventListener('wheel', (e) => { if (touch) desk.ext = Math.max(-0.9, desk.ext - Math.sign(e.deltaY) * 0.1); }, { passive: true });
  let lastMouse = null;
  addEventListener('mousemove', (e) => {
    if (page.mode !== 'desktop' || !e.buttons) { lastMouse = null; return; }
    if (lastMouse) {
      desk.yaw -= (e.clientX - lastMouse[0]) * 0.004;
      desk.pitch = Math.max(-1.4835, Math.min(1.4835, desk.pitch - (e.clientY - lastMouse[1]) * 0.004));
    }
    lastMouse = [e.clientX, e.clientY];
  });

  // ---- magic window: device orientation (web/phone/phone.js's conversion) ----
  const EARTH_TO_WORLD = qmul(qaxis(0, 1, 0, Math.PI), qaxis(1, 0, 0, -Math.PI / 2)); // (e,n,u) -> (-e,u,n)
  let orient = null, yawOffset = 0;
  function fromDeviceOrientation(e) {
    const d = Math.PI / 180;
    const r = qmul(qmul(qaxis(0, 0, 1, e.alpha * d), qaxis(1, 0, 0, e.beta * d)), qaxis(0, 1, 0, e.gamma * d));
    const so = window.screen && window.screen.orientation;
    return qmul(qmul(EARTH_TO_WORLD, r), qaxis(0, 0, 1, -(((so && so.angle) || window.orientation || 0) * d)));
  }
  const magicPhone = () => ({ pos: REST, rot: orient ? qmul(qaxis(0, 1, 0, -yawOffset), orient) : [0, 1, 0, 0] });
  function listenOrientation(reason) {
    addEventListener('deviceorientation', (e) => {
      if (e.alpha === null || e.alpha === undefined) return;
      const first = !orient;
      orient = fromDeviceOrientation(e);
      if (first) {
        yawOffset = heading(orient);
        if (page.mode === 'desktop' && !forceDesktop) setMode('magic', `${reason}: 3DoF mode, the device orientation turns the camera`);
        ui.recentre.classList.add('show');
      }
    });
  }
  const forceDesktop = forceMode === 'desktop';

  // ---- touch anywhere = the touch (buttons excepted) ----
  const isButton = (e) => e.target && e.target.tagName === 'BUTTON';
  addEventListener('pointerdown', (e) => { if (!isButton(e)) touch = true; });
  addEventListener('pointerup', () => { touch = false; });
  addEventListener('pointercancel', () => { touch = false; });
  addEventListener('touchstart', (e) => { if (!isButton(e)) { touch = true; e.preventDefault(); } }, { passive: false });
  addEventListener('touchend', (e) => { if (!e.touches.length) touch = false; });
  addEventListener('blur', () => { touch = false; });
  addEventListener('contextmenu', (e) => e.preventDefault());

  // ---- WebXR immersive-ar ----
  let xr = null;
  async function startXR() {
    ui.start.classList.remove('show');
    ui.sensors.classList.remove('show');
    try {
      const session = await navigator.xr.requestSession('immersive-ar', {
        requiredFeatures: ['local-floor'], optionalFeatures: ['hit-test', 'dom-overlay'], domOverlay: { root: ui.overlay } });
      await gl.makeXRCompatible();
      session.updateRenderState({ baseLayer: new XRWebGLLayer(session, gl, { alpha: true, antialias: true }) });
      const space = await session.requestReferenceSpace('local-floor');
      const viewer = await session.requestReferenceSpace('viewer');
      let hits = null, why = 'WebXR immersive-ar';
      try { hits = await session.requestHitTestSource({ space: viewer }); why += ', hit-test places the floor and the puppet'; }
      catch (e) { why += `; no hit test (${e.message}): the floor is the reference space's, the puppet 1 m ahead`; }
      xr = { session, space, hits, last: -1, t: 0, reticle: null, replace: true };
      screenLoop = false;
      session.addEventListener('selectstart', () => { touch = true; });
      session.addEventListener('selectend', () => { touch = false; });
      session.addEventListener('end', () => {
        xr = null; page.placed = false; screenLoop = true; last = -1;
        setMode(orient ? 'magic' : 'desktop', 'the AR session ended');
        requestAnimationFrame(screenFrame);
      });
      setMode('xr', why);
      ui.recentre.classList.add('show');
      session.requestAnimationFrame(xrFrame);
    } catch (e) { setMode(page.mode, `AR session refused: ${e.message}`); }
  }
  // Placement: T(anchor) * Ry(yaw) with the runtime's -z towards the phone: the phone starts
  // behind the puppet, as the 3DoF rest point (0, 1.2, -1) and the scenario traces do.
  function place(anchor, viewerPos) {
    const yaw = Math.atan2(-(viewerPos[0] - anchor[0]), -(viewerPos[2] - anchor[2]));
    page.place = { x: anchor[0], y: anchor[1], z: anchor[2], yaw };
    page.placed = true;
    if (M._pp_web_create_character(W, 0, 0, 0) !== 0) throw new Error(str(M._pp_web_error(W)));
  }
  function xrFrame(time, frame) {
    const s = xr && xr.session;
    if (!s || page.error) return;
    s.requestAnimationFrame(xrFrame);
    try {
      const t0 = performance.now();
      const pose = frame.getViewerPose(xr.space);
      if (!pose) return;
      const p = pose.transform.position, o = pose.transform.orientation;
      const vpos = [p.x, p.y, p.z], vrot = [o.x, o.y, o.z, o.w];
      if (xr.hits) {
        const r = frame.getHitTestResults(xr.hits);
        const hp = r.length ? r[0].getPose(xr.space) : null;
        xr.reticle = hp ? [hp.transform.position.x, hp.transform.position.y, hp.transform.position.z] : null;
      } else {
        const f = rotate(vrot, [0, 0, -1]), h = Math.hypot(f[0], f[2]) || 1;
        xr.reticle = [vpos[0] + f[0] / h, 0, vpos[2] + f[2] / h];
      }
      if (xr.replace && xr.reticle) { place(xr.reticle, vpos); xr.replace = false; }
      const layer = s.renderState.baseLayer;
      gl.bindFramebuffer(gl.FRAMEBUFFER, layer.framebuffer);
      gl.clearColor(0, 0, 0, 0);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      if (!page.placed) { ui.hud.textContent = 'point the phone at the floor'; return; }
      // the phone in the puppet's world: Ry(-yaw) * (viewer - anchor)
      const P = page.place, ry = qaxis(0, 1, 0, -P.yaw);
      const rp = rotate(ry, [vpos[0] - P.x, vpos[1] - P.y, vpos[2] - P.z]), rr = qmul(ry, vrot);
      const t = time / 1000;
      if (page.frozen) {
        // tests: the pose is held, the phone's clock goes on without steps
      } else if (xr.last >= 0 && t > xr.last) {
        const dt = Math.min(0.1, Math.max(1 / 240, t - xr.last));
        xr.t += dt;
        step(xr.t, rp, rr, dt);
      } else if (xr.last < 0) {
        xr.t = 0;
        step(xr.t + 1 / 60, rp, rr, 1 / 60);
        xr.t += 1 / 60;
      }
      xr.last = t;
      const placeM = mat4(qaxis(0, 1, 0, P.yaw), [P.x, P.y, P.z]);
      uploadSkin();
      pose.views.forEach((view, i) => {
        const v = layer.getViewport(view);
        gl.viewport(v.x, v.y, v.width, v.height);
        const vp = mmul(mmul(view.projectionMatrix, view.transform.inverse.matrix), placeM);
        drawView(vp, rp, true);
        if (i === 0) projectBox(vp);
      });
      frameDone(t0);
    } catch (e) { showError(e.message); s.end().catch(() => {}); }
  }
  ui.start.onclick = () => startXR();
  // a tap on a button of the DOM overlay is not an XR select (not a touch of the stick)
  for (const b of [ui.start, ui.sensors, ui.recentre]) b.addEventListener('beforexrselect', (e) => e.preventDefault());
  ui.recentre.onclick = () => {
    if (xr) xr.replace = true;                 // placed again at the next hit
    else if (orient) yawOffset = heading(orient);
    else { desk.pos = REST.slice(); desk.yaw = Math.PI; desk.pitch = 0; M._pp_web_create_character(W, 0, 0, 0); }
  };

  // ---- start ----
  // Why there is no AR ('' when there is), asked at once (the answer comes while loading).
  async function noArReason() {
    if (!window.isSecureContext) return 'not a secure context (open the https:// URL): no WebXR and no motion sensors';
    if (!navigator.xr) return 'this browser has no WebXR';
    let ok = false;
    try { ok = await navigator.xr.isSessionSupported('immersive-ar'); } catch (e) { ok = false; }
    return ok ? '' : 'this browser has no WebXR AR (immersive-ar)';
  }
  async function chooseMode(noAr) {
    if (traceUrl) { setMode('replay', 'a recorded phone trace drives the character (?trace=)'); return; }
    const reason = await noAr;
    if (!reason && !forceMode) {
      ui.start.classList.add('show');
      setMode('desktop', 'WebXR AR is available: tap "Start AR" and point the phone at the floor (until then: desktop controls)');
    } else setMode('desktop', `${reason || 'forced by ?mode='}: desktop mode, puppet-view's mouse and keys`);
    if (forceDesktop || typeof DeviceOrientationEvent === 'undefined') return;
    const why = reason || 'no AR session yet';
    if (typeof DeviceOrientationEvent.requestPermission === 'function') { // iOS: only from a tap
      ui.sensors.classList.add('show');
      ui.sensors.onclick = async () => {
        ui.sensors.classList.remove('show');
        try {
          if ((await DeviceOrientationEvent.requestPermission()) === 'granted') listenOrientation(why);
          else setMode(page.mode, 'motion sensors were not allowed: desktop controls');
        } catch (e) { setMode(page.mode, `motion sensors: ${e.message}`); }
      };
    } else listenOrientation(why);
  }
  async function main() {
    const module = compileModule(), worker = startMeshWorker();
    const loading = Promise.all([
      instantiate(module).then((m) => { mark('module'); return m; }), bytes(packUrl).then((b) => { mark('pack_fetched'); return b; }),
      bytes(smUrl), traceUrl ? bytes(traceUrl) : Promise.resolve(null), module]);
    loading.catch(() => {}); // reported by the await below
    const noAr = traceUrl ? Promise.resolve('') : noArReason();
    startGL(); // the context index.html created, the shaders compiling while the rest loads
    mark('gl');
    const [mod, pack, sm, trace, wasmModule] = await loading;
    M = mod;
    mark('fetched'); // module compiled, content fetched
    const inWorker = worker.post(wasmModule, pack);
    // the message reaches the worker only once this thread returns to its event loop
    // (measured: not before the renderer's wait otherwise), so return to it once
    if (inWorker) await new Promise((r) => setTimeout(r, 0));
    W = M._pp_web_create();
    if (!W) throw new Error('out of memory');
    load('pack', pack, packUrl);
    mark('pack');
    load('sm', sm, smUrl);
    if (trace) load('trace', trace, traceUrl);
    if (M._pp_web_create_character(W, 0, 0, 0) !== 0) throw new Error(str(M._pp_web_error(W)));
    mark('character');
    createRenderer();
    loadTextures();
    mark('renderer');
    // the pack's meshes, decoded by the runtime's Draco decoder (in the worker, else here)
    let decoded = inWorker ? await worker.result : null;
    if (decoded && decoded.failed) { console.warn(decoded.failed); decoded = null; } // then here
    if (decoded && decoded.error) throw new Error(`${packUrl}: ${decoded.error}`);
    if (decoded) {
      if (M._pp_web_set_size_scale(W, decoded.sizeScale) !== 0) throw new Error(`${packUrl}: ${str(M._pp_web_error(W))}`);
      page.meshesFrom = 'worker';
      for (const m of decoded.meshes) meshes.push(uploadMesh(m));
    } else {
      if (M._pp_web_load_meshes(W) !== 0) throw new Error(`${packUrl}: ${str(M._pp_web_error(W))}`);
      page.meshesFrom = 'main thread';
      for (let i = 0, nm = M._pp_web_mesh_count(W); i < nm; ++i) meshes.push(uploadMesh(heapMesh(i)));
    }
    mark('meshes');
    await chooseMode(noAr);
    mark('mode');
    requestAnimationFrame(screenFrame);
  }
  main().catch((e) => {
    setMode('error', '');
    ui.mode.textContent = 'PuppetPhone could not start';
    showError(e.message);
  });
  window.addEventListener('error', (e) => { if (!page.error) showError(`script error: ${e.message}`); });
})();
