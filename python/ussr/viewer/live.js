// SPDX-License-Identifier: MIT
// The live view (ussr-run --view, Simulation.view(); docs/viewing.md): the replay viewer (viewer.js) fed
// by the running simulation over a WebSocket. The page asks for one frame at a time, after the last one
// is painted: frames come at the page's frame rate and never pile up. Every button sends a message; the
// simulation checks it and applies it between two physics steps.
(function () {
  'use strict';
  const V = window.ussrViewer, C = V && V.core;
  if (!C || !C.D.live) return;
  const D = C.D, L = D.live, THREE = C.THREE;
  const el = function (id) { return document.getElementById(id); };
  const ui = {
    play: el('play'), step: el('step'), pace: el('pace'), conn: el('showconn'), ir: el('showir'),
    status: el('status'), panel: el('panel'), info: el('info'), clock: el('clock'),
  };
  const live = {
    connected: false, closed: false, frames: 0, t: 0, step: 0, paused: false, running: false, realtime: null,
    rtf: null, selected: null, details: {}, errors: [], done: [], irLinks: 0,
  };

  // ---- the socket ------------------------------------------------------------------------------
  const token = new URLSearchParams(location.search).get('token') || '';
  const ws = new WebSocket('ws://' + location.host + '/ws?token=' + encodeURIComponent(token));
  let waiting = false;
  function send(msg) { if (ws.readyState === 1) ws.send(JSON.stringify(msg)); }
  function requestFrame() { if (!waiting && ws.readyState === 1) { waiting = true; send({ action: 'frame' }); } }
  ws.onopen = function () { live.connected = true; status('connected'); requestFrame(); };
  ws.onclose = function (ev) {
    live.connected = false; live.closed = true;
    status('disconnected' + (ev.reason ? ': ' + ev.reason : ''), !ev.reason);
    showState();
  };
  ws.onmessage = function (ev) {
    const msg = JSON.parse(ev.data);
    if (msg.type === 'frame') onFrame(msg);
    else if (msg.type === 'state') { live.paused = msg.paused; live.running = msg.running; showState(); }
    else if (msg.type === 'error') { live.errors.push(msg.message); status('error: ' + msg.message, true); }
    else if (msg.type === 'done') { live.done.push(msg); status(describe(msg)); }
    else if (msg.type === 'queued') status(msg.message);
  };
  function status(text, bad) {
    ui.status.textContent = text;
    ui.status.title = text;
    ui.status.classList.toggle('error', !!bad);
  }
  function describe(a) {
    const at = 't = ' + a.time.toFixed(3) + ' s: ', who = a.name;
    if (a.action === 'radio') return at + 'radio packet to ' + who + ' (' + a.hex.length / 2 + ' bytes)';
    if (a.action === 'push') return at + 'pushed ' + who + ' [' + a.force.map(function (v) { return v.toFixed(1); }) + '] N for ' + a.duration + ' s';
    return at + a.action + ' ' + who + ' connector ' + a.connector + (a.ok ? ': started' : ': cannot (female, busy or nobody in reach)');
  }

  // ---- frames ----------------------------------------------------------------------------------
  function onFrame(fr) {
    waiting = false;
    live.frames += 1;
    live.t = fr.t; live.step = fr.step; live.paused = fr.paused; live.running = fr.running;
    live.realtime = fr.realtime; live.rtf = fr.rtf; live.last = fr;
    Object.keys(fr.modules).forEach(function (k) { live.details[k] = fr.modules[k]; });
    C.setFrame(fr);
    overlays(fr);
    if (highlight) highlight.update();
    showState();
    showPanel();
    C.render();
    requestAnimationFrame(requestFrame);  // the next one once this one is on screen
  }
  function showState() {
    const fr = live.last;
    ui.play.textContent = live.paused ? 'Play' : 'Pause';
    ui.step.disabled = ui.play.disabled = live.closed;
    const what = live.closed ? 'closed' : !live.running ? 'idle' : live.paused ? 'paused' : 'running';
    ui.clock.textContent = 't = ' + live.t.toFixed(3) + ' s, step ' + live.step + ' (' + what +
      (live.running && !live.paused && live.rtf !== null && live.rtf !== undefined ? ', ' + live.rtf.toFixed(2) + 'x real time' : '') + ')';
    if (document.activeElement !== ui.pace) ui.pace.value = paceOption(live.realtime);
    if (!fr) return;
    ui.info.textContent = D.title + '\n' + C.modules.length + ' modules, live\nconnections ' + fr.connections.length +
      '\npackets sent ' + fr.packets[0] + ', received ' + fr.packets[1] + ', dropped ' + fr.packets[2] +
      (fr.faults ? '\ncontroller faults ' + fr.faults : '') + (fr.steering ? '\nsteering actions ' + fr.steering : '') +
      (ui.ir.checked ? '\nIR links ' + live.irLinks : '');
  }
  function paceOption(f) {
    if (f === null || f === undefined) return 'max';
    const v = String(f);
    if (!Array.prototype.some.call(ui.pace.options, function (o) { return o.value === v; })) {
      const o = document.createElement('option');
      o.value = v; o.textContent = v + 'x';
      ui.pace.appendChild(o);
    }
    return v;
  }

  // ---- controls --------------------------------------------------------------------------------
  ui.play.addEventListener('click', function () { send({ action: live.paused ? 'play' : 'pause' }); });
  ui.step.addEventListener('click', function () { send({ action: 'step' }); });
  ui.pace.addEventListener('change', function () {
    send({ action: 'speed', realtime: ui.pace.value === 'max' ? null : parseFloat(ui.pace.value) });
    ui.pace.blur();
  });
  [ui.conn, ui.ir].forEach(function (b) { b.addEventListener('change', function () { if (live.last) { overlays(live.last); C.render(); } }); });
  document.addEventListener('keydown', function (ev) {
    if (ev.target.tagName === 'INPUT' || ev.target.tagName === 'SELECT') return;
    if (ev.code === 'Space') { ev.preventDefault(); ui.play.click(); }
    else if (ev.key === 's') ui.step.click();
    else if (ev.key === 'Escape') select(null);
  });

  // ---- overlays: connector states, IR links ------------------------------------------------------
  const STATE_COLOURS = [null, 0xffd600, 0x00c853, 0xff6d00];  // idle (as drawn), connecting, connected, disconnecting
  const irPos = new Float32Array(4096 * 18);
  const irGeom = new THREE.BufferGeometry();
  irGeom.setAttribute('position', new THREE.BufferAttribute(irPos, 3));
  const irLines = new THREE.LineSegments(irGeom, new THREE.LineBasicMaterial({ color: 0x00b8d4, depthTest: false, transparent: true, opacity: 0.9 }));
  irLines.renderOrder = 11;
  irLines.frustumCulled = false;
  C.scene.add(irLines);
  const cosHalf = Math.cos(L.ir_cone_deg * Math.PI / 360);
  const pa = new THREE.Vector3(), na = new THREE.Vector3(), tmpQ = new THREE.Quaternion();
  function overlays(fr) {
    let k = 0;
    C.modules.forEach(function (m) {
      m.marks.forEach(function (mark, c) {
        const colour = ui.conn.checked ? STATE_COLOURS[+fr.states[k]] : null;
        mark.material = colour ? C.material(colour) : mark.userData.base;
        mark.scale.setScalar(ui.conn.checked ? 1.6 : 1);
        k += 1;
      });
    });
    irLines.visible = ui.ir.checked;
    if (ui.ir.checked) drawIr();
  }
  // the pairs the communication model lets talk: within range, normals facing within the cone
  // (cpp/ussr/src/comm.cpp, Comm::deliver); drawn like a connection, centre - connector - connector -
  // centre, so a pair of touching connectors shows too (latched ones always face each other)
  function drawIr() {
    const pts = [];
    C.modules.forEach(function (m, mi) {
      m.def.connectors.forEach(function (c, ci) {
        const p = C.connectorWorld(mi, ci, new THREE.Vector3());
        m.meshes[c.part].getWorldQuaternion(tmpQ);
        pts.push({ m: mi, p: p, n: new THREE.Vector3().fromArray(c.normal).applyQuaternion(tmpQ) });
      });
    });
    let n = 0;
    for (let i = 0; i < pts.length && n < 4096; ++i) {
      pa.copy(pts[i].p); na.copy(pts[i].n);
      for (let j = i + 1; j < pts.length && n < 4096; ++j) {
        const b = pts[j];
        if (b.m === pts[i].m || pa.distanceTo(b.p) > L.ir_range || -na.dot(b.n) < cosHalf) continue;
        const ca = C.modules[pts[i].m].meshes[0].position, cb = C.modules[b.m].meshes[0].position;
        irPos.set([ca.x, ca.y, ca.z, pa.x, pa.y, pa.z, pa.x, pa.y, pa.z, b.p.x, b.p.y, b.p.z,
          b.p.x, b.p.y, b.p.z, cb.x, cb.y, cb.z], 18 * n++);
      }
    }
    irGeom.setDrawRange(0, 6 * n);
    irGeom.attributes.position.needsUpdate = true;
    live.irLinks = n;
  }

  // ---- picking and the module panel --------------------------------------------------------------
  const ray = new THREE.Raycaster(), ndc = new THREE.Vector2();
  let down = null, highlight = null;
  const canvas = C.renderer.domElement;
  canvas.addEventListener('pointerdown', function (ev) { down = [ev.clientX, ev.clientY]; });
  canvas.addEventListener('pointerup', function (ev) {
    // a click, not the end of an orbit drag
    if (!down || Math.hypot(ev.clientX - down[0], ev.clientY - down[1]) > 4) return;
    select(pick(ev.clientX, ev.clientY));
  });
  function pick(x, y) {
    const r = canvas.getBoundingClientRect();
    ndc.set((x - r.left) / r.width * 2 - 1, -(y - r.top) / r.height * 2 + 1);
    ray.setFromCamera(ndc, C.camera);
    const hit = ray.intersectObjects(C.partMeshes, false)[0];
    return hit ? hit.object.userData.module : null;
  }
  function select(m) {
    live.selected = m;
    send({ action: 'inspect', module: m });
    if (highlight) { C.scene.remove(highlight); highlight = null; }
    if (m !== null) {
      highlight = new THREE.BoxHelper(C.modules[m].group, 0x00c853);
      highlight.material.depthTest = false;
      highlight.renderOrder = 12;
      C.scene.add(highlight);
    }
    buildPanel();
    showPanel();
    C.render();
  }

  // the panel is built once per selection (inputs keep what is typed) and filled in every frame
  let rows = [], fields = {};
  function node(tag, parent, text, attrs) {
    const e = document.createElement(tag);
    if (text !== undefined) e.textContent = text;
    Object.keys(attrs || {}).forEach(function (k) { e.setAttribute(k, attrs[k]); });
    if (parent) parent.appendChild(e);
    return e;
  }
  function buildPanel() {
    const p = ui.panel, m = live.selected;
    p.textContent = '';
    rows = []; fields = {};
    if (m === null) { p.style.display = 'none'; return; }
    p.style.display = 'block';
    node('button', p, 'x', { class: 'close', title: 'close (Esc)' }).addEventListener('click', function () { select(null); });
    fields.title = node('h3', p, C.modules[m].def.name);
    fields.summary = node('pre', p, '');
    const table = node('table', p);
    C.modules[m].def.connectors.forEach(function (c, ci) {
      const tr = node('tr', table);
      node('td', tr, '#' + ci);
      node('td', tr, c.male ? 'male' : 'female');
      const state = node('td', tr, ''), partner = node('td', tr, ''), act = node('td', tr);
      let button = null;
      if (c.male) {
        button = node('button', act, 'connect', { 'data-connector': ci });
        button.addEventListener('click', function () {
          send({ action: button.dataset.next, module: m, connector: ci });
        });
      }
      rows.push({ state: state, partner: partner, button: button });
    });
    fields.log = node('pre', p, '');
    const radio = node('fieldset', p);
    node('legend', radio, 'radio packet');
    const text = node('input', radio, undefined, { type: 'text', placeholder: 'text (1 to 128 bytes)', id: 'radio-text' });
    const sendRadio = node('button', radio, 'Send', { id: 'radio-send' });
    sendRadio.style.width = 'auto';
    if (!L.controllers[m]) { text.disabled = sendRadio.disabled = true; text.placeholder = 'no controller'; }
    sendRadio.addEventListener('click', function () { send({ action: 'radio', module: m, text: text.value }); });
    const push = node('fieldset', p, undefined, { class: 'push' });
    node('legend', push, 'push');
    const force = node('input', push, undefined, { type: 'number', value: '5', min: '0', max: String(L.max_force), step: '1', id: 'push-force', title: 'force [N]' });
    node('span', push, ' N for ');
    const secs = node('input', push, undefined, { type: 'number', value: '0.2', min: '0.01', max: String(L.max_push_duration), step: '0.05', id: 'push-duration', title: 'duration [s]' });
    node('span', push, ' s ');
    node('br', push);
    [['+x', [1, 0, 0]], ['-x', [-1, 0, 0]], ['+y', [0, 1, 0]], ['-y', [0, -1, 0]], ['up', [0, 0, 1]]].forEach(function (d) {
      node('button', push, d[0], { 'data-dir': d[0] }).addEventListener('click', function () {
        const f = parseFloat(force.value);
        send({ action: 'push', module: m, force: d[1].map(function (v) { return v * f; }), duration: parseFloat(secs.value) });
      });
    });
  }
  function showPanel() {
    const m = live.selected, d = m === null ? null : live.details[m];
    if (m === null || !d) { if (fields.summary) fields.summary.textContent = m === null ? '' : 'waiting for the simulation'; return; }
    const joints = d.joints.map(function (a, j) { return a.toFixed(1) + ' deg (' + d.joint_modes[j] + ')'; }).join(', ');
    const ctrl = d.controller ? d.controller + (d.alive ? ' (running, ' + d.turns + ' turns)' : ' (stopped)') : 'none';
    const k = d.counters;
    fields.summary.textContent = d.family + (d.type !== d.family ? ' (' + d.type + ')' : '') + ', module ' + m + '\ncontroller: ' + ctrl +
      '\njoint' + (d.joints.length > 1 ? 's' : '') + ': ' + joints +
      '\nposition: ' + d.position.map(function (v) { return v.toFixed(3); }).join(', ') + ' m' +
      (k ? '\npackets: sent ' + k.sent + ', received ' + k.received + ', dropped ' + k.dropped : '');
    d.connectors.forEach(function (c, ci) {
      const r = rows[ci];
      if (!r) return;
      r.state.textContent = c.state;
      r.partner.textContent = c.partner ? C.modules[c.partner[0]].def.name + ' #' + c.partner[1] : '';
      if (r.button) {
        const next = c.state === 'connected' ? 'disconnect' : 'connect';
        r.button.dataset.next = next;
        r.button.textContent = next;
        r.button.disabled = c.state === 'connecting' || c.state === 'disconnecting';
      }
    });
    fields.log.textContent = d.log.length ? d.log.map(function (l) { return '[' + l[0].toFixed(2) + ' s] ' + l[2]; }).join('\n')
      : (d.controller ? '(no log lines yet)' : '');
  }

  // ---- scripting interface (tests) ---------------------------------------------------------------
  // a point on screen [CSS px] where a click picks module m, or null if it is hidden
  function screenPoint(m) {
    const box = new THREE.Box3().setFromObject(C.modules[m].group), c = box.getCenter(new THREE.Vector3());
    const r = canvas.getBoundingClientRect(), size = box.getSize(new THREE.Vector3());
    for (let i = 0; i < 27; ++i) {
      const p = c.clone().add(new THREE.Vector3((i % 3 - 1) * size.x / 4, (((i / 3) | 0) % 3 - 1) * size.y / 4, (((i / 9) | 0) - 1) * size.z / 4));
      p.project(C.camera);
      const x = r.left + (p.x + 1) / 2 * r.width, y = r.top + (1 - p.y) / 2 * r.height;
      if (pick(x, y) === m) return { x: x, y: y };
    }
    return null;
  }
  V.live = {
    state: function () {
      return { connected: live.connected, closed: live.closed, frames: live.frames, t: live.t, step: live.step,
        paused: live.paused, running: live.running, realtime: live.realtime, rtf: live.rtf, selected: live.selected,
        errors: live.errors.slice(), done: live.done.slice(), irLinks: live.irLinks, dt: L.dt };
    },
    send: send,
    select: select,
    screenPoint: screenPoint,
    panelText: function () { return ui.panel.style.display === 'block' ? ui.panel.innerText : ''; },
  };
  if (L.camera) V.view(L.camera[0], L.camera[1], L.camera[2] || 1);
})();
