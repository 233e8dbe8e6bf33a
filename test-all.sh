#!/usr/bin/env bash
# Every test of every part: the Rust workspace (engine and command line),
# then a short run of every fuzz target (fuzz/run.sh, 30 s each; needs the
# nightly toolchain and cargo-fuzz, which .ci/run installs where missing).
#   ./test-all.sh              # all of it
#   FUZZ_SECONDS=5 ./test-all.sh
set -euo pipefail
cd "$(dirname "$0")"
cargo test --workspace
fuzz/run.sh "${FUZZ_SECONDS:-30}"
