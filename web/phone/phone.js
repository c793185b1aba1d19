// phone.js: the PuppetPhone controller page (schemas/phone.md). Plain JS, no build step.
//
// 6DoF: a WebXR immersive-ar session (reference space local-floor) gives the phone's
// position and orientation every XR frame. 3DoF: DeviceOrientation gives the orientation
// (iOS asks for permission on a tap); the phone stays at a fixed point 1.2 m up, 1 m
// behind the character, and the stick pivots there. The whole screen is the touch
// (hold = grab); a double tap recentres (the current heading becomes "towards the
// character"). Poses are sent every display frame, timestamped with performance.now().
// The phone buzzes when the viewer reports the character grabbed and let go.
'use strict';
(() => {
  const PROTOCOL = 1;
  const REST = [0, 1.2, -1];                 // the 3DoF phone position (m)
  const $ = (id) => document.getElementById(id);
  const params = new URLSearchParams(location.search);
  const ui = { mode: $('mode'), why: $('why'), status: $('status'), pad: $('pad'), start: $('start') };

  let ws = null, welcome = null, pinged = false, seq = 0, touch = false, mode = 'none', why = '';
  let rtt = 0, latency = 0, character = '-', held = false, active = false, lastSend = 0, sent = 0, rate = 0;
  let yawOffset = 0, origin = null;          // recentre: heading and (6DoF) floor position
  let orient = null;                         // latest DeviceOrientation quaternion (world from phone)

  // ---- quaternions (x, y, z, w) ----
  const qmul = (a, b) => [
    a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
    a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
    a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
    a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2]];
  const qaxis = (x, y, z, angle) => { const s = Math.sin(angle / 2); return [x * s, y * s, z * s, Math.cos(angle / 2)]; };
  const rotate = (q, v) => { // q v q*
    const p = qmul(qmul(q, [v[0], v[1], v[2], 0]), [-q[0], -q[1], -q[2], q[3]]);
    return [p[0], p[1], p[2]];
  };
  // heading of the phone's view direction (-Z) about +Y, 0 = looking along +Z
  const heading = (q) => { const f = rotate(q, [0, 0, -1]); return Math.atan2(f[0], f[2]); };

  // DeviceOrientation (alpha about z, beta about x', gamma about y'', earth frame x east,
  // y north, z up) -> world (x = -east, y = up, z = north), phone frame = device frame.
  const EARTH_TO_WORLD = qmul(qaxis(0, 1, 0, Math.PI), qaxis(1, 0, 0, -Math.PI / 2)); // (e,n,u) -> (-e,u,n)
  function fromDeviceOrientation(e) {
    const d = Math.PI / 180;
    const q = qmul(qmul(qaxis(0, 0, 1, e.alpha * d), qaxis(1, 0, 0, e.beta * d)), qaxis(0, 1, 0, e.gamma * d));
    const so = window.screen && window.screen.orientation;
    const angle = ((so && so.angle) || window.orientation || 0) * d;
    return qmul(qmul(EARTH_TO_WORLD, q), qaxis(0, 0, 1, -angle));
  }

  function setMode(m, reason) {
    mode = m; why = reason;
    ui.mode.textContent = { '6dof': '6DoF (WebXR AR): position + orientation', '3dof': '3DoF (device orientation): the stick pivots at the phone', none: 'no motion sensor: touch only' }[m];
    ui.why.textContent = reason;
    if (ws && ws.readyState === 1) ws.send(`hello ${PROTOCOL} ${mode}`);
  }

  // ---- the stream ----
  function send(pos, q) {
    if (!ws || ws.readyState !== 1 || !welcome || !pinged) return; // unsynced poses would be dropped
    const t = performance.now();
    const f = (v, n) => (Number.isFinite(v) ? v.toFixed(n) : 'nan');
    ws.send(`pose ${++seq} ${t.toFixed(3)} ${f(pos[0], 5)} ${f(pos[1], 5)} ${f(pos[2], 5)} ` +
            `${f(q[0], 6)} ${f(q[1], 6)} ${f(q[2], 6)} ${f(q[3], 6)} ${touch ? 1 : 0}`);
    sent++;
    if (t - lastSend > 1000) { rate = sent * 1000 / (t - lastSend || 1); sent = 0; lastSend = t; }
  }

  function frame3dof() {
    if (mode !== '6dof') {
      const q = orient ? qmul(qaxis(0, 1, 0, -yawOffset), orient) : [0, 1, 0, 0];
      send(REST, q);
      requestAnimationFrame(frame3dof);
    }
  }

  function onXRFrame(time, xrFrame) {
    const session = xrFrame.session;
    session.requestAnimationFrame(onXRFrame);
    const layer = session.renderState.baseLayer;
    if (xrGl && layer) { // nothing drawn: clear to transparent
      xrGl.bindFramebuffer(xrGl.FRAMEBUFFER, layer.framebuffer);
      xrGl.clearColor(0, 0, 0, 0);
      xrGl.clear(xrGl.COLOR_BUFFER_BIT);
    }
    const pose = xrFrame.getViewerPose(xrSpace);
    if (!pose) return;
    const p = pose.transform.position, o = pose.transform.orientation;
    let q = [o.x, o.y, o.z, o.w];
    if (!origin) recentre6([p.x, p.y, p.z], q);
    const r = qaxis(0, 1, 0, -yawOffset);
    const d = rotate(r, [p.x - origin[0], 0, p.z - origin[2]]);
    send([REST[0] + d[0], p.y, REST[2] + d[2]], qmul(r, q));
  }
  let xrSpace = null, xrGl = null;
  function recentre6(p, q) { origin = p; yawOffset = heading(q); }
  function recentre() {
    if (mode === '6dof') { origin = null; }
    else if (orient) yawOffset = heading(orient);
    if (navigator.vibrate) navigator.vibrate([20, 40, 20]);
  }

  // ---- touch = grab ----
  let lastTap = 0;
  function down(e) {
    if (e.target === ui.start) return;
    e.preventDefault();
    const now = performance.now();
    if (now - lastTap < 300) recentre();
    lastTap = now;
    if (!touch) { touch = true; ui.pad.classList.add('touch'); }
  }
  function up(e) {
    if (e && e.touches && e.touches.length) return;
    if (touch) { touch = false; ui.pad.classList.remove('touch'); }
  }
  addEventListener('touchstart', down, { passive: false });
  addEventListener('touchend', up);
  addEventListener('touchcancel', up);
  addEventListener('mousedown', down);
  addEventListener('mouseup', up);
  addEventListener('blur', () => up());

  // ---- sensors ----
  async function start3dof(reason) {
    if (typeof DeviceOrientationEvent === 'undefined') { setMode('none', reason + '; no DeviceOrientation either'); requestAnimationFrame(frame3dof); return; }
    const listen = () => {
      addEventListener('deviceorientation', (e) => {
        if (e.alpha === null) return;
        const first = !orient;
        orient = fromDeviceOrientation(e);
        if (first) yawOffset = heading(orient);
      });
      setMode('3dof', reason);
      requestAnimationFrame(frame3dof);
    };
    if (typeof DeviceOrientationEvent.requestPermission === 'function') {
      // iOS (and recent Chrome): only from a user gesture
      ui.start.textContent = 'Tap to allow motion sensors';
      ui.start.classList.add('show');
      ui.why.textContent = reason + '; this browser asks permission for the motion sensors (tap the button)';
      ui.start.onclick = async () => {
        ui.start.classList.remove('show');
        try {
          const r = await DeviceOrientationEvent.requestPermission();
          if (r === 'granted') listen();
          else { setMode('none', 'motion sensors were not allowed'); requestAnimationFrame(frame3dof); }
        } catch (err) { setMode('none', 'motion sensors: ' + err.message); requestAnimationFrame(frame3dof); }
      };
    } else listen();
  }

  async function startXR() {
    if (!window.isSecureContext) return start3dof('not a secure context (open the https:// URL)');
    if (!navigator.xr) return start3dof('this browser has no WebXR');
    let ok = false;
    try { ok = await navigator.xr.isSessionSupported('immersive-ar'); } catch (e) { ok = false; }
    if (!ok) return start3dof('WebXR immersive-ar is not supported here');
    ui.start.textContent = 'Start AR (6DoF)';
    ui.start.classList.add('show');
    ui.why.textContent = 'WebXR AR is available: tap to start tracking position';
    ui.start.onclick = async () => {
      ui.start.classList.remove('show');
      try {
        const session = await navigator.xr.requestSession('immersive-ar', {
          requiredFeatures: ['local-floor'], optionalFeatures: ['dom-overlay'], domOverlay: { root: document.body } });
        // frames come only with a base layer: a transparent WebGL layer (the camera shows through)
        const gl = document.createElement('canvas').getContext('webgl', { xrCompatible: true, alpha: true });
        if (gl) session.updateRenderState({ baseLayer: new XRWebGLLayer(session, gl) });
        xrGl = gl;
        xrSpace = await session.requestReferenceSpace('local-floor');
        session.addEventListener('selectstart', (e) => down({ preventDefault() {}, target: null }));
        session.addEventListener('selectend', () => up());
        session.addEventListener('end', () => { origin = null; start3dof('the AR session ended'); });
        setMode('6dof', 'WebXR immersive-ar, local-floor');
        session.requestAnimationFrame(onXRFrame);
      } catch (err) { start3dof('AR session refused: ' + err.message); }
    };
  }

  // ---- the connection ----
  function connect() {
    const session = sessionStorage.getItem('puppetphone-session');
    const q = session ? `s=${session}` : `t=${params.get('t') || ''}`;
    ws = new WebSocket(`wss://${location.host}/ws?${q}`, 'puppetphone');
    ws.onopen = () => { ws.send(`hello ${PROTOCOL} ${mode}`); };
    ws.onmessage = (m) => {
      const f = String(m.data).split(' ');
      if (f[0] === 'ping') pinged = true, ws.send(`pong ${f[1]} ${f[2]} ${performance.now().toFixed(3)}`);
      else if (f[0] === 'welcome') { welcome = f; sessionStorage.setItem('puppetphone-session', f[2]); }
      else if (f[0] === 'state') {
        const nowHeld = f[2] === '1';
        // a short buzz when the character is really grabbed, a shorter one when it is let go
        if (nowHeld !== held && navigator.vibrate) navigator.vibrate(nowHeld ? 30 : 12);
        character = f[1]; held = nowHeld; rtt = Number(f[3]); active = f[6] === '1'; latency = Number(f[7]) || 0; }
      else if (f[0] === 'bye') ui.status.textContent = `server says bye: ${f[1]}`;
    };
    ws.onclose = () => {
      welcome = null;
      pinged = false;
      // refused with a stored session (the viewer restarted): pair again from the URL token
      if (session && !ws.everOpened) sessionStorage.removeItem('puppetphone-session');
      setTimeout(connect, 1000);
    };
    ws.addEventListener('open', () => { ws.everOpened = true; });
  }
  setInterval(() => {
    const st = !ws ? 'starting' : ws.readyState === 1 ? (welcome ? 'connected' : 'pairing') : 'reconnecting';
    ui.status.textContent = `${st} | ${mode} | ${rate.toFixed(0)} Hz | latency ${latency.toFixed(0)} ms | rtt ${rtt.toFixed(0)} ms\n` +
      `character: ${character}${held ? ' (held)' : ''}${active ? '' : ' | another phone drives'}`;
  }, 250);

  connect();
  startXR();
})();
