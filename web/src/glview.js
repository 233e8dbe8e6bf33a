// The real-time view: the scene's triangles on the GPU through the
// lecture's shaders (src/shaders.js), WebGL2. Until the camera is moved it
// draws with exactly the matrices `luxel render --integrator raster
// --glsl-exact` uses; dragging orbits the camera about its target, the
// wheel zooms. While the camera moves, frames are drawn at half the
// resolution (a quarter of the fragments: what keeps a software GPU at
// the display's rate), and the full frame again once it stops.
import { sources, MAX_LIGHTS, MAX_MATERIALS } from './shaders.js';

export class GlView {
  constructor(canvas) {
    this.canvas = canvas;
    const gl = canvas.getContext('webgl2', { antialias: false, preserveDrawingBuffer: true, alpha: false });
    if (!gl) throw new Error('this browser has no WebGL2');
    this.gl = gl;
    this.programs = new Map();
    this.vao = gl.createVertexArray();
    this.buffers = [gl.createBuffer(), gl.createBuffer(), gl.createBuffer(), gl.createBuffer()];
    this.shading = 2;
    this.blinnPhong = false;
    this.count = 0;
    this.orbit = null;
    this.#controls();
  }

  /// Draws at `scale` times the scene's resolution from now on.
  #scale(scale) {
    if (!this.info) return;
    const w = Math.max(1, Math.round(this.info.width * scale));
    const h = Math.max(1, Math.round(this.info.height * scale));
    if (this.canvas.width !== w || this.canvas.height !== h) {
      this.canvas.width = w;
      this.canvas.height = h;
    }
  }

  /// Takes the engine's lecture inputs (Engine.lecture) and the scene's info.
  setScene(lecture, info) {
    const gl = this.gl;
    this.info = info;
    this.#scale(1);
    gl.bindVertexArray(this.vao);
    const attribute = (i, data, size) => {
      gl.bindBuffer(gl.ARRAY_BUFFER, this.buffers[i]);
      gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
      gl.enableVertexAttribArray(i);
      gl.vertexAttribPointer(i, size, gl.FLOAT, false, 0, 0);
    };
    attribute(0, lecture.positions, 3);
    attribute(1, lecture.normals, 3);
    attribute(2, lecture.materialOf, 1);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, this.buffers[3]);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, lecture.indices, gl.STATIC_DRAW);
    this.count = lecture.indices.length;
    this.triangles = this.count / 3;
    this.lecture = lecture;
    this.background = info.background;
    // The scene's own camera until the user moves it (and again when the scene's camera changes).
    const cam = JSON.stringify(info.camera);
    if (cam !== this.cameraKey) {
      this.cameraKey = cam;
      this.orbit = null;
    }
    this.dropped = Math.max(0, lecture.lights.length / 8 - MAX_LIGHTS) + Math.max(0, lecture.materials.length / 12 - MAX_MATERIALS);
    this.draw();
  }

  /// The view and model-view-projection matrices (column-major f32).
  #matrices() {
    if (!this.orbit) return { v: this.lecture.view, mvp: this.lecture.mvp };
    const { target, distance, yaw, pitch } = this.orbit;
    const eye = [
      target[0] + distance * Math.cos(pitch) * Math.sin(yaw),
      target[1] + distance * Math.sin(pitch),
      target[2] + distance * Math.cos(pitch) * Math.cos(yaw),
    ];
    const v = lookAt(eye, target, [0, 1, 0]);
    return { v, mvp: multiply(this.lecture.projection, v) };
  }

  /// The program for the current shading, highlight and light count, and its uniforms.
  #program(lights) {
    const key = `${this.shading} ${this.blinnPhong} ${lights}`;
    if (!this.programs.has(key)) {
      const { vertex, fragment } = sources({ shading: this.shading, blinnPhong: this.blinnPhong, lights });
      const program = link(this.gl, vertex, fragment);
      const u = { program };
      for (const name of ['MVP', 'V', 'M', 'Lights', 'Materials']) u[name] = this.gl.getUniformLocation(program, name);
      this.programs.set(key, u);
    }
    return this.programs.get(key);
  }

  draw() {
    const gl = this.gl;
    if (!this.lecture) return;
    const { v, mvp } = this.#matrices();
    const n = Math.min(MAX_LIGHTS, this.lecture.lights.length / 8);
    const u = this.#program(n);
    gl.viewport(0, 0, this.canvas.width, this.canvas.height);
    const bg = this.background ?? [0, 0, 0];
    gl.clearColor(bg[0], bg[1], bg[2], 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LESS);
    gl.enable(gl.CULL_FACE);
    gl.cullFace(gl.BACK);
    gl.frontFace(gl.CCW);
    gl.useProgram(u.program);
    gl.uniformMatrix4fv(u.MVP, false, mvp);
    gl.uniformMatrix4fv(u.V, false, v);
    gl.uniformMatrix4fv(u.M, false, new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]));
    // Lights to camera space, in f32 as the vertex shader would: a point's
    // position V·(p, 1), a direction toward the light −V·(d, 0).
    const src = this.lecture.lights;
    const lights = new Float32Array(8 * MAX_LIGHTS);
    for (let i = 0; i < n; i++) {
      const [kind, x, y, z, r, g, b] = src.subarray(8 * i, 8 * i + 7);
      const c = transformF32(v, [x, y, z], kind === 0 ? 1 : 0);
      const s = kind === 0 ? 1 : -1;
      lights.set([kind, s * c[0], s * c[1], s * c[2], r, g, b, 0], 8 * i);
    }
    gl.uniform4fv(u.Lights, lights);
    // The engine gives the materials in the shader's layout, 12 floats each.
    const materials = new Float32Array(12 * MAX_MATERIALS);
    materials.set(this.lecture.materials.subarray(0, materials.length));
    gl.uniform4fv(u.Materials, materials);
    gl.bindVertexArray(this.vao);
    gl.drawElements(gl.TRIANGLES, this.count, gl.UNSIGNED_INT, 0);
  }

  /// The frame as RGBA8, top row first.
  pixels() {
    const gl = this.gl;
    const { width: w, height: h } = this.canvas;
    const raw = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, raw);
    const out = new Uint8Array(w * h * 4);
    for (let y = 0; y < h; y++) out.set(raw.subarray((h - 1 - y) * w * 4, (h - y) * w * 4), y * w * 4);
    return out;
  }

  /// Frames per second at `scale` times the scene's resolution: `frames`
  /// frames drawn as the page draws them, one an animation frame while the
  /// camera turns (the browser caps this at the display's rate), and
  /// `frames` drawn back to back with the GPU finished once at the end.
  async measure(frames = 60, scale = 1) {
    const pixel = new Uint8Array(4);
    const finish = () => this.gl.readPixels(0, 0, 1, 1, this.gl.RGBA, this.gl.UNSIGNED_BYTE, pixel);
    this.#startOrbit();
    this.#scale(scale);
    const yaw = this.orbit.yaw;
    this.draw();
    finish();
    let t0 = performance.now();
    for (let i = 0; i < frames; i++) {
      await new Promise((r) => requestAnimationFrame(r));
      this.orbit.yaw += 0.01;
      this.draw();
    }
    finish();
    const animated = frames / ((performance.now() - t0) / 1000);
    t0 = performance.now();
    for (let i = 0; i < frames; i++) {
      this.orbit.yaw += 0.01;
      this.draw();
    }
    finish();
    const throughput = frames / ((performance.now() - t0) / 1000);
    this.orbit.yaw = yaw;
    this.#scale(1);
    this.draw();
    return { animated, throughput };
  }

  #startOrbit() {
    if (this.orbit || !this.info) return;
    const { position: p, look_at: t } = this.info.camera;
    const d = [p[0] - t[0], p[1] - t[1], p[2] - t[2]];
    const distance = Math.hypot(...d);
    this.orbit = { target: t, distance, yaw: Math.atan2(d[0], d[2]), pitch: Math.asin(d[1] / distance) };
  }

  #controls() {
    let last = null;
    let settle = null;
    // Half resolution while the camera moves; the full frame when it stops.
    const moving = () => { clearTimeout(settle); this.#scale(0.5); };
    const still = (after) => { clearTimeout(settle); settle = setTimeout(() => { this.#scale(1); this.draw(); }, after); };
    const redraw = () => requestAnimationFrame(() => this.draw());
    this.canvas.addEventListener('pointerdown', (e) => { last = [e.clientX, e.clientY]; this.canvas.setPointerCapture(e.pointerId); });
    this.canvas.addEventListener('pointerup', () => { last = null; still(0); });
    this.canvas.addEventListener('pointermove', (e) => {
      if (!last) return;
      this.#startOrbit();
      moving();
      const [dx, dy] = [e.clientX - last[0], e.clientY - last[1]];
      last = [e.clientX, e.clientY];
      this.orbit.yaw -= dx * 0.01;
      this.orbit.pitch = Math.max(-1.5, Math.min(1.5, this.orbit.pitch + dy * 0.01));
      redraw();
    });
    this.canvas.addEventListener('wheel', (e) => {
      e.preventDefault();
      this.#startOrbit();
      moving();
      this.orbit.distance *= Math.exp(e.deltaY * 0.001);
      redraw();
      still(250);
    }, { passive: false });
    this.canvas.addEventListener('dblclick', () => { this.orbit = null; this.draw(); });
  }
}

function link(gl, vs, fs) {
  const compile = (type, src) => {
    const s = gl.createShader(type);
    gl.shaderSource(s, src);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(`shader: ${gl.getShaderInfoLog(s)}`);
    return s;
  };
  const p = gl.createProgram();
  gl.attachShader(p, compile(gl.VERTEX_SHADER, vs));
  gl.attachShader(p, compile(gl.FRAGMENT_SHADER, fs));
  gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(`shader link: ${gl.getProgramInfoLog(p)}`);
  return p;
}

/// ((m0·x + m1·y) + m2·z) + m3·w per row, every operation rounded to f32
/// (m column-major), as the engine's --glsl-exact transforms the lights.
function transformF32(m, [x, y, z], w) {
  const f = Math.fround;
  return [0, 1, 2].map((r) => f(f(f(f(m[r] * x) + f(m[4 + r] * y)) + f(m[8 + r] * z)) + f(m[12 + r] * w)));
}

/// OpenGL's lookAt, column-major.
function lookAt(eye, target, up) {
  const sub = (a, b) => a.map((v, i) => v - b[i]);
  const norm = (a) => { const l = Math.hypot(...a); return a.map((v) => v / l); };
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const f = norm(sub(target, eye));
  const s = norm(cross(f, up));
  const u = cross(s, f);
  return new Float32Array([s[0], u[0], -f[0], 0, s[1], u[1], -f[1], 0, s[2], u[2], -f[2], 0, -dot(s, eye), -dot(u, eye), dot(f, eye), 1]);
}

/// a·b, column-major.
function multiply(a, b) {
  const out = new Float32Array(16);
  for (let c = 0; c < 4; c++) for (let r = 0; r < 4; r++) {
    let s = 0;
    for (let k = 0; k < 4; k++) s += a[4 * k + r] * b[4 * c + k];
    out[4 * c + r] = s;
  }
  return out;
}
