// The page's engines: one Web Worker each (src/worker.js), all holding the
// same scene. A render gives each worker one band of rows and the same
// pass count, so a pass of every band is a pass of the image.

export class Engines {
  constructor(count) {
    this.workers = [];
    this.pending = new Map();
    this.nextId = 1;
    for (let i = 0; i < count; i++) {
      const worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
      worker.onmessage = (e) => this.#answer(e.data);
      worker.onerror = (e) => console.error(`engine ${i}: ${e.message}`);
      this.workers.push(worker);
    }
  }

  get count() { return this.workers.length; }

  #answer({ id, ok, result, error }) {
    const p = this.pending.get(id);
    if (!p) return;
    this.pending.delete(id);
    if (ok) p.resolve(result); else p.reject(parseError(error));
  }

  /// Runs `op` in worker `i`.
  call(i, op, args = {}, transfer = []) {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      this.workers[i].postMessage({ id, op, args }, transfer);
    });
  }

  /// Runs `op` in every worker; the first worker's answer.
  async all(op, args = {}) {
    const answers = await Promise.all(this.workers.map((_, i) => this.call(i, op, args)));
    return answers[0];
  }

  /// The bands of an image `height` rows tall: one a worker.
  bands(height) {
    const n = Math.min(this.count, height);
    return Array.from({ length: n }, (_, i) => [Math.floor((i * height) / n), Math.floor(((i + 1) * height) / n)]);
  }
}

/// An engine's error: the JSON it threw (a scene error with its
/// diagnostics, or a message), or the text of anything else.
function parseError(text) {
  try {
    const e = JSON.parse(text);
    if (e && typeof e === 'object') return Object.assign(new Error(e.message), e);
  } catch { /* not JSON */ }
  return new Error(text);
}
