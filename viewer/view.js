// The replay page's script (docs/viewer.md): reads the flight from the #omnidwa-data element,
// draws it with three.js (r111, global THREE, z up) and shows one planning cycle at a time.
// The page's state (the cycle shown and its costs) is written to the #omnidwa-state element
// and to document.title after every change, for people and for the browser test.
// URL hash: #cycle=N (0-based index into the cycle records) or #t=SECONDS.
(function () {
  'use strict';
  const t_start = performance.now();
  const D = JSON.parse(document.getElementById('omnidwa-data').textContent);
  D.mesh = JSON.parse(document.getElementById('omnidwa-mesh').textContent);
  const stateEl = document.getElementById('omnidwa-state');
  const C = D.cycles;
  const TERMS = D.terms;  // kCostTerms' names, in eq. 2's order
  const COL = {
    standard: 0x1f77b4, agile: 0xff7f0e, evade: 0x9467bd, path: 0x2ca02c, rejected: 0xd62728,
    chosen: 0x00bcd4, goal: 0x00c853, look: 0xffc400, unknown: 0xd500f9, threat: 0xff1744,
    vehicle: 0x37474f, frustum: 0x455a64, world: 0x9aa5b1, track: 0x795548,
  };
  // counts.rejected_<reason>: what each rejection reason means.
  const REASON = { static: 'hits O_obs (static map)', unknown: 'hits O_u', tilt: 'beyond the tilt envelope',
    unobserved: 'stops outside observed space' };
  const hex = (c) => '#' + c.toString(16).padStart(6, '0');
  // The flown trajectory's colour key: the supervisor evading, else the DWA's weight set.
  const modeKey = (c) => (c.state === 'evade' ? 'evade' : c.mode === 'agile' ? 'agile' : 'standard');

  // ---- scene
  THREE.Object3D.DefaultUp.set(0, 0, 1);
  const host = document.getElementById('scene');
  let renderer = null;
  let webgl = true;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    webgl = false;
  }
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xffffff);
  const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 500);
  camera.up.set(0, 0, 1);
  scene.add(new THREE.AmbientLight(0xffffff, 0.65));
  const sun = new THREE.DirectionalLight(0xffffff, 0.5);
  sun.position.set(3, -5, 10);
  scene.add(sun);

  const V = (a, i) => new THREE.Vector3(a[i], a[i + 1], a[i + 2]);
  const lineOf = (pts, color, opts) => {
    const g = new THREE.BufferGeometry().setFromPoints(pts);
    const m = new THREE.LineBasicMaterial(Object.assign({ color: color }, opts || {}));
    return new THREE.Line(g, m);
  };
  const tubeOf = (pts, color, radius) => {
    const curve = new THREE.CurvePath();
    for (let i = 1; i < pts.length; ++i) curve.add(new THREE.LineCurve3(pts[i - 1], pts[i]));
    const g = new THREE.TubeBufferGeometry(curve, Math.max(1, pts.length - 1), radius, 6, false);
    // Drawn after the translucent world (which writes no depth), so its colour stays exact.
    const m = new THREE.Mesh(g, new THREE.MeshBasicMaterial({ color: color, transparent: true, opacity: 1 }));
    m.renderOrder = 2;
    return m;
  };
  const ball = (p, r, color, opts) => {
    const m = new THREE.Mesh(new THREE.SphereBufferGeometry(r, 16, 12),
      new THREE.MeshBasicMaterial(Object.assign({ color: color }, opts || {})));
    m.position.copy(p);
    return m;
  };

  // Bounds of what matters (path and trajectory), for the camera.
  const box = new THREE.Box3();
  for (let i = 0; i + 2 < D.path.length; i += 3) box.expandByPoint(V(D.path, i));
  for (const c of C) box.expandByPoint(V(c.pose.p, 0));

  // World meshes (decimated by omnidwa view when large): translucent, with their edges.
  if (D.mesh && D.mesh.i.length > 0) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(D.mesh.v, 3));
    g.setIndex(D.mesh.i);
    g.computeVertexNormals();
    const m = new THREE.Mesh(g, new THREE.MeshLambertMaterial({
      color: COL.world, transparent: true, opacity: 0.22, side: THREE.DoubleSide, depthWrite: false }));
    m.renderOrder = 1;
    scene.add(m);
    scene.add(new THREE.LineSegments(new THREE.EdgesGeometry(g, 25),
      new THREE.LineBasicMaterial({ color: 0x6b7785, transparent: true, opacity: 0.6 })));
  }
  for (const b of D.boxes || []) {  // unknown boxes (not in the planner's map)
    const m = new THREE.Mesh(new THREE.BoxBufferGeometry(b.size[0], b.size[1], b.size[2]),
      new THREE.MeshLambertMaterial({ color: 0xb0855a, transparent: true, opacity: 0.45, depthWrite: false }));
    m.position.set(b.center[0], b.center[1], b.center[2]);
    m.quaternion.set(b.q[1], b.q[2], b.q[3], b.q[0]);
    scene.add(m);
  }
  // Global path.
  {
    const pts = [];
    for (let i = 0; i + 2 < D.path.length; i += 3) pts.push(V(D.path, i));
    if (pts.length > 1) scene.add(lineOf(pts, COL.path));
  }
  // Flown trajectory, one tube per run of the same colour key.
  {
    let run = [], key = null;
    const flush = () => { if (run.length > 1) scene.add(tubeOf(run, COL[key], 0.022)); };
    for (const c of C) {
      const p = V(c.pose.p, 0), k = modeKey(c);
      if (k !== key) { flush(); run = run.length ? [run[run.length - 1]] : []; key = k; }
      run.push(p);
    }
    flush();
  }
  // Threats (moving obstacles, ground truth) and their tracks over the flight.
  const tEnd = C.length ? C[C.length - 1].t : 0;
  const movingAt = (m, t) => {
    const dt = t >= m.start_time_s ? t - m.start_time_s : 0;
    return new THREE.Vector3(m.p0[0] + m.v[0] * dt, m.p0[1] + m.v[1] * dt, m.p0[2] + m.v[2] * dt);
  };
  const movers = [];
  for (const m of D.moving || []) {
    scene.add(lineOf([movingAt(m, 0), movingAt(m, tEnd)], COL.threat, { transparent: true, opacity: 0.5 }));
    const geom = m.kind === 'box' ? new THREE.BoxBufferGeometry(m.size[0], m.size[1], m.size[2])
      : new THREE.SphereBufferGeometry(m.radius_m, 20, 14);
    const o = new THREE.Mesh(geom, new THREE.MeshLambertMaterial({ color: COL.threat, transparent: true, opacity: 0.7 }));
    scene.add(o);
    movers.push([m, o]);
  }

  // The threat messages' tracks (log.threats): per id, the reported positions over the flight.
  {
    const tracks = new Map();
    for (const c of C) for (const m of c.threat_messages || []) {
      if (!tracks.has(m.id)) tracks.set(m.id, []);
      tracks.get(m.id).push(V(m.p, 0));
    }
    for (const pts of tracks.values()) if (pts.length > 1) scene.add(lineOf(pts, COL.track));
  }

  // The vehicle at t: its inflated spheres (B) and the camera frustum.
  const vehicle = new THREE.Group();
  for (const s of D.vehicle.spheres) {
    const m = new THREE.Mesh(new THREE.SphereBufferGeometry(s[3], 14, 10),
      new THREE.MeshBasicMaterial({ color: COL.vehicle, wireframe: true, transparent: true, opacity: 0.16 }));
    m.position.set(s[0], s[1], s[2]);
    vehicle.add(m);
  }
  if (D.vehicle.camera) {
    const cam = D.vehicle.camera;
    const d = cam.range_m, tx = Math.tan(cam.hfov_deg * Math.PI / 360), ty = tx / cam.aspect;
    const o = new THREE.Vector3(0, 0, 0);
    const k = [[-1, -1], [1, -1], [1, 1], [-1, 1]].map(([a, b]) => new THREE.Vector3(a * d * tx, b * d * ty, d));
    const seg = [];
    for (let i = 0; i < 4; ++i) seg.push(o, k[i], k[i], k[(i + 1) % 4]);
    const f = new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(seg), new THREE.LineBasicMaterial({ color: COL.frustum }));
    f.position.set(cam.p[0], cam.p[1], cam.p[2]);
    f.quaternion.set(cam.q[1], cam.q[2], cam.q[3], cam.q[0]);
    vehicle.add(f);
  }
  scene.add(vehicle);
  const dynamic = new THREE.Group();  // the cycle's rollouts, O_u, goal, look-ahead, evasion
  scene.add(dynamic);

  // ---- camera placement: an oblique view of the flight's bounds
  const centre = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3());
  const span = Math.max(size.x, size.y, 2.0);
  camera.position.set(centre.x - 0.1 * span, centre.y - 0.9 * span, centre.z + 0.8 * span);
  camera.lookAt(centre);
  let controls = null;
  if (webgl) {
    host.appendChild(renderer.domElement);
    controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.target.copy(centre);
    controls.update();
    controls.addEventListener('change', () => render());
  }
  function resize() {
    const w = host.clientWidth, h = host.clientHeight;
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
    if (webgl) renderer.setSize(w, h);
    drawStrip();
    render();
  }
  function render() { if (webgl) renderer.render(scene, camera); }

  // ---- one cycle
  const disposeGroup = (g) => {
    for (const o of g.children) { if (o.geometry) o.geometry.dispose(); if (o.material) o.material.dispose(); }
    g.children.length = 0;
  };
  const fmt = (x, d) => (x === null || x === undefined ? '-' : typeof x === 'number' ? x.toFixed(d === undefined ? 3 : d) : String(x));
  const esc = (s) => String(s).replace(/[&<>]/g, (ch) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;' }[ch]));
  let current = -1;

  function showCycle(i) {
    i = Math.max(0, Math.min(C.length - 1, i | 0));
    current = i;
    const c = C[i];
    vehicle.position.set(c.pose.p[0], c.pose.p[1], c.pose.p[2]);
    vehicle.quaternion.set(c.pose.q[1], c.pose.q[2], c.pose.q[3], c.pose.q[0]);
    if (followBox.checked && controls) {  // move the view with the vehicle
      const d = vehicle.position.clone().sub(controls.target);
      camera.position.add(d);
      controls.target.add(d);
      controls.update();
    }
    for (const [m, o] of movers) { o.position.copy(movingAt(m, c.t)); o.visible = c.t >= 0; }
    disposeGroup(dynamic);
    const p0 = V(c.pose.p, 0);
    const ro = c.rollouts || [];
    // Rollouts coloured by J among those shown (low green -> high grey-blue), rejected red,
    // the chosen one a thick cyan tube.
    let jmin = Infinity, jmax = -Infinity;
    for (const r of ro) if (r.kind === 'best') { jmin = Math.min(jmin, r.total_cost); jmax = Math.max(jmax, r.total_cost); }
    // Rollouts are drawn over everything (the vehicle's spheres enclose their first poses).
    const onTop = (o) => { o.material.depthTest = false; o.renderOrder = 3; return o; };
    for (const r of ro) {
      const pts = [p0];
      for (let k = 0; k + 2 < r.p.length; k += 3) pts.push(V(r.p, k));
      if (r.kind === 'chosen') {
        dynamic.add(onTop(tubeOf(pts, COL.chosen, 0.012)));
      } else if (r.kind === 'rejected') {
        dynamic.add(onTop(tubeOf(pts, COL.rejected, 0.004)));
        if (r.first_collision_pose !== undefined) dynamic.add(onTop(ball(pts[r.first_collision_pose + 1], 0.012, COL.rejected)));
      } else {
        const u = jmax > jmin ? (r.total_cost - jmin) / (jmax - jmin) : 0;
        dynamic.add(onTop(tubeOf(pts, new THREE.Color().setHSL(0.33 - 0.28 * u, 0.75, 0.38 + 0.2 * u), 0.004)));
      }
    }
    if (c.unknown_sample && c.unknown_sample.length) {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.Float32BufferAttribute(c.unknown_sample, 3));
      dynamic.add(new THREE.Points(g, new THREE.PointsMaterial({ color: COL.unknown, size: 0.06 })));
    }
    for (const m of c.threat_messages || []) {  // what the supervisor was told: position, 1 s of velocity
      const p = V(m.p, 0);
      dynamic.add(ball(p, Math.max(0.05, m.radius_m), COL.track, { wireframe: true }));
      dynamic.add(lineOf([p, p.clone().add(V(m.v, 0))], COL.track));
    }
    if (c.local_goal) dynamic.add(ball(V(c.local_goal, 0), 0.06, COL.goal));
    if (c.lookahead) dynamic.add(ball(V(c.lookahead, 0), 0.05, COL.look));
    if (c.evasion && c.evasion.candidates) {
      c.evasion.candidates.forEach((e, j) => {
        const q = p0.clone().add(new THREE.Vector3(e.direction[0], e.direction[1], e.direction[2]).multiplyScalar(j === c.evasion.chosen ? 1.2 : 0.8));
        dynamic.add(lineOf([p0, q], e.collision_free ? (j === c.evasion.chosen ? COL.chosen : COL.goal) : COL.rejected));
      });
    }
    slider.value = String(i);
    clock.textContent = `t ${c.t.toFixed(2)} s  cycle ${i + 1}/${C.length}`;
    panel(c, i);
    publish(c, i, ro.length);
    drawStrip();
    render();
  }

  // ---- side panel
  const side = document.getElementById('side');
  function panel(c, i) {
    const run = D.run;
    let h = `<h1>${esc(run.scenario)} <span class="muted">seed ${esc(run.seed)}</span></h1>`;
    h += `<div class="muted">${esc(run.outcome)} in ${fmt(run.flight_time_s, 1)} s, ${C.length} cycles${run.experiment ? ', experiment ' + esc(run.experiment) : ''}</div>`;
    h += '<h2>Cycle</h2><table class="kv">';
    const kv = (k, v) => { h += `<tr><td>${k}</td><td>${v}</td></tr>`; };
    kv('cycle', `${i} (t = ${fmt(c.t, 2)} s)`);
    kv('supervisor state', esc(c.state));
    kv('mode', `<span style="color:${hex(COL[modeKey(c)])}">${esc(c.mode)}</span>`);
    kv('planner status', esc(c.status));
    if (c.message) kv('message', esc(c.message));
    kv('planning time', `${fmt(c.planning_time_ms, 2)} ms`);
    kv('|O_u| (voxels)', c.unknown_points);
    kv('threat messages', c.threats);
    if (c.clearance_m !== undefined) kv('clearance (truth)', `${fmt(c.clearance_m)} m`);
    if (c.cross_track_m !== undefined) kv('cross-track', `${fmt(c.cross_track_m)} m`);
    h += '</table>';
    if (c.costs) {
      h += '<h2>Costs of the chosen rollout (eq. 2)</h2><table><tr><th>term</th><th>raw C</th><th>w</th><th>w C</th></tr>';
      const w = (D.weights[c.mode] || {});
      for (const t of TERMS) h += `<tr><td>${t}</td><td>${fmt(c.costs[t], 4)}</td><td>${fmt(w[t], 1)}</td><td>${fmt(c.weighted[t], 4)}</td></tr>`;
      h += `<tr class="chosen"><td>J</td><td></td><td></td><td>${fmt(c.total_cost, 4)}</td></tr></table>`;
    }
    const ro = c.rollouts || [];
    if (ro.length) {
      h += '<h2>Logged rollouts (w C per term)</h2><table class="ro"><tr><th>kind</th><th>#</th>';
      for (const t of TERMS) h += `<th>${t}</th>`;
      h += '<th>J</th></tr>';
      for (const r of ro) {
        h += `<tr class="${r.kind}"><td title="${esc(r.stage)}">${r.kind}</td><td>${r.sample}</td>`;
        if (r.kind === 'rejected') {
          const why = REASON[r.reason] || r.reason;
          h += `<td colspan="${TERMS.length + 1}" class="why">${esc(why)}${r.first_collision_pose !== undefined ? ', pose ' + (r.first_collision_pose + 1) + ' of ' + r.p.length / 3 : ''}</td>`;
        } else {
          for (const t of TERMS) h += `<td>${fmt(r.weighted[t], 2)}</td>`;
          h += `<td>${fmt(r.total_cost, 2)}</td>`;
        }
        h += '</tr>';
      }
      h += '</table>';
    } else if (c.status !== 'not_planned') {
      h += '<p class="muted">No rollouts in this log: fly with <code>--set log.rollouts=8</code> to see them.</p>';
    }
    if (c.counts) {
      h += '<h2>Samples</h2><table class="kv">';
      for (const k of Object.keys(c.counts)) kv(k.replace('_', ' '), c.counts[k]);
      h += '</table>';
    }
    if (c.evasion) {
      h += '<h2>Evasion</h2><table class="kv">';
      kv('status', esc(c.evasion.status));
      kv('t_cpa', `${fmt(c.evasion.t_cpa_s, 2)} s`);
      kv('d_miss', `${fmt(c.evasion.d_miss_m, 2)} m`);
      kv('candidates', `${c.evasion.candidates.length}, chosen ${c.evasion.chosen}`);
      h += '</table>';
    }
    if (D.events.length) {
      h += '<h2>Events</h2>';
      for (const e of D.events)
        h += `<div class="ev" data-t="${e.t}">${fmt(e.t, 2)} s: ${esc(e.transition.from)} &rarr; ${esc(e.transition.to)} (${esc(e.transition.reason)})</div>`;
    }
    side.innerHTML = h;
    for (const el of side.querySelectorAll('.ev')) el.onclick = () => showCycle(cycleAt(parseFloat(el.dataset.t)));
  }

  // The vehicle's position on the page [px from the top left] (the scene is at the top left).
  function vehiclePixel() {
    camera.updateMatrixWorld();
    const v = vehicle.position.clone().project(camera);
    return [Math.round((v.x + 1) / 2 * host.clientWidth), Math.round((1 - v.y) / 2 * host.clientHeight)];
  }

  // What the page shows, as data (the browser test reads it with --dump-dom).
  function publish(c, i, nRollouts) {
    const s = {
      cycle: i, cycles: C.length, t: c.t, state: c.state, mode: c.mode, status: c.status,
      total_cost: c.total_cost === undefined ? null : c.total_cost,
      costs: c.costs || null, weighted: c.weighted || null, counts: c.counts || null,
      rollouts_shown: nRollouts, unknown_shown: c.unknown_sample ? c.unknown_sample.length / 3 : 0,
      webgl: webgl, load_ms: load_ms, script_ms: script_ms,
      vehicle_px: vehiclePixel(), viewport: [window.innerWidth, window.innerHeight],
    };
    stateEl.textContent = JSON.stringify(s);
    document.title = `omnidwa view: ${D.run.scenario} cycle ${i} t=${c.t.toFixed(2)}`;
  }

  // ---- strip chart: rejected fraction per cycle and the chosen J
  const strip = document.getElementById('strip');
  function drawStrip() {
    const w = strip.clientWidth, h = strip.clientHeight;
    if (!w || !h) return;
    strip.width = w; strip.height = h;
    const g = strip.getContext('2d');
    g.clearRect(0, 0, w, h);
    const x = (j) => (C.length > 1 ? (j / (C.length - 1)) * (w - 1) : 0);
    let jmax = 0;
    for (const c of C) if (c.total_cost !== undefined && isFinite(c.total_cost)) jmax = Math.max(jmax, c.total_cost);
    g.strokeStyle = hex(COL.rejected); g.beginPath();
    C.forEach((c, j) => {
      const n = c.counts ? c.counts.sampled : 0;
      const r = n ? (c.counts.rejected_static + c.counts.rejected_unknown + (c.counts.rejected_tilt || 0) + (c.counts.rejected_unobserved || 0)) / n : 0;
      const y = h - 1 - r * (h - 2);
      if (j) g.lineTo(x(j), y); else g.moveTo(x(j), y);
    });
    g.stroke();
    g.strokeStyle = hex(COL.standard); g.beginPath();
    let started = false;
    C.forEach((c, j) => {
      if (c.total_cost === undefined || !jmax) { started = false; return; }
      const y = h - 1 - (c.total_cost / jmax) * (h - 2);
      if (started) g.lineTo(x(j), y); else { g.moveTo(x(j), y); started = true; }
    });
    g.stroke();
    if (current >= 0) { g.fillStyle = '#000'; g.fillRect(Math.round(x(current)) - 1, 0, 2, h); }
  }
  strip.onclick = (ev) => {
    const r = strip.getBoundingClientRect();
    showCycle(Math.round(((ev.clientX - r.left) / Math.max(1, r.width)) * (C.length - 1)));
  };

  // ---- time controls
  const slider = document.getElementById('slider'), clock = document.getElementById('clock');
  const playBtn = document.getElementById('play'), speedSel = document.getElementById('speed');
  slider.max = String(Math.max(0, C.length - 1));
  slider.oninput = () => showCycle(parseInt(slider.value, 10));
  document.getElementById('prev').onclick = () => showCycle(current - 1);
  document.getElementById('next').onclick = () => showCycle(current + 1);
  function cycleAt(t) {  // the last cycle at or before t
    let lo = 0, hi = C.length - 1;
    while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (C[mid].t <= t + 1e-9) lo = mid; else hi = mid - 1; }
    return lo;
  }
  let playing = false, simT = 0, last = 0;
  function tick(now) {
    if (!playing) return;
    simT += ((now - last) / 1000) * parseFloat(speedSel.value);
    last = now;
    if (simT >= tEnd) { simT = tEnd; playing = false; playBtn.textContent = 'play'; }
    const j = cycleAt(simT);
    if (j !== current) showCycle(j);
    if (playing) requestAnimationFrame(tick);
  }
  playBtn.onclick = () => {
    playing = !playing;
    playBtn.textContent = playing ? 'pause' : 'play';
    if (playing) {
      if (current >= C.length - 1) showCycle(0);
      simT = C[current].t;
      last = performance.now();
      requestAnimationFrame(tick);
    }
  };
  document.addEventListener('keydown', (e) => {
    if (e.target.tagName === 'INPUT' && e.target.type !== 'range') return;
    if (e.key === 'ArrowLeft') { showCycle(current - 1); e.preventDefault(); }
    else if (e.key === 'ArrowRight') { showCycle(current + 1); e.preventDefault(); }
    else if (e.key === ' ') { playBtn.click(); e.preventDefault(); }
  });
  const followBox = document.getElementById('follow');
  // Following: a close view from behind and above the vehicle (the user can orbit it).
  function followNow() {
    if (!controls || current < 0) return;
    const p = V(C[current].pose.p, 0);
    controls.target.copy(p);
    camera.position.set(p.x - 0.5, p.y - 1.1, p.z + 2.4);
    controls.update();
    render();
  }
  followBox.onchange = () => { if (followBox.checked) followNow(); };
  function fromHash() {
    const h = new URLSearchParams(location.hash.replace(/^#/, ''));
    if (h.get('follow') === '1' && !followBox.checked) { followBox.checked = true; pendingFollow = true; }
    if (h.has('cycle')) return parseInt(h.get('cycle'), 10);
    if (h.has('t')) return cycleAt(parseFloat(h.get('t')));
    return 0;
  }
  window.addEventListener('hashchange', () => showCycle(fromHash()));
  window.addEventListener('resize', resize);

  // ---- legend
  const legend = document.getElementById('legend');
  const sw = (c, text) => `<span class="sw" style="background:${hex(c)}"></span>${text}`;
  legend.innerHTML = sw(COL.standard, 'standard') + sw(COL.agile, 'agile') + sw(COL.evade, 'evading') + sw(COL.path, 'global path') +
    sw(COL.chosen, 'chosen') + sw(0x2e9e40, 'rollouts (J low&rarr;high)') + sw(COL.rejected, 'rejected') +
    sw(COL.unknown, 'O_u') + sw(COL.goal, 'local goal') + sw(COL.look, 'look-ahead') +
    (movers.length ? sw(COL.threat, 'threats (truth)') : '') +
    (C.some((c) => c.threat_messages && c.threat_messages.length) ? sw(COL.track, 'threat messages, tracks') : '') + (webgl ? '' : ' <b>WebGL unavailable: no 3-D view</b>');

  let load_ms = 0, script_ms = 0, pendingFollow = false;
  if (C.length === 0) {
    side.innerHTML = '<h1>No cycle records in this log.</h1>';
    stateEl.textContent = JSON.stringify({ cycle: -1, cycles: 0, webgl: webgl });
    return;
  }
  resize();
  showCycle(fromHash());
  if (pendingFollow) { followNow(); publish(C[current], current, (C[current].rollouts || []).length); }
  // Since navigation start (parsing the page, three.js and the data included) / this script.
  load_ms = performance.now();
  script_ms = performance.now() - t_start;
  publish(C[current], current, (C[current].rollouts || []).length);
})();
