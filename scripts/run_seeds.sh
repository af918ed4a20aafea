#!/usr/bin/env bash
# Runs SUITE once per suite seed in SEEDS (default 1000-1009, seeds nobody tuned on) into
# OUT/seed_<s>/ and concatenates the trials into OUT/trials_all.csv. Used by robustness.sh and
# symmetry.sh.
#   scripts/run_seeds.sh BUILD OUT SUITE
set -euo pipefail
BUILD=$1
OUT=$2
SUITE=$3
SEEDS=${SEEDS:-"1000 1001 1002 1003 1004 1005 1006 1007 1008 1009"}
mkdir -p "$OUT"
for s in $SEEDS; do
  sed "s/^seed = .*/seed = $s/" "$SUITE" > "$OUT/suite_seed$s.toml"
  "$BUILD/kickbench" run "$OUT/suite_seed$s.toml" --out "$OUT/seed_$s" > "$OUT/seed_$s.log"
  echo "seed $s: $(tail -1 "$OUT/seed_$s.log")"
done
all="$OUT/trials_all.csv"
head -1 "$OUT/seed_${SEEDS%% *}/trials.csv" > "$all"
for s in $SEEDS; do tail -n +2 "$OUT/seed_$s/trials.csv" >> "$all"; done
