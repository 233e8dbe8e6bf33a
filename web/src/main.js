// The lighting playground: the scene's TOML text is the one truth. Sliders
// edit one value of it (the engine rewrites just that value), the editor
// edits all of it, and every change reloads the engines (src/engines.js),
// redraws the WebGL2 view (src/glview.js) and re-renders the engine image.
import { Engines } from './engines.js';
import { GlView } from './glview.js';
import { sceneFromUrl, urlFor } from './share.js';
import { showExplanation } from './explain.js';
import { linearToHex } from './color.js';

const $ = (id) => document.getElementById(id);
const engines = new Engines(Math.max(1, Math.min(navigator.hardwareConcurrency || 2, 8)));
const gl = new GlView($('gl'));
const editor = $('scene-text');

let info = null; // the last good scene's info (Engine.info)
let latest = ''; // the newest text (being loaded, or loaded)
let queued = null; // text waiting to be loaded
let busy = null; // the promise of the load-and-render loop
let edits = Promise.resolve(); // slider edits, one after another
let componentsFor = null; // the info the components tab shows

function status(text) { $('status').textContent = text; }

// ---- loading and rendering ------------------------------------------------

/// Loads `text` (after whatever is loading) and renders it; a newer text
/// supersedes it before or between passes.
function submit(text) {
  latest = text;
  queued = text;
  if (!busy) busy = drain().finally(() => { busy = null; });
  return busy;
}

async function drain() {
  while (queued !== null) {
    const text = queued;
    queued = null;
    await loadAndRender(text);
  }
}

async function loadAndRender(text) {
  let next;
  try {
    next = await engines.all('load', { text });
  } catch (e) {
    showError(e);
    return;
  }
  showError(null);
  info = next;
  history.replaceState(null, '', await urlFor(text));
  fillControls();
  gl.setScene(await engines.call(0, 'lecture'), info);
  $('gl-note').textContent = gl.dropped ? `(${gl.dropped} lights or materials beyond the shader's arrays left out)` : '';
  if (!$('tab-components').hidden) showComponents();
  await renderEngine();
}

/// The engine image: every worker renders its band, pass by pass (the path
/// integrator doubles its samples each pass; the others take all at once).
async function renderEngine() {
  const canvas = $('engine');
  const { width, height, spp, integrator } = info;
  if (canvas.width !== width || canvas.height !== height) { canvas.width = width; canvas.height = height; }
  const ctx = canvas.getContext('2d');
  const t0 = performance.now();
  if (integrator === 'raster') {
    const rgba = await engines.call(0, 'raster');
    ctx.putImageData(new ImageData(new Uint8ClampedArray(rgba.buffer), width, height), 0, 0);
    $('progress').textContent = `rasterised in ${Math.round(performance.now() - t0)} ms`;
    return;
  }
  const steps = [];
  if (integrator === 'path') for (let k = 1; k < spp; k *= 2) steps.push(k);
  steps.push(spp);
  const bands = engines.bands(height);
  for (const samples of steps) {
    await Promise.all(bands.map(([y0, y1], i) => engines.call(i, 'pass', { y0, y1, samples }).then((rgba) => {
      ctx.putImageData(new ImageData(new Uint8ClampedArray(rgba.buffer), width, y1 - y0), 0, y0);
    })));
    const ms = Math.round(performance.now() - t0);
    $('progress').textContent = `${samples}/${spp} samples a pixel, ${ms} ms on ${bands.length} workers`;
    if (queued !== null) return; // superseded
  }
  status(`${width}×${height}, ${integrator}, ${spp} spp${info.warnings.length ? ' — ' + info.warnings.join('; ') : ''}`);
}

function showError(e) {
  const box = $('error');
  const bad = new Set();
  if (!e) {
    box.hidden = true;
    box.textContent = '';
  } else {
    box.hidden = false;
    box.textContent = e.message;
    for (const d of e.diagnostics ?? []) if (d.line) bad.add(d.line);
    status('the scene has an error: the image is the last good one');
  }
  gutter(bad);
}

function gutter(bad = new Set()) {
  const lines = editor.value.split('\n').length;
  const g = $('gutter');
  g.replaceChildren(...Array.from({ length: lines }, (_, i) => {
    const span = document.createElement('span');
    span.textContent = `${i + 1}\n`;
    if (bad.has(i + 1)) { span.className = 'bad'; span.dataset.line = String(i + 1); }
    return span;
  }));
  editor.style.height = `${lines * 1.35 + 1}em`;
}

// ---- sliders: each edits one value of the text ----------------------------

/// Sets `key` to the TOML `value` in the newest text and loads it.
function edit(key, value) {
  edits = edits.then(async () => {
    try {
      const text = await engines.call(0, 'editText', { text: latest, key, value });
      editor.value = text;
      submit(text);
    } catch (e) {
      showError(e);
    }
  });
  return edits;
}

