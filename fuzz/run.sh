#!/usr/bin/env bash
# Runs every fuzz target (or those named), seeded from ../shared/testdata at
# run time (read in place, never copied into the repository). Exits
# non-zero on the first crash, whose input is left in fuzz/artifacts/TARGET.
#
#   fuzz/run.sh --smoke            # what test-all.sh and CI run: a fixed number
#                                  # of executions per target (about 15 s each here),
#                                  # seed 1, a fresh corpus: the same run everywhere
#   fuzz/run.sh 3600               # an hour a target, growing fuzz/corpus/TARGET
#   fuzz/run.sh 3600 ply gltf      # an hour each of two targets
set -euo pipefail
cd "$(dirname "$0")"
smoke=false
if [ "${1:-}" = "--smoke" ]; then
  smoke=true
  shift
  seconds=0
else
  seconds="${1:-30}"
  shift || true
fi
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(scene_toml scene_json obj mtl ply gltf image exr)
# The longest input of a smoke run: images are cut to 64 KiB, so that a
# fixed number of runs takes a fixed, short time.
smoke_len() {
  case "$1" in image|exr) echo 65536 ;; *) echo 1048576 ;; esac
}
# Executions of a smoke run, about 15 s of each target on the 2-core machine.
runs() {
  case "$1" in
    scene_toml) echo 20000 ;; scene_json) echo 60000 ;; obj) echo 7000 ;; mtl) echo 8000 ;;
    ply) echo 300000 ;; gltf) echo 40000 ;; image) echo 750 ;; exr) echo 1500 ;;
  esac
}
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
  mkdir -p "artifacts/$target"
  if $smoke; then
    corpus="$(mktemp -d)"
    limit=(-runs="$(runs "$target")" -seed=1 -max_len="$(smoke_len "$target")")
    what="$(runs "$target") runs (seed 1)"
  else
    corpus="corpus/$target"
    mkdir -p "$corpus"
    limit=(-max_total_time="$seconds" -max_len=1048576)
    what="${seconds}s"
  fi
  log="$(mktemp)"
  # shellcheck disable=SC2046
  if ! cargo +nightly fuzz run -O "$target" "$corpus" $(seeds "$target") -- \
      "${limit[@]}" -rss_limit_mb=2560 -timeout=20 -print_final_stats=1 >"$log" 2>&1; then
    grep -E "panicked|ERROR|SUMMARY|Failing input|crash-|oom-|timeout-" "$log" | head -20 >&2 || true
    tail -15 "$log" >&2
    echo "fuzz: $target FAILED (the input is in fuzz/artifacts/$target)" >&2
    exit 1
  fi
  stats="$(grep -E 'stat::number_of_executed_units|cov: ' "$log" | tail -2 | tr '\n' ' ')"
  echo "fuzz: $target ok, $what: $stats"
  rm -f "$log"
  $smoke && rm -rf "$corpus"
done
echo "fuzz: ${#targets[@]} passed, 0 failed"
