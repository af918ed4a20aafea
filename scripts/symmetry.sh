#!/usr/bin/env bash
# Left/right symmetry on a mirror-symmetric robot (issue 13, item 6; docs/kick_engine.md):
# runs experiments/symmetry.toml with suite seeds 1000-1009 (10 x 30 kicks per condition; each
# right kick is the mirror image of the left kick with the same seed) and writes, per kick
# type, the paired left - right difference of distance with its 95 % t interval, absolute and
# relative to the mean distance, and the unpaired (Welch) interval for comparison.
#   scripts/symmetry.sh [BUILD] [OUT]   (default build, results/symmetry)
set -euo pipefail
BUILD=${1:-build}
OUT=${2:-results/symmetry}
SUITE=${SUITE:-experiments/symmetry.toml}
"$(dirname "$0")/run_seeds.sh" "$BUILD" "$OUT" "$SUITE"
all="$OUT/trials_all.csv"
# t quantile (0.975) by the Cornish-Fisher expansion in 1/df (error < 1e-4 for df >= 30).
awk -F, 'function tq(df,  z) { z = 1.959964; return z + (z^3 + z) / (4 * df) + (5 * z^5 + 16 * z^3 + 3 * z) / (96 * df^2) }
  NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  { k = $c["condition"]; side = k ~ /_left$/ ? "left" : k ~ /_right$/ ? "right" : ""; if (side == "") next
    t = substr(k, 1, length(k) - length(side) - 1); d = $c["distance_m"]
    n[t, side]++; s[t, side] += d; ss[t, side] += d * d; f[t, side] += $c["fell"]; types[t] = 1
    dist[t, side, $c["seed"]] = d; seeds[t, $c["seed"]] = 1 }
  END {
    print "| kick | pairs | falls left / right | mean distance left / right (m) | paired left - right (m), 95 % | relative | unpaired (Welch), relative |"
    print "|---|---:|---:|---:|---:|---:|---:|"
    for (t in types) {
      np = 0; sd = 0; sdd = 0
      for (key in seeds) { split(key, p, SUBSEP); if (p[1] != t) continue
        if (!((t, "left", p[2]) in dist) || !((t, "right", p[2]) in dist)) continue
        x = dist[t, "left", p[2]] - dist[t, "right", p[2]]; np++; sd += x; sdd += x * x }
      if (np < 2) continue
      md = sd / np; half = tq(np - 1) * sqrt((sdd - np * md * md) / (np - 1) / np)
      ml = s[t, "left"] / n[t, "left"]; mr = s[t, "right"] / n[t, "right"]; mean = (ml + mr) / 2
      vl = (ss[t, "left"] - n[t, "left"] * ml * ml) / (n[t, "left"] - 1)
      vr = (ss[t, "right"] - n[t, "right"] * mr * mr) / (n[t, "right"] - 1)
      uh = 1.959964 * sqrt(vl / n[t, "left"] + vr / n[t, "right"])
      printf "| %s | %d | %d / %d | %.3f / %.3f | %+.4f +- %.4f | %+.2f %% +- %.2f %% | %+.2f %% +- %.2f %% |\n",
        t, np, f[t, "left"], f[t, "right"], ml, mr, md, half, 100 * md / mean, 100 * half / mean,
        100 * (ml - mr) / mean, 100 * uh / mean
    }
  }' "$all" > "$OUT/symmetry.md"
cat "$OUT/symmetry.md"
