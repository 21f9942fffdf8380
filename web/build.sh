#!/usr/bin/env bash
# Build the page: release wasm (profile wasm-release) + wasm-bindgen into web/pkg.
# Installs what it needs first (web/setup.sh). Never runs Debian's wasm-opt: binaryen 108
# corrupts wasm-bindgen 0.2.130 output (see shared/design/web-stack.md).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
"$ROOT/web/setup.sh"

TARGET_DIR="${CARGO_TARGET_DIR:-$ROOT/target}"
echo "build: compiling rotorpath-app for wasm32 (release; ~4 min from scratch)" >&2
cargo build --quiet -p rotorpath-app --lib --target wasm32-unknown-unknown --profile wasm-release
WASM="$TARGET_DIR/wasm32-unknown-unknown/wasm-release/rotorpath_app.wasm"

rm -rf "$ROOT/web/pkg"
wasm-bindgen "$WASM" --out-dir "$ROOT/web/pkg" --target web --no-typescript --remove-name-section --remove-producers-section
raw=$(stat -c %s "$ROOT/web/pkg/rotorpath_app_bg.wasm")
gz=$(gzip -9 -c "$ROOT/web/pkg/rotorpath_app_bg.wasm" | wc -c)
echo "build: web/pkg/rotorpath_app_bg.wasm $raw bytes ($gz gzip -9)" >&2
