#!/usr/bin/env bash
# Build the page, then serve the repository root on http://127.0.0.1:8080 (PORT to change).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/web/build.sh"
PORT="${PORT:-8080}"
echo "open http://127.0.0.1:$PORT/ (Ctrl-C to stop)"
exec python3 "$ROOT/web/server.py" "$PORT" "$ROOT"