const material = () => info?.materials[$('material').selectedIndex];
const light = () => info?.lights[$('light').selectedIndex];

function fillSelect(select, items) {
  const keep = select.value;
  select.replaceChildren(...items.map((it) => new Option(it.name, it.name)));
  if (items.some((it) => it.name === keep)) select.value = keep;
}

function fillControls() {
  fillSelect($('material'), info.materials);
  fillSelect($('light'), info.lights);
  $('integrator').value = info.integrator;
  const m = material();
  $('material-controls').disabled = !m?.key;
  if (m) {
    $('ka').value = linearToHex(m.ambient);
    $('kd').value = linearToHex(m.diffuse);
    $('ks').value = linearToHex(m.specular);
    $('shininess').value = String(m.shininess);
    $('shininess-value').textContent = String(m.shininess);
    $('specular-model').value = m.specular_model;
  }
  const l = light();
  $('light-controls').disabled = !l?.key;
  if (l) {
    $('light-type').value = l.type;
    const show = (cls, on) => document.querySelectorAll(`#light-controls .${cls}`).forEach((e) => { e.hidden = !on; });
    show('where', l.type === 'point' || l.type === 'spot');
    show('aim', l.type === 'directional' || l.type === 'spot');
    show('cone', l.type === 'spot');
    show('falloff', l.type === 'point' || l.type === 'spot');
    show('shadows', l.type !== 'ambient');
    for (const [id, v] of [['position', l.position], ['direction', l.direction]]) {
      if (v) $(id).querySelectorAll('input').forEach((input, i) => { input.value = String(+v[i].toFixed(4)); });
    }
    $('light-color').value = linearToHex(l.color);
    $('intensity').value = String(l.intensity);
    $('intensity-value').textContent = String(l.intensity);
    if (l.type === 'spot') {
      $('inner-angle').value = String(l.inner_angle);
      $('outer-angle').value = String(l.outer_angle);
      $('inner-value').textContent = `${+l.inner_angle.toFixed(2)}°`;
      $('outer-value').textContent = `${+l.outer_angle.toFixed(2)}°`;
    }
    $('shadows').checked = l.shadows;
  }
}

function wire() {
  const onMaterial = (id, key, value) => $(id).addEventListener('input', () => { const m = material(); if (m?.key) edit(`${m.key}.${key}`, value()); });
  onMaterial('ka', 'ambient', () => JSON.stringify($('ka').value));
  onMaterial('kd', 'diffuse', () => JSON.stringify($('kd').value));
  onMaterial('ks', 'specular', () => JSON.stringify($('ks').value));
  onMaterial('shininess', 'shininess', () => { $('shininess-value').textContent = $('shininess').value; return $('shininess').value; });
  onMaterial('specular-model', 'specular_model', () => JSON.stringify($('specular-model').value));
  const onLight = (id, key, value, event = 'input') => $(id).addEventListener(event, () => { const l = light(); if (l?.key) edit(`${l.key}.${key}`, value()); });
  onLight('light-color', 'color', () => JSON.stringify($('light-color').value));
  onLight('intensity', 'intensity', () => { $('intensity-value').textContent = $('intensity').value; return $('intensity').value; });
  onLight('inner-angle', 'inner_angle', () => $('inner-angle').value);
  onLight('outer-angle', 'outer_angle', () => $('outer-angle').value);
  onLight('cone', 'cone', () => $('cone').value, 'change');
  onLight('falloff', 'falloff', () => $('falloff').value, 'change');
  onLight('shadows', 'shadows', () => String($('shadows').checked), 'change');
  for (const id of ['position', 'direction']) {
    $(id).addEventListener('change', () => {
      const l = light();
      const v = [...$(id).querySelectorAll('input')].map((i) => Number(i.value) || 0);
      if (l?.key) edit(`${l.key}.${id}`, `[${v.join(', ')}]`);
    });
  }
  // A new kind keeps the light where it is and gives it what the kind needs.
  $('light-type').addEventListener('change', () => {
    const l = light();
    if (!l?.key) return;
    const type = $('light-type').value;
    edit(`${l.key}.type`, JSON.stringify(type));
    if ((type === 'point' || type === 'spot') && !l.position) edit(`${l.key}.position`, '[0, 4, 4]');
    if ((type === 'directional' || type === 'spot') && !l.direction) edit(`${l.key}.direction`, '[0, -1, -1]');
  });
  $('material').addEventListener('change', fillControls);
  $('light').addEventListener('change', fillControls);
  $('integrator').addEventListener('change', () => edit('render.integrator', JSON.stringify($('integrator').value)));
  $('gl-shading').addEventListener('change', () => { gl.shading = Number($('gl-shading').value); gl.draw(); });
  $('gl-blinn').addEventListener('change', () => { gl.blinnPhong = $('gl-blinn').checked; gl.draw(); });

  let typing = null;
  editor.addEventListener('input', () => {
    gutter();
    clearTimeout(typing);
    typing = setTimeout(() => submit(editor.value), 300);
  });
  editor.addEventListener('keydown', (e) => {
    if (e.key === 'Tab') { e.preventDefault(); document.execCommand('insertText', false, '  '); }
  });

  $('engine').addEventListener('click', async (e) => {
    const c = $('engine');
    const r = c.getBoundingClientRect();
    const x = Math.min(c.width - 1, Math.floor(((e.clientX - r.left) / r.width) * c.width));
    const y = Math.min(c.height - 1, Math.floor(((e.clientY - r.top) / r.height) * c.height));
    await busy;
    showExplanation($('explain'), await engines.call(0, 'explain', { x, y }));
  });

  document.querySelectorAll('.tabs button').forEach((b) => b.addEventListener('click', () => {
    document.querySelectorAll('.tabs button').forEach((o) => o.setAttribute('aria-selected', String(o === b)));
    $('tab-image').hidden = b.dataset.tab !== 'image';
    $('tab-components').hidden = b.dataset.tab !== 'components';
    if (b.dataset.tab === 'components') showComponents();
  }));

  $('share').addEventListener('click', async () => {
    const url = new URL(await urlFor(latest), location.href).href;
    try { await navigator.clipboard.writeText(url); status('link copied: it carries the scene text (not dropped files)'); } catch { status(url); }
  });

  document.addEventListener('dragover', (e) => e.preventDefault());
  document.addEventListener('drop', async (e) => {
    e.preventDefault();
    const files = [...(e.dataTransfer?.files ?? [])];
    await dropFiles(files);
  });
}

