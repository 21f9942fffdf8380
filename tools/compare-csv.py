#!/usr/bin/env python3
"""Compare the flight CSVs of two `rotorpath` builds on every shipped scenario.

    tools/compare-csv.py OLD_ROTORPATH NEW_ROTORPATH [--keep DIR] [--scenarios DIR]

Runs `simulate SCENARIO --out F.csv` with both binaries for every `*.toml` in
`crates/core/scenarios/` (or `--scenarios DIR`), once under the file's own integrator (dopri5 at
1e-9 by default) and once with `--method rk4`, and reports per column the largest difference:

- `rel`: max |old − new| / max(|old|, |new|) over the entries whose magnitude is at least
  1e-6 of the column's largest (so that a column passing through zero, e.g. e1 after
  convergence, is judged against its own scale there, not against 0);
- `scaled`: max |old − new| / max |old| over the column (the difference relative to the
  column's scale).

The summary also gives the largest `scaled` over the state columns alone (`t` … `gamma_dot`:
p, v, r3, γ, γ̇), which derived columns such as e4 (a small residual of large terms) can
exceed by orders of magnitude.

It also counts the fields whose text differs at all (`fields`), and of those the ones that
differ only in the sign of a zero (`-0` against `0`, equal as numbers). The row count, the `t`
column and the integrator's summary line (dopri5: steps accepted and rejected) must match,
else the pair is reported as DIFFERENT. Exit status 0 when every file
matched row for row (whatever the size of the differences), 1 otherwise. Standard library only.
"""

import argparse
import csv
import os
import subprocess
import sys
import tempfile

# t, px, py, pz, vx, vy, vz, r3x, r3y, r3z, gamma, gamma_dot: the state the integrator carries.
STATE_COLUMNS = 12
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(binary, scenario, method, out):
    cmd = [binary, "simulate", scenario, "--out", out]
    if method:
        cmd += ["--method", method]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"compare-csv: {' '.join(cmd)} failed: {p.stderr.strip()}")
    return p.stderr.strip()


def read_text(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def read(path):
    rows = read_text(path)
    return rows[0], [[float(x) for x in r] for r in rows[1:]]


def text_differences(old_csv, new_csv):
    """(fields whose text differs, of which only the sign of a zero differs)."""
    fields = zeros = 0
    for ra, rb in zip(read_text(old_csv), read_text(new_csv)):
        for a, b in zip(ra, rb):
            if a != b:
                fields += 1
                if float(a) == 0.0 and float(b) == 0.0:
                    zeros += 1
    return fields, zeros


def compare(old_csv, new_csv):
    """Per column (name, rel, scaled), or a string saying why the files do not line up."""
    h_old, old = read(old_csv)
    h_new, new = read(new_csv)
    if h_old != h_new:
        return "different headers"
    if len(old) != len(new):
        return f"{len(old)} rows vs {len(new)}"
    out = []
    for j, name in enumerate(h_old):
        a = [r[j] for r in old]
        b = [r[j] for r in new]
        scale = max(max(abs(x) for x in a), max(abs(x) for x in b))
        rel = 0.0
        scaled = 0.0
        for x, y in zip(a, b):
            d = abs(x - y)
            if d == 0.0:
                continue
            if scale > 0.0:
                scaled = max(scaled, d / scale)
            m = max(abs(x), abs(y))
            if m >= 1e-6 * scale:
                rel = max(rel, d / m)
        out.append((name, rel, scaled))
    if any(x != y for x, y in zip((r[0] for r in old), (r[0] for r in new))):
        return "the t columns differ"
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--keep", help="write the CSVs here (default: a temporary directory)")
    ap.add_argument("--scenarios", default=os.path.join(ROOT, "crates/core/scenarios"))
    args = ap.parse_args()
    work = args.keep or tempfile.mkdtemp(prefix="compare-csv-")
    os.makedirs(work, exist_ok=True)
    stems = sorted(f[:-5] for f in os.listdir(args.scenarios) if f.endswith(".toml"))
    worst = (0.0, "", "")
    worst_scaled = (0.0, "", "")
    worst_state = (0.0, "", "")
    ok = True
    print(f"{'scenario':<12} {'method':<7} {'max rel':>10} {'(column)':<12} {'max scaled':>10} {'(column)':<12} {'fields':>8} {'(±0)':>6}")
    for stem in stems:
        scenario = os.path.join(args.scenarios, stem + ".toml")
        for method in (None, "rk4"):
            tag = method or "default"
            f_old = os.path.join(work, f"{stem}-{tag}-old.csv")
            f_new = os.path.join(work, f"{stem}-{tag}-new.csv")
            s_old = run(args.old, scenario, method, f_old)
            s_new = run(args.new, scenario, method, f_new)
            res = compare(f_old, f_new)
            if isinstance(res, str):
                ok = False
                print(f"{stem:<12} {tag:<7} DIFFERENT: {res}")
                continue
            if s_old.split("error estimate")[0] != s_new.split("error estimate")[0]:
                ok = False
                print(f"{stem:<12} {tag:<7} DIFFERENT step counts:\n  old: {s_old}\n  new: {s_new}")
            name_r, rel, _ = max(res, key=lambda c: c[1])
            name_s, _, scaled = max(res, key=lambda c: c[2])
            if rel == 0.0:
                name_r = "-"
            if scaled == 0.0:
                name_s = "-"
            fields, zeros = text_differences(f_old, f_new)
            print(f"{stem:<12} {tag:<7} {rel:>10.2e} {name_r:<12} {scaled:>10.2e} {name_s:<12} {fields:>8} {zeros:>6}")
            worst = max(worst, (rel, f"{stem}/{tag}", name_r))
            worst_scaled = max(worst_scaled, (scaled, f"{stem}/{tag}", name_s))
            state = res[: STATE_COLUMNS]
            name_x, _, state_scaled = max(state, key=lambda c: c[2])
            worst_state = max(worst_state, (state_scaled, f"{stem}/{tag}", name_x))
    print(f"largest relative difference: {worst[0]:.2e} ({worst[1]}, column {worst[2]})")
    print(f"largest difference relative to the column's scale: {worst_scaled[0]:.2e} "
          f"({worst_scaled[1]}, column {worst_scaled[2]})")
    print(f"largest difference in a state column (t … gamma_dot) relative to its scale: "
          f"{worst_state[0]:.2e} ({worst_state[1]}, column {worst_state[2]})")
    print(f"CSVs in {work}")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
