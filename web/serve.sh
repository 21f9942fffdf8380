#!/usr/bin/env bash
# Build the page, then serve dist/ (and nothing else) on http://127.0.0.1:8080 (PORT to change),
# precompressed files included (web/server.py).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/web/build.sh"
PORT="${PORT:-8080}"
echo "open http://127.0.0.1:$PORT/ (Ctrl-C to stop)"
exec python3 "$ROOT/web/server.py" "$PORT" "$ROOT/dist"
