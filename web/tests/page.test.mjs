// The playground in a real browser (Debian's Chromium, headless, WebGL2
// by SwiftShader), against the native `luxel` of the same tree.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { serve, browser, open, luxel, compare, exact, OUT, REPO } from './harness.mjs';

// Most tests take the built-in scene at a quarter of its pixels and 4
// samples a pixel (what `luxel serve small.toml` opens); the first takes
// it whole.
const DEFAULT = readFileSync(join(REPO, 'scenes/default.toml'), 'utf8');
const SMALL = DEFAULT.replace('width = 960', 'width = 480').replace('height = 540', 'height = 270').replace('spp = 16', 'spp = 4');
let server;
let chrome;
before(async () => {
  writeFileSync(join(OUT, 'small.toml'), SMALL);
  server = await serve([join(OUT, 'small.toml')]);
  chrome = await browser();
});
after(async () => {
  await chrome?.close();
  server?.stop();
});

/// Renders scene text natively to a PNG in test-output; its path.
function nativeRender(text, name, args = []) {
  const scene = join(OUT, `${name}.toml`);
  const png = join(OUT, `${name}.png`);
  writeFileSync(scene, text);
  luxel(['render', scene, '-o', png, ...args]);
  return png;
}

test('the page loads with no console error and its engine draws the native render of the default scene, value for value', async () => {
  const { page, errors } = await open(chrome, server.url.split('?')[0]);
  const png = nativeRender(DEFAULT, 'default');
  assert.deepEqual(await compare(page, png, 'engine'), exact(960, 540));
  assert.deepEqual(errors, []);
  await page.screenshot({ path: join(OUT, 'playground-1400x1000.png') });
  await page.setViewportSize({ width: 820, height: 1180 });
  await page.screenshot({ path: join(OUT, 'playground-820x1180.png'), fullPage: false });
  await page.close();
});

