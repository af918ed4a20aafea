#!/usr/bin/env bash
# The discrepancy workflow on the paper's own measurements (docs/discrepancy.md): fitted on the
# real NAO's Table 3, Table 4 held out. Writes results/discrepancy_paper/ (report.md, figures,
# discrepancy.json, overlay.toml, summary.md); `kickbench report` puts summary.md in REPORT.md.
# Usage: scripts/discrepancy_paper.sh [KICKBENCH_BINARY]   (default build/kickbench)
set -euo pipefail
cd "$(dirname "$0")/.."
kb=${1:-build/kickbench}
out=results/discrepancy_paper
tmp=results/.discrepancy_paper.partial
rm -rf "$tmp"
"$kb" discrepancy experiments/discrepancy/paper.toml --out "$tmp" --threads 0 > "$tmp.txt"
mv "$tmp.txt" "$tmp/steps.txt"
{
  echo "## The discrepancy workflow on the paper's measurements (Table 3 fitted, Table 4 predicted)"
  echo
  echo "\`kickbench discrepancy experiments/discrepancy/paper.toml\` (docs/discrepancy.md): the real NAO's mean"
  echo "ball locations of Table 3 are the fitting data, Table 4's (without its full-speed row, which is Table 3's"
  echo "imitated left kick) are held out. The workflow's own report: [discrepancy_paper/report.md](discrepancy_paper/report.md)."
  echo
  echo '```'
  cat "$tmp/steps.txt"
  echo '```'
  echo
  # The report's Show section: Table 4 before and after, with the figure.
  sed -n '/^## 4. Show/,$p' "$tmp/report.md" | sed '1d' | sed 's|](show_|](discrepancy_paper/show_|'
} > "$tmp/summary.md"
rm -rf "$out"; mv "$tmp" "$out"
