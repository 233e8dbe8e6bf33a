// The playground's figures for docs/performance.md, measured in Debian's
// Chromium headless on this machine (WebGL2 by SwiftShader, on the CPU):
//   node bench.mjs            (after web/build.sh; LUXEL_BIN names the native luxel)
// - WebGL2 frames per second of the lecture's shader: the default scene,
//   and one sphere of about 100k triangles;
// - the WebAssembly engine's samples per second on one thread (one Web
//   Worker) against the native `luxel render --threads 1` of the same scene.
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { spawnSync } from 'node:child_process';
import { serve, browser, open, BIN, OUT, REPO } from './tests/harness.mjs';
import { readFileSync } from 'node:fs';

const server = await serve();
const chrome = await browser();
const results = { chromium: chrome.version(), webgl: [], engine: [] };
const { page } = await open(chrome, server.url);
results.renderer = await page.evaluate(() => {
  const gl = window.luxel.gl.gl;
  const ext = gl.getExtension('WEBGL_debug_renderer_info');
  return ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
});

const DEFAULT = readFileSync(join(REPO, 'scenes/default.toml'), 'utf8');
const SPHERE = `[render]
width = 960
height = 540
sphere_stacks = 158

[camera]
position = [0, 0, 3.2]
look_at = [0, 0, 0]
fov = 45

[materials.teal]
ambient = 0.2
diffuse = [0, 1, 1]
specular = 0.7
shininess = 64

[[objects]]
type = "sphere"
center = [0, 0, 0]
radius = 1
material = "teal"

[[lights]]
type = "ambient"

[[lights]]
type = "point"
position = [-1, 4, 4]
falloff = "none"
`;

for (const [name, text] of [['default scene', DEFAULT], ['UV sphere, 158 stacks', SPHERE]]) {
  await page.evaluate((t) => window.luxel.submit(t), text);
  await page.evaluate(() => window.luxel.idle());
  const triangles = await page.evaluate(() => window.luxel.gl.triangles);
  for (const scale of [1, 0.5]) {
    const rounds = [];
    for (let round = 0; round < 3; round++) rounds.push(await page.evaluate((s) => window.luxel.gl.measure(60, s), scale));
    const med = (k) => +rounds.map((r) => r[k]).sort((a, b) => a - b)[1].toFixed(1);
    const size = scale === 1 ? '960×540 (still)' : '480×270 (while the camera moves)';
    results.webgl.push({ scene: name, triangles, size, fps_animated: med('animated'), fps_throughput: med('throughput') });
  }
}

// One engine, one thread, against the native engine on one thread.
const cases = [
  ['default scene, phong', DEFAULT.replace('width = 960', 'width = 480').replace('height = 540', 'height = 270')],
  ['default scene, path', DEFAULT.replace('width = 960', 'width = 240').replace('height = 540', 'height = 135').replace('integrator = "phong"', 'integrator = "path"')],
  ['scenes/whitted.toml', readFileSync(join(REPO, 'scenes/whitted.toml'), 'utf8')],
];
for (const [name, text] of cases) {
  const info = await page.evaluate(async (t) => { await window.luxel.submit(t); await window.luxel.idle(); return window.luxel.info(); }, text);
  const samples = info.width * info.height * info.spp;
  const wasm = [];
  for (let round = 0; round < 3; round++) {
    wasm.push(await page.evaluate(async ([h, spp]) => (await window.luxel.engines.call(0, 'bench', { y0: 0, y1: h, samples: spp })).seconds, [info.height, info.spp]));
  }
  const scene = join(OUT, 'bench.toml');
  writeFileSync(scene, text);
  const native = [];
  for (let round = 0; round < 3; round++) {
    // The render's own time, as `luxel render` reports it.
    const run = spawnSync(BIN, ['render', scene, '--threads', '1', '-o', join(OUT, 'bench.png')], { encoding: 'utf8' });
    native.push(Number(run.stderr.match(/, ([0-9.]+) s,/)[1]));
  }
  const med = (a) => a.sort((x, y) => x - y)[1];
  results.engine.push({
    scene: `${name} (${info.width}×${info.height}, ${info.spp} spp)`,
    wasm_samples_per_s: Math.round(samples / med(wasm)),
    native_samples_per_s: Math.round(samples / med(native)),
    native_over_wasm: +(med(wasm) / med(native)).toFixed(2),
  });
}
console.log(JSON.stringify(results, null, 1));
writeFileSync(join(OUT, 'performance.json'), JSON.stringify(results, null, 1));
await chrome.close();
server.stop();
