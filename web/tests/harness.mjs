// What every browser test shares: the `luxel` binary (LUXEL_BIN, else the
// suite build), `luxel serve` on a free loopback port, and Debian's
// Chromium (CHROMIUM, else /usr/bin/chromium) headless through
// playwright-core, WebGL2 by SwiftShader.
import { spawn, execFileSync } from 'node:child_process';
import { mkdirSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

export const WEB = resolve(dirname(fileURLToPath(import.meta.url)), '..');
export const REPO = resolve(WEB, '..');
export const BIN = process.env.LUXEL_BIN ?? join(REPO, 'target/suite/luxel');
export const OUT = join(WEB, 'test-output');
mkdirSync(OUT, { recursive: true });

/// Runs the native `luxel` and returns its standard output.
export function luxel(args, input) {
  return execFileSync(BIN, args, { input, maxBuffer: 1 << 28 });
}

/// `luxel serve [scene]` on a free port: { url, stop }.
export async function serve(args = []) {
  const child = spawn(BIN, ['serve', '--port', '0', '--root', WEB, ...args], { stdio: ['ignore', 'pipe', 'pipe'] });
  let err = '';
  child.stderr.on('data', (d) => { err += d; });
  const url = await new Promise((ok, fail) => {
    let out = '';
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/\S+/);
      if (m) ok(m[0]);
    });
    child.on('exit', (code) => fail(new Error(`luxel serve exited with ${code}: ${err}`)));
  });
  return { url, stop: () => child.kill() };
}

/// A headless Chromium with WebGL2 through SwiftShader.
export async function browser() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'],
  });
}

/// Opens `url` in a new page of `width`×`height` and waits for the first
/// render; `errors` collects every console error and uncaught exception.
export async function open(b, url, { width = 1400, height = 1000 } = {}) {
  const page = await b.newPage({ viewport: { width, height } });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url);
  await page.waitForFunction(() => window.luxel !== undefined);
  await page.evaluate(() => window.luxel.ready);
  await page.evaluate(() => window.luxel.idle());
  return { page, errors };
}

/// Compares a PNG file with what the page shows — `engine` (the engine
/// image), `gl` (the WebGL2 frame) or `component:NAME` — in the page (no
/// pixels cross to node): { width, height, hist (pixels by their largest
/// channel difference), differing, largest, flips (pixels that are the
/// background, black, in one image and not the other, among those beyond
/// 3 levels) }. The PNG is decoded without colour management.
export async function compare(page, pngPath, source) {
  const b64 = readFileSync(pngPath).toString('base64');
  return page.evaluate(async ([data, source]) => {
    const blob = await (await fetch(`data:image/png;base64,${data}`)).blob();
    const bmp = await createImageBitmap(blob, { colorSpaceConversion: 'none', premultiplyAlpha: 'none' });
    const c = new OffscreenCanvas(bmp.width, bmp.height);
    const ctx = c.getContext('2d');
    ctx.drawImage(bmp, 0, 0);
    const ref = ctx.getImageData(0, 0, bmp.width, bmp.height).data;
    const canvasPixels = (cv) => cv.getContext('2d').getImageData(0, 0, cv.width, cv.height).data;
    let shown;
    if (source === 'engine') shown = canvasPixels(document.getElementById('engine'));
    else if (source === 'gl') { window.luxel.gl.draw(); shown = window.luxel.gl.pixels(); }
    else shown = canvasPixels(document.querySelector(`#tab-components figure[data-name="${source.slice('component:'.length)}"] canvas`));
    if (shown.length !== ref.length) return { width: bmp.width, height: bmp.height, shownLength: shown.length };
    const hist = {};
    let differing = 0;
    let largest = 0;
    let flips = 0;
    const bg = (p, j) => p[j] === 0 && p[j + 1] === 0 && p[j + 2] === 0;
    for (let i = 0; i < ref.length; i += 4) {
      const d = Math.max(Math.abs(shown[i] - ref[i]), Math.abs(shown[i + 1] - ref[i + 1]), Math.abs(shown[i + 2] - ref[i + 2]));
      hist[d] = (hist[d] ?? 0) + 1;
      if (d) differing++;
      if (d > 3 && bg(shown, i) !== bg(ref, i)) flips++;
      largest = Math.max(largest, d);
    }
    return { width: bmp.width, height: bmp.height, hist, differing, largest, flips };
  }, [b64, source]);
}

/// What an exact match reports for a `width`×`height` image.
export const exact = (width, height) => ({ width, height, hist: { 0: width * height }, differing: 0, largest: 0, flips: 0 });
