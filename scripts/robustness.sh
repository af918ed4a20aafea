#!/usr/bin/env bash
# Robustness on seeds nobody tuned on: runs the Table 3 suite with suite seeds 1000-1009
# (10 x 30 kicks per condition) and writes, per condition, the falls of all 300 kicks and the
# mean distance, and for each kick type the left-right difference of mean distances with its
# 95 % interval (Welch, normal quantile for the large df).
#   scripts/robustness.sh [BUILD] [OUT] [SUITE]   (default build, results/robustness, table3)
set -euo pipefail
BUILD=${1:-build}
OUT=${2:-results/robustness}
SUITE=${3:-experiments/table3.toml}
"$(dirname "$0")/run_seeds.sh" "$BUILD" "$OUT" "$SUITE"
all="$OUT/trials_all.csv"
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  { k = $c["condition"]; n[k]++; f[k] += $c["fell"]; d[k] += $c["distance_m"]; dd[k] += $c["distance_m"]^2 }
  END {
    print "| condition | kicks | falls | mean distance (m) | SD (m) |"
    print "|---|---:|---:|---:|---:|"
    for (k in n) { m = d[k] / n[k]; printf "| %s | %d | %d | %.3f | %.3f |\n", k, n[k], f[k], m, sqrt((dd[k] - n[k] * m * m) / (n[k] - 1)) }
    print ""
    print "| kick | left - right mean distance (m), 95 % | relative to the mean |"
    print "|---|---:|---:|"
    for (t in n) {
      if (t !~ /_left$/) continue
      base = substr(t, 1, length(t) - 5); r = base "_right"
      if (!(r in n)) continue
      ml = d[t] / n[t]; mr = d[r] / n[r]
      vl = (dd[t] - n[t] * ml * ml) / (n[t] - 1); vr = (dd[r] - n[r] * mr * mr) / (n[r] - 1)
      diff = ml - mr; half = 1.96 * sqrt(vl / n[t] + vr / n[r]); mean = (ml + mr) / 2
      printf "| %s | %+.3f +- %.3f | %+.1f %% +- %.1f %% |\n", base, diff, half, 100 * diff / mean, 100 * half / mean
    }
  }' "$all" > "$OUT/robustness.md"
cat "$OUT/robustness.md"
