// One engine (crates/luxel-web, WebAssembly) per Web Worker: plain
// WebAssembly has no threads, so the page runs several of these and gives
// each a band of rows. Messages: { id, op, args } → { id, ok, result | error }.
import init, { Engine } from '../pkg/luxel_web.js';

let engine = null;
const ready = init().then(() => { engine = new Engine(); });

const ops = {
  addFile: ({ name, bytes }) => { engine.addFile(name, new Uint8Array(bytes)); },
  load: ({ text }) => JSON.parse(engine.load(text)),
  editText: ({ text, key, value }) => Engine.editText(text, key, value),
  modelScene: ({ name }) => engine.modelScene(name),
  defaultScene: () => Engine.defaultScene(),
  pass: ({ y0, y1, samples }) => engine.pass(y0, y1, samples),
  raster: () => engine.raster(),
  explain: ({ x, y }) => JSON.parse(engine.explain(x, y)),
  components: () => {
    const c = engine.components();
    const images = [];
    for (let i = 0; i < c.count(); i++) images.push({ name: c.name(i), set: c.set(i), rgba: c.rgba(i) });
    const out = { width: c.width(), height: c.height(), images };
    c.free();
    return out;
  },
  lecture: () => {
    const l = engine.lecture();
    const out = {
      positions: l.positions(), normals: l.normals(), indices: l.indices(), materialOf: l.cornerMaterials(),
      view: l.view(), projection: l.projection(), mvp: l.mvp(), materials: l.materials(), lights: l.lights(),
    };
    l.free();
    return out;
  },
  // Samples per second of this one engine (one thread) on rows y0..y1 at `samples` spp.
  bench: ({ y0, y1, samples }) => {
    engine.pass(y0, y1, 0); // a fresh band: every sample is taken
    const t0 = performance.now();
    engine.pass(y0, y1, samples);
    const seconds = (performance.now() - t0) / 1000;
    return { seconds };
  },
};

// Typed arrays in a result are moved, not copied.
function transferables(result) {
  const out = [];
  const visit = (v) => {
    if (ArrayBuffer.isView(v)) out.push(v.buffer);
    else if (Array.isArray(v)) v.forEach(visit);
    else if (v && typeof v === 'object') Object.values(v).forEach(visit);
  };
  visit(result);
  return out;
}

self.onmessage = async (event) => {
  const { id, op, args } = event.data;
  try {
    await ready;
    const result = ops[op](args ?? {});
    self.postMessage({ id, ok: true, result }, transferables(result));
  } catch (error) {
    self.postMessage({ id, ok: false, error: error instanceof Error ? `${error.name}: ${error.message}` : String(error) });
  }
};
