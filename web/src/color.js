// Linear RGB (the engine's) to the sRGB `#rrggbb` a colour picker shows;
// the scene file reads `"#rrggbb"` as sRGB, so a picked colour is written as is.

const encode = (c) => (c <= 0.0031308 ? 12.92 * c : 1.055 * c ** (1 / 2.4) - 0.055);

export function linearToHex(rgb) {
  return '#' + rgb.map((c) => Math.round(Math.min(1, Math.max(0, encode(c))) * 255).toString(16).padStart(2, '0')).join('');
}
