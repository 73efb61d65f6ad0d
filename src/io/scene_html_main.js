// scene.html, part 3: drawing, the render self-check and start-up.

function drawScene(gl, progs, scene, cam, replay) {
  const canvas = gl.canvas, dpr = window.devicePixelRatio || 1;
  const w = Math.max(1, Math.round(canvas.clientWidth * dpr)), h = Math.max(1, Math.round(canvas.clientHeight * dpr));
  if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
  gl.viewport(0, 0, w, h);
  gl.clearColor(BACKGROUND[0] / 255, BACKGROUND[1] / 255, BACKGROUND[2] / 255, 1);
  gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
  gl.enable(gl.DEPTH_TEST);
  gl.disable(gl.BLEND);
  gl.depthMask(true);
  const near = Math.max(cam.dist * 0.01, scene.radius * 1e-4), far = cam.dist + 4 * scene.radius;
  // The scene is centred in the part of the canvas right of the panel (a shift in clip space).
  const panel = document.getElementById('panel');
  const shift = panel.hidden ? 0 : Math.min((panel.offsetLeft + panel.offsetWidth) / Math.max(canvas.clientWidth, 1), 0.5);
  const proj = mat4Perspective(FOV, w / h, near, far);
  for (let c = 0; c < 4; ++c) proj[4 * c] += shift * proj[4 * c + 3];
  const mvp = mat4Mul(proj, mat4LookAt(cameraEye(cam), cam.target, [0, 0, 1]));

  const pts = progs.points;
  gl.useProgram(pts.program);
  gl.uniformMatrix4fv(pts.loc.u_mvp, false, mvp);
  // A point covers about 1.5 map spacings: its size in pixels at clip depth w is this / w.
  gl.uniform1f(pts.loc.u_scale, 1.5 * scene.spacing * (h / 2) / Math.tan(FOV / 2));
  gl.uniform1f(pts.loc.u_fixed, 0);
  gl.uniform1f(pts.loc.u_round, 0);
  drawMesh(gl, pts, scene.map);

  const lines = progs.lines;
  gl.useProgram(lines.program);
  gl.uniformMatrix4fv(lines.loc.u_mvp, false, mvp);
  gl.uniform2f(lines.loc.u_viewport, w / 2, h / 2);
  gl.uniform1f(lines.loc.u_width, 2.5 * dpr);
  for (const l of scene.lines) drawMesh(gl, lines, l.mesh);
  gl.uniform1f(lines.loc.u_width, 1.5 * dpr);
  for (const z of scene.zones) for (const o of z.outline) drawMesh(gl, lines, o);
  // Flights are drawn wider than the lines and win ties, so a flight over its planned line shows.
  gl.uniform1f(lines.loc.u_width, 4.0 * dpr);
  gl.depthFunc(gl.LEQUAL);
  const heads = [], headRgb = [];
  for (const f of scene.flights) {
    const head = flightHead(f, replay.t);
    if (!head) continue;
    drawMesh(gl, lines, f.mesh, 6 * head.index);
    heads.push(...head.p);
    headRgb.push(255, 255, 255);
  }

  gl.depthFunc(gl.LESS);
  gl.useProgram(pts.program);
  gl.uniform1f(pts.loc.u_round, 1);
  gl.uniform1f(pts.loc.u_fixed, 14 * dpr);
  drawMesh(gl, pts, scene.markers);
  if (heads.length) {
    gl.uniform1f(pts.loc.u_fixed, 10 * dpr);
    gl.deleteBuffer(scene.heads ? scene.heads.buf : null);
    scene.heads = pointMesh(gl, heads, headRgb);
    drawMesh(gl, pts, scene.heads);
  }

  // Translucent walls last, without depth writes, so everything behind them stays visible.
  const flat = progs.flat;
  gl.useProgram(flat.program);
  gl.uniformMatrix4fv(flat.loc.u_mvp, false, mvp);
  gl.uniform4f(flat.loc.u_color, ZONE_RGB[0] / 255, ZONE_RGB[1] / 255, ZONE_RGB[2] / 255, 0.15);
  gl.enable(gl.BLEND);
  gl.blendFunc(gl.SRC_ALPHA, gl.ONE_MINUS_SRC_ALPHA);
  gl.depthMask(false);
  for (const z of scene.zones) drawMesh(gl, flat, z.walls);
  gl.depthMask(true);
}

