#!/usr/bin/env bash
# Every test of every part: the Rust workspace (engine and command line),
# the Python package (built into a virtual environment under target/, then
# pytest: the package, the notebook, the docs' examples, Dask), the browser
# playground (the engine built for WebAssembly by web/build.sh, then the
# page in headless Chromium through playwright-core: web/tests), then a
# fixed smoke run of every fuzz target (fuzz/run.sh --smoke, about 15 s
# each). Needs the nightly toolchain, cargo-fuzz, Node.js with npm and
# Chromium, which .ci/run installs where missing.
#   ./test-all.sh              # all of it
#   (fuzz/run.sh 3600 for long runs)
set -euo pipefail
cd "$(dirname "$0")"
# In the `suite` profile (Cargo.toml): the test profile, shared with the
# Python extension below, so the engine is compiled once for both.
cargo test --workspace --profile suite
# The package's tests compare the extension with the command line the Rust
# tests built.
VENV=target/python-venv
[ -x "$VENV/bin/python" ] || python3 -m venv "$VENV"
"$VENV/bin/python" -m pip install -q --upgrade pip
MATURIN_PEP517_ARGS="--profile suite" "$VENV/bin/python" -m pip install -q "./crates/luxel-py[test]"
LUXEL_BIN="$PWD/target/suite/luxel" "$VENV/bin/python" -m pytest -q crates/luxel-py/tests
# The playground, against the command line the Rust tests built.
web/build.sh
(cd web && npm ci --no-audit --no-fund --loglevel=error && LUXEL_BIN="$PWD/../target/suite/luxel" npm test)
fuzz/run.sh --smoke
