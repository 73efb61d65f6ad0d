// scene.html, part 2: the scene, the orbit camera, mouse and touch input, the legend, the flight
// replay and the render self-check (#render-status, read by the browser test).

const BACKGROUND = [21, 23, 28];
const START_RGB = [255, 215, 0];
const GOAL_RGB = [255, 0, 255];
const ZONE_RGB = [255, 150, 0];
const FOV = Math.PI / 4;
const renderErrors = [];

function writeStatus(status) {
  status.errors = renderErrors;
  document.getElementById('render-status').textContent = JSON.stringify(status);
}

window.onerror = function (message, source, line) {
  renderErrors.push(String(message) + ' (line ' + line + ')');
  writeStatus({ status: 'error' });
};

function buildScene(gl, data) {
  const ov = data.overlays, scene = { lines: [], flights: [], zones: [], markers: null, radius: 1 };
  const xyz = decodeMap(data.map), rgb = new Uint8Array(xyz.length);
  const z0 = data.map.z_range[0], dz = data.map.z_range[1] - data.map.z_range[0];
  let r2 = 0;
  for (let i = 0; i < xyz.length; i += 3) {
    const c = rampColor(HEIGHT_RAMP, (xyz[i + 2] - z0) / dz);
    rgb[i] = c[0]; rgb[i + 1] = c[1]; rgb[i + 2] = c[2];
    r2 = Math.max(r2, xyz[i] * xyz[i] + xyz[i + 1] * xyz[i + 1] + xyz[i + 2] * xyz[i + 2]);
  }
  scene.map = pointMesh(gl, xyz, rgb);
  const grow = (p) => {
    for (let i = 0; i < p.length; i += 3) r2 = Math.max(r2, p[i] * p[i] + p[i + 1] * p[i + 1] + p[i + 2] * p[i + 2]);
  };
  for (const l of ov.lines) {
    const p = base64Float32(l.xyz);
    grow(p);
    scene.lines.push({ name: l.name, rgb: l.rgb, mesh: lineMesh(gl, p, () => l.rgb) });
  }
  for (const z of ov.zones) {
    const parts = zoneOutline(z.xy, z.z);
    parts.forEach(grow);
    scene.zones.push({ name: z.name, walls: wallMesh(gl, z.xy, z.z),
      outline: parts.map((p) => lineMesh(gl, p, () => ZONE_RGB)) });
  }
  for (const f of ov.flights) {
    const t = base64Float32(f.t), p = base64Float32(f.xyz), v = base64Float32(f.value);
    let lo = Infinity, hi = -Infinity;
    for (const x of v) { lo = Math.min(lo, x); hi = Math.max(hi, x); }
    if (!(hi > lo)) hi = lo + 1e-9;
    grow(p);
    const colorAt = (i) => rampColor(VALUE_RAMP, (v[i] - lo) / (hi - lo));
    scene.flights.push({ name: f.name, label: f.value_label, t: t, p: p, v: v, lo: lo, hi: hi,
      mesh: lineMesh(gl, p, colorAt) });
  }
  const marks = [], markRgb = [];
  if (ov.start) { marks.push(...ov.start); markRgb.push(...START_RGB); }
  if (ov.goal) { marks.push(...ov.goal); markRgb.push(...GOAL_RGB); }
  grow(marks);
  scene.markers = pointMesh(gl, marks, markRgb);
  scene.radius = Math.max(Math.sqrt(r2), 1);
  return scene;
}

// ---- camera: orbit about a target, z up ----
// The home view fits the scene's bounding sphere into the canvas right of the panel.
function homeCamera(scene) {
  const canvas = document.getElementById('view'), panel = document.getElementById('panel');
  const h = Math.max(canvas.clientHeight, 1);
  const free = Math.max(canvas.clientWidth - (panel.hidden ? 0 : panel.offsetLeft + panel.offsetWidth), 0.3 * h);
  const half = Math.min(FOV / 2, Math.atan(Math.tan(FOV / 2) * free / h));
  return { target: [0, 0, 0], dist: 0.95 * scene.radius / Math.sin(half), yaw: -Math.PI / 3, pitch: 0.6 };
}

function cameraEye(cam) {
  const c = Math.cos(cam.pitch);
  return [cam.target[0] + cam.dist * c * Math.cos(cam.yaw), cam.target[1] + cam.dist * c * Math.sin(cam.yaw),
    cam.target[2] + cam.dist * Math.sin(cam.pitch)];
}

// Moves the target by a screen drag of (dx, dy) pixels in the view plane.
function panCamera(cam, dx, dy, height) {
  const eye = cameraEye(cam), fwd = vecNorm(vecSub(cam.target, eye));
  const right = vecNorm(vecCross(fwd, [0, 0, 1])), up = vecCross(right, fwd);
  const m = 2 * cam.dist * Math.tan(FOV / 2) / height;
  for (let a = 0; a < 3; ++a) cam.target[a] += (-dx * right[a] + dy * up[a]) * m;
}

