'use strict';
// scene.html, part 1: matrices, colour ramps, data decoding and the three WebGL 1 programs
// (round or square points, screen-space thick lines, flat translucent walls). No library.

// ---- 4x4 matrices, column-major as WebGL expects ----
function mat4Perspective(fovy, aspect, near, far) {
  const f = 1 / Math.tan(fovy / 2), nf = 1 / (near - far);
  return new Float32Array([f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) * nf, -1, 0, 0, 2 * far * near * nf, 0]);
}

function vecSub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
function vecCross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
function vecNorm(a) {
  const l = Math.hypot(a[0], a[1], a[2]) || 1;
  return [a[0] / l, a[1] / l, a[2] / l];
}
function vecDot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

function mat4LookAt(eye, target, up) {
  const z = vecNorm(vecSub(eye, target)), x = vecNorm(vecCross(up, z)), y = vecCross(z, x);
  return new Float32Array([x[0], y[0], z[0], 0, x[1], y[1], z[1], 0, x[2], y[2], z[2], 0,
    -vecDot(x, eye), -vecDot(y, eye), -vecDot(z, eye), 1]);
}

function mat4Mul(a, b) {
  const o = new Float32Array(16);
  for (let c = 0; c < 4; ++c)
    for (let r = 0; r < 4; ++r) {
      let s = 0;
      for (let k = 0; k < 4; ++k) s += a[k * 4 + r] * b[c * 4 + k];
      o[c * 4 + r] = s;
    }
  return o;
}

// ---- colour ramps: stops of [r, g, b] in 0..255, evenly spaced ----
// Map heights: indigo, steel blue, teal, khaki, ivory (no saturated red, green or blue, so the
// paths stay distinct). Flight values: dark violet, magenta, orange, yellow.
const HEIGHT_RAMP = [[48, 48, 106], [42, 127, 168], [79, 179, 154], [200, 200, 106], [240, 240, 224]];
const VALUE_RAMP = [[40, 11, 84], [150, 30, 130], [235, 95, 50], [250, 230, 40]];

function rampColor(ramp, u) {
  const x = Math.min(Math.max(u, 0), 1) * (ramp.length - 1), i = Math.min(Math.floor(x), ramp.length - 2), f = x - i;
  const a = ramp[i], b = ramp[i + 1];
  return [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f];
}

function rampGradientCss(ramp) {
  return 'linear-gradient(to right, ' + ramp.map((c) => 'rgb(' + c.join(',') + ')').join(', ') + ')';
}

// ---- decoding the embedded base64 arrays (little-endian) ----
function base64Bytes(s) {
  const bin = atob(s), out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) out[i] = bin.charCodeAt(i);
  return out;
}

function base64Float32(s) {
  const bytes = base64Bytes(s), view = new DataView(bytes.buffer), out = new Float32Array(bytes.length / 4);
  for (let i = 0; i < out.length; ++i) out[i] = view.getFloat32(4 * i, true);
  return out;
}

// Map points: p = lo + (q + 32768) * step per axis.
function decodeMap(map) {
  const bytes = base64Bytes(map.xyz), view = new DataView(bytes.buffer), n = bytes.length / 6;
  const out = new Float32Array(3 * n);
  for (let i = 0; i < 3 * n; ++i) {
    const a = i % 3;
    out[i] = map.lo[a] + (view.getInt16(2 * i, true) + 32768) * map.step[a];
  }
  return out;
}

// ---- WebGL programs ----
const POINT_VS = `
attribute vec3 a_pos; attribute vec3 a_color;
uniform mat4 u_mvp; uniform float u_scale; uniform float u_fixed;
varying vec3 v_color;
void main() {
  gl_Position = u_mvp * vec4(a_pos, 1.0);
  gl_PointSize = u_fixed > 0.0 ? u_fixed : clamp(u_scale / gl_Position.w, 1.0, 8.0);
  v_color = a_color;
}`;
const POINT_FS = `
precision mediump float;
varying vec3 v_color; uniform float u_round;
void main() {
  vec2 d = gl_PointCoord - vec2(0.5);
  if (u_round > 0.5 && dot(d, d) > 0.25) discard;
  gl_FragColor = vec4(v_color, 1.0);
}`;
// A segment a-b becomes a screen-space quad u_width pixels wide; corner.x picks the end (0: a,
// 1: b), corner.y the side. Ends are extended by half the width so that joints close.
const LINE_VS = `
attribute vec3 a_a; attribute vec3 a_b; attribute vec2 a_corner; attribute vec3 a_color;
uniform mat4 u_mvp; uniform vec2 u_viewport; uniform float u_width;
varying vec3 v_color;
void main() {
  vec4 pa = u_mvp * vec4(a_a, 1.0), pb = u_mvp * vec4(a_b, 1.0);
  vec2 sa = pa.xy / max(pa.w, 1e-6) * u_viewport, sb = pb.xy / max(pb.w, 1e-6) * u_viewport;
  vec2 d = sb - sa;
  vec2 dir = dot(d, d) > 1e-12 ? normalize(d) : vec2(1.0, 0.0);
  vec2 off = (vec2(-dir.y, dir.x) * a_corner.y + dir * (a_corner.x * 2.0 - 1.0)) * u_width;
  vec4 p = a_corner.x < 0.5 ? pa : pb;
  p.xy += off / u_viewport * p.w;
  gl_Position = p;
  v_color = a_color;
}`;
const COLOR_FS = `
precision mediump float;
varying vec3 v_color;
void main() { gl_FragColor = vec4(v_color, 1.0); }`;
const FLAT_VS = `
attribute vec3 a_pos; uniform mat4 u_mvp;
void main() { gl_Position = u_mvp * vec4(a_pos, 1.0); }`;
const FLAT_FS = `
precision mediump float;
uniform vec4 u_color;
void main() { gl_FragColor = u_color; }`;

