#!/usr/bin/env bash
# Runs every fuzz target (or those named) for SECONDS each, seeded from
# ../shared/testdata at run time (read in place, never copied into the
# repository); new inputs go to fuzz/corpus/TARGET, crashes to
# fuzz/artifacts/TARGET. Exits non-zero on the first crash.
#   fuzz/run.sh 30                 # the smoke run .ci/run does
#   fuzz/run.sh 3600 ply gltf      # a long run of two targets
set -euo pipefail
cd "$(dirname "$0")"
seconds="${1:-30}"
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(scene_toml scene_json obj mtl ply gltf image exr)
shared="$(cd .. && pwd)/../shared"
[ -d "$shared/testdata" ] || { echo "error: $shared/testdata is missing (the seeds come from there)" >&2; exit 1; }
seeds() {
  local t="$shared/testdata" r="$shared/reference" d
  case "$1" in
    scene_toml) echo "../scenes" ;;
    scene_json) echo "$r/cornell" "../scenes" ;;
    obj|mtl) echo "$t/obj" ;;
    ply) echo "$ply_seeds" ;;
    gltf) echo "$t/gltf" ;;
    image|exr) echo "$t" "$r" ;;
  esac
}
# ../shared has no PLY files: two small ones (ASCII and binary) are made here.
ply_seeds="$(mktemp -d)"
trap 'rm -rf "$ply_seeds"' EXIT
printf 'ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty float u\nproperty float v\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 0 0 1 0 0\n1 0 0 0 0 1 1 0\n1 1 0 0 0 1 1 1\n0 1 0 0 0 1 0 1\n4 0 1 2 3\n' > "$ply_seeds/quad-ascii.ply"
{ printf 'ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n'
  printf '\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x80\x3f\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x80\x3f\x00\x00\x00\x00'
  printf '\x03\x00\x00\x00\x00\x01\x00\x00\x00\x02\x00\x00\x00'; } > "$ply_seeds/triangle-binary.ply"
cargo +nightly fuzz build -O
for target in "${targets[@]}"; do
  mkdir -p "corpus/$target" "artifacts/$target"
  # shellcheck disable=SC2046
  log="$(mktemp)"
  if ! cargo +nightly fuzz run -O "$target" "corpus/$target" $(seeds "$target") -- \
      -max_total_time="$seconds" -rss_limit_mb=2560 -timeout=20 -max_len=1048576 -print_final_stats=1 >"$log" 2>&1; then
    tail -40 "$log" >&2
    echo "fuzz: $target FAILED (artifacts in fuzz/artifacts/$target)" >&2
    exit 1
  fi
  stats="$(grep -E 'stat::number_of_executed_units|cov: ' "$log" | tail -2 | tr '\n' ' ')"
  echo "fuzz: $target ok for ${seconds}s: $stats"
  rm -f "$log"
done
