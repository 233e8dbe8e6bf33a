#!/usr/bin/env bash
# Makes every picture in docs/ with Luxel's own commands. The test suite runs
# it too (into a temporary folder), so the documented commands keep working.
#
#   docs/make-pictures.sh [OUT_DIR]      (default: docs/images)
#   LUXEL=/path/to/luxel docs/make-pictures.sh   (default: builds target/release/luxel)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/docs/images}"
if [ -z "${LUXEL:-}" ]; then
  (cd "$root" && cargo build --release -q)
  LUXEL="$root/target/release/luxel"
fi
mkdir -p "$out/components"
cd "$root"

# The built-in scene and Whitted's picture (README).
"$LUXEL" render -o "$out/default.png"
"$LUXEL" render scenes/whitted.toml --width 480 --height 360 -o "$out/whitted.png"
# The rendering equation: Mitsuba's Cornell box, path traced.
"$LUXEL" render scenes/cornell-box.toml --width 256 --height 256 --spp 32 -o "$out/cornell-box.png"
# The lecture's shininess figure, one command.
"$LUXEL" sweep scenes/shininess.toml --set materials.teal.shininess=2,16,64 -o "$out/shininess-sweep.png"
# Phong against Blinn-Phong at the same α: rows × columns.
"$LUXEL" sweep scenes/shininess.toml --set materials.teal.shininess=2,16,64 \
  --set materials.teal.specular_model=phong,blinn-phong --width 240 --height 180 -o "$out/phong-vs-blinn.png"
# BRDF lobes and the spot light's curves.
"$LUXEL" plot brdf --material teal_64 -o "$out/brdf-lobes.svg"
"$LUXEL" plot brdf --material teal_64 -o "$out/brdf-lobes.png"
"$LUXEL" plot light --light 3 -o "$out/spot-light.svg"
"$LUXEL" plot light --light 3 -o "$out/spot-light.png"
# The picture taken apart (PNG previews; the default is linear EXR).
"$LUXEL" render --width 320 --height 180 --components "$out/components" --components-format png -o "$out/components/picture.png"
# One pixel explained.
"$LUXEL" explain --pixel 480,230 > "$out/explain-480-230.txt"
"$LUXEL" explain --pixel 480,230 --json > "$out/explain-480-230.json"
# Wavelength and time (docs/spectral-and-time.md): the prism's spectrum, a
# black body from 1500 K to 10000 K, motion blur.
"$LUXEL" render scenes/prism.toml --width 320 --height 160 --spp 16 -o "$out/prism.png"
"$LUXEL" sweep scenes/motion-blur.toml --set lights.0.temperature=1500,2700,4000,6500,10000 --width 160 --height 90 --spp 8 -o "$out/blackbody-sweep.png"
"$LUXEL" render scenes/motion-blur.toml --width 320 --height 180 --spp 16 -o "$out/motion-blur.png"
"$LUXEL" plot spectrum --material red scenes/cornell-box.toml -o "$out/spectrum-red.png"
