#!/usr/bin/env bash
# Every test of every part: the Rust workspace (engine and command line),
# then a fixed smoke run of every fuzz target (fuzz/run.sh --smoke, about 30 s each; needs the
# nightly toolchain and cargo-fuzz, which .ci/run installs where missing).
#   ./test-all.sh              # all of it
#   (fuzz/run.sh 3600 for long runs)
set -euo pipefail
cd "$(dirname "$0")"
cargo test --workspace
fuzz/run.sh --smoke