test('moving the shininess slider from 2 to 64 changes the engine image exactly as the native render with that value', async () => {
  const { page, errors } = await open(chrome, server.url);
  const before = join(OUT, 'small-before.png');
  luxel(['render', join(OUT, 'small.toml'), '-o', before]);
  assert.deepEqual(await compare(page, before, 'engine'), exact(480, 270));
  await page.selectOption('#material', 'teal_2');
  assert.equal(await page.inputValue('#shininess'), '2');
  await page.evaluate(() => {
    const s = document.getElementById('shininess');
    s.value = '64';
    s.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await page.evaluate(() => window.luxel.idle());
  const text = await page.evaluate(() => window.luxel.text());
  const original = SMALL;
  // Only that value changed in the text: comments and layout stay.
  const changed = original.split('\n').map((l, i) => [l, text.split('\n')[i]]).filter(([a, b]) => a !== b);
  assert.deepEqual(changed, [['shininess = 2', 'shininess = 64']]);
  assert.equal(await page.locator('#scene-text').inputValue(), text);
  assert.ok((await compare(page, before, 'engine')).differing > 300, 'the highlight of the left sphere changed');
  assert.deepEqual(await compare(page, nativeRender(text, 'small-shininess-64'), 'engine'), exact(480, 270));
  // The link carries the scene: a new page opened at it shows the same text.
  const url = page.url();
  assert.match(url, /#scene=/);
  const second = await open(chrome, url);
  assert.equal(await second.page.evaluate(() => window.luxel.text()), text);
  assert.deepEqual(second.errors, []);
  await second.page.close();
  assert.deepEqual(errors, []);
  await page.close();
});

// The reference UV sphere (../shared/reference/gl), as OBJ text.
function uvSphereObj(stem) {
  const dir = join(REPO, '..', 'shared', 'reference', 'gl');
  const f32 = (f) => { const b = readFileSync(join(dir, f)); return new Float32Array(b.buffer, b.byteOffset, b.length / 4); };
  const pos = f32(`${stem}.pos.f32le.bin`);
  const nrm = f32(`${stem}.nrm.f32le.bin`);
  const idxb = readFileSync(join(dir, `${stem}.idx.u32le.bin`));
  const idx = new Uint32Array(idxb.buffer, idxb.byteOffset, idxb.length / 4);
  const lines = [];
  for (let i = 0; i < pos.length; i += 3) lines.push(`v ${pos[i]} ${pos[i + 1]} ${pos[i + 2]}`);
  for (let i = 0; i < nrm.length; i += 3) lines.push(`vn ${nrm[i]} ${nrm[i + 1]} ${nrm[i + 2]}`);
  for (let i = 0; i < idx.length; i += 3) lines.push(`f ${idx[i] + 1}//${idx[i] + 1} ${idx[i + 1] + 1}//${idx[i + 1] + 1} ${idx[i + 2] + 1}//${idx[i + 2] + 1}`);
  return lines.join('\n') + '\n';
}

// The lecture's frame (../shared/reference/gl/README.md) as a scene.
export const LECTURE_SCENE = `# The lecture's frame: the unit UV sphere, eye (2, 1.5, 1.5), one white point light.
[render]
width = 512
height = 512
integrator = "raster"
glsl_exact = true
background = [0, 0, 0]

[camera]
position = [2, 1.5, 1.5]
look_at = [0, 0, 0]
up = [0, 1, 0]
fov = 45
near = 0.1
far = 100

[materials.lecture]
ambient = 0.2
diffuse = [0, 1, 1]
specular = 0.7
shininess = 64

[[objects]]
type = "mesh"
file = "uv-sphere.obj"
material = "lecture"

[[lights]]
type = "ambient"
intensity = 1

[[lights]]
type = "point"
position = [-1, 4, 4]
falloff = "none"
`;

test("the WebGL2 lecture shader's frame of the UV sphere agrees with the native --glsl-exact raster (and with llvmpipe)", async () => {
  const obj = uvSphereObj('mesh_uv_S16_L32');
  writeFileSync(join(OUT, 'uv-sphere.obj'), obj);
  const native = join(OUT, 'lecture-glsl-exact.png');
  writeFileSync(join(OUT, 'lecture.toml'), LECTURE_SCENE);
  luxel(['render', join(OUT, 'lecture.toml'), '-o', native]);
  const { page, errors } = await open(chrome, server.url);
  await page.evaluate(async ([obj, text]) => {
    await window.luxel.engines.all('addFile', { name: 'uv-sphere.obj', bytes: new TextEncoder().encode(obj) });
    await window.luxel.submit(text);
    await window.luxel.idle();
  }, [obj, LECTURE_SCENE]);
  // SwiftShader is not llvmpipe to the bit: its f32 shading rounds some
  // pixels to the next 8-bit level, and a few pixels on the silhouette
  // are covered by one and not the other. The tolerance: at least 99 % of
  // pixels equal, all but 0.02 % within 3 levels, and those beyond are
  // coverage flips (background in one image, the sphere in the other).
  const report = {};
  const n = 512 * 512;
  for (const [what, png] of [['glsl-exact', native], ['llvmpipe', join(REPO, '..', 'shared', 'reference', 'gl', 'phong_uv960_512x512.png')]]) {
    const d = await compare(page, png, 'gl');
    report[what] = d;
    const beyond3 = Object.entries(d.hist).filter(([k]) => Number(k) > 3).reduce((a, [, v]) => a + v, 0);
    assert.ok((d.hist[0] ?? 0) >= 0.99 * n, `${what}: ${d.hist[0]} of ${n} pixels equal`);
    assert.ok(beyond3 <= 0.0002 * n, `${what}: ${beyond3} pixels beyond 3 levels`);
    assert.equal(d.flips, beyond3, `${what}: every pixel beyond 3 levels is a coverage flip`);
  }
  writeFileSync(join(OUT, 'webgl-vs-glsl-exact.json'), JSON.stringify(report, null, 1));
  // The engine image is the same raster frame, to the value.
  assert.deepEqual(await compare(page, native, 'engine'), exact(512, 512));
  assert.deepEqual(errors, []);
  await page.close();
});

test('a typo in the TOML shows an error at its line and column and keeps the last good image', async () => {
  const { page, errors } = await open(chrome, server.url);
  const good = join(OUT, 'small-good.png');
  luxel(['render', join(OUT, 'small.toml'), '-o', good]);
  const text = await page.locator('#scene-text').inputValue();
  const line = text.split('\n').indexOf('shininess = 16') + 1;
  await page.locator('#scene-text').fill(text.replace('shininess = 16', 'shininess = 16x'));
  await page.waitForSelector('#error:not([hidden])');
  const message = await page.locator('#error').textContent();
  assert.match(message, new RegExp(`scene\\.toml:${line}:13`));
  assert.equal(await page.locator('#gutter .bad').getAttribute('data-line'), String(line));
  await page.evaluate(() => window.luxel.idle());
  assert.deepEqual(await compare(page, good, 'engine'), exact(480, 270));
  // Fixing it clears the error.
  await page.locator('#scene-text').fill(text);
  await page.waitForSelector('#error', { state: 'hidden' });
  assert.deepEqual(errors, []);
  await page.close();
});

test("the explain panel's numbers are `luxel explain --json`'s at the clicked pixel", async () => {
  const { page, errors } = await open(chrome, server.url);
  const [x, y] = [150, 130];
  const box = await page.locator('#engine').boundingBox();
  await page.mouse.click(box.x + ((x + 0.5) / 480) * box.width, box.y + ((y + 0.5) / 270) * box.height);
  await page.waitForSelector(`#explain[data-pixel="${x},${y}"]`);
  const cli = JSON.parse(luxel(['explain', join(OUT, 'small.toml'), '--pixel', `${x},${y}`, '--json']).toString());
  const cells = await page.$$eval('#explain td[data-key]', (tds) => tds.map((td) => [td.dataset.key, td.dataset.value]));
  assert.ok(cells.length > 20, `${cells.length} numbers shown`);
  const at = (doc, key) => key.split('.').reduce((v, k) => v?.[k], doc);
  for (const [key, value] of cells) assert.deepEqual(JSON.parse(value), at(cli, key), key);
  // The directional, point and spot lights' terms (the ambient one is ka·Ia).
  assert.equal(cli.lights.length, 3);
  assert.equal(cli.object.name, 'sphere α=2');
  await page.screenshot({ path: join(OUT, 'playground-explain.png') });
  assert.deepEqual(errors, []);
  await page.close();
});

test('the components tab shows every component image, each as its native PNG', async () => {
  const { page, errors } = await open(chrome, server.url);
  await page.click('button[data-tab="components"]');
  await page.waitForSelector('#tab-components figure[data-name="picture"]');
  const dir = join(OUT, 'components');
  luxel(['render', join(OUT, 'small.toml'), '-o', join(OUT, 'small.png'), '--components', dir, '--components-format', 'png']);
  const files = readdirSync(dir).filter((f) => f.endsWith('.png')).map((f) => f.slice(0, -4)).sort();
  const names = await page.$$eval('#tab-components figure', (f) => f.map((e) => e.dataset.name));
  assert.deepEqual([...names].sort(), files);
  for (const name of names) assert.deepEqual(await compare(page, join(dir, `${name}.png`), `component:${name}`), exact(480, 270), name);
  assert.deepEqual(errors, []);
  await page.close();
});

test('`luxel serve SCENE` opens that scene with the files it reads', async () => {
  writeFileSync(join(OUT, 'uv-sphere.obj'), uvSphereObj('mesh_uv_S16_L32'));
  writeFileSync(join(OUT, 'lecture.toml'), LECTURE_SCENE.replace('integrator = "raster"', 'integrator = "phong"'));
  const own = await serve([join(OUT, 'lecture.toml')]);
  try {
    assert.match(own.url, /\?bundle=bundle\.json$/);
    const { page, errors } = await open(chrome, own.url);
    const info = await page.evaluate(() => window.luxel.info());
    assert.deepEqual([info.width, info.height, info.integrator], [512, 512, 'phong']);
    assert.deepEqual(await compare(page, nativeRender(readFileSync(join(OUT, 'lecture.toml'), 'utf8'), 'lecture-phong'), 'engine'), exact(512, 512));
    assert.deepEqual(errors, []);
    await page.close();
  } finally {
    own.stop();
  }
});

test('the WebGL2 view switches between flat, Gouraud and Phong shading and to Blinn-Phong, each frame its own', async () => {
  const { page, errors } = await open(chrome, server.url);
  const frame = () => page.evaluate(() => { window.luxel.gl.draw(); const p = window.luxel.gl.pixels(); let h = 0; for (let i = 0; i < p.length; i++) h = (h * 31 + p[i]) >>> 0; return h; });
  const seen = new Map();
  for (const shading of ['0', '1', '2']) {
    for (const blinn of [false, true]) {
      await page.selectOption('#gl-shading', shading);
      await page.setChecked('#gl-blinn', blinn);
      seen.set(`${shading} ${blinn}`, await frame());
    }
  }
  assert.equal(new Set(seen.values()).size, 6, JSON.stringify([...seen]));
  assert.deepEqual(errors, []);
  await page.close();
});

test('a dropped OBJ file becomes the scene, framed and lit', async () => {
  const { page, errors } = await open(chrome, server.url);
  const obj = uvSphereObj('mesh_uv_S16_L32');
  await page.evaluate(async (text) => {
    const dt = new DataTransfer();
    dt.items.add(new File([text], 'ball.obj', { type: 'text/plain' }));
    document.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, obj);
  await page.waitForFunction(() => window.luxel.text().includes('file = "ball.obj"'));
  await page.evaluate(() => window.luxel.idle());
  const text = await page.evaluate(() => window.luxel.text());
  writeFileSync(join(OUT, 'ball.obj'), obj);
  assert.deepEqual(await compare(page, nativeRender(text, 'ball'), 'engine').then((d) => d.differing), 0);
  const info = await page.evaluate(() => window.luxel.info());
  assert.ok(info.lights.length >= 1);
  assert.deepEqual(errors, []);
  await page.close();
});

test('the path integrator renders pass by pass to the native image, and a light turned from point to spot renders as natively', async () => {
  const { page, errors } = await open(chrome, server.url);
  await page.selectOption('#light', 'bulb');
  await page.selectOption('#light-type', 'spot');
  await page.evaluate(() => window.luxel.idle());
  let text = await page.evaluate(() => window.luxel.text());
  assert.match(text, /name = "bulb"\ntype = "spot"/);
  assert.deepEqual(await compare(page, nativeRender(text, 'small-bulb-spot'), 'engine'), exact(480, 270));
  await page.selectOption('#integrator', 'path');
  await page.evaluate(() => window.luxel.idle());
  text = await page.evaluate(() => window.luxel.text());
  assert.match(text, /integrator = "path"/);
  assert.match(await page.locator('#progress').textContent(), /^4\/4 samples a pixel/);
  assert.deepEqual(await compare(page, nativeRender(text, 'small-path'), 'engine'), exact(480, 270));
  assert.deepEqual(errors, []);
  await page.close();
});
