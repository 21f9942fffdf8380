#!/usr/bin/env bash
# The turbulence numbers of docs/real-world.md: the tracking error under Dryden turbulence
# (light / moderate / severe, drag 0.4 N·s/m, no mean wind, the page's defaults otherwise), on
# the paper's path and holding a point, over ten turbulence seeds; sweeps of 400 random starts
# at moderate and severe; and a tilt × azimuth atlas of the paper's start in a steady wind.
# Run from the repository root with the release binary built (cargo build --release -p rotorpath):
#   assets/results/realworld/turbulence.sh [path/to/rotorpath]
set -euo pipefail
bin=${1:-target/release/rotorpath}
dir=assets/results/realworld
out=$dir/out
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"

# 1. RMS and peak ‖e1‖ over t ≥ 20 s (both cases have converged by 10 s without turbulence).
table=$out/turbulence-error.csv
echo "case,intensity,seed,rms_e1_m,peak_e1_m,final_t_s" > "$table"
for case in paper hold; do
  for level in none light moderate severe; do
    prefix=turbulence; [ "$case" = hold ] && prefix=hold-turbulence
    for seed in 1 2 3 4 5 6 7 8 9 10; do
      f=$tmp/$case-$level-$seed.toml
      if [ "$level" = none ]; then
        # The severe file without [environment.turbulence]: drag alone, the air at rest.
        sed '/^\[environment.turbulence\]/,$d' "$dir/$prefix-severe.toml" > "$f"
        [ "$seed" = 1 ] || continue
      else
        sed -e "s/^seed = .*/seed = $seed/" "$dir/$prefix-$level.toml" > "$f"
      fi
      "$bin" simulate "$f" --quiet --out "$tmp/run.csv"
      awk -F, -v c="$case" -v l="$level" -v s="$seed" \
        'NR>1 {t=$1} NR>1 && $1>=20 {n++; e=$15^2+$16^2+$17^2; q+=e; if(e>m)m=e}
         END {printf "%s,%s,%s,%.4f,%.4f,%.2f\n", c, l, s, sqrt(q/n), sqrt(m), t}' \
        "$tmp/run.csv" >> "$table"
    done
  done
done
echo "per intensity (mean of the ten seeds' RMS, their range; the largest peak):"
awk -F, 'NR>1 {k=$1" "$2; n[k]++; s[k]+=$4; if(!(k in lo)||$4<lo[k])lo[k]=$4; if($4>hi[k])hi[k]=$4; if($5>p[k])p[k]=$5}
  END {for (k in n) printf "  %-16s rms %.4f m (%.4f–%.4f), peak %.4f m, %d runs\n", k, s[k]/n[k], lo[k], hi[k], p[k], n[k]}' \
  "$table" | sort

# 2. Sweeps: 400 random starts (seed 1, the default start distribution; the turbulence's own
# seed is the file's, 1, in every run), converged when the true ‖e1‖ stays below 0.5 m, then
# 0.2 m, for 1 s (under severe turbulence ‖e1‖ peaks near 0.4 m). The baseline is drag alone.
for tol in 0.5 0.2; do
  for s in drag-only turbulence-moderate turbulence-severe; do
    printf 'sweep %s, tolerance %s m: ' "$s" "$tol"
    "$bin" sweep "$dir/$s.toml" --runs 400 --tolerance "$tol" --quiet --out "$out/sweep-$s-tol$tol.csv" 2>/dev/null | tail -n 1
  done
done

# 3. Atlas: the paper's start over 16 × 16 initial attitudes (tilt × azimuth), calm, in a
# steady wind (3.6 m/s, drag 0.4), and in that wind with severe turbulence on top; converged
# within 0.2 m held 1 s (the steady wind's offset is about 0.1 m).
for s in paper paper-wind paper-wind-severe; do
  f=$dir/$s.toml
  [ "$s" = paper ] && f=assets/scenarios/paper.toml
  echo "atlas $s:"
  "$bin" atlas "$f" --x tilt:0:180:16 --y azimuth:0:360:16 --controller paper,paper-limited \
    --tolerance 0.2 --quiet --out "$out/atlas-$s.csv" --plot "$out/atlas-$s.png" >/dev/null 2>&1
  awk -F, '!/^#/ && $1!="controller" {n[$1]++; if($6=="converged") {c[$1]++; t[$1]+=$7; if($7>w[$1])w[$1]=$7} else s[$1]=$6}
    END {for (k in n) printf "  %s: %d/%d converged, mean %.2f s, worst %.2f s%s\n", k, c[k], n[k], t[k]/(c[k]?c[k]:1), w[k], (k in s) ? ", the rest " s[k] : ""}' \
    "$out/atlas-$s.csv" | sort
done
