#!/usr/bin/env bash
# Times Mitsuba 3 and Luxel on the same scenes, one after the other:
# scenes/cornell-box.toml and the Cornell room with the bunny
# (tools/mitsuba-bench/cornell-bunny.toml), 512×512, 64 spp, max depth 8.
#   tools/mitsuba-bench/run.sh [ROUNDS]
# Needs Python 3.11 (tomllib), PyPI for mitsuba 3.9.1 and numpy, and an LLVM
# of version 16 or later for Dr.Jit's LLVM backend (Debian 12: apt-get
# install libllvm19; older ones fail with "Cannot select: fminimum").
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
rounds=${1:-2}
venv="$here/.venv"
[ -x "$venv/bin/python" ] || { python3 -m venv "$venv" && "$venv/bin/pip" install -q mitsuba==3.9.1 numpy; }
if [ -z "${DRJIT_LIBLLVM_PATH:-}" ]; then
  for f in /usr/lib/x86_64-linux-gnu/libLLVM-19.so /usr/lib/x86_64-linux-gnu/libLLVM-18.so /usr/lib/x86_64-linux-gnu/libLLVM-17.so /usr/lib/x86_64-linux-gnu/libLLVM-16.so; do
    [ -e "$f" ] && export DRJIT_LIBLLVM_PATH=$f && break
  done
fi
[ -e "$here/sky.exr" ] || "$venv/bin/python" "$here/bench.py" --sky "$here/sky.exr"
(cd "$root" && cargo build --release -q -p luxel-cli)
for scene in "$root/scenes/cornell-box.toml" "$here/cornell-bunny.toml"; do
  for _ in $(seq "$rounds"); do
    "$root/target/release/luxel" bench render "$scene" | grep ' in '
    "$venv/bin/python" "$here/bench.py" "$scene" --rounds 1
  done
done
