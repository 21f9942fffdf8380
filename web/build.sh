#!/usr/bin/env bash
# Build the page: release wasm (profile wasm-release) + wasm-bindgen into web/pkg, then the
# self-contained dist/ any static host can serve: index.html, web/*.js, web/*.css, web/pkg/,
# each with precompressed .gz (gzip -9) and .br (brotli -q 11, when web/setup.sh could install
# Debian's brotli; else gzip only, and this says so).
# Installs what it needs first (web/setup.sh). Never runs Debian's wasm-opt: binaryen 108
# corrupts wasm-bindgen 0.2.130 output (see docs/web-stack.md).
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

# dist/: exactly the files the page loads (the same relative layout as the checkout).
DIST="$ROOT/dist"
rm -rf "$DIST"
mkdir -p "$DIST/web/pkg"
cp "$ROOT/index.html" "$DIST/"
cp "$ROOT"/web/*.js "$ROOT"/web/*.css "$DIST/web/"
cp "$ROOT"/web/pkg/*.js "$ROOT"/web/pkg/*.wasm "$DIST/web/pkg/"
have_brotli=0
command -v brotli >/dev/null && have_brotli=1
[[ $have_brotli -eq 1 ]] || echo "build: no brotli on PATH: dist/ gets .gz only" >&2
while IFS= read -r -d '' f; do
  gzip -9 -n -k -f "$f"
  if [[ $have_brotli -eq 1 ]]; then brotli -q 11 -k -f "$f"; fi
done < <(find "$DIST" -type f \( -name '*.html' -o -name '*.js' -o -name '*.css' -o -name '*.wasm' \) -print0)
size() { stat -c %s "$1"; }
w="$DIST/web/pkg/rotorpath_app_bg.wasm"
echo "build: dist/ $(du -sb "$DIST" | cut -f1) bytes; wasm $(size "$w") raw, $(size "$w.gz") gzip$([[ -f "$w.br" ]] && echo ", $(size "$w.br") brotli")" >&2