function attachInput(canvas, cam, home, redraw) {
  const pointers = new Map();
  let pinch = null;
  const pinchState = () => {
    const [a, b] = [...pointers.values()];
    return { d: Math.hypot(a.x - b.x, a.y - b.y), x: (a.x + b.x) / 2, y: (a.y + b.y) / 2 };
  };
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('pointerdown', (e) => {
    canvas.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.shiftKey || e.ctrlKey });
    pinch = pointers.size === 2 ? pinchState() : null;
  });
  const release = (e) => {
    pointers.delete(e.pointerId);
    pinch = pointers.size === 2 ? pinchState() : null;
  };
  canvas.addEventListener('pointerup', release);
  canvas.addEventListener('pointercancel', release);
  canvas.addEventListener('pointermove', (e) => {
    const p = pointers.get(e.pointerId);
    if (!p) return;
    const dx = e.clientX - p.x, dy = e.clientY - p.y;
    p.x = e.clientX; p.y = e.clientY;
    if (pointers.size === 2 && pinch) {
      const now = pinchState();
      if (now.d > 0 && pinch.d > 0) cam.dist *= pinch.d / now.d;
      panCamera(cam, now.x - pinch.x, now.y - pinch.y, canvas.clientHeight);
      pinch = now;
    } else if (pointers.size === 1) {
      if (p.pan) {
        panCamera(cam, dx, dy, canvas.clientHeight);
      } else {
        cam.yaw -= dx * 0.008;
        cam.pitch = Math.min(Math.max(cam.pitch + dy * 0.008, -1.55), 1.55);
      }
    }
    redraw();
  });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    cam.dist *= Math.exp(Math.max(Math.min(e.deltaY, 200), -200) * 0.0015);
    redraw();
  }, { passive: false });
  window.addEventListener('keydown', (e) => {
    if (e.key === 'r' || e.key === 'R') Object.assign(cam, home());
    else if (e.key === 't' || e.key === 'T') cam.pitch = 1.55;
    else if (e.key === 'h' || e.key === 'H') document.getElementById('panel').hidden = !document.getElementById('panel').hidden;
    else return;
    redraw();
  });
}

// ---- legend and numbers ----
function addRow(parent, swatchCss, text) {
  const row = document.createElement('div'), sw = document.createElement('span'), label = document.createElement('span');
  row.className = 'row';
  sw.className = 'swatch';
  sw.style.background = swatchCss;
  label.textContent = text;
  row.append(sw, label);
  parent.appendChild(row);
}

function fmt(x) { return Number(x).toFixed(Math.abs(x) >= 100 ? 1 : 2); }

function buildPanel(data, scene) {
  const rgbCss = (c) => 'rgb(' + c.join(',') + ')', ov = data.overlays;
  document.title = data.title;
  document.getElementById('title').textContent = data.title;
  const legend = document.getElementById('legend');
  const zfile = (z) => z + data.origin_local[2] + data.map_offset[2];
  addRow(legend, rampGradientCss(HEIGHT_RAMP), 'map: ' + data.map.count + ' of ' + data.map.total + ' points, z ' +
    fmt(zfile(data.map.z_range[0])) + ' to ' + fmt(zfile(data.map.z_range[1])) + ' m');
  for (const l of scene.lines) addRow(legend, rgbCss(l.rgb), l.name);
  if (ov.start) addRow(legend, rgbCss(START_RGB), 'start');
  if (ov.goal) addRow(legend, rgbCss(GOAL_RGB), 'goal');
  for (const z of scene.zones) addRow(legend, rgbCss(ZONE_RGB), 'keep-out: ' + z.name);
  for (const f of scene.flights)
    addRow(legend, rampGradientCss(VALUE_RAMP), f.name + ': ' + f.label + ' ' + fmt(f.lo) + ' to ' + fmt(f.hi));
  const table = document.getElementById('stats');
  const rows = ov.stats.slice();
  if (data.map_offset.some((x) => x !== 0)) rows.push(['map offset [m]', data.map_offset.map(fmt).join(', ')]);
  for (const [k, v] of rows) {
    const tr = table.insertRow();
    tr.insertCell().textContent = k;
    tr.insertCell().textContent = v;
  }
}

// ---- flight replay: flights are drawn up to time `replay.t` with a marker at the head ----
function flightHead(f, t) {
  let lo = 0, hi = f.t.length - 1;
  if (hi < 0) return null;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (f.t[mid] <= t) lo = mid; else hi = mid - 1;
  }
  return { index: lo, p: [f.p[3 * lo], f.p[3 * lo + 1], f.p[3 * lo + 2]], v: f.v[lo] };
}

function attachReplay(scene, replay, redraw) {
  if (!scene.flights.length) return;
  let t0 = Infinity, t1 = -Infinity;
  for (const f of scene.flights) if (f.t.length) { t0 = Math.min(t0, f.t[0]); t1 = Math.max(t1, f.t[f.t.length - 1]); }
  if (!(t1 >= t0)) return;
  const bar = document.getElementById('timebar'), slider = document.getElementById('time');
  const label = document.getElementById('time-label'), play = document.getElementById('play');
  bar.hidden = false;
  replay.t = t1;
  const show = () => {
    const parts = ['t = ' + replay.t.toFixed(2) + ' / ' + t1.toFixed(2) + ' s'];
    for (const f of scene.flights) {
      const h = flightHead(f, replay.t);
      if (h) parts.push(f.name + ': ' + f.label + ' ' + h.v.toFixed(3));
    }
    label.textContent = parts.join('   ');
    redraw();
  };
  slider.addEventListener('input', () => { replay.t = t0 + (t1 - t0) * slider.value / 1000; show(); });
  let last = null;
  const step = (now) => {
    if (!replay.playing) return;
    if (last !== null) replay.t = Math.min(replay.t + (now - last) / 1000, t1);
    last = now;
    slider.value = String(Math.round(1000 * (replay.t - t0) / Math.max(t1 - t0, 1e-9)));
    show();
    if (replay.t >= t1) { replay.playing = false; play.textContent = 'play'; } else requestAnimationFrame(step);
  };
  play.addEventListener('click', () => {
    replay.playing = !replay.playing;
    play.textContent = replay.playing ? 'pause' : 'play';
    if (replay.playing) {
      if (replay.t >= t1) replay.t = t0;
      last = null;
      requestAnimationFrame(step);
    }
  });
  show();
}
