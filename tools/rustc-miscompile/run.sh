#!/usr/bin/env bash
# Compiles repro.rs at each opt level with the `rustc` on PATH (or $RUSTC) and prints PASS/FAIL
# per build. It documents the rustc 1.95 miscompile described in repro.rs; it always exits 0.
# Usage: tools/rustc-miscompile/run.sh   (RUSTC=... or RUSTUP_TOOLCHAIN=... to pick a compiler)
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
rustc="${RUSTC:-rustc}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

"$rustc" --version --verbose
echo

build_and_run() { # label, rustc flags...
  local label="$1"
  shift
  if "$rustc" --edition 2024 "$@" "$here/repro.rs" -o "$out/repro" 2>"$out/err"; then
    local line
    line="$("$out/repro")"
    printf '%-4s  %-40s  %s\n' "${line##* }" "$label" "${line%:*}"
  else
    printf '%-4s  %-40s  %s\n' "-" "$label" "did not compile: $(head -n 1 "$out/err")"
  fi
}

for o in 0 1 2 3; do
  build_and_run "-C opt-level=$o" -C opt-level="$o"
done
for o in 1 3; do
  build_and_run "-C opt-level=$o --cfg workaround" -C opt-level="$o" --cfg workaround
done
# Diagnosis: the same builds without the MIR GVN pass (a -Z flag, so RUSTC_BOOTSTRAP=1).
for o in 1 3; do
  RUSTC_BOOTSTRAP=1 build_and_run "-C opt-level=$o -Z mir-enable-passes=-GVN" \
    -C opt-level="$o" -Z mir-enable-passes=-GVN
done
exit 0