// Membership of a colour ramp on a 32^3 colour cube (8 levels per cell, 10 levels of tolerance).
function rampCube(ramp) {
  const samples = [];
  for (let i = 0; i <= 128; ++i) samples.push(rampColor(ramp, i / 128));
  const on = new Uint8Array(32768);
  for (let c = 0; c < 32768; ++c) {
    const q = [((c >> 10) & 31) * 8 + 4, ((c >> 5) & 31) * 8 + 4, (c & 31) * 8 + 4];
    on[c] = samples.some((s) => Math.abs(s[0] - q[0]) <= 10 && Math.abs(s[1] - q[1]) <= 10 && Math.abs(s[2] - q[2]) <= 10) ? 1 : 0;
  }
  return on;
}

// Counts the drawn pixels by colour: background, each polyline's colour, the map's height ramp,
// the flights' value ramp, anything else; and the page's network requests (resource timing:
// none for a page that loads nothing). Must run right after drawScene (the drawing buffer is
// not preserved).
function checkRender(gl, scene) {
  const w = gl.drawingBufferWidth, h = gl.drawingBufferHeight, px = new Uint8Array(4 * w * h);
  gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
  const onMap = rampCube(HEIGHT_RAMP), onFlight = rampCube(VALUE_RAMP);
  const near = (i, c, tol) => Math.abs(px[i] - c[0]) <= tol && Math.abs(px[i + 1] - c[1]) <= tol && Math.abs(px[i + 2] - c[2]) <= tol;
  const resources = performance.getEntriesByType('resource').map((e) => e.name);
  const status = { status: 'ok', width: w, height: h, background_pixels: 0, map_pixels: 0,
    line_pixels: scene.lines.map(() => 0), flight_pixels: 0, other_pixels: 0, resources: resources };
  for (let i = 0; i < px.length; i += 4) {
    if (near(i, BACKGROUND, 4)) { status.background_pixels++; continue; }
    const l = scene.lines.findIndex((line) => near(i, line.rgb, 16));
    const cube = ((px[i] >> 3) << 10) | ((px[i + 1] >> 3) << 5) | (px[i + 2] >> 3);
    if (l >= 0) status.line_pixels[l]++;
    else if (onMap[cube]) status.map_pixels++;
    else if (scene.flights.length && onFlight[cube]) status.flight_pixels++;
    else status.other_pixels++;
  }
  return status;
}

function main() {
  const data = JSON.parse(document.getElementById('scene-data').textContent);
  const canvas = document.getElementById('view');
  const gl = canvas.getContext('webgl', { antialias: true });
  if (!gl) {
    document.getElementById('title').textContent = data.title + ' (this browser has no WebGL)';
    writeStatus({ status: 'no-webgl' });
    return;
  }
  const progs = { points: compileProgram(gl, POINT_VS, POINT_FS), lines: compileProgram(gl, LINE_VS, COLOR_FS),
    flat: compileProgram(gl, FLAT_VS, FLAT_FS) };
  const scene = buildScene(gl, data);
  scene.spacing = data.map.spacing_m;
  buildPanel(data, scene);
  const home = () => homeCamera(scene), cam = home(), replay = { t: Infinity, playing: false };
  let pending = false;
  const redraw = () => {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => { pending = false; drawScene(gl, progs, scene, cam, replay); });
  };
  attachInput(canvas, cam, home, redraw);
  attachReplay(scene, replay, redraw);
  window.addEventListener('resize', redraw);
  drawScene(gl, progs, scene, cam, replay);
  writeStatus(checkRender(gl, scene));
}

try {
  main();
} catch (e) {
  renderErrors.push(String((e && e.stack) || e));
  writeStatus({ status: 'error' });
}
