#!/usr/bin/env bash
# Builds the playground's engine: crates/luxel-web for wasm32-unknown-unknown
# in release, then wasm-bindgen's ES-module glue into web/pkg/. The page is
# then web/ as it stands, for any static host (or `luxel serve`).
#   web/build.sh
# Installs the wasm target and wasm-bindgen-cli (the exact version of the
# wasm-bindgen crate in Cargo.lock) where they are missing.
set -euo pipefail
cd "$(dirname "$0")/.."
if command -v rustup >/dev/null 2>&1 && ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  rustup target add wasm32-unknown-unknown
fi
# The CLI must be the crate's version to the patch: its glue and the
# crate's custom sections are one protocol.
WANT=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
HAVE=$(wasm-bindgen --version 2>/dev/null | awk '{ print $2 }' || true)
if [ "$HAVE" != "$WANT" ]; then
  echo "installing wasm-bindgen-cli $WANT (found: ${HAVE:-none})" >&2
  # Without TLS: the CLI downloads nothing here (its default feature only
  # serves the test runner's webdriver downloads), and it builds in half the time.
  cargo install wasm-bindgen-cli --version "=$WANT" --no-default-features
fi
cargo build -p luxel-web --target wasm32-unknown-unknown --release
rm -rf web/pkg
wasm-bindgen --target web --no-typescript --out-dir web/pkg target/wasm32-unknown-unknown/release/luxel_web.wasm
ls -l web/pkg >&2