function compileProgram(gl, vsSource, fsSource) {
  const shader = (type, src) => {
    const s = gl.createShader(type);
    gl.shaderSource(s, src);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error('shader: ' + gl.getShaderInfoLog(s));
    return s;
  };
  const p = gl.createProgram();
  gl.attachShader(p, shader(gl.VERTEX_SHADER, vsSource));
  gl.attachShader(p, shader(gl.FRAGMENT_SHADER, fsSource));
  gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error('program: ' + gl.getProgramInfoLog(p));
  const loc = {};
  const na = gl.getProgramParameter(p, gl.ACTIVE_ATTRIBUTES), nu = gl.getProgramParameter(p, gl.ACTIVE_UNIFORMS);
  for (let i = 0; i < na; ++i) loc[gl.getActiveAttrib(p, i).name] = gl.getAttribLocation(p, gl.getActiveAttrib(p, i).name);
  for (let i = 0; i < nu; ++i) loc[gl.getActiveUniform(p, i).name] = gl.getUniformLocation(p, gl.getActiveUniform(p, i).name);
  return { program: p, loc: loc };
}

// A vertex buffer of interleaved float attributes: layout is [[name, size], ...].
function makeMesh(gl, data, layout, mode) {
  const buf = gl.createBuffer();
  gl.bindBuffer(gl.ARRAY_BUFFER, buf);
  gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
  const stride = layout.reduce((s, l) => s + l[1], 0);
  return { buf: buf, layout: layout, stride: stride, mode: mode, count: data.length / stride };
}

function drawMesh(gl, prog, mesh, count) {
  gl.bindBuffer(gl.ARRAY_BUFFER, mesh.buf);
  let off = 0;
  const enabled = [];
  for (const [name, size] of mesh.layout) {
    const l = prog.loc[name];
    if (l !== undefined && l >= 0) {
      gl.enableVertexAttribArray(l);
      gl.vertexAttribPointer(l, size, gl.FLOAT, false, mesh.stride * 4, off * 4);
      enabled.push(l);
    }
    off += size;
  }
  gl.drawArrays(mesh.mode, 0, count === undefined ? mesh.count : count);
  for (const l of enabled) gl.disableVertexAttribArray(l);
}

// Points with per-point colours (0..255): xyz and rgb are flat arrays of equal length.
function pointMesh(gl, xyz, rgb) {
  const n = xyz.length / 3, data = new Float32Array(6 * n);
  for (let i = 0; i < n; ++i) {
    for (let a = 0; a < 3; ++a) {
      data[6 * i + a] = xyz[3 * i + a];
      data[6 * i + 3 + a] = rgb[3 * i + a] / 255;
    }
  }
  return makeMesh(gl, data, [['a_pos', 3], ['a_color', 3]], gl.POINTS);
}

// Thick polyline: six vertices (two triangles) per segment; colorAt(i) gives the 0..255 colour
// of segment i (from point i to i + 1).
function lineMesh(gl, xyz, colorAt) {
  const segs = Math.max(xyz.length / 3 - 1, 0), data = new Float32Array(segs * 6 * 11);
  const corners = [[0, -1], [1, -1], [1, 1], [0, -1], [1, 1], [0, 1]];
  let k = 0;
  for (let s = 0; s < segs; ++s) {
    const c = colorAt(s);
    for (const [end, side] of corners) {
      for (let a = 0; a < 3; ++a) data[k++] = xyz[3 * s + a];
      for (let a = 0; a < 3; ++a) data[k++] = xyz[3 * s + 3 + a];
      data[k++] = end;
      data[k++] = side;
      for (let a = 0; a < 3; ++a) data[k++] = c[a] / 255;
    }
  }
  return makeMesh(gl, data, [['a_a', 3], ['a_b', 3], ['a_corner', 2], ['a_color', 3]], gl.TRIANGLES);
}

// The vertical walls of a keep-out zone (polygon xy = [x0, y0, x1, y1, ...], band z = [lo, hi]).
function wallMesh(gl, xy, z) {
  const n = xy.length / 2, data = [];
  for (let i = 0; i < n; ++i) {
    const j = (i + 1) % n, a = [xy[2 * i], xy[2 * i + 1]], b = [xy[2 * j], xy[2 * j + 1]];
    data.push(a[0], a[1], z[0], b[0], b[1], z[0], b[0], b[1], z[1], a[0], a[1], z[0], b[0], b[1], z[1], a[0], a[1], z[1]);
  }
  return makeMesh(gl, new Float32Array(data), [['a_pos', 3]], gl.TRIANGLES);
}

// The outline of a zone as a list of polylines (bottom ring, top ring, vertical edges).
function zoneOutline(xy, z) {
  const n = xy.length / 2, rings = [[], []], edges = [];
  for (let i = 0; i <= n; ++i) {
    const k = i % n;
    rings[0].push(xy[2 * k], xy[2 * k + 1], z[0]);
    rings[1].push(xy[2 * k], xy[2 * k + 1], z[1]);
    if (i < n) edges.push([xy[2 * k], xy[2 * k + 1], z[0], xy[2 * k], xy[2 * k + 1], z[1]]);
  }
  return rings.concat(edges);
}
