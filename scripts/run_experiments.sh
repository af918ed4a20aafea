#!/usr/bin/env bash
# The main job (`make experiments`): runs every experiment that exists and writes its outputs
# under results/, with results/REPORT.md as the overview. Each experiment writes into a
# temporary directory that is renamed into place only when complete, so an interrupted run
# never leaves partial results looking complete; rerunning starts that experiment afresh.
# Usage: scripts/run_experiments.sh [BUILD_DIR]   (default build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
kb="$build/kickbench"
[ -x "$kb" ] || { echo "run_experiments: $kb not found; run 'make experiments'" >&2; exit 2; }
mkdir -p results

# run_experiment NAME COMMAND...: COMMAND runs with $out set to a fresh directory.
run_experiment() {
  local name=$1; shift
  local final="results/$name" tmp="results/.$name.partial"
  rm -rf "$tmp"; mkdir -p "$tmp"
  echo "== $name"
  out="$tmp" "$@"
  rm -rf "$final"; mv "$tmp" "$final"
}

foundation() {
  "$kb" robot info --pose zero --json > "$out/robot_info_zero.json"
  "$kb" robot info --pose stand --json > "$out/robot_info_stand.json"
  "$kb" robot info --pose zero > "$out/robot_info_zero.txt"
  # The standing robot for 10 s with default noise, the ball rolled past it.
  "$kb" sim --duration-s 10 --seed 1 --ball-speed-m-s 2 --ball-direction-deg 30 \
      --trace "$out/standing_10s_trace.csv" --json > "$out/standing_10s.json"
  "$kb" sim --duration-s 10 --seed 1 --ball-speed-m-s 2 --ball-direction-deg 30 > "$out/standing_10s.txt"
  # Ball-roll checks: rolling without slip at 1, 2, 4 m/s, and a sliding launch.
  for v in 1 2 4; do
    for dir in 0 45 120; do
      "$kb" sim --duration-s 3 --seed 1 --ball-speed-m-s "$v" --ball-direction-deg "$dir" \
          --ball-start-m 1,0 > "$out/ball_roll_${v}ms_${dir}deg.txt"
    done
  done
  "$kb" sim --duration-s 3 --seed 1 --ball-speed-m-s 3 --sliding --ball-start-m 1,0 \
      > "$out/ball_slide_3ms.txt"
}

dmp_figures() {
  "$kb" dmp figures --out "$out" > "$out/log.txt"
}

run_experiment foundation foundation
if "$kb" dmp --help > /dev/null 2>&1; then run_experiment dmp_figures dmp_figures; fi

# The overview.
report=results/.REPORT.md.partial
{
  echo "# kickbench results"
  echo
  echo "Written by \`make experiments\` ($("$kb" --version)) on $(date -u +%Y-%m-%dT%H:%M:%SZ)."
  echo
  echo "## Foundation: the NAO V5 standing in Bullet, the SPL ball"
  echo
  echo "Robot description at the zero pose (results/foundation/robot_info_zero.json):"
  echo
  echo '```'
  head -5 results/foundation/robot_info_zero.txt
  echo '```'
  echo
  echo "Standing 10 s from the stand pose with default sensor noise, ball rolled at 2 m/s"
  echo "(trace: results/foundation/standing_10s_trace.csv):"
  echo
  echo '```'
  cat results/foundation/standing_10s.txt
  echo '```'
  echo
  echo "Ball rolled without slip (configured rolling deceleration 0.3 m/s^2), 3 s each:"
  echo
  echo '```'
  for f in results/foundation/ball_roll_*.txt results/foundation/ball_slide_3ms.txt; do
    printf '%-22s %s\n' "$(basename "$f" .txt)" "$(grep '^ball:' "$f")"
  done
  echo '```'
  if [ -d results/dmp_figures ]; then
    echo
    echo "## DMP figures (the paper's Figs. 4 and 5)"
    echo
    for png in results/dmp_figures/*.png; do
      [ -e "$png" ] && echo "![$(basename "$png" .png)](dmp_figures/$(basename "$png"))"
    done
  fi
} > "$report"
mv "$report" results/REPORT.md
echo "run_experiments: wrote results/REPORT.md"
