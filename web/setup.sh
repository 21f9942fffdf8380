#!/usr/bin/env bash
# Install what building (and, with --test, testing) the page needs. Idempotent and quiet:
# each step runs only when its tool is missing or has the wrong version.
#   web/setup.sh          wasm target + wasm-bindgen-cli + Debian's brotli (what web/build.sh needs)
#   web/setup.sh --test   also wasm-pack, Debian's chromium + chromium-driver, firefox-esr + xvfb,
#                         playwright-core
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WASM_BINDGEN_VERSION=0.2.130   # must equal the wasm-bindgen in Cargo.lock
WASM_PACK_VERSION=0.15.1

say() { echo "setup: $*" >&2; }

if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
  say "adding rust target wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown >/dev/null 2>&1
fi

if [[ "$(wasm-bindgen --version 2>/dev/null || true)" != "wasm-bindgen $WASM_BINDGEN_VERSION" ]]; then
  say "installing wasm-bindgen-cli $WASM_BINDGEN_VERSION (takes ~3 min)"
  # No --locked: one of its locked dependencies is missing from the registry.
  cargo install --quiet wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION" --force >/dev/null
fi

# brotli for dist/'s .br files (web/build.sh falls back to gzip only without it).
if ! command -v brotli >/dev/null; then
  say "installing Debian's brotli"
  export DEBIAN_FRONTEND=noninteractive
  if ! { apt-get install -y -qq brotli >/dev/null 2>&1 || { apt-get update -qq >/dev/null && apt-get install -y -qq brotli >/dev/null; }; }; then
    say "could not install brotli: dist/ gets gzip only"
  fi
fi

if [[ "${1:-}" == "--test" ]]; then
  if [[ "$(wasm-pack --version 2>/dev/null || true)" != "wasm-pack $WASM_PACK_VERSION" ]]; then
    say "installing wasm-pack $WASM_PACK_VERSION (takes ~2 min)"
    cargo install --quiet wasm-pack --version "$WASM_PACK_VERSION" --locked --force >/dev/null
  fi
  # Debian's browsers for the e2e test: Chromium (headless) and Firefox ESR (headed, on an
  # Xvfb display), in one apt run for whatever is missing.
  missing=()
  command -v chromium >/dev/null || missing+=(chromium)
  command -v chromedriver >/dev/null || missing+=(chromium-driver)
  command -v firefox-esr >/dev/null || missing+=(firefox-esr)
  command -v Xvfb >/dev/null || missing+=(xvfb)
  if [[ ${#missing[@]} -gt 0 ]]; then
    say "installing Debian's ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >/dev/null
    apt-get install -y -qq "${missing[@]}" >/dev/null
  fi
  if [[ ! -d "$ROOT/web/node_modules/playwright-core" ]]; then
    say "installing playwright-core (npm; no browser download)"
    (cd "$ROOT/web" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error >/dev/null)
  fi
fi
