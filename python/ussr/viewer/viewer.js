// SPDX-License-Identifier: MIT
// The ussr replay viewer: draws a recording (embedded as JSON by `ussr view`) with three.js. The live
// view (live.js) draws with it too, one frame at a time from the running simulation (core.setFrame).
// World frame: z up, metres. URL fragment options (docs/recording.md): t, ui=0, label=0, follow=0,
// actions=0, speed, az, el, zoom, e.g. run.html#t=12.5&follow=0.
(function () {
  'use strict';

  const D = JSON.parse(document.getElementById('ussr-data').textContent);

  function decode(b64, Type) {
    const bin = atob(b64), bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    return new Type(bytes.buffer);
  }
  const TIME = decode(D.time, Float64Array);           // [F] s since the first frame
  let POS = decode(D.pos, Float32Array);               // [F, P, 3] (live: the latest frame)
  let QUAT = decode(D.quat, Int16Array);               // [F, P, 4] (w, x, y, z) * quat_scale
  const MSG_TIME = decode(D.message_time, Float64Array);  // [K] s since the first frame
  let MSG = decode(D.messages, Int32Array);            // [K, 3] packets sent, received, dropped so far
  const F = D.frames, P = D.parts, DURATION = TIME[F - 1];

  const opts = {};
  location.hash.replace(/^#/, '').split('&').forEach(function (kv) {
    const i = kv.indexOf('=');
    if (i > 0) opts[decodeURIComponent(kv.slice(0, i))] = decodeURIComponent(kv.slice(i + 1));
  });
  const renderMode = opts.ui === '0';
  if (renderMode) document.body.classList.add('render');
  if (D.live) document.body.classList.add('live');
  if (opts.label === '0') document.getElementById('label').style.visibility = 'hidden';

  // ---- colours: ATRON as USSR draws it (north blue, south red; male connectors black, female white) ----
  const COLOURS = {
    atron: { north: 0x1f4fd8, south: 0xd8262b, north_smooth: 0xc22bc2 },
    mtran: { north: 0xf4f4ef, south: 0xb9bec6, link: 0x505560 },
    male: 0x111111, female: 0xffffff, bond: 0xffb300,
  };
  const ACTION_COLOURS = [0x9e9e9e, 0xf57c00, 0x00897b, 0x8e24aa, 0x3949ab, 0xc0ca33, 0x6d4c41, 0xd81b60];
  function partColour(m, part) {
    const c = COLOURS[m.kind] || COLOURS.atron;
    if (m.kind === 'atron' && part.name === 'north' && /\bsmooth\b/.test(m.type)) return c.north_smooth;
    return c[part.name] !== undefined ? c[part.name] : 0x888888;
  }

  // ---- renderer, scene, camera ------------------------------------------------------------------
  const holder = document.getElementById('scene');
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  holder.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xdde4ec);
  const camera = new THREE.PerspectiveCamera(35, 1, 0.005, 500);
  camera.up.set(0, 0, 1);
  const hemi = new THREE.HemisphereLight(0xffffff, 0x6f6f60, 0.62);
  hemi.position.set(0, 0, 1);
  scene.add(hemi);
  const sun = new THREE.DirectionalLight(0xffffff, 0.5);
  sun.position.set(2, -3, 5);
  scene.add(sun);

  // ground: a plane at z = 0 with a 0.1 m grid and a 1 m grid, moved along under the robot. The grid is
  // drawn after the plane without depth test, and the modules after both: no z-fighting, whatever the
  // depth buffer's precision (SwiftShader's is coarse)
  const ground = new THREE.Group();
  const plane = new THREE.Mesh(new THREE.PlaneBufferGeometry(40, 40), new THREE.MeshLambertMaterial({ color: 0xb3b8aa }));
  plane.renderOrder = -2;
  ground.add(plane);
  function grid(size, cells, colour) {
    // one short segment per cell edge: a line that crosses the camera's near plane is dropped whole by
    // some software rasterisers, and long grid lines always do
    const v = [], h = size / 2, step = size / cells;
    for (let i = 0; i <= cells; ++i) {
      const a = -h + i * step;
      for (let j = 0; j < cells; ++j) {
        const b = -h + j * step;
        v.push(a, b, 0, a, b + step, 0, b, a, 0, b + step, a, 0);
      }
    }
    const geom = new THREE.BufferGeometry();
    geom.setAttribute('position', new THREE.Float32BufferAttribute(v, 3));
    const g = new THREE.LineSegments(geom, new THREE.LineBasicMaterial({ color: colour, depthTest: false, depthWrite: false }));
    g.renderOrder = -1;
    return g;
  }
  ground.add(grid(6, 60, 0x979c8f));
  ground.add(grid(40, 40, 0x6b7164));
  scene.add(ground);

  // ---- modules: one mesh per part (its physics shape), connector marks as children -----------------
  function shapeGeometry(s) {
    const pts = s.points, tri = [], nrm = [];
    const v = function (i) { return new THREE.Vector3(pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]); };
    s.faces.forEach(function (f) {
      // Newell normal of the (convex, planar) face, then a triangle fan
      const n = new THREE.Vector3();
      for (let i = 0; i < f.length; ++i) {
        const a = v(f[i]), b = v(f[(i + 1) % f.length]);
        n.x += (a.y - b.y) * (a.z + b.z); n.y += (a.z - b.z) * (a.x + b.x); n.z += (a.x - b.x) * (a.y + b.y);
      }
      n.normalize();
      for (let i = 1; i + 1 < f.length; ++i) {
        [f[0], f[i], f[i + 1]].forEach(function (k) {
          tri.push(pts[3 * k], pts[3 * k + 1], pts[3 * k + 2]);
          nrm.push(n.x, n.y, n.z);
        });
      }
    });
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(tri, 3));
    g.setAttribute('normal', new THREE.Float32BufferAttribute(nrm, 3));
    g.computeBoundingSphere();
    return g;
  }
  const geometries = D.shapes.map(shapeGeometry);
  const maleGeom = new THREE.CylinderBufferGeometry(0.0055, 0.0055, 0.009, 12);
  maleGeom.translate(0, 0.0025, 0);  // sticks out of the surface like a hook
  const femaleGeom = new THREE.CircleBufferGeometry(0.0065, 16);
  const maleMat = new THREE.MeshLambertMaterial({ color: COLOURS.male });
  const femaleMat = new THREE.MeshLambertMaterial({ color: COLOURS.female, side: THREE.DoubleSide });
  const yAxis = new THREE.Vector3(0, 1, 0), zAxis = new THREE.Vector3(0, 0, 1);
  const materials = {};
  function material(colour) {
    if (!materials[colour]) materials[colour] = new THREE.MeshLambertMaterial({ color: colour });
    return materials[colour];
  }

  const partMeshes = [];  // in the data's part order
  const modules = D.modules.map(function (m, mi) {
    const group = new THREE.Group();
    group.name = m.name;
    const meshes = m.parts.map(function (part) {
      const mesh = new THREE.Mesh(geometries[part.shape], material(partColour(m, part)));
      mesh.userData.base = mesh.material;
      mesh.userData.module = mi;  // for picking
      group.add(mesh);
      partMeshes.push(mesh);
      return mesh;
    });
    const marks = m.connectors.map(function (c) {
      const n = new THREE.Vector3().fromArray(c.normal);
      const mark = new THREE.Mesh(c.male ? maleGeom : femaleGeom, c.male ? maleMat : femaleMat);
      mark.quaternion.setFromUnitVectors(c.male ? yAxis : zAxis, n);
      mark.position.fromArray(c.pos).addScaledVector(n, c.male ? 0 : 0.0008);
      mark.userData.base = mark.material;
      meshes[c.part].add(mark);
      return mark;
    });
    scene.add(group);
    return { def: m, group: group, meshes: meshes, marks: marks };
  });
  if (partMeshes.length !== P) console.error('ussr viewer: the data has ' + P + ' parts, the modules ' + partMeshes.length);

  // ---- terrain: static boxes, wedges (slopes) and height fields, coloured by material ---------------
  // (concrete darker than the ground plane's colour, so that a concrete step stands out from the ground)
  const TERRAIN_COLOURS = { concrete: 0x8e918b, rubber: 0x4a4a4a, wood: 0xb58a5a, ice: 0xd6eef7, glass: 0xa9d6d9,
    iron: 0x7d8086, granite: 0x9d8a80, default: 0x8e918b };
  function terrainGeometry(t) {
    const hx = t.size[0] / 2, hy = t.size[1] / 2, hz = t.size[2] / 2;
    if (t.shape === 'box') {
      return shapeGeometry({ points: [-hx, -hy, -hz, hx, -hy, -hz, hx, hy, -hz, -hx, hy, -hz, -hx, -hy, hz, hx, -hy, hz,
        hx, hy, hz, -hx, hy, hz], faces: [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [2, 3, 7, 6], [1, 2, 6, 5], [0, 4, 7, 3]] });
    }
    if (t.shape === 'wedge') {  // the ramp rises from the bottom edge at -x to the top edge at +x
      return shapeGeometry({ points: [-hx, -hy, -hz, hx, -hy, -hz, hx, hy, -hz, -hx, hy, -hz, hx, -hy, hz, hx, hy, hz],
        faces: [[0, 3, 2, 1], [1, 2, 5, 4], [0, 1, 4], [3, 5, 2], [0, 4, 5, 3]] });
    }
    // height field: columns along +x, row 0 at +y; each cell split as ODE splits it, from its (+x, +y)
    // corner to its (-x, -y) corner; walls down to the bottom of its solid (thickness below the lowest)
    const R = t.rows, C = t.cols, H = t.heights, dx = t.size[0] / (C - 1), dy = t.size[1] / (R - 1);
    const v = new Float32Array(3 * R * C), index = [];
    let low = Infinity;
    for (let r = 0; r < R; ++r) {
      for (let c = 0; c < C; ++c) {
        const k = r * C + c;
        v[3 * k] = -hx + c * dx; v[3 * k + 1] = hy - r * dy; v[3 * k + 2] = H[k];
        low = Math.min(low, H[k]);
      }
    }
    for (let r = 0; r + 1 < R; ++r) {
      for (let c = 0; c + 1 < C; ++c) {
        const tl = r * C + c, tr = tl + 1, bl = tl + C, br = bl + 1;
        index.push(tl, bl, tr, br, tr, bl);
      }
    }
    const base = low - t.size[2], wall = [];
    const edge = function (k0, k1) {  // a quad from the surface edge k0-k1 down to the base, facing out
      const a = [v[3 * k0], v[3 * k0 + 1]], b = [v[3 * k1], v[3 * k1 + 1]];
      wall.push(a[0], a[1], H[k0], a[0], a[1], base, b[0], b[1], base, a[0], a[1], H[k0], b[0], b[1], base, b[0], b[1], H[k1]);
    };
    for (let c = 0; c + 1 < C; ++c) { edge(c + 1, c); edge((R - 1) * C + c, (R - 1) * C + c + 1); }
    for (let r = 0; r + 1 < R; ++r) { edge(r * C, (r + 1) * C); edge((r + 1) * C + C - 1, r * C + C - 1); }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(v, 3));
    g.setIndex(index);
    g.computeVertexNormals();
    const w = new THREE.BufferGeometry();
    w.setAttribute('position', new THREE.Float32BufferAttribute(wall, 3));
    w.computeVertexNormals();
    return [g, w];
  }
  const terrainMeshes = (D.terrain || []).map(function (t) {
    const colour = TERRAIN_COLOURS[String(t.material).toLowerCase()] || TERRAIN_COLOURS.default;
    const group = new THREE.Group();
    const geoms = [].concat(terrainGeometry(t));
    geoms.forEach(function (g, i) {
      // a height field's walls a shade darker than its surface
      group.add(new THREE.Mesh(g, material(i ? new THREE.Color(colour).multiplyScalar(0.8).getHex() : colour)));
    });
    if (t.shape !== 'heightfield') {
      group.add(new THREE.LineSegments(new THREE.EdgesGeometry(geoms[0]), new THREE.LineBasicMaterial({ color: 0x55574f })));
    }
    group.position.fromArray(t.pos);
    group.quaternion.set(t.rot[1], t.rot[2], t.rot[3], t.rot[0]);
    group.name = t.name || t.element || t.shape;
    scene.add(group);
    return group;
  });

  // connections: a line between the two module centres through the shared connector point
  // (live: any connector may latch, so room for half of them)
  const maxBonds = Math.max(D.connections.initial.length + D.connections.changes.length,
    D.live ? D.modules.reduce(function (n, m) { return n + m.connectors.length; }, 0) / 2 : 0) + 1;
  const bondPos = new Float32Array(maxBonds * 12);
  const bondGeom = new THREE.BufferGeometry();
  bondGeom.setAttribute('position', new THREE.BufferAttribute(bondPos, 3));
  const bonds = new THREE.LineSegments(bondGeom, new THREE.LineBasicMaterial({
    color: COLOURS.bond, depthTest: false, transparent: true, opacity: 0.9 }));
  bonds.renderOrder = 10;
  bonds.frustumCulled = false;
  scene.add(bonds);

  // ---- state at a time ------------------------------------------------------------------------------
  // index of the last entry of the increasing times `ts` at or before t (0 if none)
  function lastAt(ts, t) {
    let lo = 0, hi = ts.length - 1;
    if (t <= ts[0]) return 0;
    if (t >= ts[hi]) return hi;
    while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (ts[mid] <= t + 1e-9) lo = mid; else hi = mid; }
    return lo;
  }
  function frameAt(t) { return lastAt(TIME, t); }
  function connectionsAt(t) {
    const now = new Map();
    const key = function (c) { return c.slice(-4).join(','); };
    D.connections.initial.forEach(function (c) { now.set(key(c), c.slice(-4)); });
    for (const c of D.connections.changes) {
      if (c[0] - D.t0 > t + 1e-9) break;
      if (c[1] === 'connect') now.set(key(c), c.slice(-4)); else now.delete(key(c));
    }
    return Array.from(now.values());
  }
  // the learned action of each module at time t (row 0 in gait-table mode), or -1
  const actionsByModule = D.modules.map(function () { return []; });
  D.actions.forEach(function (e) { actionsByModule[e[1]].push([e[0] - D.t0, e[2]]); });
  function actionAt(mi, t) {
    const list = actionsByModule[mi];
    let a = -1;
    for (let i = 0; i < list.length && list[i][0] <= t + 1e-9; ++i) a = list[i][1];
    return a;
  }

  const q0 = new THREE.Quaternion(), q1 = new THREE.Quaternion(), centre = new THREE.Vector3();
  const state = { t: 0, frame: 0, connections: 0 };
  const s = 1 / D.quat_scale;
  function readQuat(q, f, p) {
    const o = 4 * (f * P + p);
    return q.set(QUAT[o + 1] * s, QUAT[o + 2] * s, QUAT[o + 3] * s, QUAT[o] * s).normalize();
  }
  function pose(t) {
    t = Math.min(Math.max(t, 0), DURATION);
    const f = frameAt(t), g = Math.min(f + 1, F - 1);
    const a = g > f ? (t - TIME[f]) / (TIME[g] - TIME[f]) : 0;
    centre.set(0, 0, 0);
    for (let p = 0; p < P; ++p) {
      const mesh = partMeshes[p], o = 3 * (f * P + p), o2 = 3 * (g * P + p);
      mesh.position.set(POS[o] + a * (POS[o2] - POS[o]), POS[o + 1] + a * (POS[o2 + 1] - POS[o + 1]),
        POS[o + 2] + a * (POS[o2 + 2] - POS[o + 2]));
      readQuat(q0, f, p);
      if (a > 0) q0.slerp(readQuat(q1, g, p), a);
      mesh.quaternion.copy(q0);
      mesh.updateMatrixWorld(true);
    }
    modules.forEach(function (m) { centre.add(m.meshes[0].position); });
    centre.divideScalar(modules.length);
    state.t = t;
    state.frame = f;
  }
  const tmp = new THREE.Vector3();
  function connectorWorld(mi, ci, out) {
    const m = modules[mi], c = m.def.connectors[ci];
    return m.meshes[c.part].localToWorld(out.fromArray(c.pos));
  }
  function drawBonds(t) {
    const list = ui.bonds.checked ? connectionsAt(t) : [];
    let k = 0;
    list.forEach(function (c) {
      const a = modules[c[0]].meshes[0].position, b = modules[c[2]].meshes[0].position;
      connectorWorld(c[0], c[1], tmp);
      bondPos.set([a.x, a.y, a.z, tmp.x, tmp.y, tmp.z, tmp.x, tmp.y, tmp.z, b.x, b.y, b.z], 12 * k++);
    });
    bondGeom.setDrawRange(0, 4 * k);
    bondGeom.attributes.position.needsUpdate = true;
    state.connections = list.length;
  }
  // the action's colour, in a different shade on each part, so the parts of a module stay apart
  const SHADES = [1, 0.7, 0.85];
  function actionColour(a, part) {
    return new THREE.Color(ACTION_COLOURS[a % ACTION_COLOURS.length]).multiplyScalar(SHADES[part % 3]).getHex();
  }
  function colourModules(t) {
    const on = ui.actions.checked;
    modules.forEach(function (m, mi) {
      const a = on ? actionAt(mi, t) : -1;
      m.meshes.forEach(function (mesh, p) { mesh.material = a >= 0 ? material(actionColour(a, p)) : mesh.userData.base; });
    });
  }

  // ---- camera: framed on the robot at the first frame, then (follow) carried along with it ----------
  const controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false;
  controls.screenSpacePanning = true;
  let followed = new THREE.Vector3();
  // look at the robot (as at the first frame) from azimuth az and elevation el [deg], from just far
  // enough that its bounding box fills the view; zoom > 1 is closer
  function frameCamera(az, el, zoom) {
    const t = state.t, rad = Math.PI / 180;
    pose(0);
    const box = new THREE.Box3();
    modules.forEach(function (m) { box.expandByObject(m.group); });
    const target = box.getCenter(new THREE.Vector3());
    const back = new THREE.Vector3(Math.cos(el * rad) * Math.cos(az * rad), Math.cos(el * rad) * Math.sin(az * rad),
      Math.sin(el * rad));
    const right = new THREE.Vector3().crossVectors(camera.up, back).normalize();
    const up = new THREE.Vector3().crossVectors(back, right);
    const tv = Math.tan(camera.fov / 2 * rad), th = tv * camera.aspect;
    let dist = 0.3;
    for (let i = 0; i < 8; ++i) {
      const v = new THREE.Vector3(i & 1 ? box.max.x : box.min.x, i & 2 ? box.max.y : box.min.y,
        i & 4 ? box.max.z : box.min.z).sub(target);
      // the camera at target + back * dist sees v if its sideways offsets fit the field of view at its depth
      dist = Math.max(dist, v.dot(back) + Math.abs(v.dot(right)) / th, v.dot(back) + Math.abs(v.dot(up)) / tv);
    }
    dist *= 1.02 / zoom;
    controls.target.copy(target);
    camera.position.copy(target).addScaledVector(back, dist);
    camera.near = dist / 30;
    camera.far = dist * 100;
    camera.updateProjectionMatrix();
    controls.update();
    followed.copy(centre);
    pose(t);
  }
  function follow() {
    if (!ui.follow.checked) { followed.copy(centre); return; }
    tmp.subVectors(centre, followed);
    camera.position.add(tmp);
    controls.target.add(tmp);
    followed.copy(centre);
    controls.update();
  }

  // ---- reward chart -----------------------------------------------------------------------------
  const chart = document.getElementById('chart');
  const rewards = D.rewards.map(function (r) { return [r[0] - D.t0, r[1]]; });
  const rMax = rewards.reduce(function (m, r) { return Math.max(m, r[1]); }, 0) || 1;
  const L = 58, R = 12, T = 12, B = 24;  // margins [px]: axis labels left and below
  function drawChart() {
    if (renderMode) return;
    const w = chart.clientWidth, h = chart.clientHeight, dpr = window.devicePixelRatio || 1;
    if (chart.width !== w * dpr || chart.height !== h * dpr) { chart.width = w * dpr; chart.height = h * dpr; }
    const g = chart.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, w, h);
    const x = function (t) { return L + (w - L - R) * (DURATION > 0 ? t / DURATION : 0); };
    const y = function (v) { return h - B - (h - T - B) * v / rMax; };
    g.strokeStyle = '#99a'; g.fillStyle = '#445'; g.font = '11px system-ui, sans-serif';
    g.beginPath(); g.moveTo(L, T); g.lineTo(L, h - B); g.lineTo(w - R, h - B); g.stroke();
    g.fillText((rMax * 100).toPrecision(3) + ' cm/s', 2, T + 8);
    g.fillText('0', L - 12, h - B);
    g.fillText('reward' + (D.reward_source ? ' (' + D.reward_source + ')' : ''), L + 6, T + 8);
    g.fillText((D.t0).toFixed(1) + ' s', L, h - 8);
    g.fillText((D.t0 + DURATION).toFixed(1) + ' s', w - R - 40, h - 8);
    if (!rewards.length) {
      g.fillText('no rewards in this recording', L + (w - L) / 2 - 70, h / 2);
    } else {
      g.strokeStyle = '#1565c0'; g.lineWidth = 1.5; g.beginPath();
      rewards.forEach(function (r, i) { if (i) g.lineTo(x(r[0]), y(r[1])); else g.moveTo(x(r[0]), y(r[1])); });
      g.stroke(); g.lineWidth = 1;
      g.fillStyle = '#1565c0';
      if (rewards.length < 400) rewards.forEach(function (r) { g.fillRect(x(r[0]) - 1.5, y(r[1]) - 1.5, 3, 3); });
    }
    g.strokeStyle = '#d32f2f'; g.beginPath(); g.moveTo(x(state.t), T); g.lineTo(x(state.t), h - B); g.stroke();
  }
  chart.addEventListener('click', function (ev) {
    const r = chart.getBoundingClientRect();
    setTime(DURATION * Math.min(Math.max((ev.clientX - r.left - L) / (r.width - L - R), 0), 1));
  });

  // ---- UI ---------------------------------------------------------------------------------------
  const ui = {
    play: document.getElementById('play'), scrub: document.getElementById('scrub'),
    clock: document.getElementById('clock'), speed: document.getElementById('speed'),
    follow: document.getElementById('follow'), bonds: document.getElementById('bonds'),
    actions: document.getElementById('actions'), info: document.getElementById('info'),
    legend: document.getElementById('legend'), label: document.getElementById('label'),
    log: document.getElementById('log'),
  };
  ui.scrub.max = DURATION;
  ui.scrub.step = 1 / D.fps;
  if (opts.follow === '0') ui.follow.checked = false;
  const hasActions = D.actions.length > 0;
  ui.actions.disabled = !hasActions;
  ui.actions.checked = hasActions && opts.actions !== '0';
  if ('speed' in opts) ui.speed.value = opts.speed;
  (function legend() {
    if (!hasActions) return;
    const n = 1 + D.actions.reduce(function (m, e) { return Math.max(m, e[2]); }, 0);
    let html = '<b>learned action</b>';
    for (let a = 0; a < n; ++a) {
      const name = D.action_names ? (D.action_names[a] || 'action ' + a) : 'set-point ' + a;
      html += '<br><span style="background:#' + ACTION_COLOURS[a % ACTION_COLOURS.length].toString(16)
        .padStart(6, '0') + '"></span>' + name;
    }
    ui.legend.innerHTML = html;
  })();

  let playing = false, lastWall = 0;
  function update() {
    pose(state.t);
    follow();
    drawBonds(state.t);
    colourModules(state.t);
    ui.legend.style.display = ui.actions.checked ? 'block' : 'none';
    const f = state.frame, k = lastAt(MSG_TIME, state.t), now = (D.t0 + state.t).toFixed(2);
    ui.clock.textContent = 't = ' + now + ' / ' + (D.t0 + DURATION).toFixed(2) + ' s';
    ui.label.textContent = 't = ' + now + ' s';
    ui.scrub.value = state.t;
    ui.info.textContent = D.title + '\n' + modules.length + ' modules, frame ' + (f + 1) + ' / ' + F +
      ' (' + D.fps + ' fps)\nconnections ' + state.connections + '\npackets sent ' + MSG[3 * k] +
      ', received ' + MSG[3 * k + 1] + ', dropped ' + MSG[3 * k + 2];
    const faults = D.faults.filter(function (tf) { return tf - D.t0 <= state.t + 1e-9; }).length;
    if (faults) ui.info.textContent += '\ncontroller faults ' + faults;
    showLogs(state.t);
    ground.position.set(Math.round(centre.x), Math.round(centre.y), 0);
    drawChart();
  }
  // the last few controller log lines up to time t (textContent: a log line is text, never markup)
  let LOG_T = D.logs.map(function (l) { return l[0]; });
  const LOG_LINES = 6;
  function showLogs(t) {
    const n = LOG_T.length && t + 1e-9 >= LOG_T[0] ? lastAt(LOG_T, t) + 1 : 0;
    ui.log.style.display = n ? 'block' : 'none';
    ui.log.textContent = D.logs.slice(Math.max(0, n - LOG_LINES), n).map(function (l) {
      return '[' + (D.t0 + l[0]).toFixed(2) + ' s] ' + D.modules[l[1]].name + ': ' + l[2];
    }).join('\n');
  }
  function setTime(t) { state.t = Math.min(Math.max(t, 0), DURATION); update(); render(); }
  function render() { renderer.render(scene, camera); }
  function resize() {
    const w = holder.clientWidth, h = holder.clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
    render();
    drawChart();
  }
  function setPlaying(on) {
    playing = on && DURATION > 0;
    ui.play.textContent = playing ? 'Pause' : 'Play';
    if (playing && state.t >= DURATION) state.t = 0;
    lastWall = performance.now();
  }
  if (!D.live) ui.play.addEventListener('click', function () { setPlaying(!playing); });
  ui.scrub.addEventListener('input', function () { setPlaying(false); setTime(parseFloat(ui.scrub.value)); });
  [ui.follow, ui.bonds, ui.actions].forEach(function (el) { el.addEventListener('change', function () { setTime(state.t); }); });
  document.addEventListener('keydown', function (ev) {
    if (!D.live && ev.code === 'Space' && ev.target.tagName !== 'INPUT' && ev.target.tagName !== 'SELECT') {
      ev.preventDefault(); setPlaying(!playing);
    }
  });
  controls.addEventListener('change', render);
  window.addEventListener('resize', resize);
  function loop(now) {
    if (playing) {
      const t = state.t + (now - lastWall) / 1000 * parseFloat(ui.speed.value);
      lastWall = now;
      if (t >= DURATION) { setTime(DURATION); setPlaying(false); } else setTime(t);
    }
    requestAnimationFrame(loop);
  }

  // ---- scripting interface (ussr render, tests) ------------------------------------------------
  function afterPaint() {
    return new Promise(function (resolve) { requestAnimationFrame(function () { requestAnimationFrame(resolve); }); });
  }
  function stats() {
    const frustum = new THREE.Frustum();
    const m = new THREE.Matrix4().multiplyMatrices(camera.projectionMatrix, camera.matrixWorldInverse);
    (frustum.setFromProjectionMatrix || frustum.setFromMatrix).call(frustum, m);
    let inView = 0, drawn = 0;
    modules.forEach(function (mod) {
      if (!mod.group.visible) return;
      drawn += 1;
      if (frustum.intersectsBox(new THREE.Box3().setFromObject(mod.group))) inView += 1;
    });
    return {
      time: D.t0 + state.t, frame: state.frame, frames: F, duration: DURATION, modules: drawn,
      modulesInView: inView, parts: partMeshes.length, connections: state.connections, terrain: terrainMeshes.length,
      triangles: renderer.info.render.triangles, calls: renderer.info.render.calls,
    };
  }
  window.ussrViewer = {
    duration: DURATION, t0: D.t0, modules: modules.length,
    // show simulated time t [s] (absolute, as in the recording); resolves once it is on screen
    seek: function (t) { setPlaying(false); setTime(t - D.t0); return afterPaint().then(stats); },
    stats: stats,
    // azimuth and elevation of the camera [deg] and zoom, about the robot as framed at the first frame
    view: function (az, el, zoom) { frameCamera(az, el, zoom || 1); setTime(state.t); return afterPaint().then(stats); },
    play: function () { setPlaying(true); },
  };
  // for live.js: the scene, and a frame of the running simulation (viewer/live.py's frame message)
  window.ussrViewer.core = {
    D: D, THREE: THREE, scene: scene, camera: camera, renderer: renderer, modules: modules, partMeshes: partMeshes,
    ui: ui, render: render, afterPaint: afterPaint, stats: stats, connectorWorld: connectorWorld, maleMat: maleMat,
    femaleMat: femaleMat, material: material,
    setFrame: function (fr) {
      POS = decode(fr.pos, Float32Array);
      QUAT = decode(fr.quat, Int16Array);
      D.t0 = fr.t;
      D.connections = { initial: fr.connections, changes: [] };
      MSG = new Int32Array(fr.packets);
      D.logs = fr.logs.map(function (l) { return [l[0] - fr.t, l[1], l[2]]; });
      LOG_T = D.logs.map(function (l) { return l[0]; });
      D.faults = new Array(fr.faults).fill(fr.t);
      state.t = 0;
      update();
    },
  };

  const num = function (k, v) { return k in opts && isFinite(parseFloat(opts[k])) ? parseFloat(opts[k]) : v; };
  resize();  // first: framing needs the aspect ratio
  frameCamera(num('az', -120), num('el', 30), num('zoom', 1));
  setTime('t' in opts ? parseFloat(opts.t) - D.t0 : 0);
  requestAnimationFrame(loop);
  window.ussrViewer.ready = true;
})();
