#!/usr/bin/env bash
# Luxel's ray engine and Embree on the same mesh and rays, one thread, in
# one sitting. Needs Debian's libembree-dev (Embree 3) and a release build:
#   sudo apt-get install libembree-dev && cargo build --release
#   tools/embree-bench/run.sh [TRIANGLES]      (default 1000000)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
luxel="$root/target/release/luxel"
work="${TMPDIR:-/tmp}/luxel-embree-bench"
mkdir -p "$work"
gcc -O3 -march=native -o "$work/embree_rays" "$here/embree_rays.c" -lembree3
mesh="$work/mesh-${1:-1000000}.ply"
[ -f "$mesh" ] || "$luxel" bench mesh --triangles "${1:-1000000}" -o "$mesh"
"$luxel" bench rays "$mesh" --threads 1 --save-rays "$work/rays.bin"
"$luxel" bench rays "$mesh" --threads 1 --width 8
"$work/embree_rays" "$mesh" "$work/rays.bin"
