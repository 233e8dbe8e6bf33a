// A link that carries the scene: `#scene=` and the text, deflated and in
// base64url, so a teacher can send a setting to a class. `?scene=PATH`
// (what `luxel serve SCENE` opens) fetches the text from the host instead.

async function pipe(bytes, stream) {
  return new Uint8Array(await new Response(new Blob([bytes]).stream().pipeThrough(stream)).arrayBuffer());
}

function toBase64Url(bytes) {
  let s = '';
  for (const b of bytes) s += String.fromCharCode(b);
  return btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(text) {
  const s = atob(text.replace(/-/g, '+').replace(/_/g, '/'));
  return Uint8Array.from(s, (c) => c.charCodeAt(0));
}

/// The page's address with `text` as its scene.
export async function urlFor(text) {
  const packed = await pipe(new TextEncoder().encode(text), new CompressionStream('deflate-raw'));
  const url = new URL(location.href);
  url.searchParams.delete('scene');
  url.hash = `scene=${toBase64Url(packed)}`;
  return url.pathname + url.search + url.hash;
}

/// The scene text the address carries, or null.
export async function sceneFromUrl() {
  const hash = new URLSearchParams(location.hash.slice(1)).get('scene');
  if (hash) {
    try {
      return new TextDecoder().decode(await pipe(fromBase64Url(hash), new DecompressionStream('deflate-raw')));
    } catch (e) {
      console.warn(`the link's scene cannot be read (${e.message}); the built-in scene instead`);
    }
  }
  const path = new URLSearchParams(location.search).get('scene');
  if (path) {
    const response = await fetch(path);
    if (response.ok) return await response.text();
    console.warn(`${path}: ${response.status} ${response.statusText}`);
  }
  return null;
}