/// Gives dropped files to every engine; a model among them becomes the scene.
async function dropFiles(files) {
  for (const f of files) await engines.all('addFile', { name: f.name, bytes: new Uint8Array(await f.arrayBuffer()) });
  const model = files.find((f) => /\.(obj|ply|gltf|glb)$/i.test(f.name));
  if (!model) {
    status(`added ${files.map((f) => f.name).join(', ')}: scene text can name them`);
    return;
  }
  try {
    const text = await engines.call(0, 'modelScene', { name: model.name });
    editor.value = text;
    await submit(text);
  } catch (e) {
    showError(e);
  }
}

async function showComponents() {
  if (componentsFor === info) return;
  componentsFor = info;
  const tab = $('tab-components');
  tab.replaceChildren(Object.assign(document.createElement('p'), { className: 'note', textContent: 'rendering the components…' }));
  const c = await engines.call(engines.count - 1, 'components');
  const sums = { term: 'adds up by term', source: 'adds up by source', both: 'in both sums', picture: 'the picture', '': 'an aid, in no sum' };
  tab.replaceChildren(...c.images.map((im) => {
    const fig = document.createElement('figure');
    const cv = document.createElement('canvas');
    cv.width = c.width;
    cv.height = c.height;
    cv.getContext('2d').putImageData(new ImageData(new Uint8ClampedArray(im.rgba.buffer), c.width, c.height), 0, 0);
    const cap = document.createElement('figcaption');
    cap.textContent = `${im.name} — ${sums[im.set ?? ''] ?? ''}`;
    fig.dataset.name = im.name;
    fig.append(cv, cap);
    return fig;
  }));
}

// ---- start ----------------------------------------------------------------

/// `?bundle=bundle.json` (what `luxel serve SCENE` opens): the scene's
/// files go to the engines; its text, unless the link carries its own.
async function fromBundle() {
  const where = new URLSearchParams(location.search).get('bundle');
  if (!where) return null;
  const m = await (await fetch(where)).json();
  for (const name of m.files) {
    const bytes = new Uint8Array(await (await fetch(new URL(`bundle/${encodeURI(name)}`, new URL(where, location.href)))).arrayBuffer());
    await engines.all('addFile', { name, bytes });
  }
  return m.model ? engines.call(0, 'modelScene', { name: m.name }) : m.text;
}

async function start() {
  wire();
  const bundled = await fromBundle();
  const text = (await sceneFromUrl()) ?? bundled ?? (await engines.call(0, 'defaultScene'));
  editor.value = text;
  gutter();
  await submit(text);
  if (!info) await submit(await engines.call(0, 'defaultScene'));
}

const ready = start();

// What the browser tests (web/tests) and the curious read.
window.luxel = {
  ready,
  idle: async () => { await ready; await edits; while (busy) await busy; },
  info: () => info,
  text: () => latest,
  engines,
  gl,
  submit,
  dropFiles,
};
